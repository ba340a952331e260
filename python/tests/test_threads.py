"""Runs release the GIL: threads give exactly the sequential results (no timing asserted here;
bench/python_threads.py measures the speed-up)."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import wavebuoy

INERTIAS = [0.05 + 0.025 * i for i in range(16)]


def run(inertia):
    return wavebuoy.simulate(pto__inertia=inertia, control__threshold_rpm=100, sim__duration=30)


def test_threads_give_the_sequential_results():
    sequential = [run(i) for i in INERTIAS]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(run, INERTIAS))
    for a, b in zip(sequential, threaded):
        assert a.summary == b.summary
        for name in wavebuoy.TIMESERIES_COLUMNS:
            np.testing.assert_array_equal(a.timeseries[name], b.timeseries[name])


def test_the_gil_is_released_during_a_run(ticks_during):
    _, during = ticks_during(lambda: wavebuoy.simulate(sim__duration=3000, timeseries=False))
    assert during > 0


def test_sweep_rows_do_not_depend_on_threads():
    vary = ["pto.inertia=0.1:0.4:0.1", "control.threshold_rpm=0,100,150"]
    one = wavebuoy.sweep(vary, sim__duration=20, threads=1)
    two = wavebuoy.sweep(vary, sim__duration=20, threads=2)
    for name in one.names:
        assert one[name].tolist() == two[name].tolist(), name
