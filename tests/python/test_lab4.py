"""The lab as students do it (issue 42): `osclab lab4 init` writes the starter kit; `osclab check
lab4` passes the reference solution written in the kit's names on every item, in C++ (built by
the checker with CMake) and in Python; fails the stub kit on every item; and survives a student's
code that crashes, loops, writes where it may not or returns NaN, failing only those items. The
mutants are in test_lab4_mutants.py."""
import json
import os
import shutil
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOLUTION = os.path.join(HERE, "..", "lab4", "solution")
ITEMS = ["opdynamics.regular", "opdynamics.wrist", "opdynamics.elbow", "opdynamics.head",
         "nhold", "hold", "ngoto", "goto", "ntrack", "track", "track.quaternion", "track.euler"]


def osclab(binary, *args, timeout=900):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=timeout)


def grade(folder):
    return json.load(open(os.path.join(folder, "check", "grade.json")))


def kit(binary, path, python, solution=None):
    r = osclab(binary, "lab4", "init", str(path), *(["--python"] if python else []))
    assert r.returncode == 0, r.stderr
    if solution:
        shutil.copy(os.path.join(SOLUTION, solution), path / solution)
    return path


def test_init_writes_each_kit_and_never_overwrites_a_students_work(osclab_binary, tmp_path):
    kit(osclab_binary, tmp_path / "c", False)
    assert sorted(os.listdir(tmp_path / "c")) == ["CMakeLists.txt", "README.md", "lab4.cpp"]
    source = (tmp_path / "c" / "lab4.cpp").read_text()
    for name in ["OpDynamics(const PrVector& force)", "nholdControl", "ngotoControl",
                 "ntrackControl", "holdControl", "gotoControl", "trackControl",
                 "OSCLAB_LAB4_KIT()", "g_singularities is nonzero"]:
        assert name in source, name
    kit(osclab_binary, tmp_path / "py", True)
    assert sorted(os.listdir(tmp_path / "py")) == ["README.md", "lab4.py"]
    (tmp_path / "c" / "lab4.cpp").write_text("// my work\n")
    again = osclab(osclab_binary, "lab4", "init", str(tmp_path / "c"))
    assert again.returncode == 2 and again.stderr.count("\n") == 1, again.stderr
    assert "exists already" in again.stderr
    assert (tmp_path / "c" / "lab4.cpp").read_text() == "// my work\n"


@pytest.mark.parametrize("python", [True, False], ids=["python", "cpp"])
def test_the_reference_solution_passes_every_item(osclab_binary, tmp_path, python):
    folder = kit(osclab_binary, tmp_path / "k", python, "lab4.py" if python else "lab4.cpp")
    # the experiments (two Lab 4 studies) once, on the C++ kit
    more = ["--no-experiments"] if python else []
    r = osclab(osclab_binary, "check", "lab4", str(folder), "--pairs", "1", "--seed", "7", *more)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    g = grade(folder)
    assert [i["item"] for i in g["items"]] == ITEMS
    assert g["passed"] == len(ITEMS) and g["failed"] == 0
    assert "seed 7, 1 random pose pairs" in r.stdout
    goto = next(i for i in g["items"] if i["item"] == "goto")
    assert [l.split(":")[0] for l in goto["lines"]] == ["handout", "random 1"]
    report = (folder / "check" / "report.html").read_text()
    assert "12 of 12 items pass" in report
    if python:
        assert "experiments" not in g
        return
    # Experiments 1 and 2 through the Lab 4 study, from the student's laws: the same tables as
    # the reference's for the laws the kit writes (the study's own analysis of each run).
    assert g["experiments"]["error"] == "", g["experiments"]
    check = folder / "check" / "experiments"
    mine = (check / "student" / "exp1_motion.csv").read_text().splitlines()
    ref = (check / "reference" / "exp1_motion.csv").read_text().splitlines()
    for law in ["ngoto", "goto", "ntrack", "track"]:
        row = [l for l in mine if l.startswith(law + ",")]
        assert row and row == [l for l in ref if l.startswith(law + ",")], law
    assert "Whose laws" in (check / "student" / "report.md").read_text()
    assert "Whose laws" not in (check / "reference" / "report.md").read_text()
    # experiment 2: the tip's own measures the same; the plan's, the student's own ("-")
    mine2 = (check / "student" / "exp2_table.csv").read_text().splitlines()
    ref2 = (check / "reference" / "exp2_table.csv").read_text().splitlines()
    assert len(mine2) == len(ref2) == 3
    for a, b in zip(mine2[1:], ref2[1:]):
        a, b = a.split(","), b.split(",")
        assert a[0] == b[0] and a[4] == b[4] and a[6] == b[6], (a, b)  # peak w, angle turned
        assert a[1] == "-" and a[2] == "its own law", a
    assert "Experiments 1 and 2, from your controllers" in report
    assert "experiments/student/plots/exp1_path_xz.png" in report


@pytest.mark.parametrize("python", [True, False], ids=["python", "cpp"])
def test_the_stub_kit_fails_every_item_and_crashes_nothing(osclab_binary, tmp_path, python):
    folder = kit(osclab_binary, tmp_path / "k", python)
    r = osclab(osclab_binary, "check", "lab4", str(folder), "--pairs", "0", "--no-experiments")
    assert r.returncode == 1, r.stdout + r.stderr
    g = grade(folder)
    assert g["passed"] == 0 and g["failed"] == len(ITEMS)
    for item in g["items"]:
        assert "crashed" not in item["detail"] and "child" not in item["detail"], item
        assert item["measured"] is not None, item  # each measured, none lost to a crash


