"""Controllers of one's own in Python (issue 41): the lab's track written in Python on the input's
views gives the built-in's gather file byte for byte (every column but the mode's name); the
views are read-only and share osclab's memory; an exception a controller raises stops the run
with that exception, the recording whole; NaN and a wrong shape are one line naming the
controller and the tick; Ctrl-C stops a controller that never returns; Session.step drives the
plant as the controller it replaces."""
import hashlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import traceback

import numpy as np
import pytest

import osclab

A = osclab.Pose([0.4, 0.2, 0.7], [0.8, 0, 0.6, 0], "quaternion")
B = osclab.Pose([0.9, -0.2, -0.1], [0.5, 0.5, 0.5, 0.5], "quaternion")


class LabTrack(osclab.Controller):
    """The lab's track, as a student writes it: F = -kp E+(x - x_d) - kv (v - v_d) along the
    operational spline, Gamma = OpDynamics(F) (dynamic) or J^T F + G."""

    arguments = "pose"

    def __init__(self, dynamic=True):
        self.dynamic = dynamic

    def start(self, start):
        self.spline = start.spline()
        self.end = start.now.t + self.spline.duration
        self.p = start.parameters

    def torques(self, input):
        s = self.spline.evaluate(input.t)
        x_d = s["x"]
        x = input.pose(x_d[3:])
        F = osclab.pd_force(self.p.representation, x, input.twist, x_d, s["twist"],
                            np.zeros(6), self.p.kp, self.p.kv)
        if self.dynamic:
            return input.op_dynamics(F)
        return input.J.T @ F + input.G

    def desired(self, t):
        s = self.spline.evaluate(t)
        return {"x": s["x"], "twist": s["twist"], "end_time": self.end}


def lab_track_run(path, controller=None, dynamic=True, seconds=3.0):
    s = osclab.Session()
    s.set_torque_limits(False)
    s.set_x(A)
    rec = osclab.Recorder(s, str(path), 200, True)
    s.attach(rec)
    if controller is None:
        s.track(B, "dynamic" if dynamic else "non-dynamic")
    else:
        s.add_controller("pytrack", controller)
        s.start_controller("pytrack", B)
    s.run(seconds)
    s.detach(rec)
    return s


def without_mode(path):
    lines = path.read_text().splitlines()
    mode = lines[0].split(",").index("mode")
    return [",".join(c for i, c in enumerate(l.split(",")) if i != mode) for l in lines]


@pytest.mark.parametrize("dynamic", [True, False])
def test_the_labs_track_in_python_is_the_built_in_byte_for_byte(tmp_path, dynamic):
    built_in, mine = tmp_path / "builtin.csv", tmp_path / "mine.csv"
    lab_track_run(built_in, None, dynamic)
    s = lab_track_run(mine, LabTrack(dynamic), dynamic)
    a, b = without_mode(built_in), without_mode(mine)
    assert len(a) > 600
    if dynamic:
        # Every operation is the C++ one (pd_force, op_dynamics): the same doubles.
        assert a == b, "the Python track's gather file differs from the built-in's"
    else:
        # J^T F + G in numpy sums in another order than Eigen's product (BLAS against Eigen's
        # packets): the torques differ in their last bits, and the motion by the integrator's
        # response to that. Every value agrees to 1e-9 of its column's scale.
        x, y = (np.array([[float(v) for v in l.split(",")] for l in f[1:]]) for f in (a, b))
        scale = np.maximum(np.abs(x).max(axis=0), 1e-3)
        worst = (np.abs(x - y) / scale).max()
        print(f"ntrack in numpy against the built-in: largest difference {worst:.2e} of scale")
        assert worst < 1e-9, worst
    lines = mine.read_text().splitlines()
    assert lines[5].split(",")[lines[0].split(",").index("mode")] == "pytrack"
    # status and the sidecar name it and where its code is
    assert "mode pytrack (a controller of one's own: Python test_controller.LabTrack" in s.status()
    side = json.loads((tmp_path / "mine.csv.json").read_text())
    (c,) = side["controllers"]
    assert c["kind"] == "python" and c["class"] == "test_controller.LabTrack"
    assert c["file"] == os.path.abspath(__file__)
    assert c["sha256"] == hashlib.sha256(open(__file__, "rb").read()).hexdigest()
    assert json.loads(c["arguments"]) == {"args": [dynamic], "kwargs": {}}


