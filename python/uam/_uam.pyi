"""Type stubs of the native module ``uam._uam`` (re-exported by ``uam``)."""

from os import PathLike
from typing import Any, Callable, ClassVar, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_Vector = Union[Sequence[float], npt.NDArray[np.float64]]
_Path = Union[str, PathLike[str]]

__all__ = ["AnySim", "COORDINATES", "COORDINATE_UNITS", "GraspBatch", "INPUTS", "MEASURED", "Measurement", "Multibody", "Observation", "Onboard", "Reference", "Robot", "Scene", "Sim", "TASK", "TIMESERIES_COLUMNS", "Truth", "__version__", "_integer", "_texts", "compare_table", "run", "run_any", "study", "sweep", "tune"]

__version__: str
COORDINATES: List[str]
COORDINATE_UNITS: List[str]
TASK: List[str]
INPUTS: List[str]
MEASURED: List[str]
TIMESERIES_COLUMNS: List[str]

@final
class Robot:
    """A robot model: the URDF and its robot data file, checked."""

    @staticmethod
    def load(
        path: Optional[_Path] = None, package_paths: Optional[Sequence[_Path]] = None
    ) -> Robot:
        """Loads a URDF (robot data file: same path with ``.toml``), or the bundled robot; its
        ``package://`` meshes are searched in ``package_paths``, then ``ROS_PACKAGE_PATH``."""
    @property
    def path(self) -> str: ...
    @property
    def gravity(self) -> float: ...
    @property
    def mass(self) -> float:
        """Total mass without payload (kg)."""
    @property
    def input_limits(self) -> List[Tuple[float, float]]:
        """``(low, high)`` of F1..F4 (N), tau1, tau2 (N m)."""
    def fk(self, q: _Vector) -> Dict[str, npt.NDArray[np.float64]]:
        """``{"position": (3,), "rotation": (3, 3), "euler_zyx": (3,)}`` at ``q`` (8)."""
    def ik(self, pose: _Vector) -> Dict[str, object]:
        """Every IK solution of ``[xe, ye, ze, psi_e, theta_e, phi_e]``: ``{"case": int,
        "solutions": [{"q": (8,), "within_limits": bool}], "within_limits": int}``."""
    def dynamics(
        self,
        q: _Vector,
        qd: _Vector,
        payload_mass: Optional[float] = None,
        payload_offset: Optional[_Vector] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(M (8, 8), C(q, qd) qd (8,), G (8,))``."""
    def input_matrix(self, q: _Vector) -> npt.NDArray[np.float64]:
        """B(q) (8, 6): generalized forces ``B(q) @ u``."""

@final
class Multibody:
    """Any robot's model from its URDF (``uam model`` / ``uam fk``): the paper's closed forms on
    its arm chain, the generic multibody model on any other tree."""

    @staticmethod
    def load(
        path: Optional[_Path] = None,
        data: Optional[_Path] = None,
        package_paths: Optional[Sequence[_Path]] = None,
    ) -> Multibody:
        """Loads a URDF (default: the paper's robot) with its robot data file ``data``; its
        ``package://`` meshes are searched in ``package_paths``, then ``ROS_PACKAGE_PATH``."""
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def method(self) -> str:
        """``"closed-form"`` or ``"multibody"``."""
    @property
    def closed_form_refused(self) -> Optional[str]: ...
    @property
    def name(self) -> str: ...
    def dynamics(
        self, q: _Vector, qd: _Vector
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(M (n, n), C(q, qd) qd (n,), G (n,))``, n the number of coordinates."""
    def pose(self, q: _Vector, frame: Optional[str] = None) -> Dict[str, object]:
        """``{"position": (3,), "rotation": (3, 3), "euler_zyx": (3,), "method": str}`` of the
        link ``frame`` (default: the paper chain's end effector)."""
    def jacobian(self, q: _Vector, frame: str) -> npt.NDArray[np.float64]:
        """The link ``frame``'s Jacobian (6, n): ``q_dot`` (Euler rates for the base) to the
        link origin's velocity (m/s) and its angular velocity (rad/s), world axes."""
    def forward_dynamics(self, q: _Vector, qd: _Vector, tau: _Vector) -> npt.NDArray[np.float64]:
        """``qdd = M^-1 (tau - C qd - G)`` (n,), ``tau`` one generalized force per coordinate."""

@final
class Scene:
    """A scene file loaded, checked against its robot and ready to run."""

    @staticmethod
    def load(
        path: _Path,
        *,
        duration: Optional[float] = None,
        seed: Optional[int] = None,
        controller: Optional[str] = None,
        engine: Optional[str] = None,
        gains: Optional[_Path] = None,
        robot: Optional[_Path] = None,
        package_paths: Optional[Sequence[_Path]] = None,
    ) -> Scene: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def hash(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def controller(self) -> str: ...
    @property
    def engine(self) -> str: ...
    @property
    def sensing(self) -> str:
        """``paper`` or ``onboard`` (observations are then the estimator's output)."""
    @property
    def control_dt(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def has_payload(self) -> bool: ...
    @property
    def robot(self) -> Robot: ...

@final
class Measurement:
    """The measured signals of one control period (with noise)."""

    @property
    def time(self) -> float: ...
    @property
    def position(self) -> npt.NDArray[np.float64]: ...
    @property
    def euler(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocity(self) -> npt.NDArray[np.float64]: ...
    @property
    def gyro(self) -> npt.NDArray[np.float64]: ...
    @property
    def specific_force(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_velocities(self) -> npt.NDArray[np.float64]: ...
    @property
    def wrist_force(self) -> npt.NDArray[np.float64]:
        """The wrist sensor's force (N, world frame; zeros without a contact task)."""
    @property
    def wrist_torque(self) -> npt.NDArray[np.float64]:
        """The wrist sensor's torque about the tool point (N m, world frame)."""
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def qd(self) -> npt.NDArray[np.float64]: ...
    @property
    def signals(self) -> npt.NDArray[np.float64]:
        """All 19 readings in the order of ``MEASURED``."""
    def to_dict(self) -> Dict[str, float]: ...

@final
class Reference:
    """The reference of one control period."""

    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def qd(self) -> npt.NDArray[np.float64]: ...
    @property
    def qdd(self) -> npt.NDArray[np.float64]: ...
    @property
    def ee_position(self) -> npt.NDArray[np.float64]: ...
    @property
    def ee_euler(self) -> npt.NDArray[np.float64]: ...

@final
class Observation:
    """What a controller gets at the start of a control period."""

    @property
    def step(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def measurement(self) -> Measurement: ...
    @property
    def reference(self) -> Reference: ...
    @property
    def gripper(self) -> float: ...
    @property
    def gripper_closed(self) -> bool: ...

@final
class Truth:
    """The engine's ground truth (never what a controller measures)."""

    @property
    def time(self) -> float: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def qd(self) -> npt.NDArray[np.float64]: ...
    @property
    def acceleration(self) -> npt.NDArray[np.float64]: ...
    @property
    def gripper(self) -> float: ...
    @property
    def applied(self) -> npt.NDArray[np.float64]: ...
    @property
    def contact_force(self) -> Optional[float]: ...
    @property
    def payload_position(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def payload_velocity(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def payload_held(self) -> Optional[bool]: ...
    @property
    def payload_on_stand(self) -> Optional[int]: ...

@final
class Onboard:
    """Onboard sensing's estimate and raw readings behind the current observation."""

    @property
    def time(self) -> float: ...
    @property
    def valid(self) -> bool: ...
    @property
    def position(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocity(self) -> npt.NDArray[np.float64]: ...
    @property
    def attitude(self) -> npt.NDArray[np.float64]: ...
    @property
    def gyro_bias(self) -> npt.NDArray[np.float64]: ...
    @property
    def accel_bias(self) -> npt.NDArray[np.float64]: ...
    @property
    def std(self) -> npt.NDArray[np.float64]: ...
    @property
    def imu_gyro(self) -> npt.NDArray[np.float64]: ...
    @property
    def imu_accel(self) -> npt.NDArray[np.float64]: ...
    @property
    def pose_times(self) -> Optional[tuple[float, float]]: ...
    @property
    def pose_position(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def pose_attitude(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def encoder_angles(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def magnetometer_field(self) -> Optional[npt.NDArray[np.float64]]:
        """The latest magnetometer field (uT, body frame), or ``None``."""
    @property
    def barometer_height(self) -> Optional[float]:
        """The latest barometer pressure altitude (m), or ``None``."""
    @property
    def true_gyro_bias(self) -> npt.NDArray[np.float64]: ...
    @property
    def true_accel_bias(self) -> npt.NDArray[np.float64]: ...

@final
class Sim:
    """A scene stepped one control period at a time; it belongs to the thread that made it
    (a call from another thread raises ``RuntimeError``)."""

    def __new__(cls, scene: Scene) -> Sim: ...
    def reset(self, seed: Optional[int] = None) -> Observation: ...
    def step(self, u: _Vector) -> Observation:
        """Holds ``[F1, F2, F3, F4, tau1, tau2]`` (N, N m) for one period."""
    def step_controller(self, residual: Optional[_Vector] = None) -> Observation:
        """One period with the built-in controller's command (+ ``residual``)."""
    def controller_command(self) -> npt.NDArray[np.float64]: ...
    @property
    def observation(self) -> Observation: ...
    def truth(self) -> Truth: ...
    def onboard(self) -> Optional[Onboard]: ...
    @property
    def last_u(self) -> npt.NDArray[np.float64]: ...
    @property
    def done(self) -> bool: ...
    @property
    def stop_kind(self) -> Optional[str]: ...
    @property
    def stop_reason(self) -> str: ...
    @property
    def time(self) -> float: ...
    @property
    def steps_done(self) -> int: ...
    @property
    def steps_total(self) -> int: ...
    @property
    def control_dt(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def input_limits(self) -> List[Tuple[float, float]]: ...
    def summary_json(self) -> str: ...

@final
class AnySim:
    """A scene of any robot (a URDF and its robot data file) stepped one control period at a
    time, sized and named by the robot's model; it belongs to the thread that made it (a call
    from another thread raises ``RuntimeError``)."""

    def __new__(
        cls,
        scene: _Path,
        robot: _Path,
        data: Optional[_Path] = None,
        package_paths: Optional[Sequence[_Path]] = None,
        seed: Optional[int] = None,
        duration: Optional[float] = None,
        engine: Optional[str] = None,
        controller: Optional[str] = None,
        gains: Optional[_Path] = None,
    ) -> AnySim: ...
    def reset(self, seed: Optional[int] = None) -> Dict[str, Any]: ...
    def step(self, thrusts: _Vector, efforts: _Vector) -> Dict[str, Any]:
        """Holds one thrust per rotor (N) and one effort per joint for one period."""
    def step_controller(self, residual: Optional[_Vector] = None) -> Dict[str, Any]:
        """One period with the built-in controller's command (+ ``residual``)."""
    @property
    def observation(self) -> Dict[str, Any]: ...
    @property
    def done(self) -> bool: ...
    @property
    def stop_kind(self) -> Optional[str]: ...
    @property
    def stop_reason(self) -> str: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def thrust_limits(self) -> List[Tuple[float, float]]: ...
    @property
    def effort_limits(self) -> List[Tuple[float, float]]: ...
    @property
    def last_command(
        self,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @property
    def saturated(self) -> bool: ...
    @property
    def time(self) -> float: ...
    @property
    def control_dt(self) -> float: ...
    @property
    def seed(self) -> int: ...
    def metrics(self) -> Dict[str, Any]: ...

@final
class GraspBatch:
    """``num_envs`` copies of the grasp task stepped together in Rust (``uam.VecEnv``); it
    belongs to the thread that made it (a call from another thread raises ``RuntimeError``)."""

    STOP_KINDS: ClassVar[List[str]]
    def __new__(
        cls,
        scene: Scene,
        num_envs: int,
        action: str,
        residual_scale: float,
        position_weight: float,
        attitude_weight: float,
        saturation_penalty: float,
        hold_bonus: float,
        threads: Optional[int] = None,
        randomize: Optional[Dict[str, Any]] = None,
    ) -> GraspBatch:
        """``num_envs`` is refused (``ValueError``) before any copy is made where
        ``num_envs * copy_bytes(scene)`` exceeds 16 GiB."""
    @staticmethod
    def copy_bytes(scene: Scene, randomized: Optional[int] = None) -> int:
        """The estimated memory of one copy (bytes), with ``randomized`` randomized values."""
    def reset(self, seeds: npt.NDArray[np.uint64]) -> None: ...
    def step(
        self,
        actions: npt.NDArray[np.float64],
        reset: npt.NDArray[np.bool_],
        seeds: npt.NDArray[np.uint64],
    ) -> Tuple[int, int]:
        """Returns ``(copies reset, copies that ended)``."""
    def step_autoreset(
        self,
        actions: npt.NDArray[np.float64],
        seeds: npt.NDArray[np.uint64],
    ) -> Tuple[int, int]:
        """Returns ``(copies reset, copies that ended)``."""
    @property
    def num_envs(self) -> int: ...
    @property
    def threads(self) -> int: ...
    def stop_reason(self, i: int) -> str: ...
    @property
    def observations(self) -> npt.NDArray[np.float32]: ...
    @property
    def terminal_observations(self) -> npt.NDArray[np.float32]: ...
    @property
    def randomized(self) -> npt.NDArray[np.float64]: ...
    @property
    def randomized_names(self) -> List[Tuple[str, int]]: ...
    @property
    def rewards(self) -> npt.NDArray[np.float64]: ...
    @property
    def terminated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def truncated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def time(self) -> npt.NDArray[np.float64]: ...
    @property
    def position_error_m(self) -> npt.NDArray[np.float64]: ...
    @property
    def attitude_error_rad(self) -> npt.NDArray[np.float64]: ...
    @property
    def saturated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def held(self) -> npt.NDArray[np.bool_]: ...
    @property
    def dropped(self) -> npt.NDArray[np.bool_]: ...
    @property
    def stop(self) -> npt.NDArray[np.int8]: ...
    @property
    def was_reset(self) -> npt.NDArray[np.bool_]: ...
    @property
    def seed(self) -> npt.NDArray[np.uint64]: ...

def run(
    scene: Scene,
    controller: Optional[Callable[[Measurement, Reference], _Vector]] = None,
    timeseries: Optional[bool] = None,
    name: Optional[str] = None,
) -> Tuple[str, Optional[Dict[str, npt.NDArray[np.float64]]], Optional[BaseException]]: ...
def run_any(
    scene: _Path,
    robot: _Path,
    out: _Path,
    data: Optional[_Path] = None,
    package_paths: Optional[Sequence[_Path]] = None,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    engine: Optional[str] = None,
    controller: Optional[str] = None,
    gains: Optional[_Path] = None,
) -> Tuple[str, Dict[str, npt.NDArray[np.float64]], Optional[BaseException]]: ...
def _integer(name: str, value: Any, low: int, high: int) -> int:
    """``value`` as an integer from ``low`` to ``high``, else ``ValueError`` naming ``name``."""
def _texts(name: str, value: Any) -> List[str]:
    """``value`` as a list of strings (a bare string refused), else ``ValueError`` naming ``name``."""
def compare_table(names: List[str], summaries: List[str]) -> Tuple[str, str]: ...
def sweep(
    scene: _Path,
    out: _Path,
    seeds: str,
    controllers: List[str],
    jobs: Optional[int] = None,
    engine: Optional[str] = None,
    duration: Optional[float] = None,
    vary: Optional[List[str]] = None,
    gains_flc: Optional[_Path] = None,
    gains_pd: Optional[_Path] = None,
    robot: Optional[_Path] = None,
    package_paths: Optional[Sequence[_Path]] = None,
) -> Tuple[Dict[str, object], Optional[BaseException]]: ...
def study(
    scene: _Path,
    out: _Path,
    seeds: str,
    controllers: Optional[List[str]] = None,
    baseline: Optional[str] = None,
    gains: Optional[Dict[str, _Path]] = None,
    jobs: Optional[int] = None,
    engine: Optional[str] = None,
    duration: Optional[float] = None,
    robot: Optional[_Path] = None,
    package_paths: Optional[Sequence[_Path]] = None,
    resamples: Optional[int] = None,
    bootstrap_seed: Optional[int] = None,
    alpha: Optional[float] = None,
    margin: Optional[float] = None,
    vary: Optional[List[str]] = None,
    data: Optional[List[_Path]] = None,
) -> Tuple[Optional[str], Optional[BaseException]]: ...
def tune(
    scene: _Path,
    out: _Path,
    controller: str,
    budget: Optional[int] = None,
    particles: Optional[int] = None,
    tol: Optional[float] = None,
    patience: Optional[int] = None,
    restarts: Optional[int] = None,
    agree: Optional[float] = None,
    max_factor: Optional[float] = None,
    vary: Optional[List[str]] = None,
    seeds: Optional[str] = None,
    holdout: Optional[str] = None,
    rapier_seeds: Optional[str] = None,
    rapier: Optional[bool] = None,
    engine: Optional[str] = None,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    robot: Optional[_Path] = None,
    package_paths: Optional[Sequence[_Path]] = None,
    jobs: Optional[int] = None,
    data: Optional[_Path] = None,
    gains: Optional[_Path] = None,
) -> Tuple[Optional[str], Optional[BaseException]]: ...
