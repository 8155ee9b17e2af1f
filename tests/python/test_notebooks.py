"""Every notebook in examples/notebooks runs top to bottom (nbclient, Debian's ipykernel), and
what it prints and writes equals the C++ study's for the same runs."""
import csv
import json
from html import unescape as html_unescape
import re
import shutil
import glob
import os
import subprocess

import nbformat
import pytest
from nbclient import NotebookClient

HERE = os.path.dirname(os.path.abspath(__file__))
NOTEBOOKS = os.path.join(HERE, "..", "..", "examples", "notebooks")
APPS = os.path.dirname(os.environ.get("OSCLAB_BINARY", ""))


def execute(name, env, cwd):
    nb = nbformat.read(os.path.join(NOTEBOOKS, name), as_version=4)
    old = dict(os.environ)
    os.environ.update(env)  # the kernel inherits the environment
    try:
        NotebookClient(nb, timeout=600, kernel_name="python3",
                       resources={"metadata": {"path": str(cwd)}}).execute()
    finally:
        os.environ.clear()
        os.environ.update(old)
    return nb


def printed(nb):
    return "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.get("outputs", []) if o.get("output_type") == "stream")


def test_every_notebook_is_tested():
    assert sorted(os.path.basename(p) for p in glob.glob(os.path.join(NOTEBOOKS, "*.ipynb"))) == \
        ["fr3_impedance.ipynb", "fr3_redundancy.ipynb", "lab4_experiment1.ipynb"]


@pytest.fixture(scope="module")
def lab4_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    subprocess.run([os.path.join(APPS, "study_lab4"), "--quick", "--out", str(out)], check=True,
                   capture_output=True)
    return out


def test_lab4_notebook_equals_the_study(lab4_study, tmp_path):
    runs = tmp_path / "runs"
    nb = execute("lab4_experiment1.ipynb",
                 {"OSCLAB_QUICK": "1", "OSCLAB_NOTEBOOK_OUT": str(runs)}, tmp_path)
    # The gather files: the study's, byte for byte.
    for c in ["ngoto", "goto", "ntrack", "track", "xtrack"]:
        ours = (runs / f"exp1_{c}.csv").read_bytes()
        assert ours == (lab4_study / "runs" / f"exp1_{c}.csv").read_bytes(), c
    # The printed table: the study's exp1_motion columns, to the digits it prints.
    lines = [l.split() for l in printed(nb).splitlines()]
    rows = {l[0]: l[1:] for l in lines if l and l[0] in ("ngoto", "goto", "ntrack", "track",
                                                          "xtrack")}
    assert len(rows) == 5
    with open(lab4_study / "exp1_motion.csv") as f:
        # "xtrack (ran as jtrack)": the study names what xtrack ran; "+ feed-forward" rows
        # are other runs.
        study = {r["run"].split(" (")[0]: r for r in csv.DictReader(f)}
    names = ["peak speed (m/s)", "peak accel. (m/s^2)", "peak ang. speed (rad/s)",
             "max distance from line A-B (m)"]
    for run, values in rows.items():
        assert values == [study[run][n] for n in names], run
    # And the figure was drawn.
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if "image/png" in o.get("data", {})]
    assert len(images) == 1


@pytest.fixture(scope="module")
def redundancy_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("redundancy")
    subprocess.run([os.path.join(APPS, "study_redundancy"), "--quick", "--out", str(out)],
                   check=True, capture_output=True)
    return out