def test_the_inputs_arrays_are_read_only_views_on_osclabs_memory():
    seen = {}

    class Look(osclab.Controller):
        def torques(self, input):
            J1, J2 = input.J, input.J
            seen["shares"] = np.shares_memory(J1, J2) and np.shares_memory(input.M, input.M)
            seen["writeable"] = [a.flags.writeable for a in (input.q, input.J, input.M,
                                                              input.Lambda, input.G)]
            seen["shapes"] = (input.J.shape, input.M.shape, input.Lambda.shape, input.Jbar.shape)
            # the views agree with the quantities computed apart, at this state
            q = osclab.quantities(osclab.load_model(osclab.default_model_path()),
                                  np.array(input.q), np.array(input.dq))
            seen["agree"] = max(np.abs(q["J"] - input.J).max(), np.abs(q["M"] - input.M).max(),
                                np.abs(q["Lambda"] - input.Lambda).max() / 100,
                                np.abs(q["G"] - input.G).max())
            seen["kept"] = input
            return np.array(input.G)

    s = osclab.Session()
    s.set_q(np.array([0.1, -0.5, 0.4, 0.2, 0.6, 0.1]))
    s.add_controller("look", Look())
    s.start_controller("look")
    s.run(0.002)
    assert seen["shares"] is True
    assert seen["writeable"] == [False] * 5
    assert seen["shapes"] == ((6, 6), (6, 6), (6, 6), (6, 6))
    assert seen["agree"] < 1e-9
    with pytest.raises(osclab.Error, match="valid only during the call"):
        seen["kept"].J  # noqa: B018


def faulty_session(path, how):
    class Faulty(osclab.Controller):
        def torques(self, input):
            if input.t < 0.05:
                return input.G
            if how == "raise":
                raise ZeroDivisionError("my law broke")
            if how == "nan":
                tau = np.array(input.G)
                tau[2] = np.nan
                return tau
            if how == "shape":
                return np.zeros(3)
            if how == "none":
                return None

    s = osclab.Session()
    rec = osclab.Recorder(s, str(path), 100, True)
    s.attach(rec)
    s.add_controller("faulty", Faulty())
    s.start_controller("faulty")
    return s, rec


@pytest.mark.parametrize("how,said", [("nan", "torque 3 is NaN"),
                                      ("shape", "has the shape (3,), expected (6,)"),
                                      ("none", "returned None, expected 6 torques")])
def test_nan_or_a_wrong_shape_is_one_line_naming_the_controller_and_the_tick(tmp_path, how, said):
    s, rec = faulty_session(tmp_path / "f.csv", how)
    with pytest.raises(osclab.SimulationError) as e:
        s.run(0.2)
    m = str(e.value)
    assert "faulty (Python test_controller." in m and "Faulty (" in m, m
    assert "at t = 0.05" in m and said in m, m
    assert "\n" not in m
    s.detach(rec)
    assert abs(s.time - 0.05) < 1e-9
    lines = (tmp_path / "f.csv").read_text().splitlines()
    assert len(lines) > 4 and all(len(l.split(",")) == len(lines[0].split(",")) for l in lines)
    side = json.loads((tmp_path / "f.csv.json").read_text())
    assert side["gather"]["complete"] is True


def test_an_exception_the_controller_raises_stops_the_run_with_that_exception(tmp_path):
    s, rec = faulty_session(tmp_path / "f.csv", "raise")
    with pytest.raises(ZeroDivisionError, match="my law broke") as e:
        s.run(0.2)
    notes = getattr(e.value, "__notes__", [])
    assert any("faulty" in n and "at t = 0.05" in n for n in notes), notes
    # the traceback reaches the controller's line
    assert any(f.name == "torques" for f in traceback.extract_tb(e.value.__traceback__))
    s.detach(rec)
    assert abs(s.time - 0.05) < 1e-9
    # the session carries on: another mode runs
    s.hold()
    s.run(0.01)
    # the log says why the run ended
    log = s.command_log()
    assert any("my law broke" in c["error"] for c in log), log


