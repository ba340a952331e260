"""optimize, pareto and matrix give the CLI's results (the library's JSON converters)."""

import json
import os

import numpy as np
import pytest

import wavebuoy

TIMING = ("wall_s", "threads")  # how long it took and on how many threads: not results


def without_timing(d):
    return {k: v for k, v in d.items() if k not in TIMING}


def test_optimize_grid_equals_the_cli(cli_json, tmp_path):
    args = ["--param", "pto.inertia=0.1:0.3:0.1", "--param", "pto.gear_ratio=1:2:0.5",
            "--duration", "20", "--constraint", "peak_tension<=3000"]
    expected = cli_json("optimize", "--method", "grid", *args)
    got = wavebuoy.optimize(["pto.inertia=0.1:0.3:0.1", "pto.gear_ratio=1:2:0.5"],
                            method="grid", constraints="peak_tension<=3000", sim__duration=20,
                            history=tmp_path / "h.csv")
    assert without_timing(got) == without_timing(expected)
    assert got["evaluations"] == 9
    assert (tmp_path / "h.csv").read_text().count("\n") == 10


def test_optimize_nlopt_equals_the_cli(cli_json):
    expected = cli_json("optimize", "--param", "pto.inertia=0.05:0.5", "--max-evals", "20",
                        "--duration", "20")
    got = wavebuoy.optimize("pto.inertia=0.05:0.5", max_evaluations=20, sim__duration=20)
    assert without_timing(got) == without_timing(expected)


def test_site_optimize_equals_the_cli(cli_json, source_dir, tmp_path):
    site = os.path.join(source_dir, "tests", "data", "ndbc", "41009h2021.txt")
    expected = cli_json("optimize", "--objective", "aep", "--ndbc", site, "--param",
                        "control.threshold_rpm=0:200", "--scheme", "rk4", "--duration", "10",
                        "--max-evals", "4", "--aep-duration", "20", "--period", "dpd",
                        "--history", tmp_path / "cli.csv")
    got = wavebuoy.optimize("control.threshold_rpm=0:200", objective="aep", ndbc=site,
                            period="dpd", max_evaluations=4, aep_duration=20, sim__scheme="rk4",
                            sim__duration=10, history=tmp_path / "py.csv")
    assert without_timing(got) == without_timing(expected)
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    assert got["site"] == {"ndbc": site, "period_source": "dpd", "seeds": 1, "duration_s": 20.0}
    regular = got["regular_wave_optimum"]["annual_energy_kwh"]
    assert got["stages"][0]["name"] == "start"
    assert got["objective"]["value"] >= regular > 0
    assert got["gain_over_regular_wave_optimum_pct"] == 100.0 * (
        got["objective"]["value"] / regular - 1.0)


def test_site_optimize_releases_the_gil(source_dir, ticks_during):
    site = os.path.join(source_dir, "tests", "data", "ndbc", "41009h2021.txt")
    r, during = ticks_during(lambda: wavebuoy.optimize(
        "control.threshold_rpm=0:200", objective="aep", ndbc=site, max_evaluations=2,
        aep_duration=10, sim__scheme="rk4", sim__duration=10))
    assert r["stages"][0]["name"] == "start"
    assert during > 0


def test_site_optimize_needs_the_site(tmp_path):
    with pytest.raises(wavebuoy.ConfigError, match="ndbc"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", objective="aep")
    with pytest.raises(ValueError, match="ndbc"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", ndbc="site.txt")
    with pytest.raises(ValueError, match="period"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", objective="aep", ndbc="site.txt", period="tp")
    # A site file that cannot be read is bad input (ConfigError), as in the CLI (exit 2).
    with pytest.raises(ValueError, match="none.txt: cannot read"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", objective="aep", ndbc=tmp_path / "none.txt")


def test_pareto_equals_the_cli(cli_json):
    expected = cli_json("pareto", "--param", "pto.inertia=0.05:0.5", "--param",
                        "pto.gear_ratio=1:3", "--population", "8", "--generations", "3",
                        "--duration", "20")
    got = wavebuoy.pareto(["pto.inertia=0.05:0.5", "pto.gear_ratio=1:3"], population=8,
                          generations=3, sim__duration=20)
    assert without_timing(got) == without_timing(expected)


def test_matrix_equals_the_cli(cli, tmp_path):
    r = cli("matrix", "--hs", "1,2", "--te", "5,6", "--seeds", "1", "--duration", "60", "-o",
            "m.csv", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    expected = json.loads(r.stdout)
    m = wavebuoy.matrix(hs=[1, 2], te="5,6", seeds=1, sim__duration=60)
    for key, value in m.json.items():
        assert expected[key] == value, key
    assert m.csv == (tmp_path / "m.csv").read_text()
    assert m.power.shape == (2, 2)
    assert np.all(m.power > 0) and np.all(m.flux > 0)
    pytest.importorskip("pandas")
    assert m.to_pandas().shape == (2, 2)


def test_bad_design_specs_raise_value_error():
    with pytest.raises(ValueError):
        wavebuoy.optimize("pto.inertia=0.5", method="grid")
    with pytest.raises(ValueError, match="nope"):
        wavebuoy.optimize("pto.inertia=0.05:0.5", objective="max:nope")
    with pytest.raises(ValueError):
        wavebuoy.matrix(hs="1,2", te="5", seeds=0)


def test_matrix_and_pareto_plots(tmp_path):
    pytest.importorskip("matplotlib")
    import wavebuoy.plot
    from conftest import png_size, svg_root

    m = wavebuoy.matrix(hs="1,2", te="5,6,7", seeds=1, sim__duration=60)
    wavebuoy.plot.matrix(m, tmp_path / "m.png", width=900, height=700)
    assert png_size(tmp_path / "m.png") == (900, 700)
    p = wavebuoy.pareto(["pto.inertia=0.05:0.5", "pto.gear_ratio=1:3"], population=8,
                        generations=2, sim__duration=10)
    wavebuoy.plot.pareto(p, tmp_path / "p.svg")
    svg_root(tmp_path / "p.svg")
