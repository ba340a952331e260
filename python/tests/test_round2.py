"""Issue #23 ("Hardening, round 2") in Python: the optimizer's crashes and hangs, Ctrl-C in every
long call, constraints with objective='aep', matrices that would be replaced or unreadable."""

import _thread
import math
import os
import threading
import time

import pytest

import wavebuoy


def interrupted_within(call, after=0.5):
    """Runs call() with a Ctrl-C (KeyboardInterrupt, as the terminal's SIGINT) `after` seconds in;
    returns the seconds from the Ctrl-C to the KeyboardInterrupt."""
    sent = []

    def ctrl_c():
        sent.append(time.monotonic())
        _thread.interrupt_main()

    timer = threading.Timer(after, ctrl_c)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    assert sent, "the call finished before the Ctrl-C"
    return time.monotonic() - sent[0]


@pytest.mark.parametrize("share", [0.0, 0.001])
def test_global_share_without_a_global_evaluation_runs(share):
    r = wavebuoy.optimize("pto.inertia=0.05:0.5", max_evaluations=6, global_share=share,
                          sim__scheme="rk4", sim__duration=5)
    assert r["evaluations"] <= 6


@pytest.mark.parametrize("share", [math.nan, math.inf, -1.0])
def test_global_share_that_is_not_a_fraction_is_a_config_error(share):
    with pytest.raises(wavebuoy.ConfigError, match="global_share"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", max_evaluations=6, global_share=share,
                          sim__scheme="rk4", sim__duration=5)


def test_invalid_designs_are_counted_not_fatal():
    r = wavebuoy.optimize("buoy.mass=100:1000", max_evaluations=8, sim__scheme="rk4",
                          sim__duration=5)
    assert r["invalid_designs"] > 0
    assert "case buoy.mass=" in r["first_invalid_design"]


LONG = dict(sim__scheme="rk4", sim__duration=1200)
THREE = ["pto.inertia=0.05:0.5", "pto.gear_ratio=0.5:5", "control.threshold_rpm=0:200"]


@pytest.mark.parametrize("name", ["matrix", "pareto", "grid", "nlopt", "aep"])
def test_ctrl_c_stops_every_long_call_within_a_second(name, source_dir, tmp_path):
    site = os.path.join(source_dir, "tests", "data", "ndbc", "41009h2021.txt")
    calls = {
        "matrix": lambda: wavebuoy.matrix(hs="0.5:3.5:0.5", te="4:12:1", seeds=2, threads=1,
                                          **LONG),
        # (each runs 15-20 s uninterrupted on the 2-core VM)
        "pareto": lambda: wavebuoy.pareto(THREE, population=128, generations=100, threads=1,
                                          **LONG),
        "grid": lambda: wavebuoy.optimize(["pto.inertia=0.05:0.5:0.001", "pto.gear_ratio=1:3:0.01"],
                                          method="grid", threads=1, **LONG),
        "nlopt": lambda: wavebuoy.optimize(THREE, max_evaluations=3000, **LONG),
        "aep": lambda: wavebuoy.optimize("pto.inertia=0.05:0.5", objective="aep", ndbc=site,
                                         aep_duration=600, max_evaluations=100, threads=1,
                                         sim__scheme="rk4"),
    }
    assert interrupted_within(calls[name]) < 1.5
    # The next call runs to its end (the stop was cleared).
    r = wavebuoy.optimize("pto.inertia=0.05:0.5:0.05", method="grid", sim__scheme="rk4",
                          sim__duration=5)
    assert r["evaluations"] == 10


def test_aep_takes_constraints_on_summary_outputs(source_dir):
    site = os.path.join(source_dir, "tests", "data", "ndbc", "41009h2021.txt")
    r = wavebuoy.optimize("pto.inertia=0.05:0.5", objective="aep", ndbc=site, aep_duration=20,
                          max_evaluations=3, constraints="peak_tension<=1e9",
                          sim__scheme="rk4", sim__duration=20)
    assert r["constraints"][0]["output"] == "peak_tension_n"
    assert r["constraints"][0]["satisfied"]


def test_matrix_refuses_a_given_regular_wave_and_bins_twice():
    with pytest.raises(wavebuoy.ConfigError, match="wave.type"):
        wavebuoy.matrix(hs="1", te="6", seeds=1, duration=10, wave__type="regular")
    with pytest.raises(wavebuoy.ConfigError, match="given twice"):
        wavebuoy.matrix(hs="1,1", te="6", seeds=1, duration=10)


def test_huge_python_ints_are_config_errors():
    with pytest.raises(wavebuoy.ConfigError, match="buoy.mass"):
        wavebuoy.simulate(buoy__mass=10**400)
    with pytest.raises(wavebuoy.ConfigError, match="max_evaluations"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", max_evaluations=10**400)
    with pytest.raises(wavebuoy.ConfigError, match="seeds"):
        wavebuoy.matrix(hs="1", te="6", seeds=10**400, duration=10)
