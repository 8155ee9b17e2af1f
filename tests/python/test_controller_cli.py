"""Python controllers on osclab's command line (issue 41): `--controllers MODULE.py` (and a sweep
spec's `controllers:` naming one) in the C++ programs, which hand the command line to
/usr/bin/python3. The lab's track written in Python gives the built-in track's sweep table byte
for byte, whole, in shards and with --jobs 2, and the same robustness-study table; a controller
that never returns is ended by the case's timeout; a run reruns with its module and a changed
module is refused; a module that is not one is one line."""
import os
import signal
import subprocess
import textwrap
import time

import pytest

MODULE = textwrap.dedent('''\
    """The lab's track in Python (a user's controller module)."""
    import numpy as np

    import osclab


    class LabTrack(osclab.Controller):
        arguments = "pose"
        help = "the lab's track, in Python"

        def start(self, start):
            self.spline = start.spline()
            self.end = start.now.t + self.spline.duration
            self.p = start.parameters

        def torques(self, input):
            s = self.spline.evaluate(input.t)
            x_d = s["x"]
            F = osclab.pd_force(self.p.representation, input.pose(x_d[3:]), input.twist, x_d,
                                s["twist"], np.zeros(6), self.p.kp, self.p.kv)
            return input.op_dynamics(F)

        def desired(self, t):
            s = self.spline.evaluate(t)
            return {"x": s["x"], "twist": s["twist"], "end_time": self.end}


    class Forever(osclab.Controller):
        """Holds under gravity compensation, then never returns."""

        def torques(self, input):
            if input.t >= 0.05:
                print("looping", flush=True)
                while True:
                    pass
            return input.G


    def osclab_controllers():
        return {"pytrack": LabTrack(), "forever": Forever()}
''')

SCRIPT = "startgather t.csv 100\nwait 1.2\nstopgather\n"


def spec_text(command, controllers):
    return (f"script: track.osc\n{controllers}keep_gather: true\n"
            "parameters:\n  - {name: x, values: [0.8, 0.9]}\n"
            "  - {name: kp, values: [100, 400]}\n"
            'lines: ["torqlim off", "setx 0.4 0.2 0.7 0.8 0 0.6 0", "kp {kp} op",\n'
            f'        "{command} {{x}} -0.2 -0.1 0.5 0.5 0.5 0.5"]\n')


@pytest.fixture
def project(tmp_path):
    (tmp_path / "mytrack.py").write_text(MODULE)
    (tmp_path / "track.osc").write_text(SCRIPT)
    return tmp_path


def run(args, timeout=600, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kwargs)


def test_a_sweep_of_a_python_controller_is_the_built_ins_table_however_it_runs(
        osclab_binary, project):
    (project / "mine.yaml").write_text(spec_text("pytrack", "controllers: [mytrack.py]\n"))
    (project / "builtin.yaml").write_text(spec_text("track", ""))
    sweep = lambda spec, *args: run([osclab_binary, "sweep", str(project / spec), *args])
    built_in = sweep("builtin.yaml", "--out", str(project / "builtin"))
    assert built_in.returncode == 0, built_in.stderr
    table = (project / "builtin" / "table.csv").read_text()
    assert table.count("\n") == 5 and ",error," not in table, table
    whole = sweep("mine.yaml", "--out", str(project / "whole"))
    assert whole.returncode == 0, whole.stderr
    assert (project / "whole" / "table.csv").read_text() == table
    gather = (project / "whole" / "runs" / "case-00003" / "t.csv").read_text()
    assert ",pytrack," in gather
    for k in range(2):
        shard = sweep("mine.yaml", "--out", str(project / "shards"), "--shard", f"{k}/2")
        assert shard.returncode == 0, shard.stderr
    merged = run([osclab_binary, "sweep", "merge", str(project / "shards"), "--out",
                  str(project / "shards.csv")])
    assert merged.returncode == 0, merged.stderr
    assert (project / "shards.csv").read_text() == table
    jobs = sweep("mine.yaml", "--out", str(project / "jobs"), "--jobs", "2")
    assert jobs.returncode == 0, jobs.stderr
    assert (project / "jobs" / "table.csv").read_text() == table
    # the module given on the command line instead of in the spec: the same
    (project / "given.yaml").write_text(spec_text("pytrack", ""))
    given = sweep("given.yaml", "--out", str(project / "given"), "--controllers",
                  str(project / "mytrack.py"))
    assert given.returncode == 0, given.stderr
    assert (project / "given" / "table.csv").read_text() == table


def test_a_python_controller_that_never_returns_ends_at_its_cases_timeout(osclab_binary,
                                                                          project):
    (project / "forever.osc").write_text("startgather f.csv 100\nforever\nwait 5\nstopgather\n")
    (project / "forever.yaml").write_text(
        "script: forever.osc\ncontrollers: [mytrack.py]\nkeep_gather: true\n"
        "parameters:\n  - {name: kp, values: [100, 400]}\nlines: [\"kp {kp} op\"]\n")
    started = time.monotonic()
    r = run([osclab_binary, "sweep", str(project / "forever.yaml"), "--out",
             str(project / "out"), "--jobs", "2", "--case-timeout", "2"], timeout=120)
    took = time.monotonic() - started
    assert r.returncode == 1, r.stderr
    rows = (project / "out" / "table.csv").read_text().splitlines()
    assert len(rows) == 3 and all("timed out after 2 s" in row for row in rows[1:]), rows
    print(f"two cases that never return, ended by their 2 s timeout: the sweep took {took:.1f} s")
    # The call was ended (KeyboardInterrupt raised in it), not abandoned on its thread: each run
    # stopped where the controller looped, its gather file closed whole.
    for case in ("case-00000", "case-00001"):
        lines = (project / "out" / "runs" / case / "f.csv").read_text().splitlines()
        width = len(lines[0].split(","))
        assert len(lines) > 3 and all(len(l.split(",")) == width for l in lines), case
        assert abs(float(lines[-1].split(",")[0]) - 0.05) <= 0.01, lines[-1]


