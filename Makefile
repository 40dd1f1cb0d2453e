# The README's commands. Each target does its own set-up (idempotent).
CARGO ?= cargo

.PHONY: setup demo test bench test-mpi bench-mpi python test-python bench-python

setup:
	@bash scripts/setup-mujoco.sh

# Short end-to-end demo on the built-in robot.
demo: setup
	$(CARGO) build --release -p gaitlab
	bash scripts/demo.sh

# Every test of the workspace. The report's browser tests need Chromium and
# the MuJoCo-Python worker's test its Python bindings: installed here when
# apt-get and pip can, else those tests skip with a message (under CI=true
# they fail instead).
test: setup
	@bash scripts/setup-browser.sh
	@bash scripts/setup-python-mujoco.sh
	$(CARGO) test --workspace

# Benchmarks that print their figures (quoted in the README).
bench: setup
	$(CARGO) bench -p sim --bench trial
	$(CARGO) bench -p moo
	$(CARGO) bench -p pipeline --bench explore

# The optional MPI feature (docs/mpi.md): installs Open MPI and libclang
# (Debian packages, scripts/setup-mpi.sh), then runs the MPI module's unit
# tests and the tests that start `mpirun -n 3`. `make test` needs none of it.
# `--workspace` keeps the dependencies' features those of `make test`, so
# after it only evaluate, pipeline and gaitlab are rebuilt (with `-p
# evaluate` alone, cargo would resolve other features and rebuild sim and
# MuJoCo's bindings).
MPI_FEATURES = --workspace --features pipeline/mpi,gaitlab/mpi
test-mpi: setup
	@bash scripts/setup-mpi.sh
	$(CARGO) test $(MPI_FEATURES) --lib mpi::
	$(CARGO) test $(MPI_FEATURES) --test mpi

# Trials/s on 2 threads vs `mpirun -n 3`, and the messaging cost per trial.
bench-mpi: setup
	@bash scripts/setup-mpi.sh
	$(CARGO) bench -p pipeline --features mpi --bench mpi

# The thesis's ramp study (configs/darwin-ramps.toml: 13 ramps × 100 × 100
# of 20-s trials, then sensitivity and adapt-eval) projected onto this
# machine from a measured sample (ramps 0, 6, 12°, 3 generations at full
# population: 2–3 minutes on 2 busy cores), beside the goal of under an hour;
# GAITLAB_PROJECTION_RAMPS=0,3,6,9,12 GAITLAB_PROJECTION_GENERATIONS=6 for a
# bigger sample.
.PHONY: bench-projection
bench-projection: setup
	$(CARGO) bench -p pipeline --bench projection

# gaitlab against the Python peer baseline (../shared/peer) on the same OP3
# exploration, in one run: simulated seconds per wall second of each and
# their ratio (scripts/bench-peer.sh; installs the peer's venv once).
.PHONY: bench-peer
bench-peer: setup
	$(CARGO) build --release -p gaitlab
	bash scripts/bench-peer.sh

# The Python package (docs/python.md): builds the wheel (maturin, release,
# into target/) and installs it into the git-ignored venv target/python-venv,
# which scripts/setup-python-venv.sh makes once (maturin, pytest, numpy,
# pandas, matplotlib, tqdm from PyPI). Outside it: `pip install ./python`.
PYTHON_VENV = target/python-venv/bin/python
python: setup
	@bash scripts/setup-python-venv.sh >/dev/null
	PATH="$(CURDIR)/target/python-venv/bin:$$PATH" $(PYTHON_VENV) -m pip install --quiet --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./python

# pytest on the installed package; some tests compare with the release
# `gaitlab` binary (GAITLAB=BINARY to test another).
GAITLAB ?= target/release/gaitlab
test-python: python
	$(CARGO) build --release -p gaitlab
	GAITLAB=$(GAITLAB) $(PYTHON_VENV) -m pytest -q python/tests

# One trial from Python against the same trial from Rust, in one process:
# the Python layer's overhead (python/bench/overhead.py).
bench-python: python
	$(PYTHON_VENV) python/bench/overhead.py
