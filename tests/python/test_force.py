"""Contact and force from Python: a press on the table scene gives the shell's gather file byte
for byte and reruns from its sidecar; at rest the sensed force is the desired one; the safety
bound and bad values raise Python's errors."""
import subprocess

import numpy as np
import pytest

import osclab

SCENE = osclab.default_model_path().replace("models/puma560.yaml", "scenes/table.yaml")
SCRIPT = """\
torqlim off
elbow 2
setx 0.6 0.1 0.15 0 1 0 0
scene {scene}
fcontrol on
fdes 10
startgather {path} 500 overwrite
hold
wait 1.5
stopgather
"""


def at_rest(session, x, scene):
    """The kit PUMA at rest at x (m) pointing down, torque limits off, scene loaded, the force
    task on: the shell scripts' first lines."""
    session.set_torque_limits(False)
    session.set_elbow(2)
    session.set_x(osclab.Pose(x, [0, 1, 0, 0]))
    session.set_scene(scene)
    session.set_force_control(True)
    return session


def python_press(session, path):
    at_rest(session, [0.6, 0.1, 0.15], SCENE)
    session.set_desired_force(10)
    rec = osclab.Recorder(session, path, 500, overwrite=True)
    session.attach(rec)
    session.hold()
    session.run(1.5)
    session.detach(rec)


def test_a_press_from_python_is_the_shells_byte_for_byte(osclab_binary, puma, tmp_path):
    shell_csv, py_csv = tmp_path / "shell.csv", tmp_path / "py.csv"
    script = tmp_path / "press.osc"
    script.write_text(SCRIPT.format(scene=SCENE, path=shell_csv))
    subprocess.run([osclab_binary, "run", str(script)], check=True, capture_output=True)
    python_press(osclab.Session(puma), str(py_csv))
    assert py_csv.read_bytes() == shell_csv.read_bytes()
    header = py_csv.read_text().splitlines()[0].split(",")
    assert header[-23:][:3] == ["fsx", "fsy", "fsz"] and header[-1] == "phase"
    out = subprocess.run([osclab_binary, "rerun", str(py_csv) + ".json", "--out",
                          str(tmp_path / "rerun")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "rerun" / "py.csv").read_bytes() == py_csv.read_bytes()


def test_at_rest_the_sensed_force_is_the_desired_one(puma, tmp_path):
    s = osclab.Session(puma)
    python_press(s, str(tmp_path / "p.csv"))
    s.run(2.0)
    assert s.contact_phase == "contact"
    assert s.sensed_wrench[2] == pytest.approx(10.0, abs=1e-3)
    assert np.allclose(s.desired_force, [0, 0, -10])
    c = s.contact()
    assert c["contacts"] == 1 and c["normal"][2] == pytest.approx(1.0)
    assert c["wrench"][2] == pytest.approx(s.sensed_wrench[2], rel=1e-6)
    s.release()
    s.run(2.0)
    assert s.contact_phase == "release" and s.contact()["contacts"] == 0


def test_the_safety_bound_and_bad_values_raise(puma):
    s = at_rest(osclab.Session(puma), [0.6, 0.1, 0.15], SCENE)
    s.set_force_bound(5)
    s.hold()
    with pytest.raises(osclab.SimulationError, match="passed the safety bound of 5 N"):
        s.run(3.0)
    with pytest.raises(osclab.Error, match="fdes: N -1 is outside"):
        s.set_desired_force(-1)
    with pytest.raises(osclab.Error, match="flaw: expected unified"):
        s.set_force_law("pid")
    with pytest.raises(osclab.Error, match="fsensor: NOISE_F 200 is outside"):
        s.set_sensor(noise_force=200)
    assert s.force_task["force"] == 10.0


CORNER = SCENE.replace("table.yaml", "corner.yaml")
CORNER_SCRIPT = """\
torqlim off
elbow 2
setx 0.54 0.1 0.13 0 1 0 0
scene {scene}
fcontrol on
faxes surface 1 0 1 0 0 0 5 0 0
fgains moment 4 0 30
startgather {path} 500 overwrite
hold
wait 1.0
stopgather
"""


def test_two_force_axes_from_python_are_the_shells_byte_for_byte(osclab_binary, puma, tmp_path):
    """faxes and fgains moment from Python: the corner press's gather file is the shell's, and
    the table and the block's face are pressed with 10 N and 5 N."""
    shell_csv, py_csv = tmp_path / "shell.csv", tmp_path / "py.csv"
    script = tmp_path / "corner.osc"
    script.write_text(CORNER_SCRIPT.format(scene=CORNER, path=shell_csv))
    subprocess.run([osclab_binary, "run", str(script)], check=True, capture_output=True)
    s = at_rest(osclab.Session(puma), [0.54, 0.1, 0.13], CORNER)
    s.set_force_axes("surface", force=(True, False, True), forces=(5, 0, 0))
    s.set_moment_gains(4, 0, 30)
    assert s.force_task["axes"] == {"frame": "surface", "force": [True, False, True],
                                    "moment": [False, False, False], "forces": pytest.approx([5, 0, 0])}
    assert s.force_task["moment_gains"] == (4.0, 0.0, 30.0)
    rec = osclab.Recorder(s, str(py_csv), 500, overwrite=True)
    s.attach(rec)
    s.hold()
    s.run(1.0)
    s.detach(rec)
    assert py_csv.read_bytes() == shell_csv.read_bytes()
    assert s.sensed_wrench[2] == pytest.approx(10.0, abs=0.05)
    assert -s.sensed_wrench[0] == pytest.approx(5.0, abs=0.05)
    assert np.allclose(s.desired_force, [5, 0, -10])
    with pytest.raises(osclab.Error, match="faxes: a force task is running"):
        s.set_force_axes(None)
    fresh = osclab.Session(puma)
    with pytest.raises(osclab.Error, match="faxes: expected base, tool, surface or None"):
        fresh.set_force_axes("wall")
    with pytest.raises(osclab.Error, match="is on an axis not under force control"):
        fresh.set_force_axes("surface", forces=(5, 0, 0))
    assert fresh.force_task["axes"] is None
