"""Loaders, trajectories, corridors, settings and the controller from Python."""

import numpy as np
import pytest

import cmpcc


@pytest.fixture(scope="module")
def lap(root):
    reference = cmpcc.load_reference(root / "examples" / "lap_reference.yaml")
    corridor = cmpcc.load_corridor(root / "examples" / "lap_corridor.yaml")
    return reference, corridor


def test_every_reference_format_gives_the_same_track(root, lap):
    reference, _ = lap
    from_csv = cmpcc.load_reference(str(root / "examples" / "lap_reference.csv"))
    times = np.linspace(reference.start_time, reference.end_time, 57)
    # Both files hold the same polynomials; the CSV's decimal text is within 1e-9 of the YAML.
    np.testing.assert_allclose(from_csv.position(times), reference.position(times), atol=1e-9)
    authors = cmpcc.load_corridor(str(root / "examples" / "lap_corridor_authors.yaml"))
    assert len(authors) > 0


def test_trajectory_arrays_are_the_scalar_evaluations(lap):
    reference, _ = lap
    times = np.linspace(reference.start_time - 1.0, reference.end_time + 1.0, 101)
    for name in ("position", "velocity", "acceleration", "jerk"):
        values = getattr(reference, name)(times)
        assert values.shape == (101, 3)
        for k in (0, 37, 100):
            assert np.array_equal(getattr(reference, name)(times[k])[0], values[k])
    assert reference.closed
    # A closed lap wraps: one lap later is the same point.
    np.testing.assert_allclose(reference.position(times[10] + reference.duration),
                               reference.position(times[10]), atol=1e-9)


def test_corridor_containment_agrees_with_clearance(lap):
    reference, corridor = lap
    on_track = reference.position(np.linspace(reference.start_time, reference.end_time, 40))
    assert corridor.contains(on_track).all()
    assert (corridor.clearance(on_track) > 0).all()
    rng = np.random.default_rng(3)
    points = on_track[rng.integers(0, 40, 300)] + rng.normal(0.0, 1.5, (300, 3))
    inside = corridor.contains(points)
    clearance = corridor.clearance(points)
    assert inside.any() and (~inside).any()
    # Clearance is the signed distance to the boundary of the union: > 0 exactly inside (the
    # 1e-9 m band either side is where the two tests may round differently).
    decided = np.abs(clearance) > 1e-9
    assert np.array_equal(inside[decided], clearance[decided] > 0)
    far = corridor.clearance([100.0, 100.0, 100.0])
    assert far.shape == (1,) and far[0] < -50


def test_a_bad_file_raises_the_loaders_message(tmp_path, root, cli):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z\n0,1,2,abc\n")
    with pytest.raises(cmpcc.LoadError) as error:
        cmpcc.load_reference(bad)
    assert str(bad) in str(error.value) and "abc" in str(error.value)
    assert isinstance(error.value, ValueError)
    # The CLI prints the same message.
    result = cli("check", "--reference", bad, "--corridor",
                 root / "examples" / "lap_corridor.yaml", check=False)
    assert result.returncode == 2
    assert str(error.value) in result.stderr
    with pytest.raises(cmpcc.LoadError, match="missing.yaml"):
        cmpcc.load_corridor(tmp_path / "missing.yaml")


def test_settings_have_the_documented_defaults_and_validate():
    settings = cmpcc.ControllerSettings()
    assert settings.mpc.horizon == 20
    assert settings.mpc.progress_weight == 0.005
    assert settings.mpc.dt == 0.05
    assert list(settings.mpc.jerk_limit) == [8.0, 8.0, 8.0]
    assert settings.disturbance_observer.gain == 0.5
    assert "horizon=20" in repr(settings.mpc) and "mpc=MpcSettings(" in str(settings)
    settings.mpc.horizon = 30  # nested settings change in place
    assert settings.mpc.horizon == 30
    settings.mpc.horizon = 2
    with pytest.raises(ValueError, match="horizon"):
        settings.validate()
    assert "documented defaults" in cmpcc.ControllerSettings.__doc__


def test_controller_step_returns_the_plan_in_its_tubes(lap):
    reference, corridor = lap
    controller = cmpcc.Controller(reference, corridor)
    t0 = reference.start_time
    position = reference.position(t0)[0]
    velocity = reference.velocity(t0)[0]
    plan = controller.step(0.0, position, velocity)
    n = cmpcc.MpcSettings().horizon
    assert plan.report["source"] == "solved" and plan.solve["status"] == "solved"
    assert plan.initialized
    assert plan.states.shape == (n + 1, 12) and plan.inputs.shape == (n, 4)
    np.testing.assert_allclose(plan.positions[0], position, atol=1e-12)
    assert plan.reference_times.shape == (n + 1,)
    assert np.all(np.diff(plan.reference_times) > 0)  # the re-timing moves forward
    assert len(plan.tubes) == n
    tolerance = 1e-6
    for stage, vertices in enumerate(plan.tubes, start=1):
        assert vertices.ndim == 2 and vertices.shape[1] == 3 and len(vertices) >= 3
        # Tube slices are cut from the corridor: their vertices lie in it.
        assert corridor.contains(vertices, tolerance).all(), stage
    # The plan's samples at its stage times are its states (exact cubics between stages).
    sampled = plan.sample(plan.times)
    np.testing.assert_allclose(sampled["position"], plan.positions, atol=1e-9)
    np.testing.assert_allclose(sampled["reference_time"], plan.reference_times, atol=1e-9)
    # The controller samples its current plan the same way.
    np.testing.assert_array_equal(controller.sample(plan.times)["position"],
                                  sampled["position"])
    # A non-finite estimate is rejected, not solved: the step keeps the previous plan.
    fallback = controller.step(0.05, [np.nan, 0.0, 0.0], velocity)
    assert fallback.report["failure"] == "invalid_estimate"
    assert controller.statistics["rejected_estimates"] == 1
    with pytest.raises(ValueError, match="position"):
        controller.step(0.1, [1.0, 2.0], velocity)


def test_the_observer_at_odometry_rate_takes_samples_between_steps(lap):
    reference, corridor = lap
    settings = cmpcc.ControllerSettings()
    settings.disturbance_observer.odometry_rate = True
    controller = cmpcc.Controller(reference, corridor, settings)
    t0 = reference.start_time
    position = reference.position(t0)[0]
    velocity = reference.velocity(t0)[0]
    assert not controller.observe(0.0, position, velocity, 0.0)  # no plan yet
    controller.step(0.0, position, velocity, 0.0)
    planned = controller.sample([0.01])
    before = planned["feedforward_acceleration"][0].copy()
    # 0.1 m/s faster along x than the plan: the estimate rises along x, the command drops.
    assert controller.observe(0.01, planned["position"][0],
                              planned["velocity"][0] + [0.1, 0.0, 0.0], 0.01)
    after = controller.sample([0.01])["feedforward_acceleration"][0]
    assert after[0] < before[0]
    assert not controller.observe(0.02, [np.nan, 0.0, 0.0], velocity, 0.02)
    assert not controller.observe(0.01, planned["position"][0], velocity, 0.01)  # not newer
    with pytest.raises(ValueError, match="velocity"):
        controller.observe(0.03, position, [1.0], 0.03)


def test_public_api_is_documented():
    for name in cmpcc.__all__:
        assert getattr(cmpcc, name).__doc__, name
    assert "step(" in cmpcc.Controller.step.__doc__
