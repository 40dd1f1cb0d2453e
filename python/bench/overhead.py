"""The Python layer's overhead on one trial: each ``gaitlab.trial(...)``
call, timed from Python, against the part of that same call spent in Rust
(the checks, robot load and walk that a Rust program runs for the trial),
timed inside the module. Both times are of the same walk, so the machine's
load cancels out of their difference: what is left is Python's argument and
result conversions and the GIL's release and return. Prints medians and
the overhead.

    make bench-python          # or: python python/bench/overhead.py [--rounds N] [--duration S]
"""

import argparse
import platform
import statistics
import time

import gaitlab
from gaitlab import _gaitlab


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--duration", type=float, default=5.0, help="s of walking per trial")
    args = parser.parse_args()
    keywords = {"robot": "darwin", "controller": "cpg", "context": {"slope": 2}, "duration": args.duration}
    gaitlab.trial(**keywords)  # warm-up: page in the library and the model
    calls, rust = [], []
    for _ in range(args.rounds):
        start = time.perf_counter()
        gaitlab.trial(**keywords)
        calls.append(time.perf_counter() - start)
        rust.append(_gaitlab._last_rust_seconds())
    overheads = [call - inside for call, inside in zip(calls, rust)]
    percent = [100 * o / inside for o, inside in zip(overheads, rust)]
    print(
        f"one {args.duration:g}-s darwin cpg trial (slope 2°), {args.rounds} calls; "
        f"{platform.node()}, Python {platform.python_version()}, {time.strftime('%Y-%m-%d')}"
    )
    print(f"  the call from Python:   median {statistics.median(calls) * 1e3:9.3f} ms")
    print(f"  its part in Rust:       median {statistics.median(rust) * 1e3:9.3f} ms")
    print(
        f"  Python's overhead:      median {statistics.median(overheads) * 1e6:9.1f} µs = "
        f"{statistics.median(percent):.3f} % (max {max(percent):.3f} %; goal < 1 %)"
    )


if __name__ == "__main__":
    main()
