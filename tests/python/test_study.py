"""Studies: cmpcc.montecarlo is `cmpcc montecarlo` run for run, serially and on a Dask
LocalCluster (also when a worker dies mid-study); cmpcc.sweep gives the same rows either way."""

import json
import os
import signal
import threading
import _thread

import pytest

import cmpcc
from conftest import without_wall_clock

# Short flights keep the study cheap: 4 runs of 3 s (both controllers) on the default scenario.
STUDY = dict(scenario="room", runs=4, seed=5, duration=3)


def read(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.fixture(scope="module")
def serial():
    return cmpcc.montecarlo(**STUDY, jobs=2)


def test_montecarlo_is_cmpcc_montecarlo_run_for_run(serial, tmp_path, cli):
    cli("montecarlo", "--scenario", "room", "--runs", 4, "--seed", 5, "--duration", 3, "--out",
        tmp_path / "cli")
    serial.write(tmp_path / "python")
    for name in ("runs.jsonl", "summary.json"):
        assert read(tmp_path / "cli" / name) == read(tmp_path / "python" / name), name
    assert [run["index"] for run in serial.runs] == [0, 1, 2, 3]
    assert serial.complete and serial.summary["runs_done"] == 4
    assert 0.0 <= serial.success_rate("cmpcc") <= 1.0


def test_montecarlo_settings_are_set_in_the_summary_and_every_replay(tmp_path, cli):
    study = cmpcc.montecarlo("room", runs=2, seed=5, duration=1, jobs=2,
                             settings={"solver.max_iterations": 30})
    assert study.summary["study"]["controller"] == {"set": {"solver.max_iterations": 30}}
    # The replay spells the assignment by the setting's own option.
    assert all(run["replay"].endswith(" --max-iterations 30") for run in study.runs)
    cli("montecarlo", "--scenario", "room", "--runs", 2, "--seed", 5, "--duration", 1,
        "--set", "solver.max_iterations=30", "--out", tmp_path / "cli")
    study.write(tmp_path / "python")
    for name in ("runs.jsonl", "summary.json"):
        assert read(tmp_path / "cli" / name) == read(tmp_path / "python" / name), name
    with pytest.raises(ValueError, match="setting solver.max_iterations: 0"):
        cmpcc.montecarlo("room", runs=1, duration=1, settings={"solver.max_iterations": 0})


def test_montecarlo_on_a_local_cluster_gives_the_same_runs(serial, client, tmp_path):
    calls = []
    study = cmpcc.montecarlo(**STUDY, client=client,
                             progress=lambda done, total, elapsed: calls.append((done, total)))
    assert study.runs == serial.runs
    assert study.summary == serial.summary
    assert calls[-1] == (4, 4) and len(calls) == 4
    study.write(tmp_path / "dask")
    serial.write(tmp_path / "serial")
    assert read(tmp_path / "dask" / "runs.jsonl") == read(tmp_path / "serial" / "runs.jsonl")


def test_controller_options_reach_every_run_the_cli_and_the_cluster(serial, client, tmp_path,
                                                                     cli):
    # Without its tube CMPCC flies other flights on the same draws; the baseline is unchanged.
    study = cmpcc.montecarlo(**STUDY, jobs=2, no_tube=True, horizon=16)
    assert study.summary["study"]["controller"] == {
        "set": {"mpc.horizon": 16, "mpc.tube_constraints": False}}
    assert all(run["replay"].endswith(" --horizon 16 --no-tube") for run in study.runs)
    assert [run["tracking"] for run in study.runs] == [run["tracking"] for run in serial.runs]
    assert [run["cmpcc"] for run in study.runs] != [run["cmpcc"] for run in serial.runs]
    cli("montecarlo", "--scenario", "room", "--runs", 4, "--seed", 5, "--duration", 3,
        "--no-tube", "--horizon", 16, "--out", tmp_path / "cli")
    study.write(tmp_path / "python")
    for name in ("runs.jsonl", "summary.json"):
        assert read(tmp_path / "cli" / name) == read(tmp_path / "python" / name), name
    on_cluster = cmpcc.montecarlo(**STUDY, client=client, chunks=2, no_tube=True, horizon=16)
    assert on_cluster.runs == study.runs
    with pytest.raises(ValueError, match="setting mpc.horizon"):
        cmpcc.montecarlo(**STUDY, horizon=2)
    with pytest.raises(TypeError, match=r"montecarlo\(\) got an unexpected keyword argument"):
        cmpcc.montecarlo(**STUDY, bogus=1)


def test_a_worker_killed_mid_study_leaves_every_run_once(client):
    # Longer and more runs than STUDY's, so that runs are still on the workers for several of the
    # progress polls (every 50 ms) after the first result, on a fast machine too.
    study_spec = dict(STUDY, runs=8, duration=12)
    pids = client.run(os.getpid)
    killed = {}

    def kill_a_busy_worker(done, total, elapsed):
        if killed:
            return
        busy = [address for address, tasks in client.processing().items() if tasks]
        if busy and done < total:
            killed.update(done=done, pid=pids[busy[0]])
            os.kill(pids[busy[0]], signal.SIGKILL)

    study = cmpcc.montecarlo(**study_spec, client=client, progress=kill_a_busy_worker)
    assert killed and killed["done"] < 8  # it died running a run, with runs outstanding
    assert [run["index"] for run in study.runs] == list(range(8))
    assert study.runs == cmpcc.montecarlo(**study_spec, jobs=2).runs
    # The nanny restarted the worker: the cluster is whole again for the next test.
    client.wait_for_workers(2, timeout=60)
    assert killed["pid"] not in client.run(os.getpid).values()


def test_a_study_is_assembled_from_every_run_exactly_once(serial):
    scenario = cmpcc.load_scenario("room")
    lines = [json.dumps(run) for run in serial.runs]
    timings = [json.dumps(t) for t in serial.timings]
    arguments = (scenario, "room", 5, 4, "", 0.0, 3.0, "{}")
    from cmpcc import _cmpcc

    whole = _cmpcc.assemble_study(*arguments, lines[::-1], timings, 1.0, 2)
    assert [json.loads(line) for line in whole.runs_jsonl()] == serial.runs
    with pytest.raises(ValueError, match="run 2 is given twice"):
        _cmpcc.assemble_study(*arguments, lines + lines[2:3], timings, 1.0, 2)
    with pytest.raises(ValueError, match="run 1 of 4 is missing"):
        _cmpcc.assemble_study(*arguments, lines[:1] + lines[2:], timings, 1.0, 2)


def test_montecarlo_in_chunks_and_with_a_sweep(client):
    swept = dict(STUDY, runs=2, sweep="hit:0:2:2")
    serial = cmpcc.montecarlo(**swept, jobs=2)
    chunked = cmpcc.montecarlo(**swept, client=client, chunks=3)
    assert chunked.runs == serial.runs
    assert [run["sweep_value"] for run in serial.runs] == [0.0, 0.0, 2.0, 2.0]
    assert serial.summary["sweep"]["quantity"] == "hit"
    with pytest.raises(ValueError, match="sweep"):
        cmpcc.montecarlo(**dict(STUDY, sweep="nope:0:1:2"), client=client)


def test_ctrl_c_interrupts_a_study():
    # 60 runs (a few seconds); as for the flight, a result returned before the interrupt is
    # raised would be collected in `returned` by C code.
    from cmpcc import _cmpcc

    arguments = [cmpcc.load_scenario("room"), "room", 1, 60, "", 0.0, 3.0, "{}", 0, 1, 1, None]
    returned = []
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        returned.extend(map(_cmpcc.run_study, *[[a] for a in arguments]))
    timer.join()
    assert returned == []


GRID = {"rho": [0.002, 0.01], "jerk_limit": [10.0, 30.0]}


def test_sweep_serial_and_on_the_cluster_give_the_same_rows(client):
    serial = cmpcc.sweep("room", GRID, seeds=[1], duration=3)
    threaded = cmpcc.sweep("room", GRID, seeds=[1], duration=3, jobs=2)
    spread = cmpcc.sweep("room", GRID, seeds=[1], client=client, duration=3)
    reproducible = [without_wall_clock(row) for row in serial.rows]
    assert [without_wall_clock(row) for row in threaded.rows] == reproducible
    assert [without_wall_clock(row) for row in spread.rows] == reproducible
    assert [(row["rho"], row["jerk_limit"]) for row in serial.rows] == [
        (0.002, 10.0), (0.002, 30.0), (0.01, 10.0), (0.01, 30.0)]
    # Each row is the flight cmpcc.fly gives for its point.
    alone = cmpcc.fly("room", controller="cmpcc", seed=1, undisturbed=False, duration=3,
                      rho=0.01, jerk_limit=30.0)
    assert without_wall_clock(serial.rows[3]["cmpcc"]) == without_wall_clock(
        alone.summary["cmpcc"])
    points = serial.points()
    assert len(points) == 4 and all(p["runs"] == 1 for p in points)
    assert points[3]["success_rate"] == float(alone.summary["cmpcc"]["completed"])
