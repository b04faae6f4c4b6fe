"""Typed stubs of motioncue._core (pybind11). SI units; every name carries its unit."""

from os import PathLike
from typing import Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "PathLike[str]"]
_Array = npt.ArrayLike

class ConfigError(ValueError):
    """A configuration or input error: the file, the 1-based line (0: unknown) and the key
    or column it names; str(error) is the whole message with the bad value and what is allowed."""

    file: str
    line: int
    key: str

class EngineConfig:
    """An engine configuration (the TOML files, loaded and checked)."""

    @property
    def file(self) -> str: ...
    @property
    def dt_s(self) -> float:
        """The engine tick (s)."""
    plant_enabled: bool
    @property
    def integrator(self) -> str:
        """"cvode", "rk4" or "trapezoidal"."""
    @property
    def cueing(self) -> str:
        """"classical" or "mpc"."""
    @property
    def gravity_mps2(self) -> float: ...
    def copy(self) -> "EngineConfig": ...

def load_engine_config(
    file: Optional[_Path] = None,
    *,
    plant: Optional[str] = None,
    integrator: Optional[str] = None,
    load_model: Optional[str] = None,
) -> EngineConfig:
    """Loads an engine TOML (default: the shipped motioncue.toml); the overrides are those of
    `motioncue replay` (plant "on"/"off", integrator, load_model). Raises ConfigError."""

def shipped_config_dir() -> str: ...

class Scenario:
    name: str
    description: str
    manoeuvre: str
    @property
    def duration_s(self) -> float: ...
    @property
    def initial_speed_mps(self) -> float: ...

def load_scenario(file: _Path, dt_s: float = 0.001, max_duration_s: float = 36000.0, max_ticks: int = 36000000) -> Scenario:
    """Loads a scenario TOML. Raises ConfigError naming file, line and key."""

def scenario_drive(scenario: Scenario, config: EngineConfig) -> Dict[str, Optional[np.ndarray]]:
    """One vehicle state per tick through the half-car: time_s (N,) s, a_mps2 (N, 3) m/s^2
    (CG, vehicle axes, gravity excluded), w_radps (N, 3) rad/s, dw_radps2 (N, 3) rad/s^2,
    roll_rad, pitch_rad (N,) rad, speed_mps (N,) m/s: run_drive(config, **drive)."""

def load_vehicle_csv(file: _Path, dt_s: float) -> Dict[str, Optional[np.ndarray]]:
    """A recorded drive (CSV) interpolated every dt_s, as scenario_drive's dict (dw_radps2
    None when the file has none). Raises ConfigError naming the line and column."""

class EngineStatus:
    @property
    def code(self) -> str:
        """ok, input_limited, guard_active, saturated, input_rejected, fk_failed,
        dynamics_singular or plant_failed."""
    @property
    def flags(self) -> int:
        """EngineFlag bits (docs/engine.md)."""
    @property
    def is_error(self) -> bool: ...

class Engine:
    """The whole pipeline; step() is one tick of dt_s."""

    def __init__(self, config: EngineConfig) -> None: ...
    def step(
        self,
        a_mps2: _Array,
        w_radps: _Array,
        *,
        dw_radps2: Optional[_Array] = None,
        roll_rad: float = 0.0,
        pitch_rad: float = 0.0,
        speed_mps: float = 0.0,
        time_s: Optional[float] = None,
    ) -> EngineStatus:
        """One tick: a_mps2 (3,) CG acceleration, vehicle axes, gravity excluded (m/s^2);
        w_radps (3,) angular rate (rad/s); dw_radps2 (3,) rad/s^2 (else derived)."""
    def reset(self) -> None: ...
    def output(self) -> Dict[str, Union[float, int]]:
        """The last tick as the time series' columns (name with unit -> value)."""
    @property
    def dt_s(self) -> float: ...
    @property
    def tick(self) -> int: ...
    @property
    def time_s(self) -> float: ...
    @property
    def legs_command_m(self) -> List[float]:
        """Commanded leg lengths (m)."""
    @property
    def force_N(self) -> List[float]:
        """Feedforward leg forces (N)."""
    @property
    def usable_stroke_min_m(self) -> float: ...
    @property
    def usable_stroke_max_m(self) -> float: ...

class PerceptionAxisScore:
    """One axis; m/s^2 on the f axes, rad/s on the w axes."""

    threshold: float
    rms_error: float
    peak_error: float
    correlation: float
    above_threshold_time_s: float
    false_cues: int
    false_cue_time_s: float
    rms_vehicle: float
    rms_simulator: float

class PerceptionScores:
    @property
    def axes(self) -> Dict[str, PerceptionAxisScore]:
        """f_x, f_y, f_z, w_x, w_y, w_z."""
    samples: int
    @property
    def duration_s(self) -> float: ...
    error_index: float
    """RMS perception error in multiples of the thresholds (dimensionless)."""

def perception_scores(
    perceived_vehicle: _Array, perceived_simulator: _Array, dt_s: float, *, gravity_mps2: float = 9.81
) -> PerceptionScores:
    """Scores perceived motion, (N, 6) each: f_x, f_y, f_z (m/s^2), w_x, w_y, w_z (rad/s)."""

class DriveResult:
    timeseries: Dict[str, np.ndarray]
    """Column (name with unit) -> (rows,) array; status, guard_active, engine_flags int64."""
    summary: Dict[str, object]
    """summary.json's figures (SI, names with units)."""
    scores: PerceptionScores
    engine_time_s: float
    """Wall time of the tick loop: the engine's ticks with their scoring, timed as a whole (s).
    The C++ replay's engine_wall_time_s times each tick alone."""
    call_time_s: float
    """Wall time of the whole call (s)."""
    ticks: int

def run_drive(
    config: EngineConfig,
    a_mps2: _Array,
    w_radps: _Array,
    *,
    dw_radps2: Optional[_Array] = None,
    roll_rad: Optional[_Array] = None,
    pitch_rad: Optional[_Array] = None,
    speed_mps: Optional[_Array] = None,
    time_s: Optional[_Array] = None,
    decimate: int = 1,
    timeseries: bool = True,
    name: str = "drive",
) -> DriveResult:
    """A whole drive in one C++ call, one sample per tick: a_mps2, w_radps, dw_radps2 (N, 3);
    roll_rad, pitch_rad, speed_mps, time_s (N,). The time series keeps every decimate-th tick."""

def replay(
    config: EngineConfig,
    kind: str,
    path: _Path,
    out_dir: _Path,
    *,
    decimate: int = 1,
    figures: bool = False,
) -> List[str]:
    """`motioncue replay` of one drive in this process (the GIL released): kind "scenario"
    (a scenario TOML) or "input" (a vehicle CSV). Writes the report (summary.json,
    timeseries.csv every decimate-th tick, the PNG figures when asked) into out_dir; its files
    appear only when the run succeeds: the CLI's library call, the same summary to the bit. Returns the CSV
    reader's warnings; raises ConfigError naming file, line and key."""

def omct_tests() -> List[str]: ...
def omct(
    config: EngineConfig, *, tests: Optional[List[str]] = None, short: bool = False, jobs: int = 0
) -> Dict[str, Union[np.ndarray, List[str]]]:
    """The OMCT: test, omega_radps (rad/s), amplitude (rad or m/s^2), cueing_gain,
    cueing_phase_deg, whole_gain, whole_phase_deg (NaN plant off), linear_gain,
    linear_phase_deg, cueing_limits, whole_limits."""

def timeseries_units() -> Dict[str, str]:
    """Column name -> unit."""
