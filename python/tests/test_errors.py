"""Every kind of bad input raises its exception, with the CLI's message;
nothing is written."""

import pytest

import gaitlab
from conftest import ROOT, cli_message, copy, small_config

# (keywords of gaitlab.trial, the flags of `gaitlab trial`, a part of the message)
BAD_TRIALS = [
    ({"robot": "nobot"}, ["--robot", "nobot"], "nobot"),
    ({"controller": "nope"}, ["--controller", "nope"], "unknown controller `nope`; allowed: cpg"),
    ({"params": {"speed": 1}}, ["--param", "speed=1"], "unknown parameter `speed`"),
    ({"params": {"period": 9}}, ["--param", "period=9"], "is outside its range"),
    ({"context": {"gravity": 3}}, ["--context", "gravity=3"], "gravity"),
    ({"context": {"slope": 90}}, ["--context", "slope=90"], "slope"),
    ({"duration": -1.0}, ["--duration=-1"], "duration"),
    ({"control_period": 0.003}, ["--control-period", "0.003"], "whole multiple"),
    ({"params_file": "/no/such/params.toml"}, ["--params", "/no/such/params.toml"], "cannot read /no/such/params.toml"),
]


@pytest.mark.parametrize("keywords,flags,part", BAD_TRIALS)
def test_a_bad_trial_raises_usage_error_with_the_cli_message(cli, keywords, flags, part):
    expected = cli_message(cli, "trial", *flags)
    with pytest.raises(gaitlab.UsageError) as raised:
        gaitlab.trial(**keywords)
    assert str(raised.value) == expected
    assert part in expected


def test_bad_trial_input_of_python_only():
    with pytest.raises(gaitlab.UsageError, match="penalty `harsh`: allowed: fixed, time-scaled"):
        gaitlab.trial(penalty="harsh")
    # A parameter file for another controller names the file.
    with pytest.raises(gaitlab.UsageError, match="parameters are for controller `cpg`, not `zmp`"):
        gaitlab.trial(robot="icub", controller="zmp", params_file=ROOT / "params" / "cpg-darwin-default.toml")
    with pytest.raises(TypeError):
        gaitlab.trial(params={"period": "fast"})
    with pytest.raises(TypeError):
        gaitlab.trials([{"speed": 3}])
    with pytest.raises(gaitlab.UsageError, match="--workers must be at least 1"):
        gaitlab.trials([{}], workers=0)
    # One bad spec: nothing runs.
    with pytest.raises(gaitlab.UsageError, match="nobot"):
        gaitlab.trials([{"duration": 60.0}] * 3 + [{"robot": "nobot"}])


def test_a_bad_config_raises_config_error_with_the_cli_message(cli, tmp_path):
    missing = tmp_path / "missing.toml"
    expected = cli_message(cli, "explore", missing, "--store", tmp_path / "a.sqlite")
    with pytest.raises(gaitlab.ConfigError) as raised:
        gaitlab.explore(missing, store=tmp_path / "b.sqlite", progress=False)
    assert str(raised.value) == expected
    config = small_config(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text(config.read_text().replace("seed = 1", "seed = 1\nspeed = 3"))
    expected = cli_message(cli, "explore", bad, "--store", tmp_path / "a.sqlite")
    with pytest.raises(gaitlab.ConfigError) as raised:
        gaitlab.explore(bad, store=tmp_path / "b.sqlite", progress=False)
    assert str(raised.value) == expected and "speed" in expected
    assert isinstance(raised.value, gaitlab.UsageError) and isinstance(raised.value, gaitlab.Error)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "small.toml"], "nothing written"


def test_a_store_that_cannot_be_used_raises_store_error(cli, explored, tmp_path):
    with pytest.raises(gaitlab.StoreError) as raised:
        gaitlab.Store(tmp_path / "nowhere.sqlite")
    assert str(raised.value) == cli_message(cli, "export", tmp_path / "nowhere.sqlite", "--table", "trials")
    text = tmp_path / "notes.txt"
    text.write_text("not a store\n")
    with pytest.raises(gaitlab.StoreError, match="is not a gaitlab store"):
        gaitlab.Store(text)
    # A store of another config is neither resumed nor overwritten.
    other = small_config(tmp_path)
    other.write_text(other.read_text().replace("seed = 1", "seed = 2"))
    store = copy(explored, tmp_path)
    before = gaitlab.Store(store).dump()
    expected = cli_message(cli, "explore", other, "--store", store)
    with pytest.raises(gaitlab.StoreError) as raised:
        gaitlab.explore(other, store=store, progress=False)
    assert str(raised.value) == expected and "seed" in expected
    assert gaitlab.Store(store).dump() == before


def test_a_stage_out_of_order_raises_usage_error(cli, explored, tmp_path):
    store = copy(explored, tmp_path)
    with pytest.raises(gaitlab.UsageError) as raised:
        gaitlab.Store(store).sensitivity()
    assert str(raised.value) == cli_message(cli, "export", store, "--table", "sensitivity")
    with pytest.raises(gaitlab.UsageError) as raised:
        gaitlab.adapt(store, {"slope": 3}, "speed", progress=False)
    assert str(raised.value) == cli_message(cli, "adapt", store, "--context", "slope=3", "--requirements", "speed")
    with pytest.raises(gaitlab.UsageError, match="table `moves`"):
        gaitlab.Store(store).table("moves")


def test_bad_stage_input_raises_usage_error(cli, with_sensitivity, tmp_path):
    store = copy(with_sensitivity, tmp_path)
    before = gaitlab.Store(store).dump()
    cases = [
        (
            lambda: gaitlab.sensitivity(store, contexts="slope=1,x", progress=False),
            ["sensitivity", store, "--contexts", "slope=1,x"],
            "`x` is not a number",
        ),
        (
            lambda: gaitlab.sensitivity(store, contexts={"slope": [0, 90]}, progress=False),
            None,
            "slope = 90 is outside its range",
        ),
        (
            lambda: gaitlab.adapt(store, {"slope": 3}, "quick", progress=False),
            ["adapt", store, "--context", "slope=3", "--requirements", "quick"],
            "unknown requirements preset",
        ),
        (
            lambda: gaitlab.adapt(store, {"friction": 0.5}, "speed", progress=False),
            None,
            "D_s varies `slope`",
        ),
        (lambda: gaitlab.adapt(store, {"slope": 3}, "speed", c_d=2.0, progress=False), None, "c_d"),
        (
            lambda: gaitlab.adapt(store, {"slope": 3, "friction": 1}, "speed"),
            None,
            "D_s varies `slope`; give context slope=VALUE",
        ),
        (
            lambda: gaitlab.adapt_eval(store, "slope=1:x:1", "speed", progress=False),
            ["adapt-eval", store, "--unknown", "slope=1:x:1", "--requirements", "speed"],
            "`x` is not a number",
        ),
        (lambda: gaitlab.adapt_eval(store, "slope=1,3", "speed", mode="loud", progress=False), None, "mode `loud`"),
    ]
    for call, flags, part in cases:
        with pytest.raises(gaitlab.UsageError) as raised:
            call()
        assert part in str(raised.value)
        if flags is not None:
            # The CLI's message names its flag where Python names the keyword.
            cli_text = cli_message(cli, *flags)
            assert part in cli_text
            assert str(raised.value).split(": ")[-1] == cli_text.split(": ")[-1]
    assert gaitlab.Store(store).dump() == before, "nothing written"
