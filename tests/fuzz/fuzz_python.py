"""The python door of the fuzz campaign (issue 40): seeded random calls of the Python API with
hostile arguments (NaN, inf, subnormals, 1e308, negative values, wrong shapes and types, NUL
characters, devices and foreign files as paths), on one PUMA session per case.

Each call must either return, or raise one of the errors the API documents: osclab.Error (bad
input), TypeError (pybind11's: the wrong kind of argument), osclab.Failure, or for a run that had
started osclab.SimulationError / osclab.DivergenceError. A call refused with osclab.Error or
TypeError must leave the session as it was (time, q, q-dot, mode, status and settings); every
message is one line without a library's own words; q and q-dot stay finite. A crash kills the
process (the test fails with the signal), a hang is caught by faulthandler after 60 s.

    /usr/bin/python3 tests/fuzz/fuzz_python.py [--cases N] [--seed S] [--first K]

Exit code 0 when every case passed, 1 otherwise (each failure printed with its case number, so
that `--first K --cases 1` replays it).
"""
import argparse
import faulthandler
import math
import os
import random
import sys
import tempfile

import numpy as np

import osclab

LIBRARY_WORDS = ("Simbody method", "Internal bug", "Required condition", "Eigen::", "[CPODES",
                 "terminate called", "json.exception", "bad conversion")
# The longest run or settle a case asks for (s): the API takes up to 1e6 s, the fuzzer's budget
# is a fraction of a second.
MAX_RUN = 0.03


def hostile_values(dof, scene):
    """The pool every argument is drawn from."""
    nan, inf = float("nan"), float("inf")
    return [nan, inf, -inf, -1.0, 0.0, -0.0, 1e308, -1e308, 5e-324, 1e-9, 0.5, 2.0, 100.0, 1e6,
            7, -3, 0, 1, True, None, "", "x\0y", "nan", "op", "joint", "quaternion", "euler-zyz",
            "lab", "damped", "rk4", "cvode-bdf", "on", "lambda", "/dev/zero", "/etc/passwd",
            "/nonexistent/scene.yaml", scene, [], [nan] * dof, [inf] * dof, [0.1] * dof,
            [0.1] * (dof + 1), [0.2, 0.1, 0.5], [0.5, 0.1, 0.3, 1, 0, 0, 0],
            np.zeros(dof), np.full(dof, 1e308), np.zeros((dof, dof)), np.array([nan, 0, 0]),
            np.array([0.0, 0.0, -1e-12]), {"x": 1}, osclab.Pose([0.5, 0.1, 0.3], [1, 0, 0, 0]),
            osclab.Pose([5.0, 0.0, 0.0], [1, 0, 0, 0])]


def methods():
    """The Session's methods (its properties are read by snapshot, and set below)."""
    return sorted(m for m in dir(osclab.Session) if not m.startswith("_")
                  and not isinstance(getattr(osclab.Session, m), property))


def signature(name):
    """The parameters (annotation, has a default) of a method, from pybind11's docstring, its
    first overload."""
    doc = (getattr(osclab.Session, name).__doc__ or "").strip().split("\n")[0]
    inside = doc[doc.find("(") + 1:doc.rfind(") ->")] if ") ->" in doc else ""
    params, depth, cur = [], 0, ""
    for ch in inside:
        depth += ch in "[(" 
        depth -= ch in "])"
        if ch == "," and depth == 0:
            params.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        params.append(cur)
    out = []
    for prm in params[1:]:  # self first
        annotation = prm.split(":", 1)[1] if ":" in prm else ""
        out.append((annotation, "=" in prm))
    return out


def typed_value(rng, annotation, pool, dof):
    """A hostile value of the parameter's type, or (one time in four) of any type."""
    nums = [v for v in pool if isinstance(v, (int, float)) and not isinstance(v, bool)]
    strs = [v for v in pool if isinstance(v, str)]
    arrays = [v for v in pool if isinstance(v, (list, np.ndarray))]
    if rng.random() < 0.25:
        return rng.choice(pool)
    if "float" in annotation and "ndarray" not in annotation or "int" in annotation:
        return rng.choice(nums)
    if "str" in annotation:
        return rng.choice(strs)
    if "ndarray" in annotation or "List" in annotation or "list" in annotation:
        return rng.choice(arrays)
    if "bool" in annotation:
        return rng.choice([True, False, 0, 1, 2, None])
    return rng.choice(pool)


