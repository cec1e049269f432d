"""``plan``: a world + path scenario planned as ``cmpcc plan`` does."""

import json
import os
import time

from . import _cmpcc


class PlannedScenario:
    """A planned scenario: ``scenario`` (a cmpcc.Scenario), its ``reference`` and ``corridor``,
    and ``summary`` (plan.json as a dict: polyhedra, duration, length, peak speed, ...)."""

    def __init__(self, scenario, summary):
        self.scenario = scenario
        self.summary = summary

    @property
    def reference(self):
        return self.scenario.reference

    @property
    def corridor(self):
        return self.scenario.corridor

    def write(self, directory):
        """``cmpcc plan --out``'s files: corridor.yaml, reference.yaml, plan.json, report.html.
        Returns the report's path."""
        return _cmpcc.write_plan(os.fspath(directory), self.scenario, json.dumps(self.summary))

    def __repr__(self):
        return (f"PlannedScenario({self.scenario.name!r}, {len(self.corridor)} polyhedra, "
                f"{self.summary.get('reference_duration_s', 0.0):.2f} s)")


def plan(scenario, out=None):
    """Plan ``scenario`` (a built-in name or a scenario file; one with a world is planned by the
    global planner, one with a reference and a corridor is taken as it is) and return the
    :class:`PlannedScenario`. With ``out`` its files are written as by ``cmpcc plan``.
    Raises ValueError or cmpcc.LoadError naming the file and the field. Releases the GIL."""
    started = time.perf_counter()
    loaded = _cmpcc.load_scenario(str(scenario))
    elapsed = time.perf_counter() - started
    planned = PlannedScenario(loaded, json.loads(_cmpcc.plan_summary_json(loaded, elapsed)))
    if out is not None:
        planned.write(out)
    return planned
