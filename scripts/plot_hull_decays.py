#!/usr/bin/python3
"""The figure of docs/validation.md "Hulls: BEM and decay": the free decays of the three hulls with
their WAMIT and Capytaine radiation, from the CSVs that tests/validation/test_hull_bem.cpp writes:

    WAVEBUOY_HULL_DECAY_CSV=DIR build/tests/test_hull_bem --gtest_filter=*ForTheDocs*
    /usr/bin/python3 scripts/plot_hull_decays.py DIR docs/figures/hull_decays.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BODIES = [("wecsim_cylinder", "WEC-Sim cylinder (z0 = 0.1 m)"),
          ("wavebot", "WaveBot (z0 = 0.05 m)"),
          ("rm3_float", "RM3 float, body 1 (z0 = 0.3 m)")]


def main(folder, out):
    fig, axes = plt.subplots(3, 1, figsize=(8, 9))
    for ax, (name, title) in zip(axes, BODIES):
        d = np.genfromtxt(f"{folder}/{name}_decay.csv", delimiter=",", names=True)
        ax.plot(d["t"], d["wamit"], label="WAMIT (.out)")
        ax.plot(d["t"], d["capytaine"], "--", label="Capytaine (.nc)")
        ax.set_title(title)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("z - z_eq [m]")
        ax.grid(True)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
