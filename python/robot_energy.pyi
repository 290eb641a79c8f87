"""Energy consumption of industrial arms with PMSM drives (robot-energy's Python bindings).

Units are SI throughout: rad, rad/s, rad/s^2, N m, kg, m, s, J, W, A, V. Joint numbers in
results are 1-based, as in the command line's JSON (docs/cli-json.md).
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Pose = Union[str, ArrayLike]
"""A named pose of the robot (see Robot.poses) or one angle per joint, rad."""
PayloadArg = Union[float, Dict[str, Any], None]
"""A payload: None for the description's; a mass in kg (at the description's payload centre of
mass, or the tool centre point), as the command line's --payload-mass; or a dict as the
description's `payload` mapping: {"mass": kg, "com": [x, y, z] m in the last frame (default 0),
"inertia": {"xx", "yy", "zz", "xy", "xz", "yz"} kg m^2 about the centre of mass (default 0)}."""
PathArg = Union[str, os.PathLike[str]]

class RobotEnergyError(ValueError):
    """Base class of the errors robot_energy raises for bad input."""

class SpecError(RobotEnergyError):
    """A robot description with errors; str() is the command line's located message."""

    file: str
    """The file, as named (a shipped robot's is generated/robots/<name>.yaml)."""
    line: int
    """1-based line of the first problem; 0 when it has no position."""
    column: int
    """1-based column (characters); 0 when it has no position."""
    path: str
    """Key path of the offending value, e.g. joints[1].link.mass; empty if none."""
    message: str
    """What is wrong (first problem)."""
    help: Optional[str]
    """What would be valid (first problem)."""
    errors: List[Dict[str, Any]]
    """Every problem, in file order: dicts with file, line, column, path, message, help."""

class InputError(RobotEnergyError):
    """A bad argument: unknown robot or pose, wrong number of angles, option out of range."""

class InfeasibleError(RobotEnergyError):
    """No trajectory exists for the motion at that duration."""

class InternalError(RuntimeError):
    """A bug in robot_energy (a caught Rust panic)."""

class JointLimits:
    """Limits of one joint, as far as the description gives them."""

    name: str
    q: Optional[Tuple[float, float]]
    """(min, max) position, rad."""
    qd_max: Optional[float]
    """Largest speed magnitude, rad/s."""
    qdd_max: Optional[float]
    """Largest acceleration magnitude, rad/s^2."""

class Violation:
    """A limit the motion exceeds."""

    joint: int
    """1-based joint number."""
    kind: str
    """voltage (V), current (A), motor_speed, joint_speed (rad/s) or joint_accel (rad/s^2)."""
    needed: float
    limit: float

class DriveEnergy:
    """The energy of one drive over the motion (J) and its peaks."""

    joint: int
    driven: bool
    energy_j: float
    copper_j: float
    friction_j: float
    gear_j: float
    joint_friction_j: float
    inverter_j: float
    mechanical_j: float
    peak_current_a: float
    peak_voltage_v: float
    peak_torque_nm: float
    peak_motor_speed_radps: float
    peak_joint_speed_radps: float

