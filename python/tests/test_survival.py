"""wavebuoy.survival and wavebuoy.site_loads (docs/guide/survival.md), fast settings."""
import os

import numpy as np
import pytest

import wavebuoy

HERE = os.path.dirname(os.path.abspath(__file__))
SITE = os.path.join(HERE, "..", "..", "tests", "data", "ndbc", "41009h2021.txt")


def test_survival_contour_design_values_are_the_largest():
    r = wavebuoy.survival(ndbc=SITE, points=4, seeds=2, extreme_method="peaks_weibull",
                          overrides={"sim.duration": 300})
    assert r["method"] == "contour"
    assert isinstance(r["contour_hm0_m"], np.ndarray) and r["contour_hm0_m"].size > 100
    for resp in ("tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s"):
        values = r["points_" + resp]
        assert values.size == len(r["points"])
        assert r["design"][resp]["value"] == pytest.approx(values.max())
        k = r["design"][resp]["point"]
        assert r["design"][resp]["hm0_m"] == r["points_hm0_m"][k]


def test_survival_on_a_given_contour_and_threads():
    hm0 = np.array([1.0, 2.0, 3.0, 2.0, 1.0])
    te = np.array([5.0, 6.0, 8.0, 9.0, 5.0])
    kw = dict(contour=(hm0, te), points=3, seeds=1, extreme_method="peaks_weibull",
              overrides={"sim.duration": 300})
    one = wavebuoy.survival(threads=1, **kw)
    two = wavebuoy.survival(threads=2, **kw)
    assert one["design"] == two["design"]
    assert one["design"]["tension_n"]["value"] > 100.0


def test_site_loads_lifetime_del_and_miner():
    r = wavebuoy.site_loads(ndbc=SITE, m=4.0, sn_reference=(1000.0, 1e7),
                            overrides={"sim.duration": 120})
    f, d = r["frequency"], r["del_tension_n"]
    assert isinstance(d, np.ndarray) and d.size == f.size > 0
    expected = (np.sum(f * d**4) / np.sum(f)) ** 0.25
    assert r["lifetime_del_tension_n"] == pytest.approx(expected, rel=1e-9)
    cycles = 20 * 8766 * 3600.0
    assert r["miner_damage_tension"] == pytest.approx(
        cycles * r["lifetime_del_tension_n"]**4 / (1e7 * 1000.0**4), rel=1e-9)
    assert r["miner_damage_torque"] is None


def test_bad_input_is_a_config_error():
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.survival(ndbc=SITE, points=0)
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.survival(points=3)  # no site
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.site_loads(ndbc=SITE, m=-1.0)


# Design for survival: the design loads as objectives of optimize and pareto (fast settings).
SITE_FAST = dict(ndbc=SITE, aep_duration=30, survival_points=4, survival_seeds=1,
                 survival_duration=600, sim__scheme="rk4")


def test_optimize_minimises_a_bare_design_load_under_an_energy_constraint():
    r = wavebuoy.optimize("control.threshold_rpm=0:200", objective="tension_50yr_n",
                          constraints=["annual_energy_kwh>=1"], max_evaluations=3, **SITE_FAST)
    assert r["objective"]["output"] == "tension_50yr_n"
    assert r["objective"]["maximize"] is False
    assert r["objective"]["value"] > 0
    assert r["constraints"][0]["output"] == "annual_energy_kwh"
    assert r["site"]["duration_s"] == 30.0
    m = wavebuoy.optimize("control.threshold_rpm=0:200", objective="max:tension_50yr_n",
                          max_evaluations=3, **SITE_FAST)
    assert m["objective"]["maximize"] is True


def test_pareto_of_the_annual_energy_against_the_50_year_tension():
    kw = dict(objectives=["annual_energy_kwh", "tension_50yr_n"], population=8, generations=1,
              **SITE_FAST)
    one = wavebuoy.pareto("control.threshold_rpm=0:200", threads=1, **kw)
    two = wavebuoy.pareto("control.threshold_rpm=0:200", threads=2, **kw)
    assert one["front"] == two["front"]
    assert [o["maximize"] for o in one["objectives"]] == [True, False]
    front = one["front"]
    assert len(front) >= 1
    for a, b in zip(front, front[1:]):
        assert b["annual_energy_kwh"] > a["annual_energy_kwh"]
        assert b["tension_50yr_n"] > a["tension_50yr_n"]


def test_site_objectives_bad_names_and_no_site():
    with pytest.raises(Exception, match="tension_50yr_n, torque_50yr_nm"):
        wavebuoy.pareto("control.threshold_rpm=0:200", ndbc=SITE,
                        objectives=["annual_energy_kwh", "min:tension_5yr"])
    with pytest.raises(Exception, match="ndbc=PATH"):
        wavebuoy.optimize("control.threshold_rpm=0:200", objective="tension_50yr_n")
