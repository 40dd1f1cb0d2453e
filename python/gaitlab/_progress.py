"""Progress of a stage: a tqdm bar by default, or the caller's function."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Optional


@dataclass(frozen=True)
class ProgressEvent:
    """Where a stage stands, after each trial (called from the trial's thread)."""

    #: ``"explore"``, ``"sensitivity"``, ``"adapt"`` or ``"adapt-eval"``.
    stage: str
    #: The context being explored (explore), else the stage's name.
    label: str
    #: Trials of the stage in the store, those of earlier calls included.
    done: int
    #: Trials of the stage in all (for adapt and adapt-eval: of its current step).
    total: int
    #: Trials of this call that failed.
    failed: int


class _Bar:
    """A tqdm bar (a widget in a notebook, text in a terminal)."""

    def __init__(self, tqdm: Callable[..., Any]):
        self._tqdm = tqdm
        self._bar = None
        self._label = None

    def __call__(self, stage: str, label: str, done: int, total: int, failed: int) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=total, initial=done, unit="trial", desc=stage)
        bar = self._bar
        if bar.total != total:
            bar.total = total
        if label != self._label:
            self._label = label
            bar.set_description_str(label if label == stage else f"{stage} {label}", refresh=False)
        if failed:
            bar.set_postfix_str(f"{failed} failed", refresh=False)
        bar.update(done - bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def progress_callback(stage: str, progress: Any) -> Optional[Callable[..., Any]]:
    """What the native stage calls with (stage, label, done, total, failed)."""
    if progress is False:
        return None
    if progress is None or progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            if progress is True:
                raise
            return None
        return _Bar(tqdm)
    if callable(progress):
        return lambda *event: progress(ProgressEvent(*event))
    raise TypeError(f"progress must be None, a bool or a function of a ProgressEvent, not {progress!r}")
