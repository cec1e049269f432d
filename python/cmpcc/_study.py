"""Studies: ``montecarlo`` (``cmpcc montecarlo``, run for run) and ``sweep`` (a grid of flight
options x seeds), on local threads or on a Dask cluster (one task per run or chunk)."""

import concurrent.futures
import functools
import itertools
import json
import os
import sys
import time

from . import _cmpcc
from ._run import _controller_json, fly


@functools.lru_cache(maxsize=8)
def _scenario(name_or_file):
    # Per process (a Dask worker loads and plans each scenario once, not once per task).
    return _cmpcc.load_scenario(name_or_file)


class _ProgressBar:
    """A text bar on stderr: runs done, rate and ETA (as ``cmpcc montecarlo`` prints it)."""

    def __init__(self, label):
        self.label = label
        self.terminal = sys.stderr.isatty()
        self.decile = 0

    def __call__(self, done, total, elapsed):
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else 0.0
        if self.terminal:
            filled = int(30 * done / max(1, total))
            sys.stderr.write(f"\r{self.label} [{'#' * filled}{'.' * (30 - filled)}] "
                             f"{done}/{total}  {rate:.2f}/s  ETA {eta:.0f} s ")
            if done == total:
                sys.stderr.write("\n")
        elif 10 * done // max(1, total) > self.decile:
            self.decile = 10 * done // max(1, total)
            sys.stderr.write(f"{self.label}: {done}/{total} ({10 * self.decile} %), "
                             f"{rate:.2f}/s, ETA {eta:.0f} s\n")
        sys.stderr.flush()


def _progress_function(progress, label):
    if progress is True:
        return _ProgressBar(label)
    if progress in (None, False):
        return None
    return progress


def _results_in_order(futures, wait_as_completed, progress, cancel):
    """The futures' results in the order of `futures`, taken as they finish (with the progress
    display); on Ctrl-C the futures are cancelled (`cancel`) and KeyboardInterrupt re-raised."""
    def identity(future):  # a Dask future by its task's key, a thread's by the object
        return getattr(future, "key", None) or id(future)

    position = {identity(future): k for k, future in enumerate(futures)}
    results = [None] * len(futures)
    started = time.perf_counter()
    try:
        for done, future in enumerate(wait_as_completed(futures), start=1):
            results[position[identity(future)]] = future.result()
            if progress:
                progress(done, len(futures), time.perf_counter() - started)
    except KeyboardInterrupt:
        cancel(futures)
        raise
    return results


def _on_dask(client, function, argument_lists, progress):
    """One Dask task per argument list, gathered as they finish; results in submission order."""
    from distributed import as_completed

    futures = [client.submit(function, *arguments, pure=False) for arguments in argument_lists]
    return _results_in_order(futures, as_completed, progress, client.cancel)


def _on_threads(jobs, function, argument_lists, progress):
    """As _on_dask on a pool of `jobs` threads here (the flights release the GIL)."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
        futures = [pool.submit(function, *arguments) for arguments in argument_lists]
        return _results_in_order(futures, concurrent.futures.as_completed, progress,
                                 lambda pending: [f.cancel() for f in pending])


class Study:
    """A Monte Carlo study's result, the same as ``cmpcc montecarlo`` writes:

    * ``runs``: runs.jsonl as a list of dicts (index, draw, per controller the reproducible
      metrics, the replay command), by increasing index;
    * ``timings``: timing.jsonl (wall clock) in the same order;
    * ``summary``: summary.json (success rates with Wilson intervals, distributions, sweep);
    * ``timing``: timing.json; ``wall_time_s``; ``complete``.
    """

    def __init__(self, study):
        self._study = study
        self.runs = [json.loads(line) for line in study.runs_jsonl()]
        self.timings = [json.loads(line) for line in study.timings_jsonl()]
        self.summary = json.loads(study.summary_json())
        self.timing = json.loads(study.timing_json())
        self.complete = study.complete
        self.wall_time_s = study.wall_time_s

    def success_rate(self, controller="cmpcc"):
        """The share of completed runs of ``controller`` (None for no runs)."""
        return self.summary["controllers"][controller]["success_rate"]

    def write(self, directory):
        """runs.jsonl, timing.jsonl, summary.json, timing.json and report.html, as
        ``cmpcc montecarlo --out``. Returns the report's path."""
        return self._study.write(os.fspath(directory))

    def __repr__(self):
        c = self.summary["controllers"]
        return (f"Study({self.summary['study']['scenario']!r}, {len(self.runs)} runs, "
                f"cmpcc {c['cmpcc']['successes']}/{c['cmpcc']['runs']}, "
                f"tracking {c['tracking']['successes']}/{c['tracking']['runs']})")


def _study_shard(scenario, seed, runs, sweep, laps, duration, controller, index, count):
    """One Dask task: the runs i % count == index of the study, as JSON lines."""
    shard = _cmpcc.run_study(_scenario(scenario), scenario, seed, runs, sweep, laps, duration,
                             controller, index, count, 1, None)
    return shard.runs_jsonl(), shard.timings_jsonl()