class EnergyResult:
    """The energy of a motion, its breakdown (J) and feasibility: the command line's report."""

    robot: str
    model: str
    """generated or numeric."""
    profile: str
    duration_s: float
    regen: str
    dc_link: str
    energy_j: float
    """Energy drawn by the drives (paper Eq. 18 for regen='net'), J."""
    copper_j: float
    friction_j: float
    gear_j: float
    joint_friction_j: float
    inverter_j: float
    supply_j: float
    chopper_j: float
    mechanical_j: float
    regenerated_j: float
    recovered_j: float
    auxiliary_j: float
    """Cabinet auxiliary power times the duration, J."""
    total_j: float
    """energy_j + auxiliary_j, J."""
    error_estimate_j: float
    tcp_speed_max_mps: float
    tcp_speed_mean_mps: float
    feasible: bool
    reason: str
    violations: List[Violation]
    drives: List[DriveEnergy]
    evaluations: int
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `energy --json` document."""

class SweepPoint:
    duration_s: float
    feasible: bool
    reason: str
    report: Optional[EnergyResult]
    """None when no trajectory exists at this duration."""
    def to_dict(self) -> Dict[str, Any]: ...

class Optimum:
    duration_s: float
    accel_fraction: Optional[float]
    objective: str
    """total_j or energy_j."""
    min_feasible_duration_s: Optional[float]
    interval: Tuple[float, float]
    evaluations: int
    report: EnergyResult
    def to_dict(self) -> Dict[str, Any]: ...

class SweepResult:
    """Energy against duration; columns are arrays over the points (NaN without a trajectory)."""

    robot: str
    model: str
    profile: str
    regen: str
    method: str
    points: List[SweepPoint]
    optimum: Optional[Optimum]
    optimum_error: Optional[str]
    accel_optimum: Optional[Optimum]
    duration_s: FloatArray
    feasible: npt.NDArray[np.bool_]
    energy_j: FloatArray
    copper_j: FloatArray
    friction_j: FloatArray
    gear_j: FloatArray
    joint_friction_j: FloatArray
    inverter_j: FloatArray
    supply_j: FloatArray
    chopper_j: FloatArray
    mechanical_j: FloatArray
    regenerated_j: FloatArray
    recovered_j: FloatArray
    auxiliary_j: FloatArray
    total_j: FloatArray
    error_estimate_j: FloatArray
    tcp_speed_max_mps: FloatArray
    tcp_speed_mean_mps: FloatArray
    def column(self, name: str) -> FloatArray: ...
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `sweep --json` document."""
    def __len__(self) -> int: ...

class SimulationResult:
    """A simulated motion; per-joint traces have shape (samples, n)."""

    report: EnergyResult
    energy_j: float
    algebraic_energy_j: float
    feasible: bool
    step_s: float
    steps: int
    max_tracking_error_rad: float
    t: FloatArray
    """Sample times, s."""
    bus_power: FloatArray
    """Total bus power, W."""
    q_ref: FloatArray
    q: FloatArray
    qd: FloatArray
    i_d: FloatArray
    i_q: FloatArray
    i_q_ref: FloatArray
    u_d: FloatArray
    u_q: FloatArray
    tau_e: FloatArray
    power: FloatArray
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `simulate --json` document (files empty)."""

class RecordedResult:
    """The energy of a recorded motion (`Robot.energy_recorded`)."""

    @property
    def report(self) -> EnergyResult: ...
    @property
    def energy_j(self) -> float:
        """The drives' input energy, J."""
    @property
    def t(self) -> FloatArray:
        """Sample times, s."""
    @property
    def power_w(self) -> FloatArray:
        """The model's electrical power per sample (with the auxiliary power), W."""
    @property
    def tcp_speed_mps(self) -> FloatArray:
        """Tool centre point speed per sample, m/s."""
    @property
    def comparison(self) -> Dict[str, Any]:
        """Measured against modelled (torque, current, power; None where not logged)."""
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `energy --trajectory FILE --json` document."""

class ProgramResult:
    """A cell program's study (`run_program`)."""

    @property
    def fastest_cycle_s(self) -> float: ...
    @property
    def fastest_total_j(self) -> float: ...
    @property
    def optimized_total_j(self) -> Optional[float]: ...
    @property
    def saving_j(self) -> Optional[float]: ...
    @property
    def pareto(self) -> List[Tuple[float, float]]:
        """(cycle time s, total energy J) from the fastest cycle on."""
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `program --json` document."""

def run_program(
    file: Union[str, os.PathLike[str]], *, pareto_points: int = 20
) -> ProgramResult:
    """The command line's `program`: fastest timing, energy-optimal timing at the program's
    cycle time, Pareto front (docs/program-format.md)."""

class IdentificationResult:
    """Parameters identified from recorded motions (`Robot.identify`): the command line's
    `identify --json` document, with the calibrated description."""

    @property
    def parameters(self) -> List[Dict[str, Any]]:
        """Each: name, kind, joint (1-based or None), nominal, value, std (the parameter's
        unit), identified, sources, regrouping."""
    @property
    def rigid(self) -> Optional[Dict[str, Any]]:
        """The torque/current fit: rows, iterations, condition_number, signals."""
    @property
    def power(self) -> Optional[Dict[str, Any]]:
        """The drive-loss fit from power_w: rows, iterations, condition_number, rmse_w (W)."""
    @property
    def consistency(self) -> Optional[Dict[str, Any]]:
        """The physical-consistency step: misfit in standard deviations, adjusted links."""
    @property
    def logs(self) -> List[Dict[str, Any]]:
        """Per log: file, held_out, nominal and calibrated residuals (N m, A, W; J)."""
    @property
    def notes(self) -> List[str]: ...
    @property
    def yaml(self) -> str:
        """The calibrated robot description (YAML), what `out` receives."""
    @property
    def urdf(self) -> Optional[str]:
        """The calibrated URDF of an arm from a URDF (the YAML names it), or None."""
    @property
    def out(self) -> Optional[str]:
        """Where the calibrated description was written, or None."""
    @property
    def out_urdf(self) -> Optional[str]:
        """Where the calibrated URDF was written (beside `out`), or None."""
    def robot(self) -> Robot:
        """The calibrated robot on the numeric model."""
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `identify --json` document."""

