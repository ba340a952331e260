"""Every figure is written, as a valid PNG of the requested size or a valid SVG: the Python
(matplotlib) plots and the CLI's `sweep --plot` (gnuplot)."""

import os

import pytest

import wavebuoy
import wavebuoy.plot
from conftest import png_size, svg_root

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def run():
    return wavebuoy.simulate(sim__duration=20)


def test_timeseries_png_and_svg(run, tmp_path):
    png = tmp_path / "run.png"
    assert wavebuoy.plot.timeseries(run, png, width=1000, height=800) == str(png)
    assert png_size(png) == (1000, 800)
    svg = tmp_path / "run.svg"
    wavebuoy.plot.timeseries(run, svg)
    root = svg_root(svg)
    assert root.get("width").startswith("864")  # 1200 px at 100 dpi = 864 pt
    assert sorted(os.listdir(tmp_path)) == ["run.png", "run.svg"]  # no temporary left


def test_bench_timeseries(tmp_path):
    r = wavebuoy.bench(sim__duration=10)
    wavebuoy.plot.timeseries(r, tmp_path / "bench.png", width=800, height=600)
    assert png_size(tmp_path / "bench.png") == (800, 600)


def test_sweep_1d_2d_and_heatmap(tmp_path):
    one = wavebuoy.sweep("pto.inertia=0.1:0.5:0.1", sim__duration=20)
    wavebuoy.plot.sweep(one, tmp_path / "one.png", ["mean_electrical_power_w", "mean_rpm"])
    assert png_size(tmp_path / "one.png") == (1200, 800)
    two = wavebuoy.sweep(["pto.inertia=0.1:0.5:0.2", "pto.gear_ratio=1,2"], sim__duration=20)
    wavebuoy.plot.sweep(two, tmp_path / "two.svg")
    svg_root(tmp_path / "two.svg")
    wavebuoy.plot.sweep(two, tmp_path / "heat.png", style="heatmap", width=640, height=480)
    assert png_size(tmp_path / "heat.png") == (640, 480)


def test_plot_errors(run, tmp_path):
    with pytest.raises(ValueError, match=".png, .svg or .pdf"):
        wavebuoy.plot.timeseries(run, tmp_path / "run.jpg")
    s = wavebuoy.sweep("pto.inertia=0.1,0.2", sim__duration=10)
    with pytest.raises(ValueError, match="unknown summary column"):
        wavebuoy.plot.sweep(s, tmp_path / "s.png", "pto.inertia")
    with pytest.raises(ValueError, match="no time series"):
        wavebuoy.plot.timeseries(wavebuoy.simulate(sim__duration=5, timeseries=False),
                                 tmp_path / "x.png")
    assert os.listdir(tmp_path) == []


def test_cli_sweep_plot(cli, tmp_path):
    r = cli("sweep", "--vary", "pto.inertia=0.1:0.3:0.1", "--duration", "10", "-o", "s.csv",
            "--plot", "s.png", "--plot-y", "mean_rpm", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "s.png") == (1200, 900)
    r = cli("sweep", "--vary", "pto.inertia=0.1:0.3:0.1", "--vary", "pto.gear_ratio=1,2",
            "--duration", "10", "-o", "s2.csv", "--plot", "s2.svg", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    root = svg_root(tmp_path / "s2.svg")
    assert root.get("viewBox") == "0 0 1200 900"
    text = "".join(root.itertext())
    assert "pto.inertia [kg m^2]" in text and "mean electrical power [W]" in text
    r = cli("sweep", "--vary", "pto.inertia=0.1,0.2", "-o", "s3.csv", "--plot", "s3.png",
            "--plot-y", "nope", cwd=tmp_path)
    assert r.returncode == 2 and "unknown summary column 'nope'" in r.stderr
    assert not (tmp_path / "s3.csv").exists()
