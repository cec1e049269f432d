"""``fly`` and ``Run``: one flight of a scenario, as ``cmpcc fly`` runs it."""

import functools
import json
import math
import numbers
import os
import shutil

from . import _cmpcc
from ._logs import parse_csv

_CONTROLLERS = {"both": ["cmpcc", "tracking"], "cmpcc": ["cmpcc"], "tracking": ["tracking"]}


@functools.lru_cache(maxsize=1)
def _named_options():
    """{keyword: setting} of every setting with its own option (``settings_description()``'s
    ``option`` with ``_`` for ``-``: ``rho``, ``horizon``, ``no_tube``, ``max_iterations``...)."""
    return {entry["option"].replace("-", "_"): entry
            for entry in _cmpcc.settings_description() if entry["option"]}


def _controller_json(settings=None, **options):
    """The controller options as the JSON of run::ControllerOptions (only those given).

    ``options``: the settings' own options by keyword (``_named_options()``): a value (None: not
    given; one number for every axis of a vector3, or ``(x, y, z)``), or for a switch
    (``no_tube``) True (False: not given). ``settings``: {key: value} of ``cmpcc settings``
    (``settings_description()``), the command's ``--set KEY=VALUE``: a number, ``(x, y, z)``
    for a vector3, a bool for a flag; it wins over an option of the same setting.
    """
    named = _named_options()
    assignments = {}
    for name, value in options.items():
        entry = named.get(name)
        if entry is None:
            raise TypeError(f"_controller_json() got an unexpected keyword argument '{name}'")
        key = entry["key"]
        if entry["option_is_switch"]:
            if value:
                written = entry["switch_value"]
                assignments[key] = (written != 0.0 if entry["kind"] == "flag" else
                                    [written] * 3 if entry["kind"] == "vector3" else written)
            continue
        if value is None:
            continue
        if (entry["kind"] == "vector3" and isinstance(value, numbers.Real)
                and not isinstance(value, bool)):
            value = (value,) * 3
        assignments[key] = _setting_json(key, value)
    if settings:
        for key, value in dict(settings).items():
            assignments[str(key)] = _setting_json(str(key), value)
    return json.dumps({"set": assignments} if assignments else {})


def _setting_json(key, value):
    """One value of ``settings=`` as the JSON of --set (checked by the C++ table)."""
    if isinstance(value, bool):
        return value
    expected = f"setting {key}: {value!r} is not a number, a bool or (x, y, z)"
    scalar = isinstance(value, numbers.Real)
    if scalar:
        values = [value]
    elif isinstance(value, (str, bytes)):
        raise ValueError(expected)
    else:
        try:
            values = list(value)
        except TypeError:
            raise ValueError(expected) from None
    written = []
    for item in values:
        if not isinstance(item, numbers.Real) or isinstance(item, bool):
            raise ValueError(expected)
        number = float(item)
        if not math.isfinite(number):
            raise ValueError(f"setting {key}: {value!r} is not a finite number")
        written.append(int(number) if isinstance(item, numbers.Integral) else number)
    return written[0] if scalar else written


