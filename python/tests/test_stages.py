"""sensitivity, adapt and adapt_eval against their commands; progress."""

import json

import pandas as pd

import gaitlab
from conftest import copy, read_csv, run_cli


def test_sensitivity_equals_the_command(cli, explored, tmp_path):
    mine = copy(explored, tmp_path, "mine.sqlite")
    theirs = copy(explored, tmp_path, "theirs.sqlite")
    run_cli(cli, "sensitivity", theirs, "--contexts", "slope=1", "--workers", "2")
    events = []
    tables = gaitlab.sensitivity(mine, contexts={"slope": [1]}, workers=1, progress=events.append)
    assert gaitlab.Store(mine).dump() == gaitlab.Store(theirs).dump()
    assert tables, "the sensitivity tables"
    for name, frame in tables.items():
        # The command saves each table beside its store.
        expected = gaitlab._read_csv(tmp_path / f"theirs.{name}.csv")
        pd.testing.assert_frame_equal(frame, expected)
        assert frame.attrs["title"]
    # One event per trial, the last with all of D_s.
    assert events[-1].done == events[-1].total == len(gaitlab.Store(mine).sensitivity())
    assert [e.done for e in events] == sorted(e.done for e in events)
    assert {e.stage for e in events} == {"sensitivity"}


def test_adapt_equals_the_command_json(cli, with_sensitivity, tmp_path):
    mine = copy(with_sensitivity, tmp_path, "mine.sqlite")
    theirs = copy(with_sensitivity, tmp_path, "theirs.sqlite")
    flags = ["--context", "slope=3", "--requirements", "speed", "--naive", "--json"]
    expected = json.loads(run_cli(cli, "adapt", theirs, *flags).stdout)
    report = gaitlab.adapt(mine, {"slope": 3}, "speed", naive=True, progress=False)
    assert report.pop("store").endswith("mine.sqlite")
    assert expected.pop("store").endswith("theirs.sqlite")
    assert report.pop("decision_seconds") > 0 and expected.pop("decision_seconds") > 0
    assert report == expected
    assert report["context"] == {"slope": 3.0}
    assert set(report["b_star"]) >= {"success", "features", "penalized"}
    assert gaitlab.Store(mine).dump() == gaitlab.Store(theirs).dump()


def test_adapt_eval_equals_the_command(cli, with_sensitivity, tmp_path):
    mine = copy(with_sensitivity, tmp_path, "mine.sqlite")
    theirs = copy(with_sensitivity, tmp_path, "theirs.sqlite")
    run_cli(cli, "adapt-eval", theirs, "--unknown", "slope=1,3", "--requirements", "speed", "--reduced", "0,4")
    tables = gaitlab.adapt_eval(mine, {"slope": [1, 3]}, ["speed"], reduced=[0, 4], progress=False)
    assert gaitlab.Store(mine).dump() == gaitlab.Store(theirs).dump()
    assert tables
    for name, frame in tables.items():
        expected = gaitlab._read_csv(tmp_path / f"theirs.{name}.csv")
        pd.testing.assert_frame_equal(frame, expected)
    adaptation = gaitlab.Store(mine).adaptation()
    pd.testing.assert_frame_equal(adaptation, read_csv(run_cli(cli, "export", theirs, "--table", "adaptation").stdout))


def test_a_tqdm_bar_by_default_and_errors_of_the_callback(explored, tmp_path, capsys):
    store = copy(explored, tmp_path)
    gaitlab.sensitivity(store, contexts="slope=1")
    assert "trial" in capsys.readouterr().err, "a tqdm bar on stderr"

    def fails(event):
        raise RuntimeError(f"callback saw {event.done}")

    again = copy(explored, tmp_path, "again.sqlite")
    try:
        gaitlab.sensitivity(again, contexts="slope=1", workers=1, progress=fails)
    except RuntimeError as error:
        assert str(error).startswith("callback saw")
    else:
        raise AssertionError("the callback's error is raised")
    # Stopped after its first committed batch; a rerun completes it.
    partial = len(gaitlab.Store(again).sensitivity())
    gaitlab.sensitivity(again, contexts="slope=1", progress=False)
    assert 0 < partial < len(gaitlab.Store(again).sensitivity())
    assert gaitlab.Store(again).dump() == gaitlab.Store(store).dump()
