"""examples/python_quickstart.py runs and writes its figures into the folder it is given."""

import os
import subprocess
import sys

from conftest import png_size


def test_quickstart_runs(source_dir, tmp_path):
    script = os.path.join(source_dir, "examples", "python_quickstart.py")
    r = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True,
                       check=False, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "mean electrical power     582.11 W" in r.stdout
    assert sorted(os.listdir(tmp_path)) == ["sweep_threshold_gear.png", "table1_timeseries.png"]
    for name in os.listdir(tmp_path):
        assert png_size(tmp_path / name) == (1200, 1000 if "timeseries" in name else 800)
