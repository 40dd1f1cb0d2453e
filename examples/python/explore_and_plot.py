"""gaitlab from Python: one recorded walk, an exploration of
configs/quick.toml (3 slopes, 288 trials: about a minute on 2 cores, resumed
if run again), and a figure of its fronts and the walk, drawn with
matplotlib from the DataFrames.

    make python
    target/python-venv/bin/python examples/python/explore_and_plot.py
    # → runs/python-example/quick.sqlite and runs/python-example/fronts.png
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no window
import matplotlib.pyplot as plt

import gaitlab

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "quick.toml")
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "python-example")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    walk = gaitlab.trial(robot="darwin", controller="cpg", context={"slope": 4}, duration=5.0, record=True)
    verdict = "walked the whole 5 s" if walk.success else f"{walk.failure} at {walk.fall_time:.2f} s"
    print(f"default gait on a 4° slope: {verdict}, v_mean = {walk.features['v_mean']:.4f} m/s")

    store = gaitlab.explore(args.config, store=args.out / f"{args.config.stem}.sqlite")
    trials, fronts = store.trials(), store.fronts()
    print(f"{len(trials)} trials, {trials['success'].mean():.0%} walked; fronts of {fronts.groupby('context').size().to_dict()}")

    figure, (objectives, path) = plt.subplots(1, 2, figsize=(11, 4.5))
    walked = trials[trials["success"]]
    objectives.scatter(walked["v_mean"], walked["tau_mean"], s=8, color="0.8", label="walked (every context)")
    for label, front in fronts.groupby("context", sort=False):
        front = front.sort_values("v_mean")
        objectives.plot(front["v_mean"], front["tau_mean"], "o-", markersize=4, label=f"front, {label}")
    objectives.set(xlabel="v_mean (m/s)", ylabel="tau_mean (N·m)", title="Pareto fronts (maximize v, minimize τ)")
    objectives.legend(fontsize=8)

    series = walk.series
    path.plot(series["torso_x"], series["torso_y"], label="torso")
    path.plot(series["cop_x"], series["cop_y"], ".", markersize=1, alpha=0.4, label="centre of pressure")
    path.set(xlabel="x (m)", ylabel="y (m)", title="the recorded walk on a 4° slope (from above)")
    path.axis("equal")
    path.legend(fontsize=8)

    figure.tight_layout()
    png = args.out / "fronts.png"
    figure.savefig(png, dpi=120)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
