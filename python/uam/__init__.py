"""uam: simulate and control an unmanned aerial manipulator from Python.

A quadrotor carrying a 2-DOF arm with a gripper, its exact analytic model, the hybrid
disturbance observer with the fuzzy (DOb-FLC) or PD (DOb-PD) outer loop, and two engines: a
Rapier multibody world where the payload is held by friction, and an RK4 analytic plant.

    import uam
    robot = uam.Robot.load()                       # the bundled robot
    result = uam.run("scenes/paper.toml")          # the same run as `uam run`
    print(result.summary["task_rms_error"])
    report = uam.study("scenes/paper.toml", seeds=10, out="study")  # study.json as a dict
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml"))
    obs = sim.step_controller()                    # or sim.step(u) with your own command

Bad input raises ``ValueError`` with the message the ``uam`` command line prints.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Callable, Dict, Iterable, Optional, Sequence, Union

import numpy as np

from ._uam import (
    COORDINATE_UNITS,
    COORDINATES,
    INPUTS,
    MEASURED,
    TASK,
    TIMESERIES_COLUMNS,
    Measurement,
    Multibody,
    Observation,
    Onboard,
    Reference,
    Robot,
    Scene,
    Sim,
    AnySim,
    Truth,
    __version__,
)
from ._uam import _integer, _texts
from ._uam import compare_table as _compare_table
from ._uam import run as _run
from ._uam import run_any as _run_any
from ._uam import study as _study
from ._uam import sweep as _sweep
from ._uam import tune as _tune

__all__ = [
    "COORDINATES",
    "COORDINATE_UNITS",
    "INPUTS",
    "MEASURED",
    "TASK",
    "TIMESERIES_COLUMNS",
    "Measurement",
    "Multibody",
    "Observation",
    "Onboard",
    "Reference",
    "Robot",
    "AnyRunResult",
    "RunResult",
    "Scene",
    "Sim",
    "AnySim",
    "SweepResult",
    "Truth",
    "CompareResult",
    "compare",
    "run",
    "run_any",
    "study",
    "sweep",
    "tune",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]
Controller = Callable[[Measurement, Reference], Sequence[float]]


class RunResult:
    """A finished (or interrupted) run.

    ``summary`` is ``summary.json`` as a dict (the same keys and numbers as ``uam run``
    writes); ``timeseries`` maps every ``timeseries.csv`` column name to a numpy array (NaN
    where the CSV has an empty cell), or is ``None`` when the run was asked not to keep it.
    """

    def __init__(self, summary: Dict[str, Any], timeseries: Optional[Dict[str, np.ndarray]]):
        self.summary = summary
        self.timeseries = timeseries

    @property
    def complete(self) -> bool:
        """Whether the run reached its duration."""
        return bool(self.summary["complete"])

    @property
    def stop(self) -> Dict[str, Any]:
        """How and when it ended: ``{"kind", "reason", "time_s"}``."""
        return self.summary["stop"]

    def to_pandas(self):
        """The time series as a ``pandas.DataFrame`` (needs pandas)."""
        if self.timeseries is None:
            raise ValueError("this run kept no time series (timeseries=False)")
        import pandas as pd

        return pd.DataFrame(self.timeseries)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"RunResult(scene={s['scene']!r}, controller={s['controller']!r}, "
            f"stop={s['stop']['kind']!r}, sim_time_s={s['sim_time_s']})"
        )


def _raise_with(error: Optional[BaseException], result: Any) -> None:
    """Raises `error` (a Ctrl-C, a controller's exception) with what was computed attached."""
    if error is None:
        return
    try:
        setattr(error, "result", result)
    except AttributeError:
        pass
    raise error


def _scene(scene: Union[Scene, PathLike], overrides: Dict[str, Any]) -> Scene:
    if isinstance(scene, Scene):
        if overrides:
            raise ValueError(
                "overrides (" + ", ".join(sorted(overrides)) + ") go to Scene.load, "
                "not to an already loaded Scene"
            )
        return scene
    if not isinstance(scene, (str, os.PathLike)):
        raise ValueError(
            f"scene: expected a Scene or a scene file's path, got {scene!r} ({type(scene).__name__})"
        )
    return Scene.load(scene, **overrides)


def run(
    scene: Union[Scene, PathLike],
    *,
    controller: Union[None, str, Controller] = None,
    timeseries: bool = True,
    **overrides: Any,
) -> RunResult:
    """Runs a scene to its end (or its divergence).

    ``scene`` is a ``Scene`` or a path, loaded with ``overrides`` (``duration``, ``seed``,
    ``engine``, ``gains``, ``robot``; see ``Scene.load``). With ``controller=None`` the
    scene's built-in controller runs, and a name (``"dob-flc"``, ``"dob-pd"``) picks the
    built-in one: the same run, number for number, as ``uam run``. A callable
    ``controller(measurement, reference)`` is called every control period instead and
    returns the six commands ``[F1, F2, F3, F4, tau1, tau2]`` (N, N m).

    Ctrl-C (or an exception in ``controller``) stops the run at the next period; the
    exception is raised with the partial result as its ``result`` attribute.
    """
    if isinstance(controller, str):
        overrides["controller"] = controller
        controller = None
    s = _scene(scene, overrides)
    summary, columns, error = _run(s, controller, timeseries)
    result = RunResult(json.loads(summary), columns)
    _raise_with(error, result)
    return result


class AnyRunResult(RunResult):
    """A finished (or interrupted) run of any robot (``run_any``): ``summary`` is its
    ``summary.json`` as a dict (``uam_run::any_run::AnySummary``: per-coordinate ``errors``,
    ``stop``, ``complete``, ...), ``timeseries`` its ``timeseries.csv`` by column name, the
    columns named by the model (``t``, then each coordinate, ``<name>_ref`` and
    ``<name>_dot``, then ``thrust_<i>`` per rotor and ``effort_<joint>`` per joint)."""

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"AnyRunResult(scene={s['scene']!r}, robot={s['robot']!r}, engine={s['engine']!r}, "
            f"stop={s['stop']['kind']!r}, periods={s['periods']})"
        )


