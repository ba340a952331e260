"""The paper's sphere, a cylinder and a cone-bottomed float of the same mass (docs/tutorials/hulls.md).

Mean electrical power against the wave frequency at Table 1's amplitude (1 m), Table 1's
drivetrain, the paper's RK4 (dt 0.02 s, 60 s), for examples/table1.toml, examples/cylinder.toml
and examples/cone_float.toml, each with the axis and the ring-averaged Froude-Krylov pressure.
Writes docs/figures/hulls_power.png and prints the table.

    /usr/bin/python3 examples/hull_comparison.py [path/to/wavebuoy]
"""
import json
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
WAVEBUOY = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build/apps/wavebuoy/wavebuoy")
SHAPES = [("sphere R 0.5 m (Table 1)", "table1.toml"), ("cylinder R 0.5 m, H 1 m", "cylinder.toml"),
          ("cone-bottomed float", "cone_float.toml")]
FREQS = [0.10 + 0.02 * i for i in range(16)]


def power(config: str, freq: float, pressure: str) -> float:
    out = subprocess.run([WAVEBUOY, "simulate", "--config", str(ROOT / "examples" / config),
                          "--set", f"wave.frequency={freq:.4f}", "--set", "sim.scheme=rk4",
                          "--set", f"hydro.fk_pressure={pressure}", "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["mean_electrical_power_w"]


def main() -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, config in SHAPES:
        axis = [power(config, f, "axis") for f in FREQS]
        ring = [power(config, f, "ring") for f in FREQS]
        line, = ax.plot(FREQS, axis, marker="o", ms=3, label=label)
        ax.plot(FREQS, ring, ls="--", color=line.get_color())
        print(label)
        for f, a, r in zip(FREQS, axis, ring):
            print(f"  F {f:.2f} Hz  axis {a:8.2f} W  ring {r:8.2f} W")
    ax.set_xlabel("wave frequency F [Hz] (amplitude 1 m)")
    ax.set_ylabel("mean electrical power [W]")
    ax.set_title("Same mass (200 kg), Table 1's drivetrain; dashed: ring-averaged pressure")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    out = ROOT / "docs/figures/hulls_power.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