def test_a_run_with_a_python_module_reruns_and_a_changed_module_is_refused(osclab_binary,
                                                                           project):
    (project / "run.osc").write_text(
        "torqlim off\nsetx 0.4 0.2 0.7 0.8 0 0.6 0\nstartgather r.csv 100\n"
        "pytrack 0.9 -0.2 -0.1 0.5 0.5 0.5 0.5\nwait 1\nstatus\nstopgather\n")
    module = str(project / "mytrack.py")
    r = run([osclab_binary, "run", str(project / "run.osc"), "--out", str(project / "out"),
             "--controllers", module])
    assert r.returncode == 0, r.stderr
    assert "mode pytrack (a controller of one's own: Python mytrack.LabTrack" in r.stdout, r.stdout
    sidecar = str(project / "out" / "r.csv.json")
    again = run([osclab_binary, "rerun", sidecar, "--out", str(project / "again"),
                 "--controllers", module])
    assert again.returncode == 0, again.stderr
    assert (project / "again" / "r.csv").read_bytes() == (project / "out" / "r.csv").read_bytes()
    # no module given: refused, nothing run (a sidecar loads no code by itself)
    bare = run([osclab_binary, "rerun", sidecar, "--out", str(project / "bare")])
    assert bare.returncode == 2 and bare.stderr.count("\n") == 1, bare.stderr
    assert "--controllers MODULE.py" in bare.stderr
    # a module of the same name, changed: refused
    other = project / "other"
    other.mkdir()
    (other / "mytrack.py").write_text(MODULE.replace("self.p.kp, self.p.kv", "self.p.kp, 0"))
    changed = run([osclab_binary, "rerun", sidecar, "--out", str(project / "changed"),
                   "--controllers", str(other / "mytrack.py")])
    assert changed.returncode == 2 and changed.stderr.count("\n") == 1, changed.stderr
    assert not (project / "changed" / "r.csv").exists()


def test_ctrl_c_ends_a_python_controller_that_never_returns_as_a_built_in_run_ends(
        osclab_binary, project):
    (project / "forever.osc").write_text("startgather f.csv 100\nforever\nwait 30\nstopgather\n")
    p = subprocess.Popen([osclab_binary, "run", str(project / "forever.osc"), "--out",
                          str(project / "out"), "--controllers", str(project / "mytrack.py")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "looping"
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    # as Ctrl-C ends a built-in run: exit 1, "interrupted at t = ...", the gather file whole
    assert p.returncode == 1, err
    assert err.count("\n") == 1 and "interrupted at t = 0.05 s" in err, err
    lines = (project / "out" / "f.csv").read_text().splitlines()
    assert len(lines) > 3 and all(len(l.split(",")) == len(lines[0].split(",")) for l in lines)


@pytest.mark.parametrize("source,said", [
    ("import nosuchmodule\n", "importing it raised ModuleNotFoundError"),
    ("x = 1\n", "defines no osclab_controllers()"),
    ("def osclab_controllers():\n    return [1]\n", "returned a list, expected a dict"),
    ("def osclab_controllers():\n    return {'m': object()}\n", "has no torques(input)"),
    ("def osclab_controllers():\n    return {'track': object()}\n", "track"),
])
def test_a_module_that_is_not_a_controller_module_is_one_line(osclab_binary, tmp_path, source,
                                                               said):
    (tmp_path / "bad.py").write_text(source)
    (tmp_path / "s.osc").write_text("wait 0.01\n")
    r = run([osclab_binary, "run", str(tmp_path / "s.osc"), "--out", str(tmp_path / "out"),
             "--controllers", str(tmp_path / "bad.py")])
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and said in r.stderr, r.stderr
    assert str(tmp_path / "bad.py") in r.stderr


def test_the_robustness_study_runs_a_python_controller_beside_the_built_ins(osclab_binary,
                                                                             project):
    study = os.path.join(os.path.dirname(osclab_binary), "study_robustness")
    out = project / "robustness"
    started = time.monotonic()
    r = run([study, "--quick", "--jobs", "2", "--out", str(out), "--controllers",
             str(project / "mytrack.py"), "--controller", "pytrack"], timeout=1200)
    print(f"study_robustness --quick with a Python track: {time.monotonic() - started:.0f} s")
    assert r.returncode == 0, r.stderr[-2000:]
    mine = (out / "sweeps" / "puma_pytrack" / "table.csv").read_text()
    assert mine == (out / "sweeps" / "puma_track" / "table.csv").read_text()
    assert "kit PUMA 560, pytrack" in (out / "report.md").read_text()
    assert (out / "plots" / "heat_puma_pytrack.dat").exists()
    spec = (out / "specs" / "puma_pytrack.yaml").read_text()
    assert str(project / "mytrack.py") in spec
