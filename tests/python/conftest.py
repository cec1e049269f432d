"""Fixtures of the Python package's tests: the repository, the `cmpcc` binary of the same build
(CMPCC_CLI, set by the ctest test python_package) and one small Dask LocalCluster for the
session (2 worker processes, 1 thread each).

Under ctest (CMPCC_PYTEST_STRICT=1, set by the test python_package) nothing may be skipped: a
missing dependency (dask.distributed, the cmpcc binary) fails the test instead, and the session
fails when any test was skipped all the same. Run by hand, such tests skip."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
STRICT = os.environ.get("CMPCC_PYTEST_STRICT") == "1"


def skip_or_fail(reason):
    """Skips, or under ctest (CMPCC_PYTEST_STRICT=1) fails: a skipped test guards nothing."""
    if STRICT:
        pytest.fail(f"{reason} (CMPCC_PYTEST_STRICT=1: under ctest this fails instead of "
                    "skipping)", pytrace=False)
    pytest.skip(reason)


def pytest_sessionfinish(session, exitstatus):
    """Under ctest a skip from anywhere (a marker, an importorskip) fails the session."""
    if not STRICT:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = len(reporter.stats.get("skipped", [])) if reporter else 0
    if skipped and session.exitstatus == 0:
        print(f"\nCMPCC_PYTEST_STRICT=1: {skipped} test(s) skipped; failing the session")
        session.exitstatus = 1

# The entries of summary.json, report_data.json and runs.jsonl/timing.jsonl measured by the wall
# clock: everything else is a function of the inputs, bit for bit.
WALL_CLOCK_KEYS = {"solve_us", "step_us", "step_cpu_us", "wall_time_s", "real_time_factor",
                   "first_minute_solve_us", "last_minute_solve_us"}


def without_wall_clock(value):
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items() if k not in WALL_CLOCK_KEYS}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    return value


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CMPCC_CLI") or shutil.which("cmpcc") or str(ROOT / "build" / "cmpcc")
    if not os.path.exists(path):
        skip_or_fail("no cmpcc binary (set CMPCC_CLI)")

    def run(*args, check=True):
        return subprocess.run([path, *map(str, args)], capture_output=True, text=True,
                              check=check)

    return run


@pytest.fixture(scope="session")
def cluster():
    try:
        import distributed
    except ImportError:
        skip_or_fail("dask.distributed is not installed (Debian: python3-distributed)")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as local:
        yield local


@pytest.fixture
def client(cluster):
    import distributed

    with distributed.Client(cluster) as c:
        c.wait_for_workers(2, timeout=60)
        yield c
