#!/usr/bin/python3
"""Per-call overhead of cmpcc.Controller.step from Python against the C++ step.

Flies the example lap (examples/lap_reference.yaml in examples/lap_corridor.yaml) with perfect
tracking, the setting of `cmpcc bench`: every step's estimate is the previous plan's sample at
the step's time. For every step it records the wall time of the Python call (time.perf_counter_ns
around controller.step: argument conversion, the C++ step, and the Plan snapshot with its tube
vertex arrays) and the C++ step's own wall time (plan.report["step_time_us"], measured inside
CmpccController::step by std::chrono), then prints both medians and the median difference.

    /usr/bin/python3 bench/python/step_overhead.py [--laps 3] [--horizon 20]
"""

import argparse
import pathlib
import statistics
import time

import cmpcc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--laps", type=float, default=3.0, help="laps flown (default 3)")
    parser.add_argument("--horizon", type=int, default=20, help="MPC stages N (default 20)")
    args = parser.parse_args()

    reference = cmpcc.load_reference(ROOT / "examples" / "lap_reference.yaml")
    corridor = cmpcc.load_corridor(ROOT / "examples" / "lap_corridor.yaml")
    settings = cmpcc.ControllerSettings()
    settings.mpc.horizon = args.horizon
    controller = cmpcc.Controller(reference, corridor, settings)
    dt = settings.mpc.dt
    steps = int(args.laps * reference.duration / dt)
    position = reference.position(reference.start_time)[0]
    velocity = reference.velocity(reference.start_time)[0]

    python_us, cpp_us = [], []
    for k in range(steps):
        t = k * dt
        started = time.perf_counter_ns()
        plan = controller.step(t, position, velocity)
        python_us.append((time.perf_counter_ns() - started) / 1e3)
        cpp_us.append(plan.report["step_time_us"])
        sample = plan.sample([t + dt])
        position, velocity = sample["position"][0], sample["velocity"][0]

    overhead = [p - c for p, c in zip(python_us, cpp_us)]
    print(f"{steps} steps of N = {args.horizon} on the example lap (perfect tracking)")
    print(f"Controller.step from Python: median {statistics.median(python_us):8.1f} us")
    print(f"C++ step (inside the call):  median {statistics.median(cpp_us):8.1f} us")
    print(f"per-call overhead:           median {statistics.median(overhead):8.1f} us "
          f"({100 * statistics.median(overhead) / statistics.median(cpp_us):.0f} % of the step)")
    print(f"fallbacks: {controller.statistics['fallbacks']}")


if __name__ == "__main__":
    main()