def test_ctrl_c_stops_a_controller_that_never_returns(tmp_path):
    path = tmp_path / "loop.csv"
    code = textwrap.dedent(f"""
        import sys, osclab
        class Forever(osclab.Controller):
            def torques(self, input):
                if input.t >= 0.05:
                    print("looping", flush=True)
                    while True:
                        pass
                return input.G
        s = osclab.Session()
        rec = osclab.Recorder(s, {str(path)!r}, 100)
        s.attach(rec)
        s.add_controller("forever", Forever())
        s.start_controller("forever")
        try:
            s.run(10)
        except KeyboardInterrupt as e:
            print("interrupted", s.time, flush=True)
            s.detach(rec)
            s.hold()
            s.run(0.01)
            print("carried on", flush=True)
            sys.exit(0)
        sys.exit(3)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "looping"
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 0, out
    words = out.split()
    assert words[0] == "interrupted" and abs(float(words[1]) - 0.05) < 1e-9, out
    assert "carried on" in out
    lines = path.read_text().splitlines()
    assert len(lines) > 2 and all(len(l.split(",")) == len(lines[0].split(",")) for l in lines)


def test_bad_registrations_and_starts_are_one_line_and_change_nothing():
    s = osclab.Session()
    with pytest.raises(osclab.Error, match="has no torques"):
        s.add_controller("x", object())
    with pytest.raises(osclab.Error, match="built-in mode's name"):
        s.add_controller("track", LabTrack())
    with pytest.raises(osclab.Error, match="arguments must be"):
        s.add_controller("x", LabTrack(), arguments="sometimes")

    class Refuses(osclab.Controller):
        def start(self, start):
            raise ValueError("not from here")

        def torques(self, input):
            return input.G

    s.add_controller("refuses", Refuses())
    with pytest.raises(osclab.Error, match="refuses: start\\(start\\) raised ValueError: not from"):
        s.start_controller("refuses")
    assert s.mode == "float"
    s.add_controller("pytrack", LabTrack())
    with pytest.raises(osclab.Error, match="expected one osclab.Pose"):
        s.start_controller("pytrack")
    assert s.controller_names == ["pytrack", "refuses"]


def test_step_drives_the_plant_as_the_controller_whose_torques_it_is_given():
    q0 = np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.1])
    ref, mine, oracle = osclab.Session(), osclab.Session(), osclab.Session()
    for x in (ref, mine):
        x.set_integrator("rk4")
        x.set_q(q0)
    ref.joint_goto(np.zeros(6))
    oracle.joint_goto(np.zeros(6))
    for _ in range(100):
        tau = oracle.command(mine.q, mine.dq, mine.time)["tau"]
        st = mine.step(tau)
        ref.run(0.001)
    assert abs(st["t"] - ref.time) < 1e-12
    assert np.abs(st["q"] - ref.q).max() < 1e-12
    assert np.linalg.norm(st["q"] - q0) > 0.01
    assert mine.mode == "step"
    with pytest.raises(osclab.Error, match="expected 6 torques"):
        mine.step(np.zeros(5))


def test_a_python_controllers_run_reruns_from_python_and_a_changed_source_is_refused(tmp_path):
    module = tmp_path / "mine_ctrl.py"
    module.write_text(textwrap.dedent("""
        import osclab
        class Hold(osclab.Controller):
            def __init__(self, gain):
                self.gain = gain
            def start(self, start):
                import numpy as np
                self.q0 = np.array(start.now.q)
            def torques(self, input):
                return input.G + self.gain * (self.q0 - input.q) - 2 * input.dq
    """))
    sys.path.insert(0, str(tmp_path))
    try:
        import mine_ctrl
        s = osclab.Session()
        s.set_q(np.array([0.1, -0.5, 0.4, 0.2, 0.6, 0.1]))
        rec = osclab.Recorder(s, str(tmp_path / "h.csv"), 100, True)
        s.attach(rec)
        s.add_controller("myhold", mine_ctrl.Hold(50.0))
        s.start_controller("myhold")
        s.step(np.array(s.torque))
        s.start_controller("myhold")
        s.run(0.3)
        s.detach(rec)
        sidecar = str(tmp_path / "h.csv.json")
        r = osclab.rerun(sidecar, str(tmp_path / "again"), controllers=[mine_ctrl.Hold(50.0)])
        assert r["compared"] and r["identical"], r
        with pytest.raises(osclab.Error, match="give an instance with controllers"):
            osclab.rerun(sidecar, str(tmp_path / "r1"), True)
        with pytest.raises(osclab.Error, match="constructed with"):
            osclab.rerun(sidecar, str(tmp_path / "r2"), True, [mine_ctrl.Hold(60.0)])
        module.write_text(module.read_text() + "# changed\n")
        with pytest.raises(osclab.Error, match="is not the one the run used"):
            osclab.rerun(sidecar, str(tmp_path / "r3"), True, [mine_ctrl.Hold(50.0)])
        assert not (tmp_path / "r3" / "h.csv").exists()
        # the osclab program refuses it in one line, naming the way that works
        p = subprocess.run([os.environ["OSCLAB_BINARY"], "rerun", sidecar, "--out",
                            str(tmp_path / "r4")], capture_output=True, text=True)
        assert p.returncode == 2 and "osclab.rerun(sidecar" in p.stderr, p.stderr
    finally:
        sys.path.remove(str(tmp_path))