def run_any(
    scene: PathLike,
    robot: PathLike,
    *,
    data: Optional[PathLike] = None,
    package_paths: Optional[Sequence[PathLike]] = None,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    engine: Optional[str] = None,
    controller: Optional[str] = None,
    gains: Optional[PathLike] = None,
    out: Optional[PathLike] = None,
) -> AnyRunResult:
    """Runs a scene of any robot (``[[body_waypoints]]``, e.g. ``scenes/hover_any.toml``, or
    tool ``[[waypoints]]`` of its ``[tool] frame``, e.g. ``scenes/hexarm_circle.toml``)
    flown by the robot ``robot`` (a URDF) with its robot data file ``data`` (default: the
    URDF's path with ``.toml``), its meshes searched in ``package_paths`` first, then in
    ``ROS_PACKAGE_PATH``'s: ``uam run SCENE --robot URDF [--data FILE] --out DIR`` from
    Python, the same run number for number, with the interpreter released. ``seed``,
    ``duration`` (s), ``engine`` (``"analytic"``, ``"rapier"``) and ``controller``
    (``"dob-pd"``, ``"dob-flc"``, ``"dob-task"``) override the scene's; ``gains`` is a gains
    file of the robot (bandwidths keyed by coordinate group or name, ``uam run --gains``'s),
    its keys over the scene's ``[controller.gains]``.

    With ``out`` the run's folder (``timeseries.csv``, ``summary.json``) is kept there;
    without, a temporary folder is used and removed. Ctrl-C stops the run at the next control
    period; the ``KeyboardInterrupt`` is raised with the partial result as its ``result``.
    """
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="uam-run-any-")
        folder: PathLike = tmp.name
    else:
        folder = out
    try:
        summary, columns, error = _run_any(
            scene,
            robot,
            folder,
            data,
            package_paths,
            seed,
            duration,
            engine,
            controller,
            gains,
        )
    finally:
        if tmp is not None:
            tmp.cleanup()
    result = AnyRunResult(json.loads(summary), columns)
    _raise_with(error, result)
    return result


class CompareResult:
    """The runs of ``compare`` under their names (``runs``: name -> ``RunResult``), the table
    (``table``: ``comparison.json``'s ``table``, one value per run in each row) and its
    Markdown (``markdown``, as ``comparison.md`` has it after its heading)."""

    def __init__(self, runs: Dict[str, "RunResult"], table: Dict[str, Any], markdown: str):
        self.runs = runs
        self.table = table
        self.markdown = markdown

    def __repr__(self) -> str:
        return f"CompareResult(runs={list(self.runs)!r})"


