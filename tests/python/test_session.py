"""The Session from Python: the same motion as an `osclab run` script gives the same gather file
byte for byte, errors map to Python's, runs release the GIL and stop on Ctrl-C."""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import osclab

DEG = np.pi / 180
SCRIPT = """\
kp 400
kv 40
orientation quaternion
setq 10.8 -32.2 23.5 -10.5 82.3 -1.6
track .9 -.2 -.1 .5 .5 .5 .5
startgather {path} 200 overwrite
wait 1.5
stopgather
"""


def python_motion(session, path):
    session.set_gains(400, 40)
    session.set_orientation("quaternion")
    session.set_q(np.array([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]) * DEG)
    plan = session.track(osclab.Pose([.9, -.2, -.1], [.5, .5, .5, .5]))
    rec = osclab.Recorder(session, path, 200, overwrite=True)
    session.attach(rec)
    session.run(1.5)
    session.detach(rec)
    return plan


def test_python_and_the_shell_write_the_same_gather_file(osclab_binary, puma, tmp_path):
    shell_csv, py_csv = tmp_path / "shell.csv", tmp_path / "py.csv"
    script = tmp_path / "motion.osc"
    script.write_text(SCRIPT.format(path=shell_csv))
    subprocess.run([osclab_binary, "run", str(script)], check=True, capture_output=True)
    plan = python_motion(osclab.Session(puma), str(py_csv))
    assert plan["binding"] in ("vmax", "amax", "wmax") and plan["duration"] > 1
    assert py_csv.read_bytes() == shell_csv.read_bytes()
    # And the Python run's sidecar reruns to the same file (its commands logged as shell lines).
    out = subprocess.run([osclab_binary, "rerun", str(py_csv) + ".json", "--out",
                          str(tmp_path / "rerun")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "rerun" / "py.csv").read_bytes() == py_csv.read_bytes()


def test_memory_rows_are_the_files_rows(puma, tmp_path):
    s = osclab.Session(puma)
    mem = osclab.Recorder(s, 200)
    f = osclab.Recorder(s, str(tmp_path / "g.csv"), 200)
    s.attach(mem)
    s.attach(f)
    s.hold()
    s.run(0.3)
    s.detach(f)
    table = osclab.gather_array(mem)
    assert table.dtype.names == tuple(mem.columns)
    disk = np.genfromtxt(tmp_path / "g.csv", delimiter=",", names=True)
    assert len(table) == len(disk) == 61
    np.testing.assert_allclose(table["q2"], disk["q2"], rtol=1e-8, atol=1e-12)


def test_bad_values_raise_the_shells_line_and_change_nothing(puma):
    s = osclab.Session(puma)
    before = s.status()
    for call, text in [(lambda: s.set_kp(-1), "kp: -1 is outside the allowed range"),
                       (lambda: s.set_q(np.zeros(5)), "setq"),
                       (lambda: s.goto(osclab.Pose([5, 0, 0], [1, 0, 0, 0])), "goto"),
                       (lambda: s.set_integrator("euler-ish"), "euler-ish"),
                       (lambda: s.hold("sideways"), "law")]:
        with pytest.raises(osclab.Error, match=None) as e:
            call()
        assert text in str(e.value), str(e.value)
    assert s.status() == before


def test_a_divergence_raises_its_own_error_with_time_and_joint(puma):
    # A 10 Hz servo holding a 5 degree joint goto: the sampled loop is unstable (kv T = 4 > 2),
    # and with ideal actuators the motion grows until the divergence check stops it.
    s = osclab.Session(puma)
    s.set_servo_rate(10)
    s.set_torque_limits(False)
    s.joint_goto(np.array([5, 0, 0, 0, 0, 0]) * DEG)
    with pytest.raises(osclab.DivergenceError) as e:
        s.run(60)
    assert 0 < e.value.t < 60 and 1 <= e.value.joint <= 6
    assert "diverged at t =" in str(e.value)
    assert s.time == pytest.approx(e.value.t, abs=0.1)


def run_pair(model, threads):
    def one(i, out):
        s = osclab.Session(model)
        rec = osclab.Recorder(s, 100)
        s.attach(rec)
        s.set_q(np.array([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]) * DEG)
        s.track(osclab.Pose([.9, -.2, -.1], [.5, .5, .5, .5]))
        s.run(2.0)
        out[i] = rec.rows()

    out = [None, None]
    start = time.perf_counter()
    if threads:
        ts = [threading.Thread(target=one, args=(i, out)) for i in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
    else:
        one(0, out)
        one(1, out)
    return out, time.perf_counter() - start


def test_two_sessions_on_two_threads_give_the_serial_results(puma):
    serial, t_serial = run_pair(puma, threads=False)
    parallel, t_parallel = run_pair(puma, threads=True)
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)
    # Measured, not asserted (timing is the machine's): the GIL is released during run().
    print(f"two runs: serial {t_serial:.2f} s, on two threads {t_parallel:.2f} s")


def test_ctrl_c_stops_a_run_and_the_recording_is_whole(tmp_path):
    path = tmp_path / "long.csv"
    code = textwrap.dedent(f"""
        import sys, time, osclab
        s = osclab.Session()
        rec = osclab.Recorder(s, {str(path)!r}, 100)
        s.attach(rec)
        s.hold()
        print("running", flush=True)
        t0 = time.perf_counter()
        try:
            s.run(1000)
        except KeyboardInterrupt as e:
            print("interrupted", s.time, time.perf_counter(), e, flush=True)
            s.detach(rec)
            sys.exit(0)
        sys.exit(3)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "running"
    time.sleep(1.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 0, out
    words = out.split()
    assert words[0] == "interrupted" and 0 < float(words[1]) < 1000
    print(f"stopped {float(words[2]) - sent:.3f} s after the signal")
    lines = path.read_text().splitlines()
    assert len(lines) > 2 and all(len(l.split(",")) == len(lines[0].split(",")) for l in lines)
    sidecar = (tmp_path / "long.csv.json").read_text()
    assert '"complete": true' in sidecar


def resident_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def test_a_thousand_sessions_leave_resident_memory_flat(puma):
    def cycle(count):
        for _ in range(count):
            s = osclab.Session(puma)
            rec = osclab.Recorder(s, 100)
            s.attach(rec)
            s.hold()
            s.run(0.01)
            del rec, s

    cycle(100)  # the allocator's pools and the module's caches warmed
    warm = resident_mb()
    cycle(900)
    grown = resident_mb() - warm
    print(f"1000 sessions: resident {warm:.1f} MB after 100, +{grown:.2f} MB after 900 more")
    # A live session and its recorder hold about 210 KB (measured: 100 kept alive); 900 leaked
    # would be some 180 MB.
    assert grown < 8, grown


def test_the_readings_of_the_state(puma):
    s = osclab.Session(puma)
    assert s.operational_force() is None and s.desired_tip() is None  # float: no law, no goal
    s.set_q(np.array([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]) * DEG)
    s.hold()
    s.run(0.2)
    F = s.operational_force()
    assert F.shape == (6,) and np.all(np.isfinite(F))
    d = s.desired_tip()
    np.testing.assert_allclose(d["p"], s.pose("quaternion")[:3], atol=1e-4)  # holding: still
    shown = s.pose_shown()
    np.testing.assert_allclose(shown[:3], s.pose("quaternion")[:3], rtol=0, atol=0)
    assert s.measured_speed > 0 and s.pace == 0
    assert s.tip_wrench().shape == (6,)


@pytest.mark.parametrize("payload", [0.0, 2.0])
def test_the_controller_in_a_loop_of_ones_own_commands_what_the_servo_applies(puma, payload):
    # Under the continuous servo the applied torque is the controller's command at the state
    # now: command(q, dq, t) must give it (two paths: the actuator's realized state, and the
    # joint state handed in), with and without a plant that differs from the controller's model.
    s = osclab.Session(puma)
    s.set_continuous()
    s.set_payload(payload)
    s.set_q(np.array([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]) * DEG)
    s.track(osclab.Pose([.9, -.2, -.1], [.5, .5, .5, .5]))
    s.run(0.7)
    c = s.command(s.q, s.dq)
    assert c["fallback"] is False
    np.testing.assert_allclose(c["tau"], s.torque, rtol=1e-9, atol=1e-9)
    # Another state gives another command, and asking changes nothing.
    before = s.status()
    other = s.command(s.q + 0.01, s.dq)
    assert np.max(np.abs(other["tau"] - c["tau"])) > 1e-3
    assert s.status() == before
    with pytest.raises(osclab.Error, match="command: dq: expected 6 values"):
        s.command(s.q, np.zeros(5))


def test_a_loop_of_ones_own_with_osclabs_dynamics(puma):
    # The controller's command and the plant's M, b, G from osclab, the integration here
    # (semi-implicit Euler at 1 kHz): the tip holds its pose against gravity.
    s = osclab.Session(puma)
    q = np.array([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]) * DEG
    s.set_q(q)
    s.hold()
    p0 = osclab.quantities(puma, q)["position"]
    dq = np.zeros(6)
    for k in range(1000):
        tau = s.command(q, dq, t=k * 1e-3)["tau"]
        d = osclab.quantities(puma, q, dq)
        dq = dq + np.linalg.solve(d["M"], tau - d["b"] - d["G"]) * 1e-3
        q = q + dq * 1e-3
    drift = np.linalg.norm(osclab.quantities(puma, q)["position"] - p0)
    assert drift < 1e-4, drift


# ---- issue 40: one call at a time, values checked, the twist computed --------------------------


def test_one_session_shared_by_two_threads_serializes_its_calls():
    """The probe's reproducer: one thread in run(0.05), the other calling status, hold, set_q and
    run, for 5 s. Before, the interpreter died (exit 134 or 139); now a call made while the other
    thread's runs raises osclab.Error("… session busy …") and changes nothing."""
    arm = osclab.Session()
    arm.set_q(np.radians([0, -45, 160, 0, 45, 0]))
    arm.hold()
    stop = threading.Event()
    counts = {"runs": 0, "busy": 0, "other": 0}
    unexpected = []

    def note(e):
        if "session busy: another thread is in " in str(e):
            counts["busy"] += 1
        else:
            unexpected.append(repr(e))

    def runner():
        while not stop.is_set():
            try:
                arm.run(0.05)
                counts["runs"] += 1
            except osclab.Error as e:
                note(e)

    def caller():
        k = 0
        while not stop.is_set():
            try:
                [lambda: arm.status(), lambda: arm.hold(),
                 lambda: (arm.set_q(np.radians([0, -45, 160, 0, 45, 0])), arm.hold()),
                 lambda: arm.run(0.01)][k % 4]()
                counts["other"] += 1
            except osclab.Error as e:
                note(e)
            k += 1

    threads = [threading.Thread(target=runner), threading.Thread(target=caller)]
    for t in threads:
        t.start()
    time.sleep(5)
    stop.set()
    for t in threads:
        t.join()
    assert not unexpected, unexpected[:3]
    assert counts["runs"] > 10 and counts["busy"] > 10 and counts["other"] > 10, counts
    assert np.all(np.isfinite(arm.q))


TWIST_CHILD = """
import json, numpy as np, osclab
arm = osclab.Session()
arm.set_q(np.radians([0, -45, 160, 0, 45, 0]))
arm.joint_hold()
held = arm.desired_tip()["twist"]
arm.joint_track(np.radians([20, -30, 150, 10, 40, 5]))
arm.run(0.3)
print(json.dumps([held.tolist(), arm.desired_tip()["twist"].tolist()]))
"""


def test_the_desired_twist_in_joint_modes_is_the_same_in_every_process():
    """desired_tip()['twist'] in joint modes was uninitialised memory (6.95e-310, another value in
    every process): now it is zero at rest and J(q_d) q_d' along a spline, the same bytes in two
    processes."""
    outs = [subprocess.run([sys.executable, "-c", TWIST_CHILD], capture_output=True, text=True,
                           check=True).stdout for _ in range(2)]
    assert outs[0] == outs[1]
    import json
    held, moving = json.loads(outs[0])
    assert held == [0.0] * 6
    assert 1e-3 < np.linalg.norm(moving) < 10


def test_values_the_shell_refuses_python_refuses():
    arm = osclab.Session()
    for rate in (float("nan"), -1.0, float("inf"), 1e9):
        with pytest.raises(osclab.Error, match=r"startgather: .* is outside the allowed range"):
            osclab.Recorder(arm, rate)
    with pytest.raises(osclab.Error):
        osclab.Recorder(arm, "/tmp/osclab_nul.csv\0.x", 100)
    assert not os.path.exists("/tmp/osclab_nul.csv")
    with pytest.raises(osclab.Error):
        arm.set_payload(5e-324)
    q = np.radians([0, -45, 160, 0, 45, 0])
    arm.hold()
    with pytest.raises(osclab.Error, match="divergence bound"):
        arm.command(q, np.array([0, 0, 1e308, 0, 0, 0]))


def test_a_pose_without_a_representation_takes_the_sessions():
    """Pose(p, [30, 120, -40], degrees=True) under `orientation euler-zyz` is ZYZ Euler angles,
    as the same values typed in the shell are (it was read as a quaternion and refused)."""
    arm = osclab.Session()
    arm.set_orientation("euler-zyz")
    arm.set_q(np.radians([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]))
    pose = osclab.Pose([0.5, 0.1, 0.4], [30, 120, -40], degrees=True)
    assert pose.representation is None
    arm.goto(pose)
    typed = osclab.Session()
    typed.set_orientation("euler-zyz")
    typed.set_q(np.radians([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]))
    typed.goto(osclab.Pose([0.5, 0.1, 0.4], [30, 120, -40], "euler-zyz", degrees=True))
    assert np.array_equal(arm.desired_tip()["R"], typed.desired_tip()["R"])


def test_an_unknown_column_lists_the_columns():
    arm = osclab.Session()
    rows = osclab.Recorder(arm, 100)
    arm.attach(rows)
    arm.run(0.05)
    table = osclab.gather_array(rows)
    with pytest.raises(KeyError, match=r"no column 'p_x' \(the columns: t q1"):
        table["p_x"]
    assert table["x"].shape == (6,)
    with pytest.raises(osclab.Error, match=r"no column 'p_x' \(the columns: t q1"):
        rows.column("p_x")