def chromium_dom(page, tmp_path):
    """The DOM of `page` after its scripts ran, in Debian's headless chromium (WebGL through
    SwiftShader, no network), as tests/support/Browser.h loads the study reports."""
    chromium = os.environ.get("OSCLAB_CHROMIUM") or shutil.which("chromium")
    if not chromium:
        pytest.fail("chromium is not installed (bash scripts/setup.sh installs it)")
    out = subprocess.run(
        ["timeout", "120", chromium, "--headless=new", "--no-sandbox",
         "--enable-unsafe-swiftshader", "--no-first-run", "--disable-background-networking",
         "--host-resolver-rules=MAP * ~NOTFOUND", f"--user-data-dir={tmp_path}/profile",
         "--virtual-time-budget=10000", "--dump-dom", "file://" + str(page)],
        capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout


def test_fr3_notebook_equals_the_study_and_its_view_draws(redundancy_study, tmp_path):
    runs = tmp_path / "runs"
    nb = execute("fr3_redundancy.ipynb",
                 {"OSCLAB_QUICK": "1", "OSCLAB_NOTEBOOK_OUT": str(runs)}, tmp_path)
    for variant in ["posture", "none"]:
        ours = (runs / variant / "fr3_track.csv").read_bytes()
        assert ours == (redundancy_study / "runs" / variant / "fr3_track.csv").read_bytes()
    # The printed table: the study's joints table, track rows, to its digits.
    with open(redundancy_study / "table_fr3_joints.csv") as f:
        study = {r["variant"]: r for r in csv.DictReader(f) if r["controller"] == "track"}
    names = ["|q_end - q_0| (rad)", "joint path, integral of |dq/dt| (rad)",
             "peak self-motion (rad/s)", "final self-motion (rad/s)"]
    checked = 0
    for line in printed(nb).splitlines():
        words = line.split()
        if words and words[0] in ("posture", "none"):
            title = line.split("   ")[-1].strip()
            assert words[1:5] == [study[title][n] for n in names], line
            checked += 1
    assert checked == 2
    # Exported to HTML, the inline 3-D view draws in a real browser.
    from nbconvert import HTMLExporter
    html, _ = HTMLExporter().from_notebook_node(nb)
    page = tmp_path / "fr3_redundancy.html"
    page.write_text(html)
    dom = chromium_dom(page, tmp_path)
    root = re.search(r"<html[^>]*>", dom).group(0)  # the viewer's record of the page
    assert 'data-views="1"' in root, "the viewer did not start: " + root
    assert "data-view-error" not in root, root
    view = re.search(r'<div[^>]*class="osclab-view"[^>]*>', dom)
    assert view and 'data-ready="1"' in view.group(0), "the view was not drawn"
    # The arms changed pixels of the canvas, and a tip is drawn inside it for each of the two runs.
    assert int(re.search(r'data-arm-pixels="(\d+)"', view.group(0)).group(1)) > 100
    tips = json.loads(html_unescape(re.search(r'data-tip-pixel="([^"]*)"', view.group(0)).group(1)))
    width, height = map(int, re.search(r'data-canvas="(\d+)x(\d+)"', view.group(0)).groups())
    assert len(tips) == 2 and all(0 <= x < width and 0 <= y < height for x, y in tips), tips


def test_impedance_notebook_prints_what_its_gather_files_hold(tmp_path):
    """The impedance notebook (a controller of one's own against track, issue 41): its table
    recomputed from its gather files with csv and math alone, the Python and C++ impedance laws
    agreeing (two implementations of one law), each run's mode column naming its law."""
    import math
    runs = tmp_path / "runs"
    plugins = os.environ.get("OSCLAB_PLUGINS", "")
    assert os.path.exists(os.path.join(plugins, "libimpedance.so")), "ctest sets OSCLAB_PLUGINS"
    nb = execute("fr3_impedance.ipynb",
                 {"OSCLAB_NOTEBOOK_OUT": str(runs), "OSCLAB_PLUGINS": plugins,
                  "OSCLAB_EXAMPLES": os.path.join(HERE, "..", "..", "examples", "python")},
                 tmp_path)
    out = printed(nb)
    for name in ["track", "pyimpedance", "cimpedance"]:
        with open(runs / f"{name}.csv") as f:
            rows = list(csv.DictReader(f))
        assert rows[10]["mode"] == name
        e = [math.dist((float(r["x"]), float(r["y"]), float(r["z"])),
                       (float(r["xd"]), float(r["yd"]), float(r["zd"]))) for r in rows]
        tau = max(abs(float(r[k])) for r in rows for k in r if re.fullmatch(r"tau\d+", k))
        rms = 1000 * math.sqrt(sum(x * x for x in e) / len(e))
        line = re.search(rf"^{name}\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)$", out, re.M)
        assert line, out
        printed_values = [float(v) for v in line.groups()]
        assert printed_values == pytest.approx(
            [round(rms, 3), round(1000 * max(e), 3), round(1000 * e[-1], 3), round(tau, 2)],
            abs=1.5e-3), name
    diff = float(re.search(r"largest joint difference (\S+) rad", out).group(1))
    assert diff < 1e-8, diff
    assert (runs / "impedance_vs_track.png").stat().st_size > 10000
