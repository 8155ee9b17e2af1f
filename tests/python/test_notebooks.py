"""Every notebook in examples/notebooks runs top to bottom (nbclient, Debian's ipykernel), and
what it prints and writes equals the C++ study's for the same runs."""
import csv
import glob
import os
import subprocess

import nbformat
import pytest
from nbclient import NotebookClient

HERE = os.path.dirname(os.path.abspath(__file__))
NOTEBOOKS = os.path.join(HERE, "..", "..", "examples", "notebooks")
STUDY_LAB4 = os.path.join(os.path.dirname(os.environ.get("OSCLAB_BINARY", "")), "study_lab4")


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
        ["lab4_experiment1.ipynb"]


@pytest.fixture(scope="module")
def lab4_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    subprocess.run([STUDY_LAB4, "--quick", "--out", str(out)], check=True, capture_output=True)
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
