"""Grading a class (issue 42): `osclab check lab4 --class SUBMISSIONS` checks every submission,
J at a time, into one CSV of items by student -- a submission that does not load is a row saying
so -- and the same table in shards merged (as GNU parallel or a Slurm array runs them)."""
import csv
import os
import shutil
import subprocess
import time

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOLUTION = os.path.join(HERE, "..", "lab4", "solution", "lab4.py")
SLURM = os.path.join(HERE, "..", "..", "scripts", "slurm")


def class_of_three(osclab_binary, root):
    """ada: the reference solution; bob: the stub; cy: does not load."""
    subs = root / "submissions"
    for name in ["ada", "bob", "cy"]:
        r = subprocess.run([osclab_binary, "lab4", "init", str(subs / name), "--python"],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    shutil.copy(SOLUTION, subs / "ada" / "lab4.py")
    (subs / "cy" / "lab4.py").write_text("import nosuchmodule\n")
    return subs


def test_a_class_is_one_table_whole_and_in_shards(osclab_binary, tmp_path):
    subs = class_of_three(osclab_binary, tmp_path)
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


def wait_for_job(env, job, timeout):
    until = time.monotonic() + timeout
    state = "UNKNOWN"
    while time.monotonic() < until:
        out = subprocess.run(["scontrol", "show", "job", "-o", job], env=env,
                             capture_output=True, text=True).stdout
        state = out.split("JobState=", 1)[1].split()[0] if "JobState=" in out else "UNKNOWN"
        if state not in ("PENDING", "RUNNING", "COMPLETING", "CONFIGURING"):
            return state
        time.sleep(0.5)
    return state


def test_a_class_on_gnu_parallel_and_on_a_slurm_array_is_the_same_table(osclab_binary, tmp_path):
    """docs/teaching.md's two ways of grading a class on many cores: GNU parallel over the shards,
    and scripts/slurm/check-class.sh (a job array and its merge job) on a loopback Slurm cluster.
    Each gives class.csv byte for byte as the run in one piece."""
    subs = class_of_three(osclab_binary, tmp_path)
    flags = ["--items", "opdynamics.regular,nhold", "--pairs", "0", "--no-experiments"]
    whole = subprocess.run([osclab_binary, "check", "lab4", "--class", str(subs), "--out",
                            str(tmp_path / "whole"), *flags],
                           capture_output=True, text=True, timeout=900)
    assert whole.returncode == 0, whole.stdout + whole.stderr
    table = (tmp_path / "whole" / "class.csv").read_text()
    rows = list(csv.reader(table.splitlines()))
    assert [r[:2] for r in rows[1:3]] == [["ada", "graded"], ["bob", "graded"]], table
    assert rows[1][2:4] == ["2", "0"] and rows[2][2:4] == ["0", "2"], table
    skipped = []

    if shutil.which("parallel"):
        out = tmp_path / "parallel"
        line = (f"parallel --will-cite {osclab_binary} check lab4 --class {subs} --out {out} "
                f"--shard {{}}/2 {' '.join(flags)} ::: 0 1 && "
                f"{osclab_binary} check lab4 --class {subs} --out {out} --merge")
        r = subprocess.run(["bash", "-c", line], capture_output=True, text=True, timeout=900)
        assert r.returncode == 0, r.stdout + r.stderr
        assert (out / "class.csv").read_text() == table
    else:
        skipped.append("GNU parallel is not installed (scripts/setup.sh installs it)")

    cluster = tmp_path / "cluster"
    if os.environ.get("OSCLAB_TEST_CLUSTER", "1") == "0":
        skipped.append("the cluster tests are off (-DOSCLAB_TEST_CLUSTER=OFF)")
        start = None
    else:
        start = subprocess.run(["bash", os.path.join(SLURM, "loopback-cluster.sh"), "start",
                                str(cluster)], capture_output=True, text=True, timeout=120)
    if start is None:
        pass
    elif start.returncode != 0:
        skipped.append("Slurm: the loopback cluster did not start: " +
                       (start.stderr.splitlines() or ["?"])[0])
    else:
        try:
            env = dict(os.environ, SLURM_CONF=str(cluster / "slurm.conf"), OSCLAB=osclab_binary)
            submit = [os.path.join(SLURM, "check-class.sh"), str(subs)]
            # bad arguments: one line, exit 2, nothing submitted
            for bad, said in [([str(tmp_path / "pct%j"), "2"], "a path with %"),
                              ([str(tmp_path / "slurm"), "0"], "not a whole number"),
                              ([str(tmp_path / "slurm"), "2", "--shard", "0/2"], "this script's")]:
                r = subprocess.run(submit + bad, env=env, capture_output=True, text=True)
                assert r.returncode == 2 and said in r.stderr and r.stderr.count("\n") == 1, \
                    r.stderr
            assert not (tmp_path / "pct%j").exists()
            out = tmp_path / "slurm"
            r = subprocess.run(submit + [str(out), "2", *flags], env=env, capture_output=True,
                               text=True, timeout=60)
            assert r.returncode == 0, r.stdout + r.stderr
            jobs = dict(line.split() for line in r.stdout.splitlines())
            assert wait_for_job(env, jobs["merge"], 900) == "COMPLETED", \
                [p.read_text() for p in out.glob("slurm-*.out")]
            assert (out / "class.csv").read_text() == table
            tasks = sorted(out.glob(f"slurm-{jobs['array']}_*.out"))
            assert len(tasks) == 2, list(out.iterdir())
        finally:
            subprocess.run(["bash", os.path.join(SLURM, "loopback-cluster.sh"), "stop",
                            str(cluster)], capture_output=True, timeout=120)
    if skipped:
        pytest.skip("; ".join(skipped))
