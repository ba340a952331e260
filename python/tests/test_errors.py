"""Bad input raises the CLI's messages as Python exceptions: ValueError with the key."""

import pytest

import wavebuoy


def cli_message(result):
    assert result.returncode == 2, result.stderr
    prefix = "wavebuoy: error: "
    assert result.stderr.startswith(prefix)
    return result.stderr[len(prefix):].strip()


def test_unknown_key_in_a_file_has_the_location_and_the_cli_message(cli, tmp_path):
    path = tmp_path / "case.toml"
    path.write_text("[pto]\ninertia = 0.2\ngear_ratoi = 2.0\n")
    with pytest.raises(ValueError) as info:
        wavebuoy.simulate(str(path))
    e = info.value
    assert isinstance(e, wavebuoy.ConfigError)
    assert "{}:3:".format(path) in str(e)
    assert "pto.gear_ratio" in str(e)  # the suggestion
    assert e.key == "pto.gear_ratoi"
    assert str(e) == cli_message(cli("simulate", "--config", str(path)))


def test_too_heavy_buoy_in_a_toml_string():
    with pytest.raises(ValueError, match=r"<toml string>:2:\d+: buoy too heavy to float") as info:
        wavebuoy.simulate("[buoy]\nmass = 900.0\n")
    assert info.value.key == "buoy.mass"


def test_out_of_range_override_names_the_key(cli):
    with pytest.raises(ValueError) as info:
        wavebuoy.simulate(pto__inertia=-1.0)
    e = info.value
    assert e.key == "pto.inertia"
    assert "pto.inertia" in str(e)
    assert str(e).startswith("pto__inertia=-1.0: ")
    # the same message as the CLI after the location
    assert e.message == cli_message(cli("simulate", "--set", "pto.inertia=-1.0")).split(": ", 1)[1]
    with pytest.raises(ValueError, match=r"overrides\['sim.dt'\]=1: .*sim.dt"):
        wavebuoy.simulate(overrides={"sim.dt": 1})


def test_wrong_types_and_unknown_keys():
    with pytest.raises(ValueError, match="pto.gear_ratio"):
        wavebuoy.simulate(pto__gear_ratoi=2.0)
    with pytest.raises(ValueError, match="pto.inertia"):
        wavebuoy.simulate({"pto": {"inertia": "heavy"}})
    with pytest.raises(ValueError, match="sim.scheme"):
        wavebuoy.simulate(sim__scheme="euler")
    with pytest.raises(ValueError, match="config dict"):
        wavebuoy.simulate({"ptoo": {"inertia": 0.2}})
    with pytest.raises(TypeError):
        wavebuoy.simulate(42)
    with pytest.raises(TypeError):
        wavebuoy.simulate(pto__inertia=object())


def test_bad_sweep_axis_and_bench_dt():
    with pytest.raises(ValueError, match="pto.inertia"):
        wavebuoy.sweep(["pto.inertia=0.5:0.1:0.1"])
    with pytest.raises(ValueError, match="sim.dt"):
        wavebuoy.bench(bench__frequency=10.0)


def test_runaway_raises_numerical_error(cli):
    kwargs = dict(sim__scheme="rk4", buoy__mass=0.01, pto__spool_tension=0, pto__inertia=0.0001)
    with pytest.raises(wavebuoy.NumericalError) as info:
        wavebuoy.simulate(**kwargs)
    e = info.value
    assert isinstance(e, RuntimeError)
    assert "at t = " in str(e) and "mode = " in str(e)
    assert e.time > 0
    r = cli("simulate", "--scheme", "rk4", "--set", "buoy.mass=0.01", "--set",
            "pto.spool_tension=0", "--set", "pto.inertia=0.0001")
    assert r.returncode == 3
    assert r.stderr.strip() == "wavebuoy: error: " + str(e)


def test_missing_file_raises_oserror(tmp_path):
    # A configuration file that cannot be read is bad input (as every input file); an output
    # that cannot be written is an OSError.
    with pytest.raises(wavebuoy.ConfigError, match="no_such.toml: cannot read"):
        wavebuoy.simulate(str(tmp_path / "no_such.toml"))
    with pytest.raises(OSError):
        wavebuoy.sweep("pto.inertia=0.1,0.2", out=tmp_path / "no" / "dir" / "s.csv")
