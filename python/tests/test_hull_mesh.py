"""wavebuoy.hull (docs/model.md §18.6): the hull's report as `wavebuoy hull --json`, and its meshes."""

import os

import pytest

import wavebuoy


def test_paper_buoy_report():
    r = wavebuoy.hull()
    assert r["shape"] == "sphere"
    assert r["equilibrium"]["draft_m"] == pytest.approx(0.434728, abs=1e-6)
    assert r["volume_m3"] == pytest.approx(0.210826, abs=1e-6)
    assert r["C33_N_per_m"] == pytest.approx(r["rho"] * r["g"] * r["waterplane_m2"])
    assert "mesh" not in r


def test_cylinder_meshes(tmp_path):
    paths = {k: str(tmp_path / ("m." + k)) for k in ("stl", "gdf", "dat")}
    r = wavebuoy.hull(buoy__shape="cylinder", buoy__radius=0.35, buoy__height=1.26,
                      buoy__mass="equilibrium", buoy__draft=0.63, water__density=1000.0,
                      pto__type="none", panels=1000, stl=paths["stl"], gdf=paths["gdf"],
                      nemoh=paths["dat"])
    for p in paths.values():
        assert os.path.getsize(p) > 0
    m = r["mesh"]
    assert m["boundary_edges_off_waterline"] == 0
    assert m["misoriented_edges"] == 0 and m["nonmanifold_edges"] == 0
    # The inscribed polygon's deficit (2 pi / n)^2 / 6, within a factor 1.5.
    deficit = (2 * 3.141592653589793 / m["circumferential"]) ** 2 / 6
    assert 0 < 1 - m["volume_m3"] / r["volume_m3"] < 1.5 * deficit
    assert 0 < 1 - m["waterplane_m2"] / r["waterplane_m2"] < 1.5 * deficit


def test_bad_draft_writes_nothing(tmp_path):
    stl = tmp_path / "bad.stl"
    with pytest.raises(wavebuoy.ConfigError, match="--draft"):
        wavebuoy.hull(draft=5.0, stl=str(stl))
    assert not stl.exists()
