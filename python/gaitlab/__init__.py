"""gaitlab from Python: walking trials, explorations, sensitivity analyses
and adaptations on MuJoCo, with the Rust library doing the work.

>>> import gaitlab
>>> walk = gaitlab.trial(robot="darwin", controller="cpg", context={"slope": 4}, duration=5.0)
>>> walk.success, walk.features["v_mean"]

Stages write to a run store (SQLite), read back as pandas DataFrames with
the columns of ``gaitlab export``:

>>> store = gaitlab.explore("configs/quick.toml", store="runs/quick.sqlite")
>>> store.fronts().plot.scatter("v_mean", "tau_mean")

Everything runs with the GIL released; stages show a tqdm bar by default
and stop at the next commit on Ctrl-C (KeyboardInterrupt), so calling them
again resumes. Errors are :class:`Error` subclasses with the messages of the
``gaitlab`` command. See docs/python.md.
"""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from . import _gaitlab
from ._gaitlab import ConfigError, Error, StoppedError, StoreError, UsageError
from ._progress import ProgressEvent, progress_callback

__version__: str = _gaitlab.__version__

__all__ = [
    "ConfigError",
    "Error",
    "ProgressEvent",
    "Store",
    "StoppedError",
    "StoreError",
    "TrialResult",
    "UsageError",
    "adapt",
    "adapt_eval",
    "explore",
    "sensitivity",
    "trial",
    "trials",
]

PathLike = Union[str, "os.PathLike[str]"]
#: ``None``: a tqdm bar when tqdm is installed; ``False``: nothing; or a
#: function called with a :class:`ProgressEvent` after every trial.
Progress = Union[None, bool, Callable[[ProgressEvent], Any]]


def _read_csv(source):
    """A CSV of gaitlab's (text or a file) as a DataFrame, every float read
    back exactly as written."""
    import pandas as pd

    if isinstance(source, str):
        source = io.StringIO(source)
    # pandas 3 reads floats exactly by default (and deprecates the option).
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    return pd.read_csv(source, **exact)


@dataclass(frozen=True)
class TrialResult:
    """One walk: what ``gaitlab trial --json`` reports, the computer time it
    took, and with ``record=True`` its time series."""

    robot: str
    controller: str
    success: bool
    #: ``"fall"``, ``"explosion"`` or ``"error"``; None on success.
    failure: Optional[str]
    #: Detail of a failure, for people (e.g. MuJoCo's message).
    reason: Optional[str]
    #: Time of the fall or explosion, s.
    fall_time: Optional[float]
    #: The requested length of the walk, s.
    duration: float
    context: Dict[str, float]
    #: Every parameter of the controller, by id.
    params: Dict[str, float]
    #: Features as measured over the time walked (None: undefined).
    features: Dict[str, Optional[float]]
    #: Features after the failure penalty (equal to ``features`` on success).
    penalized: Dict[str, Optional[float]]
    #: Seconds the trial took (not deterministic, so not compared).
    wall_time: float = field(compare=False)
    #: With ``record=True``: one row per control period (time, torso pose,
    #: joint angles, foot forces and soles, CoP), the columns of
    #: ``gaitlab trial --record``.
    series: Any = field(default=None, repr=False, compare=False)


def _result(native: Dict[str, Any]) -> TrialResult:
    text = native.pop("series")
    return TrialResult(**native, series=None if text is None else _read_csv(text))


def _request(
    robot: PathLike = "darwin",
    controller: str = "cpg",
    params: Optional[Mapping[str, float]] = None,
    context: Optional[Mapping[str, float]] = None,
    duration: Optional[float] = None,
    *,
    joint_map: Optional[PathLike] = None,
    params_file: Optional[PathLike] = None,
    control_period: Optional[float] = None,
    penalty: Optional[str] = None,
    record: bool = False,
) -> Dict[str, Any]:
    return {
        "robot": os.fspath(robot),
        "joint_map": None if joint_map is None else os.fspath(joint_map),
        "controller": controller,
        "params": None if params is None else dict(params),
        "params_file": None if params_file is None else os.fspath(params_file),
        "context": None if context is None else dict(context),
        "duration": duration,
        "control_period": control_period,
        "penalty": penalty,
        "record": bool(record),
    }


