#!/usr/bin/env python3
"""Opens wavebuoy's HTML reports in a real browser, offline, and checks them (docs/guide/report.md).

For every kind of report (simulate, sweep 1-D and 2-D, matrix, aep, pareto, optimize, study
paper, study controls) it runs the real program to write the report, opens the file in headless
Chromium (Debian's chromium + chromium-driver, driven by Debian's python3-selenium) with the network
unreachable, and checks:
  - no console message of level SEVERE (a JavaScript error, a failed load);
  - no request to the network (an http, https, ws or ftp URL);
  - the page's script drew every plot (<body data-wb-ready="N">, N = the number of plot divs,
    and no data-wb-error);
  - every plot has its traces, and every trace has data points (a DOM check on plotly's
    gd.data and on the SVG it drew);
  - a full-page screenshot is not blank: many distinct colours, a share of non-white pixels.
The screenshots are kept in --shots (default: a temporary folder) to be looked at.

  python3 tests/browser/check_reports.py --wavebuoy build/apps/wavebuoy/wavebuoy [--shots DIR]

Exit 0 when every report passes, 1 otherwise (each failure printed), 77 when Chromium,
ChromeDriver or Selenium is missing (ctest's SKIP_RETURN_CODE), except under CI=true, where a
missing browser is a failure (CI installs them: scripts/deps.sh).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

SKIP = 77


def find_browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def run(cmd, cwd):
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise RuntimeError("command failed (%d): %s\n%s" % (proc.returncode, " ".join(cmd), proc.stderr))
    return proc.stdout


def browser_driver(profile_dir):
    """Headless Chromium through ChromeDriver, offline (every host name fails to resolve), with
    the console and network logs kept (also used by scripts/gen_docs.py for its screenshots)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = find_browser()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--disable-quic", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--window-size=1280,900",
                 "--hide-scrollbars", "--user-data-dir=" + profile_dir,
                 "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE localhost"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def wait_drawn(driver, seconds=60):
    """Waits until the report's script has drawn every plot (or failed)."""
    from selenium.webdriver.support.ui import WebDriverWait

    WebDriverWait(driver, seconds).until(lambda d: d.execute_script(
        "return document.body && (document.body.hasAttribute('data-wb-ready') || "
        "document.body.hasAttribute('data-wb-error'))"))


def make_reports(wavebuoy, source_dir, work):
    """Runs wavebuoy to write one report of each kind; returns {name: path}."""
    ndbc = os.path.join(source_dir, "tests", "data", "ndbc", "41009h2021.txt")
    reports = {}

    def out(name):
        reports[name] = os.path.join(work, name + ".html")
        return reports[name]

    run([wavebuoy, "simulate", "--report", out("simulate")], work)
    # The same page from the files the command wrote.
    run([wavebuoy, "simulate", "--json", "--timeseries", "ts.csv"], work)
    with open(os.path.join(work, "s.json"), "w") as f:
        f.write(run([wavebuoy, "simulate", "--json"], work))
    run([wavebuoy, "report", "s.json", "ts.csv", "-o", out("simulate_from_files")], work)
    # An irregular sea, long enough that the time series is decimated.
    run([wavebuoy, "simulate", "--set", "wave.type=jonswap", "--set", "wave.hs=1.5",
         "--set", "wave.tp=7", "--duration", "600", "--output-dt", "0.01", "--report",
         out("simulate_irregular")], work)
    run([wavebuoy, "sweep", "--vary", "pto.gear_ratio=0.5:3:0.25", "-o", "sweep1.csv",
         "--report", out("sweep_1d")], work)
    run([wavebuoy, "sweep", "--vary", "pto.gear_ratio=0.5:3:0.5", "--vary", "pto.inertia=0.1:0.5:0.1",
         "-o", "sweep2.csv", "--report", out("sweep_2d")], work)
    run([wavebuoy, "matrix", "--hs", "0.5:2:0.5", "--te", "5:9:1", "--seeds", "1", "--duration", "300",
         "-o", "m.csv", "--report", out("matrix")], work)
    run([wavebuoy, "aep", "--ndbc", ndbc, "--matrix", "m.csv", "--report", out("aep")], work)
    run([wavebuoy, "pareto", "--param", "pto.gear_ratio=0.5:3", "--param", "pto.inertia=0.05:0.5",
         "--population", "8", "--generations", "4", "--report", out("pareto")], work)
    run([wavebuoy, "optimize", "--param", "pto.gear_ratio=0.5:3:0.5", "--param",
         "pto.inertia=0.1:0.5:0.2", "--method", "grid", "--report", out("optimize")], work)
    run([wavebuoy, "study", "paper", "--no-joint", "--max-evals", "60", "--out-dir", "study",
         "--report", out("study_paper")], work)
    run([wavebuoy, "study", "controls", "--quick", "--out-dir", "controls",
         "--report", out("study_controls")], work)
    return reports