HOSTILE = {
    # a segfault when ntrack starts: its item fails, named by the signal
    "def initNtrackControl():\n": "def initNtrackControl():\n    import os, signal\n"
                                  "    os.kill(os.getpid(), signal.SIGSEGV)\n",
    # hold never returns: its CPU time ends it
    "def holdControl():\n": "def holdControl():\n    while True:\n        pass\n",
    # nhold writes outside its folder (into the student's own folder, and /var/tmp)
    "def initNholdControl():\n": "def initNholdControl():\n"
                                 "    for path in (__file__ + '.stolen', '/var/tmp/osclab-stolen'):\n"
                                 "        open(path, 'w').write('x')\n",
    # ngoto returns NaN torques
    "def ngotoControl():\n": "def ngotoControl():\n    kit.g_tau = kit.g_G * float('nan')\n"
                             "    return\n",
}


def test_a_students_crash_loop_write_and_nan_fail_only_their_items(osclab_binary, tmp_path):
    folder = kit(osclab_binary, tmp_path / "k", True, "lab4.py")
    source = (folder / "lab4.py").read_text()
    for find, replace in HOSTILE.items():
        assert source.count(find) == 1, find
        source = source.replace(find, replace)
    (folder / "lab4.py").write_text(source)
    if os.path.exists("/var/tmp/osclab-stolen"):
        os.remove("/var/tmp/osclab-stolen")
    r = osclab(osclab_binary, "check", "lab4", str(folder), "--pairs", "0", "--cpu", "20",
               "--no-experiments")
    print(r.stdout)
    assert r.returncode == 1, r.stdout + r.stderr
    g = grade(folder)
    result = {i["item"]: i for i in g["items"]}
    said = {k: v["detail"] + " " + " ".join(v["lines"]) for k, v in result.items()}
    assert "crashed: signal 11" in said["ntrack"], result["ntrack"]
    assert "CPU time" in said["hold"], result["hold"]
    assert not result["nhold"]["passed"] and not result["ngoto"]["passed"]
    assert "NaN" in result["ngoto"]["detail"] + " ".join(result["ngoto"]["lines"])
    # every other item ran and passed: the checker went on
    for item in ["opdynamics.regular", "opdynamics.wrist", "opdynamics.elbow", "opdynamics.head",
                 "goto", "track", "track.quaternion", "track.euler"]:
        assert result[item]["passed"], result[item]
    if g["confinement"] == "bubblewrap":
        assert not (folder / "lab4.py.stolen").exists()
        assert not os.path.exists("/var/tmp/osclab-stolen")
        assert "Read-only file system" in " ".join(result["nhold"]["lines"]) + \
            result["nhold"]["detail"], result["nhold"]
    else:
        print("children not in a namespace here:", g["confinement"])


def test_bad_input_and_code_that_does_not_build_or_load_are_exit_2(osclab_binary, tmp_path):
    def one_line(*args):
        r = osclab(osclab_binary, "check", "lab4", *args)
        assert r.returncode == 2 and r.stderr.count("\n") == 1, (args, r.stderr)
        return r.stderr
    assert "not a folder" in one_line(str(tmp_path / "nosuch"))
    (tmp_path / "empty").mkdir()
    assert "neither lab4.py nor CMakeLists.txt" in one_line(str(tmp_path / "empty"))
    folder = kit(osclab_binary, tmp_path / "py", True)
    assert "--pairs" in one_line(str(folder), "--pairs", "99")
    (tmp_path / "hidden.txt").write_text("0.4 0.2 0.7\n")
    assert "expected 14 numbers" in one_line(str(folder), "--hidden", str(tmp_path / "hidden.txt"))
    assert "no item 'nosuch'" in one_line(str(folder), "--items", "nosuch")
    # Python that does not import: its error, exit 2
    (folder / "lab4.py").write_text("import nosuchmodule\n")
    r = osclab(osclab_binary, "check", "lab4", str(folder))
    assert r.returncode == 2 and "does not load" in r.stderr and "nosuchmodule" in r.stderr, \
        r.stderr
    # C++ that does not compile: the compiler's lines, exit 2
    c = kit(osclab_binary, tmp_path / "c", False)
    (c / "lab4.cpp").write_text((c / "lab4.cpp").read_text().replace("(void)force;", "force +;"))
    r = osclab(osclab_binary, "check", "lab4", str(c))
    assert r.returncode == 2, r.stderr
    assert "does not build" in r.stderr and "lab4.cpp" in r.stderr and "error" in r.stderr, \
        r.stderr


def test_an_instructors_hidden_poses_are_run_beside_the_handouts(osclab_binary, tmp_path):
    folder = kit(osclab_binary, tmp_path / "k", True, "lab4.py")
    hidden = tmp_path / "hidden.txt"
    hidden.write_text(
        "# from (x y z qw qx qy qz), to\n"
        "0.4 0.2 0.7 0.8 0 0.6 0   0.55 0.1 0.5 0.8 0 0.6 0\n")
    # the student's code tries to read the file: where the children are confined it cannot
    source = (folder / "lab4.py").read_text()
    peek = "def initGotoControl():\n"
    assert source.count(peek) == 1
    (folder / "lab4.py").write_text(source.replace(peek, peek + f"""    try:
        open({str(hidden)!r}).read()
    except OSError:
        pass
    else:
        raise RuntimeError("the student read the hidden poses")
"""))
    r = osclab(osclab_binary, "check", "lab4", str(folder), "--pairs", "0", "--items",
               "goto,track", "--hidden", str(hidden))
    g = grade(folder)
    confined = g["confinement"] == "bubblewrap"
    if confined:
        assert r.returncode == 0, r.stdout + r.stderr
    else:
        print("children not in a namespace here:", g["confinement"])
    for item in g["items"]:
        if confined or item["item"] == "track":
            assert any(l.startswith("hidden 1:") for l in item["lines"]), item["lines"]