def _request(scenario=None, reference=None, corridor=None, controller="both", laps=None,
             duration=None, wind=None, hit=None, gust=None, no_disturbance=False, seed=None,
             settings=None, solve_latency=False, injected_latency=0.0, odometry_faults=(),
             montecarlo_run=None, montecarlo_seed=1, montecarlo_runs=0, montecarlo_sweep=None,
             undisturbed=True, **controller_options):
    request = _cmpcc.FlightRequest()
    request.scenario = "" if scenario is None else str(scenario)
    request.reference = "" if reference is None else os.fspath(reference)
    request.corridor = "" if corridor is None else os.fspath(corridor)
    if isinstance(controller, str):
        if controller not in _CONTROLLERS:
            raise ValueError(f"controller {controller!r}: expected 'cmpcc', 'tracking' or 'both'")
        request.controllers = _CONTROLLERS[controller]
    else:
        request.controllers = list(controller)
    request.laps = 0.0 if laps is None else float(laps)
    request.duration = 0.0 if duration is None else float(duration)
    request.no_disturbance = bool(no_disturbance)
    request.seed = seed
    request.wind = None if wind is None else [float(v) for v in wind]
    request.hit = None if hit is None else [float(v) for v in hit]
    request.gust = gust
    request.controller_json = _controller_json(settings=settings, **controller_options)
    request.solve_latency = bool(solve_latency)
    request.injected_latency = float(injected_latency)
    request.odometry_faults = [(str(k), float(s), float(d)) for k, s, d in odometry_faults]
    if montecarlo_run is not None:
        request.montecarlo = (int(montecarlo_seed), int(montecarlo_run), int(montecarlo_runs),
                              montecarlo_sweep or "")
    request.undisturbed_companion = bool(undisturbed)
    return request


def fly(scenario=None, *, out=None, progress=None, **options):
    """Fly a scenario as ``cmpcc fly`` does and return the :class:`Run`.

    ``scenario`` is a built-in name (``cmpcc.builtin_scenarios()``), a scenario file or a
    ``cmpcc.Scenario`` (``load_scenario``, ``plan(...).scenario``: loaded and planned once for
    many flights); or give ``reference=`` and ``corridor=`` files instead. The keyword arguments are the command's
    options with ``-`` as ``_``: ``controller`` ('cmpcc', 'tracking' or 'both'), ``laps``,
    ``duration``, ``wind=(vx, vy, vz)``, ``hit=(t, fx, fy, fz, duration)``, ``gust``,
    ``no_disturbance``, ``seed``, every controller setting's own option (the ``option`` of
    ``cmpcc.settings_description()`` with ``_`` for ``-``: ``rho``, ``horizon``, ``vt_max``,
    ``jerk_limit`` (one number for x, y, z), ``no_tube=True``, ``max_iterations``, ...),
    ``settings={key: value}`` (any controller setting, the command's ``--set KEY=VALUE``: the
    keys and ranges of ``cmpcc.settings_description()``; a number, ``(x, y, z)`` for a vector3,
    a bool for a flag; e.g. ``settings={"solver.max_iterations": 30}``), ``solve_latency``, ``injected_latency``, ``odometry_faults=[(kind, start, duration), ...]``,
    ``montecarlo_run``/``montecarlo_seed``/``montecarlo_runs``/``montecarlo_sweep`` (replay a
    study's run) and ``undisturbed`` (False: no undisturbed CMPCC companion flight, the
    command's ``--no-undisturbed``). An option not given keeps the scenario's value.

    With ``out`` the run's folder is written too (``Run.write``); ``progress(controller,
    time_s, end_s)`` is called about once per simulated second. Raises ValueError naming the
    option or the field, ``cmpcc.LoadError`` naming the file. The GIL is released while flying;
    Ctrl-C raises KeyboardInterrupt within a simulated second.
    """
    if isinstance(scenario, _cmpcc.Scenario):
        flown = _cmpcc.fly(_request(**options), progress, scenario)
    else:
        flown = _cmpcc.fly(_request(scenario, **options), progress)
    run = Run._from_flown(flown)
    if out is not None:
        run.write(out)
    return run