def properties():
    return sorted(m for m in dir(osclab.Session) if not m.startswith("_")
                  and isinstance(getattr(osclab.Session, m), property))


def snapshot(s):
    return (s.time, s.q.tobytes(), s.dq.tobytes(), s.mode, s.status(), repr(s.settings()))


def bounded(name, args):
    """Durations cut to the fuzzer's budget (finite positive ones only: the others are the
    hostile part)."""
    if name in ("run", "settle", "track", "joint_track", "xtrack"):
        out = []
        for a in args:
            if isinstance(a, (int, float)) and not isinstance(a, bool) and math.isfinite(a) \
                    and a > MAX_RUN:
                a = MAX_RUN
            out.append(a)
        return out
    return args


def message_problem(e):
    text = str(e)
    if "\n" in text:
        return "a message of several lines: " + text[:300]
    for w in LIBRARY_WORDS:
        if w in text:
            return "a library's words: " + text[:300]
    return ""


def run_case(k, seed, names, props, scene, log):
    rng = random.Random(seed * 1000003 + k)
    s = osclab.Session()
    s.set_q(np.radians([0, -45, 160, 0, 45, 0]))
    s.hold()
    dof = s.dof
    pool = hostile_values(dof, scene)
    for call in range(rng.randint(3, 12)):
        name = rng.choice(names + props)
        if name in props:
            args = []
        else:
            params = signature(name)
            required = sum(1 for _, d in params if not d)
            n = rng.randint(required, len(params)) if rng.random() < 0.9 else rng.randint(0, 4)
            args = bounded(name, [typed_value(rng, params[i][0] if i < len(params) else "", pool,
                                              dof) for i in range(n)])
        if name in props:  # a property set (most are read-only: AttributeError is the refusal)
            args = args[:1] or [rng.choice(pool)]
        what = f"case {k} call {call}: {name}({', '.join(repr(a)[:60] for a in args)})"
        before = snapshot(s)
        try:
            if name in props:
                try:
                    setattr(s, name, args[0])
                except AttributeError:
                    log["read-only"] += 1
                    if snapshot(s) != before:
                        return f"{what}: a refused property set changed the session"
                    continue
            else:
                getattr(s, name)(*args)
        except (osclab.Error, TypeError) as e:
            # pybind11's TypeError for arguments of the wrong kind lists the signatures on
            # several lines (Python's own form); osclab's errors are one line.
            p = message_problem(e) if isinstance(e, osclab.Error) else ""
            if p:
                return f"{what}: {p}"
            after = snapshot(s)
            if after != before:
                changed = [f for f, a, b in zip(("time", "q", "dq", "mode", "status", "settings"),
                                                before, after) if a != b]
                return f"{what}: refused ({str(e)[:120]}) but changed {', '.join(changed)}"
            log["refused"] += 1
            continue
        except (osclab.SimulationError, osclab.Failure) as e:
            p = message_problem(e)
            if p:
                return f"{what}: {p}"
            log["failed"] += 1
            continue
        except Exception as e:  # anything else is a defect: the API's errors are the above
            return f"{what}: {type(e).__name__}: {str(e)[:300]}"
        log["ran"] += 1
        if not (np.all(np.isfinite(s.q)) and np.all(np.isfinite(s.dq))):
            return f"{what}: a non-finite state after the call"
    return ""


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", type=int, default=200)
    p.add_argument("--seed", type=int, default=13)
    p.add_argument("--first", type=int, default=0)
    a = p.parse_args()
    faulthandler.enable()
    names, props = methods(), properties()
    scene = os.path.join(osclab.data_directory(), "scenes", "table.yaml")
    log = {"ran": 0, "refused": 0, "failed": 0, "read-only": 0}
    failures = 0
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="osclab_fuzz_py_") as tmp:
        os.chdir(tmp)  # anything a call writes stays here
        for k in range(a.first, a.first + a.cases):
            faulthandler.dump_traceback_later(60, exit=True)  # a hang: traceback, exit 1
            problem = run_case(k, a.seed, names, props, scene, log)
            faulthandler.cancel_dump_traceback_later()
            if problem:
                failures += 1
                print("FAIL", problem, flush=True)
        os.chdir(cwd)
    print(f"python: {a.cases} cases from {a.first} (seed {a.seed}), {failures} failed "
          f"(calls: {log['ran']} ran, {log['refused']} refused, {log['failed']} failed in a run)")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
