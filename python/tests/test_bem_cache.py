"""The BEM database a run uses is the file's current contents (issue #23): a replaced or deleted
file, or a relative path after os.chdir, never gives a stale result (the cache is keyed on the
canonical path and a hash of the contents, not on the path as written)."""

import os
import re

import pytest

import wavebuoy

BIG_BUOY = {
    "buoy.radius": 5.0,
    "buoy.mass": 261800.0,
    "pto.type": "linear",
    "pto.damping": 300000.0,
    "sim.duration": 10.0,
    "hydro.radiation": "bem",
}


def wamit_with_damping_times(source_dir, factor):
    """sphere.out with every period block's B33 times `factor` (the same number of bytes)."""
    with open(os.path.join(source_dir, "tests", "data", "bem", "sphere.out")) as f:
        text = f.read()
    out = []
    in_period = False
    for line in text.split("\n"):
        if "Wave period (sec) =" in line:
            in_period = True
        m = re.match(r"^(     3     3   )(\S+)(   )(\S+)$", line)
        if in_period and m:
            line = "{}{}{}{:.6E}".format(m.group(1), m.group(2), m.group(3),
                                         float(m.group(4)) * factor)
        out.append(line)
    return "\n".join(out)


def radiated(path):
    overrides = dict(BIG_BUOY)
    overrides["hydro.bem_file"] = str(path)
    s = wavebuoy.simulate(overrides=overrides, timeseries=False).summary
    return s["mean_radiated_power_w"], s.get("radiation_fit")


def test_a_replaced_file_is_read_again(source_dir, tmp_path):
    path = tmp_path / "db.out"
    path.write_text(wamit_with_damping_times(source_dir, 1.0))
    first, fit = radiated(path)
    # Rewritten in place at once: the same size, most likely the same mtime tick.
    size = path.stat().st_size
    path.write_text(wamit_with_damping_times(source_dir, 1.5))
    assert path.stat().st_size == size
    second, _ = radiated(path)
    assert second != pytest.approx(first, rel=1e-3)
    # The same contents under another name give the same figure (the content decides).
    other = tmp_path / "other.out"
    other.write_text(wamit_with_damping_times(source_dir, 1.5))
    assert radiated(other)[0] == second
    # Replaced by rename (a new inode), back to the first contents.
    fresh = tmp_path / "fresh.out"
    fresh.write_text(wamit_with_damping_times(source_dir, 1.0))
    os.replace(fresh, path)
    assert radiated(path)[0] == first
    # The summary names the fit the run used.
    assert fit["met"] and fit["order"] >= 4 and fit["source"] == str(path)


def test_a_deleted_file_is_an_error(source_dir, tmp_path):
    path = tmp_path / "gone.out"
    path.write_text(wamit_with_damping_times(source_dir, 1.0))
    radiated(path)
    path.unlink()
    with pytest.raises(ValueError, match="gone.out: cannot open"):
        radiated(path)


def test_a_relative_path_follows_the_current_directory(source_dir, tmp_path, monkeypatch):
    for name, factor in (("a", 1.0), ("b", 1.5)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "db.out").write_text(wamit_with_damping_times(source_dir, factor))
    monkeypatch.chdir(tmp_path / "a")
    in_a, _ = radiated("db.out")
    monkeypatch.chdir(tmp_path / "b")
    in_b, _ = radiated("db.out")
    assert in_b != pytest.approx(in_a, rel=1e-3)
    assert in_b == radiated(tmp_path / "b" / "db.out")[0]
