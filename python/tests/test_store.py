"""gaitlab.Store against `gaitlab export`, and explorations from Python
against the CLI's."""

import tomllib

import pandas as pd
import pytest

import gaitlab
from conftest import copy, read_csv, run_cli

TABLES = ["trials", "fronts", "generations", "sensitivity", "adaptation", "adaptation-trials"]


@pytest.fixture(scope="module")
def adapted(with_sensitivity, tmp_path_factory):
    """A store with every table: explored, D_s, and one adaptation."""
    store = copy(with_sensitivity, tmp_path_factory.mktemp("adapted"))
    gaitlab.adapt(store, {"slope": 3}, "speed", naive=True, progress=False)
    return store


@pytest.mark.parametrize("table", TABLES)
def test_a_table_equals_gaitlab_export(cli, adapted, table):
    expected = read_csv(run_cli(cli, "export", adapted, "--table", table).stdout)
    frame = gaitlab.Store(adapted).table(table)
    assert len(frame) > 0
    pd.testing.assert_frame_equal(frame, expected)


def test_the_named_readers_are_the_tables(adapted):
    store = gaitlab.Store(adapted)
    for name, frame in [
        ("trials", store.trials()),
        ("fronts", store.fronts()),
        ("generations", store.generations()),
        ("sensitivity", store.sensitivity()),
        ("adaptation", store.adaptation()),
        ("adaptation-trials", store.adaptation_trials()),
    ]:
        pd.testing.assert_frame_equal(frame, store.table(name))
    trials = store.trials()
    assert len(trials) == 72
    assert {"context", "slope", "period", "v_mean", "v_mean_penalized", "success"} <= set(trials.columns)


def test_the_config_and_contexts(config, explored):
    store = gaitlab.Store(explored)
    assert store.config_text == config.read_text()
    assert store.config == tomllib.loads(config.read_text())
    assert store.config["nsga2"]["population"] == 8
    assert store.contexts == [{"slope": 0.0}, {"slope": 2.0}, {"slope": 4.0}]
    assert store.seed == 1 and store.finished
    assert repr(store).startswith("gaitlab.Store(")


def test_an_exploration_from_python_is_the_cli_exploration(cli, config, explored, tmp_path):
    # Same config, 1 worker here and 2 in the fixture: the same store, byte for byte.
    store = tmp_path / "cli.sqlite"
    run_cli(cli, "explore", config, "--store", store, "--workers", "1")
    one = gaitlab.explore(config, store=tmp_path / "one.sqlite", workers=1, progress=False)
    assert one.dump() == gaitlab.Store(store).dump() == gaitlab.Store(explored).dump()
    # A finished store is resumed as complete: nothing runs.
    events = []
    again = gaitlab.explore(config, store=tmp_path / "one.sqlite", progress=events.append)
    assert again.dump() == one.dump()
    assert events and all(e.done == e.total == 72 for e in events)
