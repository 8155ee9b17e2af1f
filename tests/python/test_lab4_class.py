"""Grading a class (issue 42): `osclab check lab4 --class SUBMISSIONS` checks every submission,
J at a time, into one CSV of items by student -- a submission that does not load is a row saying
so -- and the same table in shards merged (as GNU parallel or a Slurm array runs them)."""
import csv
import os
import shutil
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
SOLUTION = os.path.join(HERE, "..", "lab4", "solution", "lab4.py")


def test_a_class_is_one_table_whole_and_in_shards(osclab_binary, tmp_path):
    subs = tmp_path / "submissions"
    for name in ["ada", "bob", "cy"]:
        r = subprocess.run([osclab_binary, "lab4", "init", str(subs / name), "--python"],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    shutil.copy(SOLUTION, subs / "ada" / "lab4.py")              # the reference solution
    (subs / "cy" / "lab4.py").write_text("import nosuchmodule\n")  # does not load; bob: the stub
    flags = ["--pairs", "0", "--no-experiments"]
    whole = subprocess.run([osclab_binary, "check", "lab4", "--class", str(subs), "--out",
                            str(tmp_path / "whole"), "--jobs", "2", *flags],
                           capture_output=True, text=True, timeout=1200)
    assert whole.returncode == 0, whole.stdout + whole.stderr
    rows = list(csv.reader(open(tmp_path / "whole" / "class.csv")))
    assert rows[0][:5] == ["student", "status", "passed", "failed", "opdynamics.regular"]
    ada, bob, cy = rows[1:]
    assert ada[:4] == ["ada", "graded", "12", "0"] and set(ada[4:]) == {"pass"}
    assert bob[:4] == ["bob", "graded", "0", "12"] and set(bob[4:]) == {"FAIL"}
    assert cy[0] == "cy" and cy[1].startswith("does not build or load") and "nosuchmodule" in cy[1]
    # in two shards, then merged: the same table
    for shard in ["0/2", "1/2"]:
        r = subprocess.run([osclab_binary, "check", "lab4", "--class", str(subs), "--out",
                            str(tmp_path / "shards"), "--shard", shard, *flags],
                           capture_output=True, text=True, timeout=1200)
        assert r.returncode == 0, r.stderr
    merged = subprocess.run([osclab_binary, "check", "lab4", "--class", str(subs), "--out",
                             str(tmp_path / "shards"), "--merge"], capture_output=True, text=True)
    assert merged.returncode == 0, merged.stderr
    assert (tmp_path / "shards" / "class.csv").read_text() == \
        (tmp_path / "whole" / "class.csv").read_text()
