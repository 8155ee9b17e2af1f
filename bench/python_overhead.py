#!/usr/bin/python3
"""The cost of calling osclab from Python against C++ (docs/python.md, "Call overhead").

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--build build]

1. osclab.quantities per call against the C++ call behind it (bench_model's BM_Inspection, run
   here), on seeded states of the kit PUMA;
2. Lab 4 experiment 1's track (20 s simulated, 1 kHz servo, gather at 200 Hz to a file) run from
   Python against the same script run by `osclab run`, wall time, best of five each.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np

import osclab

SCRIPT = """\
load {settings}
orientation quaternion
setq 10.8 -32.2 23.5 -10.5 82.3 -1.6
setx .4 .2 .7 .8 0 .6 0
track .9 -.2 -.1 .5 .5 .5 .5
startgather {path} 200 overwrite
wait 20
stopgather
"""


def quantities_per_call(model, reps=2000):
    rng = np.random.default_rng(42)
    states = [(rng.uniform(-1.5, 1.5, 6), rng.uniform(-1, 1, 6)) for _ in range(64)]
    for q, dq in states[:8]:
        osclab.quantities(model, q, dq)
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        for i in range(reps):
            q, dq = states[i % 64]
            osclab.quantities(model, q, dq)
        best = min(best, (time.perf_counter() - t) / reps)
    return best


def cxx_inspection(build):
    out = subprocess.run([os.path.join(build, "bench", "bench_model"),
                          "--benchmark_filter=BM_Inspection$", "--benchmark_repetitions=5",
                          "--benchmark_format=json", "--benchmark_min_time=0.2"],
                         check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return min(b["real_time"] for b in runs) * {"ns": 1e-9, "us": 1e-6}[runs[0]["time_unit"]]


def python_run(path):
    s = osclab.Session()
    s.set_torque_limits(False)
    s.set_friction(False)
    s.set_joint_limits(False)
    s.set_orientation("quaternion")
    s.set_q(np.radians([10.8, -32.2, 23.5, -10.5, 82.3, -1.6]))
    s.set_x(osclab.Pose([.4, .2, .7], [.8, 0, .6, 0]))
    s.track(osclab.Pose([.9, -.2, -.1], [.5, .5, .5, .5]))
    rec = osclab.Recorder(s, path, 200, overwrite=True)
    s.attach(rec)
    s.run(20)
    s.detach(rec)


def best_of(f, n=5):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    a = ap.parse_args()
    model = osclab.load_model(osclab.default_model_path())
    py = quantities_per_call(model)
    cxx = cxx_inspection(a.build)
    print(f"quantities: Python {py * 1e6:.1f} us per call, C++ {cxx * 1e6:.1f} us: "
          f"ratio {py / cxx:.2f}")
    with tempfile.TemporaryDirectory() as d:
        settings = os.path.join(d, "settings.osc")
        with open(settings, "w") as f:
            f.write("torqlim off\nfriction off\njlimit off\n")
        script = os.path.join(d, "track.osc")
        with open(script, "w") as f:
            f.write(SCRIPT.format(settings=settings, path=os.path.join(d, "cli.csv")))
        binary = os.path.join(a.build, "apps", "osclab")
        cli = best_of(lambda: subprocess.run([binary, "run", script], check=True,
                                             capture_output=True))
        pyrun = best_of(lambda: python_run(os.path.join(d, "py.csv")))
        same = open(os.path.join(d, "cli.csv"), "rb").read() == \
            open(os.path.join(d, "py.csv"), "rb").read()
    print(f"experiment 1 track, 20 s: osclab run {cli:.3f} s, Python {pyrun:.3f} s: "
          f"ratio {pyrun / cli:.3f} (gather files identical: {same})")


if __name__ == "__main__":
    main()
