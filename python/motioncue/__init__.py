"""motioncue for Python: the C++ motion-cueing engine (docs/python.md).

Units are SI and every name carries its unit (``a_mps2``, ``dt_s``, ``leg1_force_N``);
frames as in docs/notation.md (V vehicle axes at the CG, H the driver's head).

    import motioncue
    config = motioncue.load_engine_config(plant="off")        # the shipped motioncue.toml
    drive = motioncue.scenario_drive(motioncue.load_scenario("config/scenarios/thesis_case1.toml"), config)
    result = motioncue.run_drive(config, **drive)                # one C++ call, NumPy in and out
    result.timeseries["leg1_length_cmd_m"], result.scores.error_index

Tools run as ``python -m motioncue.<tool>``; the package installs no console script (the
C++ tool is ``build/bin/motioncue``): ``motioncue.sweep`` and ``motioncue.tune`` (docs/sweeps.md).
This module only imports the native ``_core``.
"""

# A ``motioncue`` folder later on sys.path (an installed prefix's ``motioncue/lcmtypes``, or
# build/generated/python) adds its modules to this package (docs/lcm.md).
__path__ = __import__("pkgutil").extend_path(__path__, __name__)

from ._core import (
    ConfigError,
    DriveResult,
    Engine,
    EngineConfig,
    EngineStatus,
    PerceptionAxisScore,
    PerceptionScores,
    Scenario,
    load_engine_config,
    load_scenario,
    load_vehicle_csv,
    omct,
    omct_tests,
    perception_scores,
    replay,
    run_drive,
    scenario_drive,
    shipped_config_dir,
    timeseries_units,
)

__all__ = [
    "ConfigError",
    "DriveResult",
    "Engine",
    "EngineConfig",
    "EngineStatus",
    "PerceptionAxisScore",
    "PerceptionScores",
    "Scenario",
    "load_engine_config",
    "load_scenario",
    "load_vehicle_csv",
    "omct",
    "omct_tests",
    "perception_scores",
    "replay",
    "run_drive",
    "scenario_drive",
    "shipped_config_dir",
    "timeseries_units",
]
