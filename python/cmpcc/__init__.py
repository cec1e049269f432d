"""cmpcc: Corridor-based Model Predictive Contouring Control from Python.

The C++ core (no second implementation) with numpy arrays in and out:

* files: ``load_reference``, ``load_corridor``, ``load_scenario`` (every format the ``cmpcc``
  command reads; a bad file raises ``cmpcc.LoadError`` with the loader's message);
* geometry and control: ``Trajectory``, ``Corridor``, ``Controller`` with ``MpcSettings``,
  ``ControllerSettings``, ``DisturbanceObserverSettings``, ``IpmSettings``,
  ``ProjectionSettings`` and ``TubeSettings`` (every setting: ``settings_description()``);
* runs: ``fly(...)`` -> ``Run`` (as ``cmpcc fly``), ``Run.load(dir)``, ``plan(...)`` (as
  ``cmpcc plan``);
* studies: ``montecarlo(...)`` (as ``cmpcc montecarlo``, run for run) and ``sweep(...)``, on
  local threads or, with a ``dask.distributed.Client``, one task per run or chunk.

Long calls release the GIL and a Ctrl-C interrupts them. See docs/python.md.
"""

import numpy as _np

from ._cmpcc import (
    Controller,
    ControllerSettings,
    Corridor,
    DisturbanceObserverSettings,
    IpmSettings,
    LoadError,
    MpcSettings,
    Plan,
    ProjectionSettings,
    Scenario,
    Trajectory,
    TubeSettings,
    VehicleEnvelope,
    builtin_scenarios,
    load_corridor,
    load_reference,
    load_scenario,
    settings_description,
)
from ._run import Run, fly
from ._plan import PlannedScenario, plan
from ._study import Study, SweepResult, montecarlo, sweep


def _settings_repr(self):
    parts = []
    for name in type(self)._fields:
        value = getattr(self, name)
        if isinstance(value, _np.ndarray):
            value = value.tolist()
        parts.append(f"{name}={value!r}")
    return f"{type(self).__name__}({', '.join(parts)})"


for _settings in (MpcSettings, DisturbanceObserverSettings, IpmSettings, ProjectionSettings,
                  TubeSettings, VehicleEnvelope, ControllerSettings):
    _settings.__repr__ = _settings_repr
    _settings.__str__ = _settings_repr

__all__ = [
    "Controller",
    "ControllerSettings",
    "Corridor",
    "DisturbanceObserverSettings",
    "IpmSettings",
    "LoadError",
    "MpcSettings",
    "Plan",
    "ProjectionSettings",
    "PlannedScenario",
    "Run",
    "Scenario",
    "Study",
    "SweepResult",
    "Trajectory",
    "TubeSettings",
    "VehicleEnvelope",
    "builtin_scenarios",
    "fly",
    "load_corridor",
    "load_reference",
    "load_scenario",
    "settings_description",
    "montecarlo",
    "plan",
    "sweep",
]
