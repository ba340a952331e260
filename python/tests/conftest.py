"""Shared fixtures of the wavebuoy Python tests (run by ctest with the build-tree PYTHONPATH)."""

import json
import os
import struct
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET

import pytest


@pytest.fixture(scope="session")
def cli():
    """A function running the wavebuoy CLI: cli(*args, cwd=...) -> CompletedProcess."""
    path = os.environ.get("WAVEBUOY_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("WAVEBUOY_CLI does not name the wavebuoy program")
    path = os.path.abspath(path)

    def run(*args, cwd=None):
        return subprocess.run([path, *map(str, args)], cwd=cwd, capture_output=True, text=True,
                              check=False)

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """A function returning the parsed --json output of the CLI (asserts exit code 0)."""

    def run(*args, cwd=None):
        r = cli(*args, "--json", cwd=cwd)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    return run


@pytest.fixture(scope="session")
def source_dir():
    """The project's source folder (examples/, data/)."""
    return os.environ.get(
        "WAVEBUOY_SOURCE_DIR",
        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def png_size(path):
    """(width, height) of a PNG file from its IHDR chunk; asserts the PNG signature."""
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG: {}".format(path)
    assert head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def svg_root(path):
    """The root element of an SVG file (parsed as XML); asserts it is <svg> with a size (width
    and height, or a viewBox: gnuplot's `dynamic` SVGs scale to their container)."""
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg"), root.tag
    assert (root.get("width") and root.get("height")) or root.get("viewBox")
    return root


@pytest.fixture(scope="session")
def ticks_during():
    """ticks_during(call) -> (result of call(), ticks of a counter thread while it ran).

    With a long switch interval the GIL changes hands only where a thread gives it up: the counter
    thread (sleep(0) after each tick) can only tick while the main thread is inside a call that
    released the GIL, so ticks > 0 shows that it did."""

    def run(call):
        ticks = []
        done = threading.Event()

        def count():
            while not done.is_set():
                ticks.append(1)
                time.sleep(0)

        interval = sys.getswitchinterval()
        sys.setswitchinterval(5.0)
        counter = threading.Thread(target=count)
        try:
            counter.start()
            time.sleep(0.01)
            before = len(ticks)
            result = call()
            during = len(ticks) - before
        finally:
            done.set()
            counter.join()
            sys.setswitchinterval(interval)
        return result, during

    return run
