#!/usr/bin/python3
"""The paper's spatial- and time-profile figures from a cmpcc.Run: a run folder `cmpcc fly`
wrote, or a flight made here.

    /usr/bin/python3 examples/python/profiles_from_run.py RUN_DIR --out profiles
    /usr/bin/python3 examples/python/profiles_from_run.py --scenario figure-eight --out profiles

spatial_profile.png: top-down x-y view of the reference, CMPCC and the tracking baseline over the
corridor's footprint, the hits marked; time_profile.png: the reference time t (CMPCC's re-timing)
against flight time, with and without the disturbances, and the reference's own clock.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cmpcc  # noqa: E402

COLOURS = {"cmpcc": "tab:blue", "tracking": "tab:orange"}


def convex_hull(points):
    """Counter-clockwise hull of 2-D points (Andrew's monotone chain)."""
    points = sorted(set(map(tuple, np.round(points, 9))))
    if len(points) < 3:
        return np.array(points)

    def half(sequence):
        chain = []
        for p in sequence:
            while len(chain) >= 2 and np.cross(np.subtract(chain[-1], chain[-2]),
                                               np.subtract(p, chain[-2])) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return np.array(half(points) + half(reversed(points)))


def spatial_profile(run, path):
    data = run.report_data
    figure, axes = plt.subplots(figsize=(7, 6))
    for polyhedron in data["corridor"]:
        vertices = np.concatenate([np.reshape(face, (-1, 3)) for face in polyhedron])[:, :2]
        hull = convex_hull(vertices)
        axes.fill(hull[:, 0], hull[:, 1], color="0.85", edgecolor="0.7", linewidth=0.5)
    reference = data["reference"]
    axes.plot(reference["x"], reference["y"], "k--", linewidth=1, label="reference")
    for name, log in run.logs.items():
        axes.plot(log["x"], log["y"], color=COLOURS.get(name), linewidth=1.2, label=name)
        outside = log["clearance"] < 0
        if outside.any():
            axes.plot(log["x"][outside], log["y"][outside], "x", color="tab:red", markersize=3)
    for hit in data["disturbances"].get("impulses", []):
        point, force = np.array(hit["point"]), np.array(hit["force"])
        axes.annotate("", xy=point[:2] + 0.05 * force[:2], xytext=point[:2],
                      arrowprops=dict(arrowstyle="->", color="tab:red"))
        axes.plot(*point[:2], "o", color="tab:red")
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(f"spatial profile: {run.scenario_name} (red x: outside the corridor)")
    axes.legend(loc="best")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def time_profile(run, path):
    """t against flight time (the paper's figure) and, below, t minus the reference's clock:
    the re-timing's lead (> 0) or lag (< 0), too small to see in the upper plot."""
    figure, (axes, lag_axes) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                            gridspec_kw={"height_ratios": [2, 1]})
    any_log = run.logs.get("cmpcc") or next(iter(run.logs.values()))
    start = any_log["reference_t"][0]
    curves = []
    if "cmpcc" in run.logs:
        log = run.logs["cmpcc"]
        curves.append(("CMPCC", log["time"], log["reference_t"], "-"))
    undisturbed = (run.report_data or {}).get("undisturbed")
    if undisturbed:
        curves.append(("CMPCC without disturbance", np.array(undisturbed["time"]),
                       np.array(undisturbed["ref_t"]), ":"))
    for label, time, reference_t, style in curves:
        axes.plot(time, reference_t, color=COLOURS["cmpcc"], linestyle=style, label=label)
        lag_axes.plot(time, reference_t - (start + time), color=COLOURS["cmpcc"],
                      linestyle=style)
    axes.plot(any_log["time"], start + any_log["time"], "k--", linewidth=1,
              label="reference (t = flight time)")
    lag_axes.axhline(0.0, color="k", linestyle="--", linewidth=1)
    for hit in run.report_data["disturbances"].get("impulses", []):
        for a in (axes, lag_axes):
            a.axvline(hit["t"], color="tab:red", linestyle=":", linewidth=1)
    axes.set_ylabel("reference time t (s)")
    axes.set_title(f"time profile: {run.scenario_name} (red: hits)")
    axes.legend(loc="best")
    lag_axes.set_xlabel("flight time (s)")
    lag_axes.set_ylabel("t - clock (s)")
    for a in (axes, lag_axes):
        a.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", nargs="?", help="a run folder (cmpcc fly --out DIR)")
    parser.add_argument("--scenario", default="figure-eight",
                        help="fly this scenario when no run folder is given")
    parser.add_argument("--out", default="profiles", help="folder of the PNGs")
    args = parser.parse_args()
    run = cmpcc.Run.load(args.run_dir) if args.run_dir else cmpcc.fly(args.scenario)
    os.makedirs(args.out, exist_ok=True)
    for name, draw in (("spatial_profile.png", spatial_profile),
                       ("time_profile.png", time_profile)):
        draw(run, os.path.join(args.out, name))
        print("wrote", os.path.join(args.out, name))


if __name__ == "__main__":
    main()
