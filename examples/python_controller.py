#!/usr/bin/env python3
"""A user-defined controller of the linear PTO in Python (docs/guide/control.md, docs/model.md
§17.3): a velocity-feedback damper with a force limit, on WEC-Sim's sphere in its regular wave,
against the passive damper of the same gain.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_controller.py
"""

import os

import wavebuoy

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "sphere_reactive.toml")
GAIN = 8.8345e5    # N s/m
LIMIT = 3.0e5      # N


def saturated_damper(m):
    """The PTO force for the next control.dt: c z', clipped to +-LIMIT."""
    return max(-LIMIT, min(LIMIT, GAIN * m.zdot))


base = {"pto.stiffness": 0.0, "control.efficiency": 1.0, "control.dt": 0.05}
user = wavebuoy.simulate(CONFIG, dict(base, **{"pto.damping": 0.0}), controller=saturated_damper,
                         timeseries=False)
passive = wavebuoy.simulate(CONFIG, dict(base, **{"pto.damping": GAIN}), timeseries=False)
for name, r in (("passive damper", passive), ("saturated damper (Python)", user)):
    s = r.summary
    print(f"{name:27s} {s['mean_pto_power_w'] / 1e3:8.1f} kW, peak force "
          f"{s['peak_pto_force_n'] / 1e3:7.1f} kN, {s['control']['ticks']} ticks")
