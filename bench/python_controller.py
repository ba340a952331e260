#!/usr/bin/env python3
"""Overhead of a Python controller (docs/model.md §17.3): the cost per tick of calling a callable
from the run, GIL taken, a Measurement built, the force converted back.

Runs 400 s of WEC-Sim's sphere (sphere.out, H 2.5 m, T 9.6664 s, rk4 at dt = 0.01) twice: with
the passive damper pto.damping (no controller) and with the same damper as a Python callable
called every control.dt = 0.01 s. The difference of their median wall times, divided by the
ticks (40 000), is the controller's overhead per tick.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_controller.py
"""

import argparse
import os
import statistics
import time

import wavebuoy

HERE = os.path.dirname(os.path.abspath(__file__))
SPHERE = {
    "buoy": {"radius": 5.0, "mass": 261800.0},
    "water": {"density": 1000.0, "gravity": 9.81},
    "hydro": {"drag_coefficient": 0.0, "radiation": "bem",
              "bem_file": os.path.join(HERE, "..", "tests", "data", "bem", "sphere.out"),
              "hydrostatics": "linear", "excitation": "linear"},
    "pto": {"type": "linear"},
    "wave": {"amplitude": 1.25, "frequency": 0.10345},
    "sim": {"duration": 400.0, "average_start": 303.336, "scheme": "rk4", "dt": 0.01},
    "control": {"dt": 0.01},
}
C = 8.8345e5


def damper(m):
    return C * m.zdot


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    passive = dict(SPHERE, pto={"type": "linear", "damping": C})
    wavebuoy.simulate(passive, timeseries=False)  # reads and fits the database once
    t_passive = median_time(lambda: wavebuoy.simulate(passive, timeseries=False), args.repeat)
    user = wavebuoy.simulate(SPHERE, controller=damper, timeseries=False)
    ticks = user.summary["control"]["ticks"]
    t_user = median_time(lambda: wavebuoy.simulate(SPHERE, controller=damper, timeseries=False),
                         args.repeat)
    print(f"400 s, rk4 dt 0.01 s: passive damper {1e3 * t_passive:.1f} ms; Python damper at "
          f"control.dt 0.01 s ({ticks} ticks) {1e3 * t_user:.1f} ms")
    print(f"overhead per tick: {1e6 * (t_user - t_passive) / ticks:.2f} us "
          f"(median of {args.repeat} runs each)")


if __name__ == "__main__":
    main()
