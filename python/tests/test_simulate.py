"""Python results equal the CLI's for the same configuration, in every form of configuration."""

import csv
import os

import numpy as np
import pytest

import wavebuoy

CASE_TOML = """\
[wave]
amplitude = 0.8
frequency = 0.25

[pto]
inertia = 0.2
gear_ratio = 2.2

[control]
threshold_rpm = 150.0
"""

CASE_DICT = {
    "wave": {"amplitude": 0.8, "frequency": 0.25},
    "pto": {"inertia": 0.2, "gear_ratio": 2.2},
    "control": {"threshold_rpm": 150.0},
}


def test_defaults_equal_the_cli(cli_json):
    r = wavebuoy.simulate()
    assert r.summary == cli_json("simulate")
    assert r.summary["mean_electrical_power_w"] == pytest.approx(582.11, abs=0.01)


def test_file_and_overrides_equal_the_cli(cli_json, tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(CASE_TOML)
    expected = cli_json("simulate", "--config", path, "--set", "sim.scheme=rk4", "--set",
                        "pto.friction=0.4")
    got = wavebuoy.simulate(path, sim__scheme="rk4", pto__friction=0.4)
    assert got.summary == expected
    got = wavebuoy.simulate(str(path), {"sim.scheme": "rk4", "pto.friction": 0.4})
    assert got.summary == expected


def test_every_config_form_gives_the_same_result(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(CASE_TOML)
    reference = wavebuoy.simulate(path, timeseries=False).summary
    assert wavebuoy.simulate(str(path), timeseries=False).summary == reference
    assert wavebuoy.simulate(CASE_TOML, timeseries=False).summary == reference
    assert wavebuoy.simulate(CASE_DICT, timeseries=False).summary == reference
    dotted = {"wave.amplitude": 0.8, "wave.frequency": 0.25, "pto.inertia": 0.2,
              "pto.gear_ratio": 2.2, "control.threshold_rpm": 150}
    assert wavebuoy.simulate(dotted, timeseries=False).summary == reference
    assert wavebuoy.simulate(overrides=dotted, timeseries=False).summary == reference
    assert wavebuoy.simulate(wave__amplitude=0.8, wave__frequency=0.25, pto__inertia=0.2,
                             pto__gear_ratio=2.2, control__threshold_rpm=150,
                             timeseries=False).summary == reference
    assert wavebuoy.configure(CASE_DICT) == reference["config"]


def test_examples_equal_the_cli(cli_json, source_dir):
    for name in ("paper_joint_optimum.toml", "threshold_hysteresis.toml"):
        path = os.path.join(source_dir, "examples", name)
        assert wavebuoy.simulate(path, timeseries=False).summary == cli_json(
            "simulate", "--config", path), name


def test_timeseries_arrays_match_the_cli_csv(cli, tmp_path):
    r = cli("simulate", "--duration", "10", "--output-dt", "0.05", "--timeseries", "ts.csv",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "ts.csv") as f:
        rows = list(csv.DictReader(f))
    res = wavebuoy.simulate(sim__duration=10, sim__output_dt=0.05)
    s = res.timeseries
    assert list(s) == list(wavebuoy.TIMESERIES_COLUMNS)
    assert len(s["t"]) == len(rows) == 201
    for name, column in [("t", "t"), ("eta", "eta"), ("z", "z"), ("zdot", "zdot"),
                         ("omega", "omega"), ("rpm", "rpm"), ("tension", "tension"),
                         ("power", "p_e"), ("load", "load")]:
        assert s[name].dtype == np.float64
        expected = np.array([float(row[column]) for row in rows])
        np.testing.assert_allclose(s[name], expected, rtol=2e-8, atol=1e-9, err_msg=name)
    assert list(s["mode"]) == [row["mode"] for row in rows]
    assert res.rpm is s["rpm"]
    assert res.config["sim"]["duration"] == 10.0


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = wavebuoy.simulate(sim__duration=5)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(wavebuoy.TIMESERIES_COLUMNS)
    assert len(df) == len(r.timeseries["t"]) == 251
    assert df["power"].mean() == pytest.approx(np.mean(r.timeseries["power"]))
    assert set(df["mode"]) <= {"stuck", "free", "coupled", "sliding"}
    with pytest.raises(ValueError):
        wavebuoy.simulate(sim__duration=5, timeseries=False).to_pandas()


def test_bench_equals_the_cli(cli_json):
    expected = cli_json("bench", "--duration", "20", "--amplitude", "0.12", "--set",
                        "pto.inertia=0.2")
    got = wavebuoy.bench(sim__duration=20, bench__amplitude=0.12, pto__inertia=0.2)
    assert got.summary == expected
    assert got.kind == "bench"
    assert len(got.timeseries["t"]) > 0


def test_sweep_equals_the_cli_csv(cli, tmp_path):
    vary = ["pto.inertia=0.1:0.3:0.1", "pto.gear_ratio=1,2"]
    r = cli("sweep", "--vary", vary[0], "--vary", vary[1], "--duration", "20", "-o", "s.csv",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "s.csv") as f:
        rows = list(csv.DictReader(f))
    s = wavebuoy.sweep(vary, sim__duration=20, threads=2)
    assert s.keys == ["pto.inertia", "pto.gear_ratio"]
    assert s.names == list(rows[0].keys())
    assert len(s) == len(rows) == 6
    for name in s.names:
        expected = [float(row[name]) for row in rows]
        assert s[name].tolist() == expected, name
    assert s["steps"].dtype == np.int64
    assert s.report["cases"] == 6 and s.report["out"] is None
    # the dict form of vary, and the DataFrame
    s2 = wavebuoy.sweep({"pto.inertia": "0.1:0.3:0.1", "pto.gear_ratio": [1, 2]},
                        sim__duration=20)
    assert s2["mean_electrical_power_w"].tolist() == s["mean_electrical_power_w"].tolist()
    pytest.importorskip("pandas")
    df = s.to_pandas()
    assert list(df.columns) == s.names and len(df) == 6


def test_sweep_out_writes_the_cli_files(tmp_path):
    out = tmp_path / "sweep.csv"
    s = wavebuoy.sweep("pto.inertia=0.1,0.2", sim__duration=10, out=out)
    assert out.exists() and (tmp_path / "sweep.csv.json").exists()
    assert s.report["manifest"]["cases"] == 2
    again = wavebuoy.sweep("pto.inertia=0.1,0.2", sim__duration=10, out=out, resume=True)
    assert again.report["already_complete"]
    assert again["mean_rpm"].tolist() == s["mean_rpm"].tolist()


def test_calibrate_equals_the_cli(cli_json):
    expected = cli_json("calibrate", "--fit", "transmission", "--use", "a10cm_I0.10")
    assert wavebuoy.calibrate(fit="transmission", use="a10cm_I0.10") == expected


def test_validate_equals_the_cli(cli_json):
    got = wavebuoy.validate()
    assert got == cli_json("validate")
    assert [e["held_out"] for e in got["experiments"]] == [False, True, True]


def test_integer_keys_are_python_ints():
    """Issue #22: integer keys are ints in the configuration dict and in the schema."""
    cfg = wavebuoy.configure(overrides={"wave.seed": 7}, wave__components=64.0)
    for key, value in (("seed", 7), ("components", 64), ("spectrum_row", 0)):
        assert type(cfg["wave"][key]) is int, key
        assert cfg["wave"][key] == value
    assert type(cfg["pto"]["inertia"]) is float
    keys = {k["key"]: k for k in wavebuoy.schema()}
    assert keys["wave.seed"]["kind"] == "integer"
    assert keys["wave.components"]["min"] == 1 and keys["wave.components"]["max"] == 100000
    assert keys["wave.spectrum_file"]["kind"] == "text"
    assert keys["pto.inertia"]["kind"] == "real"
    with pytest.raises(wavebuoy.ConfigError, match="wave.seed must be a whole number"):
        wavebuoy.configure(wave__seed=2.5)


def test_schema_and_units():
    keys = {k["key"]: k for k in wavebuoy.schema()}
    assert keys["pto.inertia"]["unit"] == "kg m^2"
    assert wavebuoy.unit_of("control.threshold_rpm") == "RPM"
    assert wavebuoy.unit_of("no.such_key") is None
    assert wavebuoy.__version__
