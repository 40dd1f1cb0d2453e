"""What the tests share: the repository, the `gaitlab` binary to compare
with, a small exploration config, and stores made once per session."""

import io
import json
import os
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest

import gaitlab

ROOT = Path(__file__).resolve().parents[2]


def require(what: str, reason: str):
    """A missing test dependency: skip, but fail under CI=true."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} is missing under CI=true: {reason}")
    pytest.skip(f"SKIPPED: {what} is missing: {reason}")


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `gaitlab` binary (GAITLAB, default target/release/gaitlab)."""
    binary = Path(os.environ.get("GAITLAB", ROOT / "target" / "release" / "gaitlab"))
    if not binary.is_file():
        require(str(binary), "build it with `cargo build --release -p gaitlab` (make test-python does)")
    return binary.resolve()


def run_cli(binary: Path, *args, cwd=None, check=True) -> subprocess.CompletedProcess:
    result = subprocess.run(
        [str(binary), *map(str, args)], cwd=cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    if check and result.returncode != 0:
        raise AssertionError(f"gaitlab {' '.join(map(str, args))} failed ({result.returncode}): {result.stderr}")
    return result


def cli_message(binary: Path, *args, cwd=None) -> str:
    """The message of a command refused as bad input (exit status 2)."""
    result = run_cli(binary, *args, cwd=cwd, check=False)
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert result.stderr.startswith("gaitlab: "), result.stderr
    return result.stderr[len("gaitlab: ") :].rstrip("\n")


def read_csv(text: str) -> pd.DataFrame:
    return gaitlab._read_csv(io.StringIO(text))


def small_config(folder: Path) -> Path:
    """configs/quick.toml at 8 × 3 with 2-s trials (72 trials), as the CLI's tests use it."""
    quick = (ROOT / "configs" / "quick.toml").read_text()
    base = json.dumps(str(ROOT / "params" / "cpg-darwin-default.toml"))
    text = (
        quick.replace('"../params/cpg-darwin-default.toml"', base)
        .replace("population = 16", "population = 8")
        .replace("generations = 6", "generations = 3")
        .replace("duration = 5.0", "duration = 2.0")
    )
    assert text != quick
    path = folder / "small.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="session")
def config(tmp_path_factory) -> Path:
    return small_config(tmp_path_factory.mktemp("config"))


@pytest.fixture(scope="session")
def explored(config, tmp_path_factory) -> Path:
    """An uninterrupted Python exploration of the small config (2 workers)."""
    path = tmp_path_factory.mktemp("explored") / "small.sqlite"
    store = gaitlab.explore(config, store=path, workers=2, progress=False)
    assert store.finished
    return path


@pytest.fixture(scope="session")
def with_sensitivity(explored, tmp_path_factory) -> Path:
    """A copy of the explored store with D_s over its three slopes."""
    path = tmp_path_factory.mktemp("sensitivity") / "small.sqlite"
    shutil.copy(explored, path)
    gaitlab.sensitivity(path, workers=2, progress=False)
    return path


def copy(store: Path, folder: Path, name: str = "copy.sqlite") -> Path:
    path = folder / name
    shutil.copy(store, path)
    return path