def compare(
    scene: Union[Scene, PathLike],
    controllers: Union[Sequence[str], Dict[str, Union[str, Controller]]] = ("dob-flc", "dob-pd"),
    *,
    timeseries: bool = False,
    **overrides: Any,
) -> CompareResult:
    """Runs a scene with each controller on the same seed and tabulates them as
    ``uam compare`` does (the metric registry's rows, the better run by each metric's
    direction). ``controllers`` is a sequence of built-in names (``"dob-flc"``, ``"dob-pd"``)
    or a mapping from a name to a built-in name or to a callable ``controller(measurement,
    reference)``: a user's controller is compared under the name it is given (its summary's
    ``controller``). ``overrides`` are ``run``'s (``duration``, ``seed``, ...).
    """
    named = (
        dict(controllers)
        if isinstance(controllers, dict)
        else {c: c for c in _texts("controllers", controllers)}
    )
    runs: Dict[str, RunResult] = {}
    for name, c in named.items():
        if isinstance(c, str):
            runs[name] = run(scene, controller=c, timeseries=timeseries, **overrides)
        else:
            s = _scene(scene, dict(overrides))
            summary, columns, error = _run(s, c, timeseries, name)
            result = RunResult(json.loads(summary), columns)
            _raise_with(error, result)
            runs[name] = result
    markdown, table = _compare_table(
        list(runs), [json.dumps(r.summary) for r in runs.values()]
    )
    return CompareResult(runs, json.loads(table), markdown)


