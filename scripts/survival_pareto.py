#!/usr/bin/python3
"""The design-for-survival trade-off at NDBC 41009 (docs/tutorials/survival.md): a small NSGA-II
Pareto front of the annual energy against the 50-year chain tension, drawn with matplotlib (Agg).

    /usr/bin/python3 scripts/survival_pareto.py [--wavebuoy build/apps/wavebuoy/wavebuoy]

runs `wavebuoy pareto` with the cheap settings below (each design: the site's annual energy,
60 s per occupied sea state, and its 50-year contour study, 8 points x 2 seeds x 30 min), writes
the front to survival_pareto_41009.csv / .json in --workdir and the figure to
docs/figures/survival_pareto_41009.png, and prints the wall time.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ARGS = [
    "pareto", "--ndbc", "tests/data/ndbc/41009h2021.txt",
    "--objective", "annual_energy_kwh", "--objective", "tension_50yr_n",
    "--param", "pto.inertia=0.05:0.5", "--param", "pto.gear_ratio=0.5:5",
    "--param", "control.threshold_rpm=0:200",
    "--scheme", "rk4", "--population", "16", "--generations", "8",
    "--aep-duration", "60", "--threads", "2",
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wavebuoy", default=os.path.join(ROOT, "build/apps/wavebuoy/wavebuoy"))
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/figures/survival_pareto_41009.png"))
    ap.add_argument("--from-json", help="redraw a previous run's survival_pareto_41009.json")
    a = ap.parse_args()
    wall = float("nan")
    if a.from_json:
        with open(a.from_json) as f:
            doc = json.load(f)
    else:
        csv = os.path.join(a.workdir, "survival_pareto_41009.csv")
        cmd = [a.wavebuoy] + ARGS + ["--out", os.path.abspath(csv), "--json"]
        t0 = time.monotonic()
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        wall = time.monotonic() - t0
        if p.returncode != 0:
            sys.stderr.write(p.stderr)
            return p.returncode
        doc = json.loads(p.stdout)
        with open(os.path.join(a.workdir, "survival_pareto_41009.json"), "w") as f:
            f.write(p.stdout)
    front = doc["front"]
    aep = [d["annual_energy_kwh"] for d in front]
    ten = [d["tension_50yr_n"] for d in front]
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    ax.plot(ten, aep, "-", lw=1.0, color="0.6", zorder=1)
    sc = ax.scatter(ten, aep, c=[d["design"]["pto.gear_ratio"] for d in front], cmap="viridis",
                    s=40, zorder=2)
    fig.colorbar(sc, ax=ax, label="gear ratio GR")
    ax.set_xlabel("50-year chain tension [N] (8 contour points x 2 seeds x 30 min)")
    ax.set_ylabel("annual energy at 41009 [kWh]")
    ax.grid(True, alpha=0.4)
    ax.set_title("Design for survival at NDBC 41009 (2021 Q1): NSGA-II, population 16,\n"
                 "8 generations, {} designs; wavebuoy pareto, {}".format(
                     doc["evaluations"], datetime.date.today().isoformat()), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("{} designs, {} on the front, {:.0f} s wall".format(doc["evaluations"], len(front), wall))
    for d in front:
        print("I {:.3f} GR {:.3f} L {:.1f}: {:.1f} kWh, {:.0f} N".format(
            d["design"]["pto.inertia"],
            d["design"]["pto.gear_ratio"], d["design"]["control.threshold_rpm"],
            d["annual_energy_kwh"], d["tension_50yr_n"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