class ExcitationResult:
    """A periodic excitation motion (`Robot.excite`)."""

    @property
    def t(self) -> FloatArray:
        """Sample times, s: (samples,), the CSV's rows."""
    @property
    def q(self) -> FloatArray:
        """Joint angles, rad: (samples, dof)."""
    @property
    def qd(self) -> FloatArray:
        """Joint speeds, rad/s: (samples, dof)."""
    @property
    def qdd(self) -> FloatArray:
        """Joint accelerations, rad/s^2: (samples, dof)."""
    @property
    def period_s(self) -> float: ...
    @property
    def condition_number(self) -> float:
        """Of the column-normalised base regressor on the motion."""
    @property
    def base_parameters(self) -> int: ...
    @property
    def out(self) -> Optional[str]:
        """Where the CSV was written, or None."""
    def to_dict(self) -> Dict[str, Any]:
        """The command line's `excite --json` document (q0 rad, a and b rad/s)."""

class Robot:
    """A robot description and its model (generated code or the numeric reference model)."""

    @staticmethod
    def load(
        robot: Union[str, os.PathLike[str]],
        *,
        tip: Optional[str] = None,
        off_chain: Optional[str] = None,
    ) -> Robot:
        """A shipped robot's name (generated code), a YAML path or a `.urdf` path (numeric
        model). tip, off_chain ('refuse' or 'merge'): for a URDF, the chain's end link and
        what to do with movable joints off the chain."""
    @staticmethod
    def shipped() -> List[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def model(self) -> str:
        """generated or numeric."""
    @property
    def source(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def limits(self) -> List[JointLimits]: ...
    @property
    def poses(self) -> Dict[str, FloatArray]:
        """Named poses, rad."""
    @property
    def payload_mass(self) -> float:
        """The description's payload mass, kg."""
    def mass_matrix(self, q: ArrayLike, payload: PayloadArg = None) -> FloatArray:
        """B(q), kg m^2: (n, n), or (N, n, n) for q of shape (N, n). payload: see PayloadArg."""
    def coriolis_matrix(
        self, q: ArrayLike, qd: ArrayLike, payload: PayloadArg = None
    ) -> FloatArray:
        """C(q, qd) (Christoffel form), kg m^2/s: (n, n) or (N, n, n)."""
    def gravity(self, q: ArrayLike, payload: PayloadArg = None) -> FloatArray:
        """g(q), N m: (n,) or (N, n)."""
    def inverse_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        payload: PayloadArg = None,
    ) -> FloatArray:
        """tau = B qdd + C qd + g, N m (rad, rad/s, rad/s^2 in): (n,) or (N, n)."""
    def inverse_dynamics_derivatives(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        payload: PayloadArg = None,
    ) -> FloatArray:
        """d tau/d q and d tau/d qd, exact: (2, n, n) (`dq, dqd = ...`) or (N, 2, n, n)."""
    def forward_kinematics(self, q: ArrayLike) -> FloatArray:
        """T_0n(q), the last frame in the base frame (m): (4, 4) or (N, 4, 4)."""
    def tcp_velocity(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """Tool centre point velocity in the base frame, m/s: (3,) or (N, 3)."""
    def energy(
        self,
        from_: Pose,
        to: Pose,
        duration: float,
        *,
        via: Optional[Sequence[Pose]] = None,
        profile: str = "trapezoid",
        accel_fraction: Union[float, str, None] = None,
        jerk_fraction: float = 0.25,
        regen: Union[str, float, None] = None,
        dc_link: Optional[str] = None,
        payload: PayloadArg = None,
    ) -> EnergyResult:
        """The command line's `energy`: duration in s; profile trapezoid, scurve or quintic;
        accel_fraction in (0, 0.5] (default 0.25) or 'limits'; regen 'net' (default), 'none'
        or an efficiency in [0, 1]; dc_link 'shared' or 'per_drive'; payload a mass in kg or a
        dict (PayloadArg)."""
    def sweep(
        self,
        from_: Optional[Pose] = None,
        to: Optional[Pose] = None,
        durations: Optional[Sequence[float]] = None,
        *,
        optimize: Optional[Tuple[float, float]] = None,
        objective: str = "total",
        optimize_accel: bool = False,
        via: Optional[Sequence[Pose]] = None,
        profile: str = "trapezoid",
        accel_fraction: Union[float, str, None] = None,
        jerk_fraction: float = 0.25,
        regen: Union[str, float, None] = None,
        dc_link: Optional[str] = None,
        payload: PayloadArg = None,
    ) -> SweepResult:
        """The command line's `sweep`: from_/to default the poses start and goal; durations
        in s (default the paper's 1.3 ... 2.0),
        optimize (lo, hi) in s, objective 'total' or 'drives'."""
    def simulate(
        self,
        from_: Pose,
        to: Pose,
        duration: float,
        *,
        via: Optional[Sequence[Pose]] = None,
        profile: str = "trapezoid",
        accel_fraction: Union[float, str, None] = None,
        jerk_fraction: float = 0.25,
        regen: Union[str, float, None] = None,
        dc_link: Optional[str] = None,
        payload: PayloadArg = None,
        step: Optional[float] = None,
        pwm_hz: Optional[float] = None,
        decimate: Optional[int] = None,
        feed_forward: bool = True,
        max_steps: Optional[int] = None,
    ) -> SimulationResult:
        """The command line's `simulate` (feed-forward structure): step in s, pwm_hz in Hz,
        decimate keeps every k-th step in the traces."""
    def energy_recorded(
        self,
        log: Union[str, os.PathLike[str]],
        *,
        window: int = 21,
        regen: Union[str, float, None] = None,
        dc_link: Optional[str] = None,
        payload: PayloadArg = None,
    ) -> RecordedResult:
        """The command line's `energy --trajectory log.csv` (docs/recorded-format.md)."""
    def identify(
        self,
        logs: Union[PathArg, Sequence[PathArg]],
        *,
        out: Optional[PathArg] = None,
        holdout: Optional[PathArg] = None,
        window: Optional[int] = None,
        max_samples: Optional[int] = None,
        stride: int = 1,
        regen: Union[str, float, None] = None,
        seed: int = 1,
        min_speed: Optional[float] = None,
    ) -> IdentificationResult:
        """The command line's `identify <robot> <log.csv>... --out calibrated.yaml --json`
        (docs/identification.md): out writes the calibrated YAML; holdout is a log not
        fitted; window (samples, odd, default 21) differentiates what the logs lack; stride
        fits every N-th sample; regen is the policy behind power_w; min_speed in rad/s
        (default 0.01)."""
    def excite(
        self,
        duration: float,
        harmonics: int = 5,
        *,
        seed: int = 1,
        iterations: int = 300,
        rate: float = 100.0,
        periods: int = 1,
        out: Optional[PathArg] = None,
    ) -> ExcitationResult:
        """The command line's `excite --duration T --harmonics K --json`: period in s,
        samples at rate Hz over periods periods; out writes the CSV log."""
