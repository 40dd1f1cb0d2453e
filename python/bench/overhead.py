"""The Python layer's overhead on one trial: ``gaitlab.trial(...)`` against
the same trial timed inside Rust (checks, robot load and walk, without
Python's argument and result conversions), alternated in one process so
that the machine's load hits both alike. Prints medians and the overhead.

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
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--duration", type=float, default=5.0, help="s of walking per trial")
    args = parser.parse_args()
    keywords = {"robot": "darwin", "controller": "cpg", "context": {"slope": 2}, "duration": args.duration}
    request = gaitlab._request(**keywords)
    gaitlab.trial(**keywords)  # warm-up: page in the library and the model
    rust, python = [], []
    for _ in range(args.rounds):
        rust.append(_gaitlab._time_trial(request))
        start = time.perf_counter()
        gaitlab.trial(**keywords)
        python.append(time.perf_counter() - start)
    r, p = statistics.median(rust), statistics.median(python)
    print(f"one {args.duration:g}-s darwin cpg trial, {args.rounds} rounds alternated, {platform.node()}, {time.strftime('%Y-%m-%d')}")
    print(f"  Rust   (in the module): median {r * 1e3:8.2f} ms   min {min(rust) * 1e3:8.2f} ms")
    print(f"  Python (gaitlab.trial): median {p * 1e3:8.2f} ms   min {min(python) * 1e3:8.2f} ms")
    print(f"  overhead: {100 * (p - r) / r:+.2f} % of the median, {100 * (min(python) - min(rust)) / min(rust):+.2f} % of the minimum (goal < 1 %)")


if __name__ == "__main__":
    main()
