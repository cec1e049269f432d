"""cmpcc.fly, Run and plan: the same flights and files as `cmpcc fly` and `cmpcc plan`."""

import json
import os
import threading
import _thread

import numpy as np
import pytest

import cmpcc
from cmpcc import _cmpcc
from conftest import without_wall_clock

# A short disturbed flight with options of every kind (scenario, controller, disturbance,
# fault, a study's draw): what `cmpcc fly` gets as options, cmpcc.fly as keyword arguments.
CLI_OPTIONS = ["--scenario", "figure-eight", "--duration", "6", "--rho", "0.01", "--horizon",
               "15", "--jerk-limit", "20", "--hit", "2,1,0.5,0,0.1", "--wind", "1,0,0",
               "--gust", "0.5", "--seed", "4", "--odometry-fault", "nan,3,0.2",
               "--montecarlo-run", "3", "--montecarlo-seed", "2"]
PY_OPTIONS = dict(duration=6, rho=0.01, horizon=15, jerk_limit=20, hit=(2, 1, 0.5, 0, 0.1),
                  wind=(1, 0, 0), gust=0.5, seed=4, odometry_faults=[("nan", 3, 0.2)],
                  montecarlo_run=3, montecarlo_seed=2)


def read(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def flown_pair(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("runs")
    cli("fly", *CLI_OPTIONS, "--out", out / "cli")
    run = cmpcc.fly("figure-eight", out=out / "python", **PY_OPTIONS)
    return run, out / "cli", out / "python"


def test_fly_writes_the_files_of_cmpcc_fly(flown_pair):
    run, cli_dir, py_dir = flown_pair
    assert sorted(os.listdir(cli_dir)) == sorted(os.listdir(py_dir))
    for name in ("log_cmpcc.csv", "log_tracking.csv"):
        assert read(cli_dir / name) == read(py_dir / name), name
    for name in ("summary.json", "report_data.json"):
        cli_json = json.loads(read(cli_dir / name))
        py_json = json.loads(read(py_dir / name))
        assert without_wall_clock(cli_json) == without_wall_clock(py_json), name
    assert run.montecarlo_draw["noise_seed"] > 0
    # The options reached the flight (the comparison above cannot see a mapping both share).
    mpc = run.controller_settings.mpc
    assert (mpc.progress_weight, mpc.horizon, list(mpc.jerk_limit)) == (0.01, 15, [20.0] * 3)
    assert run.summary["cmpcc"]["faulted_odometry_steps"] > 0
    hits = run.report_data["disturbances"]["impulses"]
    assert any(h["start"] == 2.0 and h["force"] == [1.0, 0.5, 0.0] for h in hits)
    # --wind 1,0,0 adds 1 m/s to the drawn wind and the gust (same seeds, same gust).
    no_wind = dict(PY_OPTIONS, duration=0.5, controller="tracking")
    no_wind.pop("wind")
    calm = cmpcc.fly("figure-eight", **no_wind).logs["tracking"]["wind_x"]
    windy = run.logs["tracking"]["wind_x"][:len(calm)]
    np.testing.assert_allclose(windy[1:] - calm[1:], 1.0, atol=1e-12)


def test_logs_in_memory_are_the_files_bit_for_bit(flown_pair):
    run, _, py_dir = flown_pair
    loaded = cmpcc.Run.load(py_dir)
    assert loaded.controllers == run.controllers == ["cmpcc", "tracking"]
    assert loaded.summary == run.summary
    for name in run.controllers:
        assert run.logs[name].keys() == loaded.logs[name].keys()
        for column, values in run.logs[name].items():
            assert np.array_equal(values, loaded.logs[name][column]), (name, column)
    log = run.logs["cmpcc"]
    assert len(log["time"]) == 601  # 6 s at 100 Hz and the start
    assert log["x"].dtype == np.float64
    assert run.summary["cmpcc"]["flight_time_s"] == pytest.approx(6.0)
    assert run.undisturbed is not None and len(run.undisturbed["time"]) > 0
    assert "cmpcc" in run.timings and len(run.timings["cmpcc"]["solve_us"]) > 0
    assert loaded.report_data["controllers"].keys() == run.report_data["controllers"].keys()


def test_run_report_and_write(flown_pair, tmp_path):
    run, _, py_dir = flown_pair
    loaded = cmpcc.Run.load(py_dir)
    os.remove(py_dir / "report.html")
    assert loaded.report() == str(py_dir / "report.html")
    assert os.path.getsize(py_dir / "report.html") > 10000
    copy = loaded.write(tmp_path / "copy")
    assert read(os.path.join(copy, "log_cmpcc.csv")) == read(py_dir / "log_cmpcc.csv")
    assert run.report(tmp_path / "again").endswith("report.html")


def test_fly_rejects_bad_options_with_the_clis_messages(tmp_path, cli):
    with pytest.raises(ValueError, match="neither a built-in scenario .*room"):
        cmpcc.fly("no-such-scenario")
    with pytest.raises(ValueError, match="progress_weight"):
        cmpcc.fly("room", rho=-1.0)
    with pytest.raises(ValueError, match="controller 'fast'"):
        cmpcc.fly("room", controller="fast")
    with pytest.raises(TypeError):
        cmpcc.fly("room", no_such_option=1)
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: cmpcc-trajectory\nversion: 7\n")
    with pytest.raises(cmpcc.LoadError) as error:
        cmpcc.fly(reference=bad, corridor=bad)
    result = cli("fly", "--reference", bad, "--corridor", bad, "--out", tmp_path / "x",
                 check=False)
    assert result.returncode == 2 and str(error.value) in result.stderr
    assert not (tmp_path / "x").exists()


def test_ctrl_c_interrupts_a_long_flight():
    # An hour of flight (about 15 s of wall time). The call's result, if any, is collected by C
    # code (list.extend over map) before any Python bytecode runs: a KeyboardInterrupt raised by
    # the interpreter after the call returned would leave it in `returned`; the binding's own
    # signal check raises inside the flight, so nothing returns.
    request = cmpcc._run._request("room", controller="cmpcc", duration=3600, undisturbed=False)
    returned = []
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        returned.extend(map(_cmpcc.fly, [request]))
    timer.join()
    assert returned == []


def test_fly_reports_its_progress():
    seen = []
    cmpcc.fly("room", controller="cmpcc", duration=4, undisturbed=False,
              progress=lambda controller, time, end: seen.append((controller, time, end)))
    assert [c for c, _, _ in seen] == ["cmpcc"] * len(seen) and len(seen) >= 3
    times = [t for _, t, _ in seen]
    assert times == sorted(times) and times[-1] <= 4.0 and seen[0][2] == 4.0


def test_plan_gives_the_files_of_cmpcc_plan(tmp_path, root, cli):
    scenario = root / "examples" / "hall_scenario.yaml"
    cli("plan", "--scenario", scenario, "--out", tmp_path / "cli")
    planned = cmpcc.plan(scenario, out=tmp_path / "python")
    assert planned.scenario.planned
    for name in ("corridor.yaml", "reference.yaml"):
        assert read(tmp_path / "cli" / name) == read(tmp_path / "python" / name), name
    cli_plan = json.loads(read(tmp_path / "cli" / "plan.json"))
    cli_plan.pop("planning_time_s")
    summary = dict(planned.summary)
    summary.pop("planning_time_s")
    assert summary == cli_plan
    assert len(planned.corridor) == cli_plan["polyhedra"]
    times = np.linspace(planned.reference.start_time, planned.reference.end_time, 50)
    assert planned.corridor.contains(planned.reference.position(times), 1e-6).all()


def test_settings_reach_the_flight_as_set_does(tmp_path, cli):
    # The solver's iteration cap, which no named option sets: settings= is --set, flight for flight.
    options = dict(controller="cmpcc", duration=1, undisturbed=False)
    capped = cmpcc.fly("figure-eight-calm", out=tmp_path / "python",
                       settings={"solver.max_iterations": 1}, **options)
    cli("fly", "--scenario", "figure-eight-calm", "--controller", "cmpcc", "--duration", 1,
        "--no-undisturbed", "--set", "solver.max_iterations=1", "--out", tmp_path / "cli")
    assert read(tmp_path / "cli" / "log_cmpcc.csv") == read(tmp_path / "python" / "log_cmpcc.csv")
    assert capped.controller_settings.solver.max_iterations == 1
    # A warm solve and its cold retry: at most 2 iterations a step; more without the cap.
    assert max(capped.timings["cmpcc"]["iterations"]) <= 2
    free = cmpcc.fly("figure-eight-calm", **options)
    assert max(free.timings["cmpcc"]["iterations"]) > 2
    # A vector and a flag.
    run = cmpcc.fly("figure-eight-calm", controller="cmpcc", duration=0.2, undisturbed=False,
                    settings={"mpc.jerk_limit": (20, 20, 10), "mpc.soft_tube": False})
    assert list(run.controller_settings.mpc.jerk_limit) == [20.0, 20.0, 10.0]
    assert not run.controller_settings.mpc.soft_tube
    # Bad values: the messages of --set.
    for settings, message in (({"solver.max_iterations": 0},
                               r"setting solver.max_iterations: 0 is not in \[1, 1000\]"),
                              ({"solver.max_iterations": 2.5}, "is not an integer"),
                              ({"mpc.bogus": 1}, "setting mpc.bogus: unknown setting"),
                              ({"mpc.dt": float("nan")}, "setting mpc.dt: nan is not a finite"),
                              ({"mpc.jerk_limit": (1, 2)}, "setting mpc.jerk_limit: 1,2 is 2"),
                              ({"mpc.soft_tube": "yes"}, "setting mpc.soft_tube")):
        with pytest.raises(ValueError, match=message):
            cmpcc.fly("figure-eight-calm", duration=0.1, settings=settings)


def test_settings_description_is_the_table_of_docs_settings_md(root):
    table = cmpcc.settings_description()
    with open(root / "docs" / "settings.md", encoding="utf-8") as f:
        # The controller's table: the first section (the planner's and the flight's follow).
        controller_section = f.read().split("\n# Planner settings")[0].splitlines()
        documented = [line.split("`")[1] for line in controller_section if line.startswith("| `")]
    assert [entry["key"] for entry in table] == documented
    by_key = {entry["key"]: entry for entry in table}
    cap = by_key["solver.max_iterations"]
    assert (cap["kind"], cap["default"], cap["rule"]) == ("integer", 25, "[1, 1000]")
    assert (cap["lower"], cap["upper"], cap["lower_open"], cap["upper_open"]) == (1, 1000, False,
                                                                                  False)
    assert by_key["mpc.jerk_limit"]["default"] == (8.0, 8.0, 8.0)
    assert by_key["mpc.soft_tube"]["default"] is True
    assert by_key["mpc.horizon"]["default"] == cmpcc.ControllerSettings().mpc.horizon
    assert all(entry["help"] for entry in table)


def test_ipm_settings_document_their_defaults_and_the_controllers():
    # IpmSettings() is the robust preset; a controller's solver is controllerSolverSettings().
    plain = cmpcc.IpmSettings()
    assert (plain.tol_stationarity, plain.max_iterations, plain.warm_start) == (1e-8, 50, False)
    assert "default 1e-08, a controller's: 1e-06." in cmpcc.IpmSettings.tol_stationarity.__doc__
    assert "default 50, a controller's: 25." in cmpcc.IpmSettings.max_iterations.__doc__
    assert "default False, a controller's: True." in cmpcc.IpmSettings.warm_start.__doc__
    controller = cmpcc.ControllerSettings().solver
    assert (controller.max_iterations, controller.warm_start) == (25, True)
    assert "max_iterations=50" in repr(plain)
    # Every part of ControllerSettings is bound from its table: every key of the description is an
    # attribute path, with the table's help in its docstring.
    settings = cmpcc.ControllerSettings()
    for entry in cmpcc.settings_description():
        *parts, name = entry["key"].split(".")
        owner = settings
        for part in parts:
            owner = getattr(owner, part)
        value = getattr(owner, name)
        value = tuple(value) if entry["kind"] == "vector3" else value
        assert value == entry["default"], entry["key"]
        if parts:
            assert entry["help"] in getattr(type(owner), name).__doc__, entry["key"]
    assert "Range [5, 400]; default 20." in cmpcc.MpcSettings.horizon.__doc__


def test_every_option_of_the_settings_description_is_a_keyword_of_fly():
    # The keywords come from the description: each setting's own option with '_' for '-'.
    from cmpcc import _run
    named = [entry for entry in cmpcc.settings_description() if entry["option"]]
    assert {"rho", "horizon", "vt_max", "jerk_limit", "no_tube", "no_lag_compensation",
            "max_iterations"} <= {entry["option"].replace("-", "_") for entry in named}
    for entry in named:
        keyword = entry["option"].replace("-", "_")
        if entry["option_is_switch"]:
            value = True
        elif entry["kind"] == "vector3":
            value = entry["default"][0]  # one number for x, y, z
        else:
            value = entry["default"]
        written = json.loads(_run._controller_json(**{keyword: value}))["set"]
        assert list(written) == [entry["key"]], keyword
        assert json.loads(_run._controller_json(**{keyword: None if not entry["option_is_switch"]
                                                   else False})) == {}, keyword
    run = cmpcc.fly("figure-eight-calm", controller="cmpcc", duration=0.2, undisturbed=False,
                    no_tube=True, no_lag_compensation=True, vt_max=1.05, jerk_limit=12,
                    no_observer=True, settings={"mpc.progress_rate_max": 1.07})
    flown = run.controller_settings
    assert not flown.mpc.tube_constraints and not flown.disturbance_observer.enabled
    assert list(flown.acceleration_lag) == [0.0] * 3 and list(flown.mpc.jerk_limit) == [12.0] * 3
    # settings= wins over the option of the same setting, as --set does.
    assert flown.mpc.progress_rate_max == 1.07
