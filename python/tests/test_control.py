"""docs/model.md §17.3: a Python callable as the linear PTO's controller."""

import os

import pytest

import wavebuoy

DATA = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "bem", "sphere.out")

SPHERE = {
    "buoy": {"radius": 5.0, "mass": 261800.0},
    "water": {"density": 1000.0, "gravity": 9.81},
    "hydro": {"drag_coefficient": 0.0, "radiation": "bem", "bem_file": os.path.abspath(DATA),
              "hydrostatics": "linear", "excitation": "linear"},
    "pto": {"type": "linear"},
    "wave": {"amplitude": 1.25, "frequency": 0.10345},
    "sim": {"duration": 100.0, "average_start": 50.0, "scheme": "rk4", "dt": 0.01},
}


def test_a_callable_damper_is_the_passive_damper():
    calls = []

    def damper(m):
        calls.append(m.t)
        assert m.tick == len(calls) - 1
        return 8.8345e5 * m.zdot

    user = wavebuoy.simulate(SPHERE, controller=damper, timeseries=False)
    passive = wavebuoy.simulate(SPHERE, {"pto.damping": 8.8345e5}, timeseries=False)
    assert len(calls) == 10000  # every sim.dt over 100 s, none at the end
    assert user.summary["control"]["policy"] == "user"
    assert user.summary["control"]["ticks"] == 10000
    assert user.summary["mean_pto_power_w"] == pytest.approx(
        passive.summary["mean_pto_power_w"], rel=5e-3)  # held over 10 ms steps


def test_the_measurement_has_the_state_and_the_wave():
    seen = {}

    def probe(m):
        if m.tick == 500:
            seen.update(t=m.t, z=m.z, z_eq=m.z_eq, zdot=m.zdot, eta=m.eta,
                        fe=m.excitation_force, frad=m.radiation_force, f=m.pto_force)
        return 1e5 * m.zdot

    wavebuoy.simulate(SPHERE, {"control.dt": 0.02}, controller=probe, timeseries=False)
    assert seen["t"] == pytest.approx(10.0)
    assert abs(seen["eta"]) <= 1.25 + 1e-9
    assert abs(seen["z_eq"]) < 1e-3  # half submerged: m = rho V / 2
    assert abs(seen["fe"]) > 0.0


def test_an_exception_in_the_controller_is_raised_to_the_caller():
    def failing(m):
        if m.t > 5.0:
            raise KeyError("from the controller")
        return 0.0

    with pytest.raises(KeyError, match="from the controller"):
        wavebuoy.simulate(SPHERE, controller=failing, timeseries=False)
    with pytest.raises(TypeError):
        wavebuoy.simulate(SPHERE, controller=3.0, timeseries=False)
    with pytest.raises(wavebuoy.ConfigError, match="pto.type"):
        wavebuoy.simulate(controller=lambda m: 0.0, timeseries=False)