class SweepResult:
    """The rows of a sweep, one per run: ``columns`` maps each ``runs.csv`` column to a numpy
    array (numbers; NaN for an empty cell) or a list (``run_id``, ``controller``, ``engine``,
    ``stop``). ``out`` is the sweep folder, or ``None`` if it was temporary."""

    def __init__(self, columns: Dict[str, Any], out: Optional[str]):
        self.columns = columns
        self.out = out

    def __len__(self) -> int:
        return len(self.columns["run_id"])

    def to_pandas(self):
        """The rows as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.columns)

    def __repr__(self) -> str:
        return f"SweepResult(runs={len(self)}, out={self.out!r})"


def _seeds(seeds: Union[int, range, str, Iterable[int]], name: str = "seeds") -> str:
    """``seeds`` (a count, a ``range`` of step 1, consecutive integers or ``"A..B"``) as the
    CLI's text, or a ``ValueError`` naming ``name`` (for a float, a bool, a range of another
    step, integers with gaps)."""
    expected = "expected a count, a range of consecutive seeds, consecutive integers or 'A..B'"
    if isinstance(seeds, str):
        return seeds
    if isinstance(seeds, range):
        if seeds.step != 1:
            raise ValueError(f"{name}: {seeds!r}: a range of step 1 (seeds A, A+1, ..., B-1)")
        return f"{seeds.start}..{seeds.stop}"
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, (bool, np.bool_)):
        return str(_integer(name, seeds, 0, 2**64 - 1))
    if isinstance(seeds, (bytes, dict)) or not isinstance(seeds, Iterable):
        raise ValueError(f"{name}: {expected}, got {seeds!r} ({type(seeds).__name__})")
    values = sorted(_integer(f"{name}[{i}]", s, 0, 2**64 - 1) for i, s in enumerate(seeds))
    if values and values == list(range(values[0], values[-1] + 1)):
        return f"{values[0]}..{values[-1] + 1}"
    raise ValueError(f"{name}: {expected}, got {seeds!r}")


def sweep(
    scene: PathLike,
    *,
    seeds: Union[int, range, str, Iterable[int]],
    controller: Union[str, Sequence[str]] = ("dob-flc", "dob-pd"),
    jobs: Optional[int] = None,
    out: Optional[PathLike] = None,
    engine: Optional[str] = None,
    duration: Optional[float] = None,
    vary: Sequence[str] = (),
    gains_flc: Optional[PathLike] = None,
    gains_pd: Optional[PathLike] = None,
    robot: Optional[PathLike] = None,
    package_paths: Optional[Sequence[PathLike]] = None,
) -> SweepResult:
    """Runs the scene for every seed x controller x varied value, ``jobs`` at a time (default:
    one per core; capped to the runs and to 4 per core) with the interpreter released:
    ``uam sweep`` from Python, with its size limits and its lock on ``out`` (a second sweep
    into a folder in use raises ``ValueError``).

    ``vary`` takes the CLI's ``KEY=A:B:N`` or ``KEY=a,b,c``. With ``out`` the sweep folder
    is kept (and a second call with the same arguments resumes it); without, a temporary
    folder is used and removed. Ctrl-C stops it after the runs in flight; the
    ``KeyboardInterrupt`` is raised with the rows finished so far as its ``result``.
    """
    if isinstance(scene, Scene):
        raise ValueError(
            "sweep: pass the scene file's path (a sweep edits the scene's text and takes "
            "duration=, engine= and robot= itself), not a loaded Scene"
        )
    path = scene
    # One name or a sequence of names (checked natively: a ValueError naming `controllers`).
    controllers = [controller] if isinstance(controller, str) else controller
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="uam-sweep-")
        folder = tmp.name
    else:
        folder = out
    try:
        columns, error = _sweep(
            path,
            folder,
            _seeds(seeds),
            controllers,
            jobs=jobs,
            engine=engine,
            duration=duration,
            vary=vary,
            gains_flc=gains_flc,
            gains_pd=gains_pd,
            robot=robot,
            package_paths=package_paths,
        )
    finally:
        if tmp is not None:
            tmp.cleanup()
    result = SweepResult(columns, None if tmp is not None else os.fspath(folder))
    _raise_with(error, result)
    return result


def _folder(out: Optional[PathLike], prefix: str):
    """``(folder, temporary)``: ``out``, or a temporary folder removed afterwards."""
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix=prefix)
        return tmp.name, tmp
    return out, None


def _path_of(scene: Any, what: str) -> str:
    if isinstance(scene, Scene):
        raise ValueError(
            f"{what}: pass the scene file's path (it edits the scene's text and takes "
            "duration=, engine= and robot= itself), not a loaded Scene"
        )
    return scene


def _finish(text: Optional[str], error: Optional[BaseException], out: str) -> Dict[str, Any]:
    if error is not None:
        setattr(error, "result", None)
        setattr(error, "out", out)
        raise error
    assert text is not None
    return json.loads(text)


def study(
    scene: PathLike,
    *,
    seeds: Union[int, range, str, Iterable[int]],
    controllers: Optional[Sequence[str]] = None,
    baseline: Optional[str] = None,
    gains: Optional[Dict[str, PathLike]] = None,
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    engine: Optional[str] = None,
    duration: Optional[float] = None,
    robot: Optional[PathLike] = None,
    package_paths: Optional[Sequence[PathLike]] = None,
    resamples: int = 10_000,
    bootstrap_seed: int = 1,
    alpha: float = 0.05,
    margin: float = 2.0,
    vary: Sequence[str] = (),
    data: Sequence[PathLike] = (),
) -> Dict[str, Any]:
    """The paired study of ``uam study`` from Python: every seed x controller (x varied
    value) run, ``jobs`` at a time with the interpreter released, then the statistics; returns
    ``study.json`` as a dict (the same keys and numbers as the CLI writes). ``controllers`` are
    compared against ``baseline`` (default: the last); ``gains`` maps a controller's name to a
    gains file; ``margin`` is the equivalence margin in per cent; ``vary`` takes the CLI's
    ``KEY=A:B:N`` or ``KEY=a,b,c``. With ``out`` the folder (``runs.csv``, ``report.md``, the
    figures) is kept, and the same call resumes it; without, a temporary one is used. Ctrl-C
    stops it after the runs in flight and raises ``KeyboardInterrupt``.

    ``controllers`` defaults to ``("dob-flc", "dob-pd")``. On a scene of any robot
    (``[[body_waypoints]]`` or ``[tool]``, with ``robot=URDF``) the study's arms are two or more
    ``controllers`` (``"dob-pd"``, ``"dob-flc"``, ``"dob-task"``) on one robot data file
    (``data=[FILE]``, default the URDF's ``.toml``), or two or more ``data`` files under one
    controller; ``gains`` maps a controller's name to a gains file of the robot; the result is
    its ``study.json``
    (``uam study SCENE --robot URDF``'s, docs/studies.md); ``baseline`` and ``vary`` are not yet
    taken there, and a stopped study is rerun whole.
    """
    path = _path_of(scene, "study")
    folder, tmp = _folder(out, "uam-study-")
    try:
        text, error = _study(
            path,
            folder,
            _seeds(seeds),
            controllers,
            baseline=baseline,
            gains=gains,
            jobs=jobs,
            engine=engine,
            duration=duration,
            robot=robot,
            package_paths=package_paths,
            resamples=resamples,
            bootstrap_seed=bootstrap_seed,
            alpha=alpha,
            margin=margin,
            vary=vary,
            data=list(data),
        )
        return _finish(text, error, folder)
    finally:
        if tmp is not None:
            tmp.cleanup()


def tune(
    scene: PathLike,
    *,
    controller: str,
    out: Optional[PathLike] = None,
    budget: int = 160,
    particles: int = 16,
    tol: float = 1e-3,
    patience: int = 5,
    restarts: int = 1,
    agree: float = 2.0,
    max_factor: Optional[float] = None,
    vary: Sequence[str] = (),
    seeds: Union[int, range, str, Iterable[int]] = "1000..1003",
    holdout: Union[int, range, str, Iterable[int]] = "2000..2010",
    rapier_seeds: Union[int, range, str, Iterable[int]] = "2000..2003",
    rapier: bool = True,
    engine: str = "analytic",
    seed: int = 1,
    duration: Optional[float] = None,
    robot: Optional[PathLike] = None,
    package_paths: Optional[Sequence[PathLike]] = None,
    jobs: Optional[int] = None,
    data: Optional[PathLike] = None,
    gains: Optional[PathLike] = None,
) -> Dict[str, Any]:
    """``uam tune`` from Python: ``controller``'s gains tuned by particle swarm on the training
    ``seeds`` (``restarts`` restarts of at most ``budget`` evaluations, stopped by the
    ``tol``/``patience`` rule), checked on ``holdout`` seeds and, unless ``rapier=False``, on
    Rapier; returns ``tune.json`` as a dict. The tuned gains are ``gains.toml`` in ``out``
    (kept when given, and the same call resumes; else a temporary folder). ``agree`` is in per
    cent; ``max_factor`` bounds a widened multiplier (default: the CLI's). Ctrl-C stops it and
    raises ``KeyboardInterrupt`` (the best gains so far stay in ``out``).

    On a scene of any robot (``robot=URDF``, its robot data ``data``, default the URDF's
    ``.toml``; ``gains`` a gains file of the robot to start from) it is ``uam tune SCENE
    --robot URDF``'s tuning (multipliers by coordinate group, docs/studies.md) and returns its
    ``tune.json``; ``vary`` is not yet taken there, and a stopped tuning is rerun whole.
    """
    path = _path_of(scene, "tune")
    folder, tmp = _folder(out, "uam-tune-")
    extra: Dict[str, Any] = {} if max_factor is None else {"max_factor": max_factor}
    try:
        text, error = _tune(
            path,
            folder,
            controller,
            budget=budget,
            particles=particles,
            tol=tol,
            patience=patience,
            restarts=restarts,
            agree=agree,
            vary=vary,
            seeds=_seeds(seeds),
            holdout=_seeds(holdout, "holdout"),
            rapier_seeds=_seeds(rapier_seeds, "rapier_seeds"),
            rapier=rapier,
            engine=engine,
            seed=seed,
            duration=duration,
            robot=robot,
            package_paths=package_paths,
            jobs=jobs,
            data=data,
            gains=gains,
            **extra,
        )
        return _finish(text, error, folder)
    finally:
        if tmp is not None:
            tmp.cleanup()


def __getattr__(name: str) -> Any:
    # `uam.VecEnv` is a gymnasium VectorEnv: imported on first use, so that `import uam`
    # does not need gymnasium.
    if name == "VecEnv":
        from .vector import VecEnv

        return VecEnv
    raise AttributeError(f"module 'uam' has no attribute {name!r}")