def trial(
    robot: PathLike = "darwin",
    controller: str = "cpg",
    params: Optional[Mapping[str, float]] = None,
    context: Optional[Mapping[str, float]] = None,
    duration: Optional[float] = None,
    *,
    joint_map: Optional[PathLike] = None,
    params_file: Optional[PathLike] = None,
    control_period: Optional[float] = None,
    penalty: Optional[str] = None,
    record: bool = False,
) -> TrialResult:
    """Runs one walking trial, as ``gaitlab trial`` does.

    robot: a built-in robot's name (``darwin``, ``icub``, ``manikin``), an MJCF file
        (with ``joint_map``), or a joint-map file naming its MJCF.
    controller: ``cpg``, ``cpg_feedback``, ``zmp``, ``zmp_fb`` or ``wbc``.
    params: parameter values by id, replacing those of ``params_file`` (or
        of the robot's default for this controller: its joint map's file, a
        built-in robot's shipped set, else values derived from its body).
    context: e.g. ``{"slope": 4, "friction": 0.6}``; default: flat floor.
    duration: length of the walk, s (default 20).
    control_period: controller period, s (default 0.008; a whole multiple of
        the physics step).
    penalty: ``"time-scaled"`` (default) or ``"fixed"``.
    record: also return the time series (``TrialResult.series``, a DataFrame).

    A fall, an explosion or a simulator error is a result (``success`` False,
    ``failure`` and ``reason`` say why); bad input raises :class:`UsageError`.
    """
    request = _request(
        robot,
        controller,
        params,
        context,
        duration,
        joint_map=joint_map,
        params_file=params_file,
        control_period=control_period,
        penalty=penalty,
        record=record,
    )
    return _result(_gaitlab.trial(request))


def trials(specs: Iterable[Mapping[str, Any]], workers: Optional[int] = None) -> List[TrialResult]:
    """Runs many trials in parallel on ``workers`` threads (default: every
    core). Each spec is a dict of :func:`trial`'s keywords; the results come
    in the order of ``specs`` and do not depend on ``workers``. Every spec is
    checked before any trial runs."""
    requests = [_request(**spec) for spec in specs]
    return [_result(native) for native in _gaitlab.trials(requests, workers)]


class Store:
    """A run store (the SQLite file of ``gaitlab explore``), read as
    DataFrames with the columns of ``gaitlab export STORE --table …``.

    Raises :class:`StoreError` when the file is missing or not a store."""

    def __init__(self, path: PathLike):
        self.path: str = os.fspath(path)
        info = _gaitlab.store_info(self.path)
        #: The experiment config as written (TOML).
        self.config_text: str = info["config_text"]
        #: The experiment config, as a dict.
        self.config: Dict[str, Any] = json.loads(info["config_json"])
        #: The config file as it was given to explore.
        self.config_path: str = info["config_path"]
        self.seed: int = info["seed"]
        #: Θ_t: the explored contexts, in config order, e.g. ``[{"slope": 0.0}, …]``.
        self.contexts: List[Dict[str, float]] = info["contexts"]

    def __repr__(self) -> str:
        return f"gaitlab.Store({self.path!r})"

    def __fspath__(self) -> str:
        return self.path

    @property
    def finished(self) -> bool:
        """Whether the exploration has run every generation of every context."""
        return bool(_gaitlab.store_info(self.path)["finished"])

    def table(self, name: str):
        """A table by ``gaitlab export``'s name: trials, fronts, generations,
        sensitivity, adaptation or adaptation-trials."""
        return _read_csv(_gaitlab.export(self.path, name))

    def trials(self):
        """D_t: every exploration trial."""
        return self.table("trials")

    def fronts(self):
        """D_Pf: each context's stored Pareto front."""
        return self.table("fronts")

    def generations(self):
        """Per-generation statistics of every context."""
        return self.table("generations")

    def sensitivity(self):
        """D_s: every front solution in every context of Θ_s (after :func:`sensitivity`)."""
        return self.table("sensitivity")

    def adaptation(self):
        """Every adaptation decision with its final trial (after :func:`adapt` or :func:`adapt_eval`)."""
        return self.table("adaptation")

    def adaptation_trials(self):
        """Every trial at an unknown context (after :func:`adapt` or :func:`adapt_eval`)."""
        return self.table("adaptation-trials")

    def dump(self) -> str:
        """Everything deterministic in the store, as text: equal for equal
        runs, whatever the number of workers or interruptions."""
        return _gaitlab.dump(self.path)


