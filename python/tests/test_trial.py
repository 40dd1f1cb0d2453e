"""gaitlab.trial and gaitlab.trials against `gaitlab trial`."""

import json
import threading
import time

import pandas as pd
import pytest

import gaitlab
from conftest import read_csv, run_cli

# (keywords of gaitlab.trial, the same as flags of `gaitlab trial`)
CASES = [
    ({"duration": 2.0}, ["--duration", "2"]),
    (
        {"context": {"slope": 4}, "params": {"period": 0.6}, "duration": 2.0},
        ["--context", "slope=4", "--param", "period=0.6", "--duration", "2"],
    ),
    (
        {"context": {"friction": 0.3, "slope": 6}, "penalty": "fixed", "duration": 3.0},
        ["--context", "friction=0.3", "--context", "slope=6", "--penalty", "fixed", "--duration", "3"],
    ),
    # A fall: penalized features differ from the measured ones.
    (
        {"params": {"o_hip_roll": -60, "a_flexion_hip": 80}, "duration": 5.0},
        ["--param", "o_hip_roll=-60", "--param", "a_flexion_hip=80", "--duration", "5"],
    ),
]

CLI_FIELDS = ["robot", "controller", "success", "failure", "reason", "fall_time", "duration", "context", "params", "features", "penalized"]


@pytest.mark.parametrize("keywords,flags", CASES)
def test_a_trial_equals_the_cli_json(cli, keywords, flags):
    expected = json.loads(run_cli(cli, "trial", "--json", *flags).stdout)
    result = gaitlab.trial(**keywords)
    got = {name: getattr(result, name) for name in CLI_FIELDS}
    assert got == {name: expected[name] for name in CLI_FIELDS}
    assert result.wall_time > 0


def test_the_cases_include_a_fall_and_a_walk():
    outcomes = [gaitlab.trial(**keywords) for keywords, _ in CASES[::3]]
    assert outcomes[0].success and outcomes[0].failure is None
    fall = outcomes[1]
    assert not fall.success and fall.failure == "fall" and 0 < fall.fall_time < 5
    assert fall.penalized["v_mean"] != fall.features["v_mean"]


def test_a_recorded_series_is_the_cli_record_csv(cli, tmp_path):
    csv = tmp_path / "walk.csv"
    run_cli(cli, "trial", "--duration", "1", "--context", "slope=2", "--record", csv)
    result = gaitlab.trial(duration=1.0, context={"slope": 2}, record=True)
    expected = gaitlab._read_csv(csv)
    assert isinstance(result.series, pd.DataFrame)
    assert list(result.series.columns) == list(expected.columns)
    assert list(result.series.columns[:4]) == ["time", "torso_x", "torso_y", "torso_z"]
    assert len(result.series) > 100
    pd.testing.assert_frame_equal(result.series, expected)
    assert gaitlab.trial(duration=1.0).series is None


def test_a_batch_is_the_same_whatever_the_workers():
    specs = [
        {"duration": 1.5, "context": {"slope": slope}, "params": {"period": period}}
        for slope in (0, 3)
        for period in (0.5, 0.7)
    ]
    one = gaitlab.trials(specs, workers=1)
    two = gaitlab.trials(specs, workers=2)
    alone = [gaitlab.trial(**spec) for spec in specs]
    # wall_time and series are left out of the comparison.
    assert one == two == alone
    assert [r.context["slope"] for r in one] == [0, 0, 3, 3]
    assert len({r.features["v_mean"] for r in one}) == 4


def test_a_trial_releases_the_gil_while_it_simulates():
    times = {}

    def walk():
        times["start"] = time.perf_counter()
        gaitlab.trial(duration=20.0)
        times["end"] = time.perf_counter()

    thread = threading.Thread(target=walk)
    thread.start()
    ticks = []
    while thread.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.002)
    thread.join()
    during = [t for t in ticks if times["start"] <= t <= times["end"]]
    call = times["end"] - times["start"]
    assert call > 0.1, call
    # Had the walk held the GIL, this thread would have waited for all of it.
    assert len(during) > 3, (len(during), call)
    assert max(b - a for a, b in zip(during, during[1:])) < call / 3
