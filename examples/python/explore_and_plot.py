"""gaitlab from Python: the default gait on a 4° slope, an exploration of
configs/quick.toml (3 slopes, 288 trials: about a minute on 2 cores, resumed
if run again), its fastest front solution on the steepest slope walked
again, and a figure of the fronts and both walks, drawn with matplotlib
from the DataFrames.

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


def verdict(walk: gaitlab.TrialResult) -> str:
    if walk.success:
        return f"walked the whole {walk.duration:g} s at {walk.features['v_mean']:.3f} m/s"
    return f"{walk.failure} at {walk.fall_time:.2f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "quick.toml")
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "python-example")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    slope = {"slope": 4}

    default = gaitlab.trial(robot="darwin", controller="cpg", context=slope, duration=5.0, record=True)
    print(f"default gait on a 4° slope: {verdict(default)}")

    store = gaitlab.explore(args.config, store=args.out / f"{args.config.stem}.sqlite")
    trials, fronts = store.trials(), store.fronts()
    sizes = fronts.groupby("context").size().to_dict()
    print(f"{len(trials)} trials, {trials['success'].mean():.0%} walked; front sizes {sizes}")

    # The fastest front solution of the steepest explored slope, walked there again.
    steepest = fronts[fronts["slope"] == fronts["slope"].max()]
    best = steepest.loc[steepest["v_mean"].idxmax()]
    tuned = {name: float(best[name]) for name in store.config["params"]["tune"]}
    context = {"slope": float(best["slope"])}
    duration = store.config["trial"]["duration"]
    walk = gaitlab.trial(context=context, params=tuned, duration=duration, record=True)
    print(f"fastest front solution at {best['context']} ({tuned}): {verdict(walk)}")

    figure, (objectives, progress) = plt.subplots(1, 2, figsize=(11, 4.5))
    walked = trials[trials["success"]]
    objectives.scatter(walked["v_mean"], walked["tau_mean"], s=8, color="0.8", label="walked (every context)")
    for label, front in fronts.groupby("context", sort=False):
        objectives.scatter(front["v_mean"], front["tau_mean"], s=24, label=f"front, {label}")
    # The fronts are of three objectives (v_mean, tau_mean, cop_distance): two are drawn.
    objectives.set(xlabel="v_mean (m/s)", ylabel="tau_mean (N·m)", title="trials and fronts: speed against torque")
    objectives.legend(fontsize=8)

    for name, result in [("default gait, 4°", default), (f"fastest front solution, {best['context']}", walk)]:
        series = result.series
        progress.plot(series["time"], series["torso_x"], label=f"{name}: {verdict(result)}")
    progress.set(xlabel="time (s)", ylabel="torso x (m)", title="forward progress of the recorded walks")
    progress.legend(fontsize=8)

    figure.tight_layout()
    png = args.out / "fronts.png"
    figure.savefig(png, dpi=120)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