StoreLike = Union[PathLike, Store]


def _tables(native: Sequence[tuple]) -> Dict[str, Any]:
    tables = {}
    for name, title, text in native:
        frame = _read_csv(text)
        frame.attrs["title"] = title
        tables[name] = frame
    return tables


def _run(stage: str, progress: Progress, call: Callable[[Any], Any]):
    callback = progress_callback(stage, progress)
    try:
        return call(callback)
    finally:
        if callback is not None and hasattr(callback, "close"):
            callback.close()


def explore(
    config: PathLike,
    store: Optional[PathLike] = None,
    workers: Optional[int] = None,
    progress: Progress = None,
) -> Store:
    """Explores every context of the experiment config with NSGA-II
    (``gaitlab explore``), storing every trial; a store of the same config
    is resumed, one of another config refused (:class:`StoreError`).

    store: default ``runs/<config name>.sqlite`` (from the working folder).
    workers: trials at once (default: the config's ``workers``, else every
    core); results do not depend on it. Raises :class:`ConfigError` for a
    config that does not validate; on Ctrl-C, KeyboardInterrupt after the
    generation in flight is committed.
    """
    store_path = None if store is None else os.fspath(store)
    path = _run(
        "explore",
        progress,
        lambda callback: _gaitlab.explore(os.fspath(config), store_path, workers, callback),
    )
    return Store(path)


def _contexts_text(contexts: Union[None, str, Mapping[str, Iterable[float]]]) -> Optional[str]:
    """``{"slope": [0, 1]}`` → ``slope=0.0,1.0``; several variables: every combination."""
    if contexts is None or isinstance(contexts, str):
        return contexts
    if len(contexts) == 0:
        raise UsageError("contexts {}: give a context variable, e.g. {'slope': [0, 1, 2]}")
    return ",".join(f"{name}=" + ",".join(repr(float(v)) for v in values) for name, values in contexts.items())


