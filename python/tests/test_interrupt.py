"""Ctrl-C (SIGINT) during an exploration from Python: KeyboardInterrupt
once the generation in flight is committed, and a store that resumes to
the uninterrupted one."""

import signal
import subprocess
import sys
import textwrap

import gaitlab

SCRIPT = textwrap.dedent(
    """
    import sys
    import gaitlab

    def report(event):
        print(event.done, event.total, flush=True)

    gaitlab.explore(sys.argv[1], store=sys.argv[2], workers=1, progress=report)
    print("finished", flush=True)
    """
)


def test_sigint_during_explore_leaves_a_resumable_store(config, explored, tmp_path):
    store = tmp_path / "interrupted.sqlite"
    child = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(config), str(store)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # After the first generation (8 trials) and one more trial: Ctrl-C in the second.
    for line in child.stdout:
        done, total = map(int, line.split())
        if done >= 9:
            child.send_signal(signal.SIGINT)
            break
    rest, stderr = child.communicate(timeout=120)
    assert "finished" not in rest
    assert "KeyboardInterrupt" in stderr, stderr
    assert child.returncode != 0
    interrupted = gaitlab.Store(store)
    assert not interrupted.finished
    stored = len(interrupted.trials())
    # Whole generations only: the one in flight was committed, no more.
    assert stored % 8 == 0 and 16 <= stored < total, stored
    gaitlab.explore(config, store=store, progress=False)
    assert gaitlab.Store(store).dump() == gaitlab.Store(explored).dump()


def test_an_interrupted_store_refuses_the_next_stage(config, tmp_path):
    store = tmp_path / "partial.sqlite"

    def stop(event):
        if event.done == 8:
            raise KeyboardInterrupt

    try:
        gaitlab.explore(config, store=store, workers=1, progress=stop)
    except KeyboardInterrupt:
        pass
    else:
        raise AssertionError("KeyboardInterrupt from the callback")
    assert len(gaitlab.Store(store).trials()) == 8
    try:
        gaitlab.sensitivity(store, progress=False)
    except gaitlab.UsageError as error:
        assert "the exploration is not finished" in str(error)
    else:
        raise AssertionError("sensitivity of an unfinished exploration")