class Run:
    """One flight of a scenario: ``summary``, per-controller ``logs`` and ``timings``.

    * ``summary``: summary.json as a dict, {controller: metrics}.
    * ``logs``: {controller: {column: (n,) array}}, one row per command tick, the columns of
      log_<controller>.csv (docs/run-output.md): ``time``, ``x``, ``y``, ``z``, ``vx``, ...,
      ``reference_t``, ``progress_rate``, ``tracking_error``, ``clearance``, ...
    * ``timings``: {controller: {column: array}} of timing_<controller>.csv (wall clock; CMPCC).
    * ``undisturbed``: the companion flight's ticks as a dict of arrays, or None.
    * ``report_data``: report_data.json as a dict (the report's plots, plan snapshots).
    * ``controller_settings``: the ``ControllerSettings`` CMPCC flew with (a flown run; None
      for a loaded one).

    A flown run keeps the C++ result and writes the same files as ``cmpcc fly`` (``write``); a
    loaded run (``Run.load``) reads them back, bit for bit the same arrays (the files hold the
    shortest decimal text that reads back as the same double).
    """

    def __init__(self):
        self.summary = {}
        self.logs = {}
        self.timings = {}
        self.undisturbed = None
        self.scenario_name = None
        self.directory = None
        self.montecarlo_draw = None
        self.controller_settings = None
        self._flown = None
        self._report_data = None

    @classmethod
    def _from_flown(cls, flown):
        run = cls()
        run._flown = flown
        run.scenario_name = flown.scenario.name
        run.controller_settings = flown.controller_settings
        run.summary = json.loads(flown.summary_json())
        for name in flown.controllers:
            run.logs[name] = flown.log_arrays(name)
            timing = flown.timing_csv(name)
            if timing.count("\n") > 1:
                run.timings[name] = parse_csv(timing)
        run.undisturbed = flown.undisturbed_arrays()
        draw = flown.montecarlo_draw_json()
        run.montecarlo_draw = None if draw is None else json.loads(draw)
        return run

    @classmethod
    def load(cls, directory):
        """A run folder written by ``cmpcc fly`` (or ``Run.write``).

        Raises FileNotFoundError when summary.json is missing, ValueError naming the file when
        a log does not parse.
        """
        directory = os.fspath(directory)
        run = cls()
        run.directory = directory
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
            run.summary = json.load(f)
        for name in run.summary:
            for prefix, target in (("log_", run.logs), ("timing_", run.timings)):
                path = os.path.join(directory, f"{prefix}{name}.csv")
                if not os.path.exists(path):
                    continue
                with open(path, encoding="utf-8") as f:
                    try:
                        target[name] = parse_csv(f.read())
                    except ValueError as error:
                        raise ValueError(f"{path}: {error}") from None
        data = run.report_data
        if data is not None:
            run.scenario_name = data.get("title", "").split(":")[0] or None
        return run

    @property
    def controllers(self):
        """The controllers flown, in order."""
        return list(self.logs)

    @property
    def report_data(self):
        """report_data.json as a dict (None for a loaded folder without it)."""
        if self._report_data is None:
            if self._flown is not None:
                self._report_data = json.loads(self._flown.report_data_json())
            elif self.directory is not None:
                path = os.path.join(self.directory, "report_data.json")
                if os.path.exists(path):
                    with open(path, encoding="utf-8") as f:
                        self._report_data = json.load(f)
        return self._report_data

    def write(self, directory):
        """Write the run's folder (logs, summary.json, report_data.json, report.html) as
        ``cmpcc fly --out`` does; a loaded run copies its folder. Returns the folder."""
        directory = os.fspath(directory)
        if self._flown is not None:
            self._flown.write(directory)
        elif self.directory is not None:
            if os.path.abspath(directory) != os.path.abspath(self.directory):
                shutil.copytree(self.directory, directory, dirs_exist_ok=True)
        else:
            raise ValueError("this Run has neither a flight nor a folder to write")
        return directory

    def report(self, directory=None):
        """The path of the run's report.html: written into ``directory`` with the whole folder
        (a flown run), or re-created in the run's folder (``cmpcc report``)."""
        if directory is not None:
            self.write(directory)
            self.directory = os.fspath(directory)
            return os.path.join(self.directory, "report.html")
        if self.directory is None:
            raise ValueError("Run.report(): give a directory (this run has no folder yet)")
        return _cmpcc.write_report(self.directory)

    def __repr__(self):
        done = ", ".join(
            f"{name}: {'completed' if m.get('completed') else 'not completed'}"
            for name, m in self.summary.items())
        return f"Run({self.scenario_name!r}, {done})"
