#!/usr/bin/env python3
"""wavebuoy from Python: a notebook-style tour (each "# %%" block is a cell).

Run from the build tree or after `cmake --install`:

    PYTHONPATH=build/python /usr/bin/python3 examples/python_quickstart.py [OUTPUT_DIR]

The figures go to OUTPUT_DIR (default: a new temporary folder, printed at the end).
"""

# %% Set-up
import os
import sys
import tempfile

import wavebuoy
import wavebuoy.plot

out_dir = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="wavebuoy-quickstart-")
os.makedirs(out_dir, exist_ok=True)
print("wavebuoy", wavebuoy.__version__)

# %% The paper's Table 1 case (the defaults): the same numbers as `wavebuoy simulate --json`
run = wavebuoy.simulate()
s = run.summary
print("mean electrical power   {:8.2f} W".format(s["mean_electrical_power_w"]))
print("mean / peak shaft speed {:8.1f} / {:.1f} RPM".format(s["mean_rpm"], s["peak_rpm"]))
print("peak cable tension      {:8.1f} N".format(s["peak_tension_n"]))
print("absorbed / Budal bound  {:8.1%}".format(s["absorbed_to_budal"]))

# %% The time series as NumPy arrays, and as a pandas DataFrame
print("samples:", len(run.timeseries["t"]), "| columns:", ", ".join(run.timeseries))
try:
    df = run.to_pandas()
    print(df.groupby("mode")["power"].agg(["count", "mean"]))
except ImportError:
    print("(pandas is not installed: skipping to_pandas)")

# %% Another case: overrides as keywords (section__key) or as a dict with dotted keys
tuned = wavebuoy.simulate(pto__gear_ratio=2.2, control__threshold_rpm=190)
same = wavebuoy.simulate(overrides={"pto.gear_ratio": 2.2, "control.threshold_rpm": 190})
assert tuned.summary == same.summary
print("GR = 2.2, L = 190 RPM: {:.2f} W".format(tuned.summary["mean_electrical_power_w"]))

# %% Configurations: a TOML string (or a file path, or a nested dict)
toml = """
[wave]
amplitude = 0.8
[pto]
inertia = 0.25
"""
print("A = 0.8 m, I = 0.25: {:.2f} W".format(
    wavebuoy.simulate(toml).summary["mean_electrical_power_w"]))

# %% Errors are Python exceptions with the CLI's message (ValueError with the key)
try:
    wavebuoy.simulate(pto__inertia=-1)
except ValueError as e:
    print("ValueError:", e, "| key:", e.key)

# %% A small sweep on all cores: threshold RPM x gear ratio
sweep = wavebuoy.sweep(["control.threshold_rpm=0:200:20", "pto.gear_ratio=1,1.5,2"])
best = sweep["mean_electrical_power_w"].argmax()
print("sweep: {} cases, best {:.2f} W at L = {:g} RPM, GR = {:g}".format(
    len(sweep), sweep["mean_electrical_power_w"][best], sweep["control.threshold_rpm"][best],
    sweep["pto.gear_ratio"][best]))

# %% Figures (matplotlib, Agg backend)
files = [
    wavebuoy.plot.timeseries(run, os.path.join(out_dir, "table1_timeseries.png")),
    wavebuoy.plot.sweep(sweep, os.path.join(out_dir, "sweep_threshold_gear.png"),
                        ["mean_electrical_power_w", "peak_tension_n"]),
]
for f in files:
    print("figure:", f)
