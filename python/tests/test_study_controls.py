"""study_controls gives the CLI's `study controls`: the same CSVs byte for byte, the same cases."""

import json

import pytest

import wavebuoy

CSVS = ("passive.csv", "reactive.csv", "latch.csv", "declutch.csv", "passive_irregular.csv",
        "reactive_irregular.csv", "mpc.csv")


def test_study_controls_equals_the_cli(cli, tmp_path):
    r = cli("study", "controls", "--quick", "--threads", "2", "--out-dir", tmp_path / "cli")
    assert r.returncode == 0, r.stderr
    got = wavebuoy.study_controls(tmp_path / "py", quick=True, threads=1)
    for name in CSVS:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "py" / "sphere.out").read_bytes() == \
        (tmp_path / "cli" / "sphere.out").read_bytes()
    expected = json.loads((tmp_path / "cli" / "study.json").read_text())
    assert [c["name"] for c in got["cases"]] == [c["name"] for c in expected["cases"]]
    for g, e in zip(got["cases"], expected["cases"]):
        g = {k: v for k, v in g.items() if k != "wall_s"}
        assert g == e
    assert got["table"] == (tmp_path / "py" / "table.md").read_text()
    assert got["table"] == (tmp_path / "cli" / "table.md").read_text()
    assert got["threads"] == 1
    assert "| mpc |" in got["table"]


def test_study_controls_bad_input_is_a_config_error(tmp_path):
    with pytest.raises(wavebuoy.ConfigError, match="buoy.radius"):
        wavebuoy.study_controls(tmp_path / "out", quick=True, buoy__radius=-1)
    assert not (tmp_path / "out").exists()
    with pytest.raises(wavebuoy.ConfigError, match="missing.out"):
        wavebuoy.study_controls(tmp_path / "out", quick=True, bem=tmp_path / "missing.out")
    assert not (tmp_path / "out").exists()
