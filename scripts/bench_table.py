#!/usr/bin/python3
"""Run `cmpcc bench --json` several times and print the issue-11 table.

Usage: scripts/bench_table.py CMPCC RUNS [cmpcc bench options...]
e.g.   scripts/bench_table.py build/cmpcc 5 --horizons 10 20 40 80 160 400

Each figure is the minimum over the runs (a shared machine only ever slows a run down); the
last column lists every run's median so the spread stays visible.
"""
import json
import subprocess
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    binary, runs, extra = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    results = []
    for _ in range(runs):
        out = subprocess.run([binary, "bench", "--json"] + extra, capture_output=True,
                             text=True, check=True).stdout
        results.append(json.loads(out))
    keys = ["median_us", "p90_us", "p99_us", "max_us",
            "cpu_median_us", "cpu_p90_us", "cpu_p99_us", "cpu_max_us"]
    print("| N | " + " | ".join(k[:-3] for k in keys) +
          " | mean it | fallbacks | the runs' medians |")
    print("|" + "---|" * (len(keys) + 4))
    for i, row in enumerate(results[0]):
        minima = [min(run[i][k] for run in results) for k in keys]
        medians = ", ".join("%.1f" % run[i]["median_us"] for run in results)
        fallbacks = max(run[i]["fallbacks"] for run in results)
        print("| %d | " % row["N"] + " | ".join("%.1f" % v for v in minima) +
              " | %.2f | %d | %s |" % (row["mean_iterations"], fallbacks, medians))


if __name__ == "__main__":
    main()