def montecarlo(scenario="room", runs=100, seed=1, *, sweep=None, laps=None, duration=None,
               client=None, chunks=None, jobs=None, progress=False, out=None, **controller):
    """A Monte Carlo study: ``runs`` flights of CMPCC and of the tracking baseline on the same
    random draws of the scenario's ``montecarlo:`` ranges, as ``cmpcc montecarlo --scenario
    SCENARIO --runs RUNS --seed SEED [--sweep SWEEP] [--laps L] [--duration S]`` (its runs,
    summary and files are the same, run for run).

    ``controller``: the controller options of :func:`fly` (each setting's own option by its
    keyword, ``rho``, ``horizon``, ``no_tube=True``, ...: ``cmpcc.settings_description()``; and
    ``settings={key: value}`` for ``--set KEY=VALUE``), the command's options of those names: CMPCC flies every run with them, and every run's replay
    command repeats them.

    Without ``client`` the study runs on ``jobs`` threads (default: the cores; the GIL is
    released) in this process. With a ``dask.distributed.Client`` it is split into ``chunks``
    tasks (default: one per run; each task flies the runs i % chunks == k), gathered as they
    finish; a task lost with its worker is run again by Dask, so every run is in the result once.

    ``progress``: True prints a bar on stderr, or a callable(done, total, elapsed_s).
    With ``out`` the study's folder is written too. Returns a :class:`Study`. Ctrl-C raises
    KeyboardInterrupt (without a client: after the runs in flight).
    """
    scenario = str(scenario)
    try:
        controller = _controller_json(**controller)
    except TypeError as error:
        raise TypeError(str(error).replace("_controller_json()", "montecarlo()")) from None
    sweep = sweep or ""
    laps = 0.0 if laps is None else float(laps)
    duration = 0.0 if duration is None else float(duration)
    loaded = _scenario(scenario)
    report = _progress_function(progress, "montecarlo")
    started = time.perf_counter()
    if client is None:
        study = _cmpcc.run_study(loaded, scenario, int(seed), int(runs), sweep, laps, duration,
                                 controller, 0, 1, int(jobs or 0), report)
    else:
        # Validates the study here, before anything is submitted.
        total = _cmpcc.study_total_runs(loaded, scenario, int(seed), int(runs), sweep, laps,
                                        duration, controller)
        count = int(chunks or total)
        if count < 1:
            raise ValueError(f"chunks = {count}: must be >= 1")
        shards = _on_dask(client, _study_shard,
                          [(scenario, int(seed), int(runs), sweep, laps, duration, controller, k,
                            count)
                           for k in range(min(count, total))], report)
        run_lines = [line for runs_of_shard, _ in shards for line in runs_of_shard]
        timing_lines = [line for _, timings_of_shard in shards for line in timings_of_shard]
        workers = len(client.scheduler_info().get("workers", {}))
        study = _cmpcc.assemble_study(loaded, scenario, int(seed), int(runs), sweep, laps,
                                      duration, controller, run_lines, timing_lines,
                                      time.perf_counter() - started, workers)
    result = Study(study)
    if out is not None:
        result.write(out)
    return result


def _fly_point(scenario, point, seed, controller, options):
    """One sweep task: fly the grid point with the seed; the metrics of each controller."""
    run = fly(_scenario(scenario), controller=controller, seed=seed, undisturbed=False,
              **dict(options, **point))
    return run.summary


class SweepResult:
    """A sweep's flights: ``rows`` (one per grid point and seed, in grid order: the point's
    options, ``seed`` and per controller the metrics of summary.json) and ``points()``."""

    def __init__(self, names, rows, wall_time_s):
        self.names = names
        self.rows = rows
        self.wall_time_s = wall_time_s

    def points(self, controller="cmpcc"):
        """Per grid point: its options, ``runs``, ``success_rate`` (completed runs),
        ``mean_flight_time_s`` over the completed runs (None when none completed) and
        ``max_tracking_error_m`` (the largest over the runs)."""
        out = []
        for key, group in itertools.groupby(self.rows,
                                            key=lambda r: tuple(r[n] for n in self.names)):
            metrics = [row[controller] for row in group]
            completed = [m for m in metrics if m["completed"]]
            out.append(dict(zip(self.names, key),
                            runs=len(metrics),
                            success_rate=len(completed) / len(metrics),
                            mean_flight_time_s=(sum(m["flight_time_s"] for m in completed) /
                                                len(completed) if completed else None),
                            max_tracking_error_m=max(m["max_tracking_error_m"]
                                                     for m in metrics)))
        return out

    def __repr__(self):
        return f"SweepResult({len(self.rows)} flights over {', '.join(self.names)})"


def sweep(scenario, grid, seeds, client=None, *, controller="cmpcc", jobs=1, progress=False,
          **options):
    """Fly ``scenario`` at every point of ``grid`` with every seed.

    ``grid``: {option: [values]} of ``cmpcc.fly`` options (e.g. ``{"rho": [0.002, 0.005],
    "jerk_limit": [10, 30]}``), crossed in the order given; ``seeds``: the disturbance seeds
    (an int n means range(n)); ``options``: more fly options, the same for every flight.
    Each flight is ``cmpcc.fly(scenario, controller=controller, seed=s, undisturbed=False,
    **options, **point)``.

    Without ``client`` the flights run on ``jobs`` threads here (1: one after the other); with a
    ``dask.distributed.Client`` one task per flight, gathered as they finish. The rows are the
    same either way. ``progress`` as for ``montecarlo``. Returns a :class:`SweepResult`.
    """
    names = list(grid)
    seeds = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    points = [dict(zip(names, values)) for values in itertools.product(*grid.values())]
    tasks = [(point, seed) for point in points for seed in seeds]
    report = _progress_function(progress, "sweep")
    scenario = str(scenario)
    started = time.perf_counter()
    argument_lists = [(scenario, point, seed, controller, options) for point, seed in tasks]
    if client is None:
        summaries = _on_threads(jobs, _fly_point, argument_lists, report)
    else:
        summaries = _on_dask(client, _fly_point, argument_lists, report)
    rows = [dict(point, seed=seed, **summary)
            for (point, seed), summary in zip(tasks, summaries)]
    return SweepResult(names, rows, time.perf_counter() - started)