def sensitivity(
    store: StoreLike,
    contexts: Union[None, str, Mapping[str, Iterable[float]]] = None,
    min_speed: Optional[float] = None,
    workers: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """Tests every front solution in every context of Θ_s = Θ_t ∪ contexts
    (``gaitlab sensitivity``), adding D_s to the store (resumed when run
    again); returns the sensitivity tables by name, as DataFrames (title in
    ``.attrs["title"]``). ``Store(store).sensitivity()`` is D_s itself.

    contexts: ``"slope=0:12:1"`` (start:stop:step), ``"slope=1,3,5"``, or
        ``{"slope": [1, 3, 5]}``.
    min_speed: m/s; only front solutions at least this fast are tested, and
        a success must reach it.
    """
    text = _contexts_text(contexts)
    native = _run(
        "sensitivity",
        progress,
        lambda callback: _gaitlab.sensitivity(os.fspath(store), text, min_speed, workers, callback),
    )
    return _tables(native)


def _one_context(context: Mapping[str, float]) -> str:
    """``{"height": 1.75, "mass": 76.5}`` → ``height=1.75,mass=76.5``."""
    if len(context) == 0:
        raise UsageError("context {}: give D_s's variables, e.g. {'slope': 3}")
    return ",".join(f"{name}={float(value)!r}" for name, value in context.items())


def adapt(
    store: StoreLike,
    context: Mapping[str, float],
    requirements: str,
    *,
    naive: bool = False,
    c_s: Optional[int] = None,
    c_d: Optional[float] = None,
    mode: str = "thesis",
    features: str = "objectives",
    max_trials: int = 4,
    min_speed: float = 0.0075,
    workers: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """Adapts to one unknown context (``gaitlab adapt``): walks the
    identification solution x_id there, identifies the context θ_id,
    chooses x* on D_id for the requirements and walks it. Returns the
    report of ``gaitlab adapt --json`` as a dict (``b_star`` is x*'s trial,
    ``feedback`` the choices after it, ``walked`` whether the last one walked).

    context: the unknown context, D_s's variables, e.g. ``{"slope": 3}`` or
        ``{"height": 1.75, "mass": 76.5}``.
    requirements: ``speed``, ``balanced-friction``, ``balanced-slope``, or a
        TOML file with ``hierarchy`` and ``weights``.
    naive: also walk the naive choice (Alg. 8 over all of D_s).
    c_s, c_d, mode: the identification's cut-offs and dispersion
        (``thesis`` or ``normalized``); defaults as the thesis's.
    features: what identifies: ``objectives`` (the thesis's, 7.3.1), ``all``
        or a comma-separated list of D_s's features.
    max_trials: trials at the unknown context at most, x_id's included: after
        a fall or a walk slower than ``min_speed`` (m/s), another choice at a
        neighbouring context (2: the thesis's, no feedback).
    """
    context_text = _one_context(context)
    text = _run(
        "adapt",
        progress,
        lambda callback: _gaitlab.adapt(
            os.fspath(store),
            context_text,
            requirements,
            naive,
            c_s,
            c_d,
            mode,
            features,
            max_trials,
            min_speed,
            workers,
            callback,
        ),
    )
    return json.loads(text)


def adapt_eval(
    store: StoreLike,
    unknown: Union[str, Mapping[str, Iterable[float]]],
    requirements: Union[str, Sequence[str]],
    *,
    reduced: Union[None, str, Sequence[float]] = None,
    oracle: bool = False,
    c_s: Optional[int] = None,
    c_d: Optional[float] = None,
    mode: str = "thesis",
    features: str = "objectives",
    zero_method: str = "pratt",
    min_speed: float = 0.0075,
    max_trials: int = 4,
    margin: float = 0.8,
    neighbours: int = 5,
    workers: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """Evaluates the adaptation like the thesis (``gaitlab adapt-eval``):
    ID vs random vs naive (and the oracle), and the approaches beyond the
    thesis (feedback, between, robust) at every unknown value; returns
    the result tables by name, as DataFrames; ``Store(store).adaptation()``
    has every decision.

    unknown: ``"slope=0:12:0.5"``, ``"slope=1,3,5"`` or ``{"slope": [1, 3, 5]}``.
    requirements: one name or file, or several.
    reduced: repeat with D_s restricted to these contexts (``"0,4,8"`` or a list).
    oracle: also run every solution of D_s at each unknown value.
    features: what identifies, as for ``adapt``.
    zero_method: equal pairs in the Wilcoxon tests, as scipy names them:
        ``pratt`` (the thesis's), ``wilcox`` or ``zsplit``.
    min_speed: m/s; the second success rate counts walks at least this fast
        (and the feedback approach stops at the first such walk).
    max_trials: the feedback approach's trials at one unknown value, the
        identification trial included (at least 2).
    margin, neighbours: the robust approach's transferability margin: the
        fraction of a solution's nearest neighbours in parameter space that
        must walk where it is chosen.
    """
    unknown_text = _contexts_text(unknown)
    if isinstance(requirements, str):
        requirements = [requirements]
    if reduced is not None and not isinstance(reduced, str):
        reduced = ",".join(repr(float(v)) for v in reduced)
    native = _run(
        "adapt-eval",
        progress,
        lambda callback: _gaitlab.adapt_eval(
            os.fspath(store),
            unknown_text,
            list(requirements),
            reduced,
            oracle,
            c_s,
            c_d,
            mode,
            features,
            zero_method,
            min_speed,
            max_trials,
            margin,
            neighbours,
            workers,
            callback,
        ),
    )
    return _tables(native)
