#!/usr/bin/python3
"""A rho x jerk-bound sweep of CMPCC on the default scenario (room, with a 1 m/s gust so that
the seeds differ), serially or on a Dask cluster; plots the success rate and the lap time.

    /usr/bin/python3 examples/python/sweep_rho_jerk.py --out sweep-plots            # serial
    /usr/bin/python3 examples/python/sweep_rho_jerk.py --local-cluster 2 --out ...  # LocalCluster
    /usr/bin/python3 examples/python/sweep_rho_jerk.py --scheduler tcp://host:8786  # a cluster
    /usr/bin/python3 examples/python/sweep_rho_jerk.py --compare                    # both, timed

Writes success_rate.png and lap_time.png into --out and prints the table and the wall time.
"""

import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cmpcc  # noqa: E402

GRID = {"rho": [0.002, 0.01, 0.05, 0.3], "jerk_limit": [10.0, 20.0, 30.0]}


def run(client, seeds):
    started = time.perf_counter()
    result = cmpcc.sweep("room", GRID, seeds=seeds, client=client, gust=1.0, progress=True)
    return result, time.perf_counter() - started


def local_cluster(workers):
    import distributed

    cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                       dashboard_address=None, silence_logs=40)
    return cluster, distributed.Client(cluster)


def print_table(result):
    print(f"{'rho':>7} {'jerk':>6} {'runs':>5} {'success':>8} {'lap time (s)':>13} "
          f"{'max err (m)':>12}")
    for p in result.points():
        lap = "-" if p["mean_flight_time_s"] is None else f"{p['mean_flight_time_s']:.2f}"
        print(f"{p['rho']:>7g} {p['jerk_limit']:>6g} {p['runs']:>5} "
              f"{100 * p['success_rate']:>7.0f}% {lap:>13} {p['max_tracking_error_m']:>12.3f}")


def plot(result, out):
    os.makedirs(out, exist_ok=True)
    points = result.points()
    for key, label, name in (("success_rate", "success rate", "success_rate.png"),
                             ("mean_flight_time_s", "lap time (s, completed runs)",
                              "lap_time.png")):
        figure, axes = plt.subplots(figsize=(6, 4))
        for jerk in GRID["jerk_limit"]:
            rows = [p for p in points if p["jerk_limit"] == jerk and p[key] is not None]
            axes.plot([p["rho"] for p in rows], [p[key] for p in rows], "o-",
                      label=f"jerk bound {jerk:g} m/s³")
        axes.set_xscale("log")
        axes.set_xlabel("rho (progress weight)")
        axes.set_ylabel(label)
        axes.set_title(f"CMPCC on room (1 m/s gust), {points[0]['runs']} seeds per point")
        axes.grid(True, alpha=0.3)
        axes.legend()
        figure.tight_layout()
        figure.savefig(os.path.join(out, name), dpi=120)
        plt.close(figure)
        print("wrote", os.path.join(out, name))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=4, help="seeds per grid point (default 4)")
    parser.add_argument("--local-cluster", type=int, metavar="WORKERS",
                        help="run on a LocalCluster of this many worker processes")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--compare", action="store_true",
                        help="run serially and on a 2-worker LocalCluster, print both times")
    parser.add_argument("--out", default="sweep-plots", help="folder of the PNGs")
    args = parser.parse_args()

    if args.compare:
        serial, serial_s = run(None, args.seeds)
        cluster, client = local_cluster(2)
        with cluster, client:
            spread, spread_s = run(client, args.seeds)
        same = [p for p in serial.points()] == [p for p in spread.points()]
        print_table(serial)
        print(f"serial: {serial_s:.1f} s; LocalCluster (2 workers): {spread_s:.1f} s; "
              f"same table: {same}")
        plot(serial, args.out)
        return
    client = None
    cluster = None
    if args.local_cluster:
        cluster, client = local_cluster(args.local_cluster)
    elif args.scheduler:
        import distributed

        client = distributed.Client(args.scheduler)
    try:
        result, seconds = run(client, args.seeds)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    print_table(result)
    print(f"{len(result.rows)} flights in {seconds:.1f} s")
    plot(result, args.out)


if __name__ == "__main__":
    main()
