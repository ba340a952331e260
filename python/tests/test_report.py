"""wavebuoy.report: the HTML report of a run or a study (docs/guide/report.md)."""
import json
import os
import subprocess

import pytest

import wavebuoy


def figures(path):
    """The page's figures: the JSON of <script id="wb-figures">."""
    with open(path, encoding="utf-8") as f:
        html = f.read()
    start = html.index('<script type="application/json" id="wb-figures">')
    start = html.index(">", start) + 1
    return json.loads(html[start:html.index("</script>", start)])


def test_simulate_report(tmp_path):
    out = tmp_path / "r.html"
    assert wavebuoy.report(out, wavebuoy.simulate()) == "simulate"
    figs = figures(out)
    assert figs[0]["title"] == "Time series"
    assert len(figs[0]["data"][0]["x"]) == 3001
    # Without the time series: the summary's sections only.
    wavebuoy.report(tmp_path / "s.html", wavebuoy.simulate(timeseries=False))
    assert all(f["title"] != "Time series" for f in figures(tmp_path / "s.html"))


@pytest.mark.skipif(not os.environ.get("WAVEBUOY_CLI"), reason="needs the wavebuoy program")
def test_the_same_figures_as_the_program(tmp_path):
    cli = os.environ["WAVEBUOY_CLI"]
    subprocess.run([cli, "simulate", "--report", str(tmp_path / "cli.html")], check=True,
                   stdout=subprocess.DEVNULL)
    wavebuoy.report(tmp_path / "py.html", wavebuoy.simulate())
    assert figures(tmp_path / "cli.html") == figures(tmp_path / "py.html")


def test_studies(tmp_path):
    sweep = wavebuoy.sweep({"pto.gear_ratio": "1:2:0.5"})
    assert wavebuoy.report(tmp_path / "sweep.html", sweep) == "sweep"
    m = wavebuoy.matrix(hs="1,2", te="6,8", seeds=1, duration=100)
    assert wavebuoy.report(tmp_path / "m.html", m) == "matrix"
    assert figures(tmp_path / "m.html")[0]["data"][0]["type"] == "heatmap"
    front = wavebuoy.pareto("pto.gear_ratio=1:3", population=8, generations=2)
    assert wavebuoy.report(tmp_path / "p.html", front, title="Front") == "pareto"
    with open(tmp_path / "p.html", encoding="utf-8") as f:
        assert "<title>Front</title>" in f.read()


def test_bad_items(tmp_path):
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.report(tmp_path / "x.html", {"a": 1})
    with pytest.raises(wavebuoy.ConfigError):
        wavebuoy.report(tmp_path / "x.html", str(tmp_path / "missing.json"))
    with pytest.raises(TypeError):
        wavebuoy.report(tmp_path / "x.html", 3.0)
    assert not (tmp_path / "x.html").exists()