PAGE_CHECK = """
const plots = Array.from(document.querySelectorAll('div.plot'));
const result = {ready: document.body.getAttribute('data-wb-ready'),
                error: document.body.getAttribute('data-wb-error'),
                plots: plots.length, problems: []};
plots.forEach(function (el) {
  if (!el.data || el.data.length === 0) { result.problems.push(el.id + ': no traces'); return; }
  el.data.forEach(function (tr, i) {
    const n = (tr.type === 'heatmap') ? (tr.z || []).length
            : Math.max((tr.x || []).length, (tr.y || []).length);
    if (!(n > 0)) result.problems.push(el.id + ': trace ' + i + ' (' + tr.type + ') has no data');
  });
  const drawn = el.querySelectorAll('.scatterlayer .trace, .barlayer .trace, .heatmaplayer .hm, image').length;
  if (drawn === 0) result.problems.push(el.id + ': plotly drew no trace into the SVG');
});
return result;
"""


def blank_problems(png_path):
    from PIL import Image  # Debian python3-pil

    with Image.open(png_path) as im:
        im = im.convert("RGB")
        small = im.resize((max(1, im.width // 4), max(1, im.height // 4)))
        pixels = list(small.getdata())
    colours = len(set(pixels))
    non_white = sum(1 for p in pixels if min(p) < 235) / float(len(pixels))
    problems = []
    if colours < 50:
        problems.append("screenshot has only %d colours" % colours)
    if non_white < 0.02:
        problems.append("screenshot is %.1f %% non-white" % (100 * non_white))
    return problems


def check(driver, name, path, shots):
    problems = []
    driver.get_log("browser")  # drop what an earlier page left
    driver.get("file://" + os.path.abspath(path))
    try:
        wait_drawn(driver)
    except Exception:  # a timeout: reported below with what the page says
        problems.append("the page's script did not finish within 60 s")
    state = driver.execute_script(PAGE_CHECK)
    if state["error"]:
        problems.append("data-wb-error: %s" % state["error"])
    if state["plots"] == 0:
        problems.append("no plots on the page")
    if state["ready"] != str(state["plots"]):
        problems.append("data-wb-ready = %s for %d plots" % (state["ready"], state["plots"]))
    problems += state["problems"]
    for entry in driver.get_log("browser"):
        if entry.get("level") == "SEVERE":
            problems.append("console: %s" % entry.get("message"))
    for entry in driver.get_log("performance"):
        try:
            message = json.loads(entry["message"])["message"]
        except (KeyError, ValueError):
            continue
        if message.get("method") == "Network.requestWillBeSent":
            url = message["params"]["request"]["url"]
            if url.split(":", 1)[0].lower() in ("http", "https", "ws", "wss", "ftp"):
                problems.append("network request: %s" % url)
    height = driver.execute_script("return Math.min(document.body.scrollHeight, 12000)")
    driver.set_window_size(1280, max(800, int(height)))
    shot = os.path.join(shots, name + ".png")
    driver.save_screenshot(shot)
    problems += blank_problems(shot)
    driver.set_window_size(1280, 900)
    return state["plots"], problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--wavebuoy", required=True)
    parser.add_argument("--source-dir", default=os.path.join(os.path.dirname(__file__), "..", ".."))
    parser.add_argument("--shots", default="")
    args = parser.parse_args()

    missing = 1 if os.environ.get("CI") == "true" else SKIP
    browser = find_browser()
    driver_path = shutil.which("chromedriver")
    try:
        import selenium  # noqa: F401
        import PIL  # noqa: F401
    except ImportError as e:
        print("SKIP: %s (apt-get install python3-selenium python3-pil)" % e)
        return missing
    if not browser or not driver_path:
        print("SKIP: no chromium/chromedriver (apt-get install chromium chromium-driver)")
        return missing

    work = tempfile.mkdtemp(prefix="wavebuoy-report-")
    shots = args.shots or os.path.join(work, "screenshots")
    os.makedirs(shots, exist_ok=True)
    try:
        start = time.monotonic()
        reports = make_reports(os.path.abspath(args.wavebuoy), os.path.abspath(args.source_dir), work)
        print("wrote %d reports in %.1f s" % (len(reports), time.monotonic() - start))
        driver = browser_driver(os.path.join(work, "profile"))
        failures = 0
        try:
            for name, path in reports.items():
                start = time.monotonic()
                plots, problems = check(driver, name, path, shots)
                size = os.path.getsize(path) / 1e6
                line = "%-20s %d plots, %.1f MB, %.1f s" % (name, plots, size, time.monotonic() - start)
                if problems:
                    failures += 1
                    print("FAIL " + line)
                    for p in problems:
                        print("     - " + p)
                else:
                    print("ok   " + line)
        finally:
            driver.quit()
        print("screenshots: %s" % shots)
        print("%d passed, %d failed" % (len(reports) - failures, failures))
        return 1 if failures else 0
    finally:
        if args.shots:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
