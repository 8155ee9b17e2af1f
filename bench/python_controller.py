#!/usr/bin/python3
"""A controller of one's own in Python, timed (docs/performance.md, "Controllers of one's own").

    PYTHONPATH=build/python /usr/bin/python3 bench/python_controller.py [--seconds 20]

1. Lab 4 experiment 1's track (A to B, 1 kHz servo, rkm at 1e-6, gathered at 200 Hz to a file)
   for --seconds of simulated time: the built-in `track`, and the same law written in Python
   with numpy on the input's views (tests/python/test_controller.py's LabTrack, which gives the
   built-in's gather file byte for byte); wall time, the best of --reps runs taken in turn, and the real-time factor.
2. The call itself: a run under a Python controller that returns a fixed array (no work) against
   the same run under the built-in `float` (no work in C++): the difference per servo tick.
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

import osclab

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests",
                                "python"))
from test_controller import A, B, LabTrack  # noqa: E402


class Nothing(osclab.Controller):
    """Returns a fixed array: the cost of the call and nothing else."""

    def start(self, start):
        self.tau = np.zeros(start.now.dof)

    def torques(self, input):
        return self.tau


def timed(how, seconds, path):
    s = osclab.Session()
    s.set_torque_limits(False)
    s.set_x(A)
    rec = osclab.Recorder(s, path, 200, True)
    s.attach(rec)
    if how == "track":
        s.track(B)
    elif how == "pytrack":
        s.add_controller("pytrack", LabTrack(True))
        s.start_controller("pytrack", B)
    elif how == "float":
        s.float_arm()
    else:
        s.add_controller("nothing", Nothing())
        s.start_controller("nothing")
    t = time.perf_counter()
    s.run(seconds)
    wall = time.perf_counter() - t
    s.detach(rec)
    return wall


def interleaved(hows, seconds, path, reps):
    """Each run's best wall time, the runs taken in turn (so that the machine's slow phases fall
    on every one alike)."""
    walls = {h: float("inf") for h in hows}
    for _ in range(reps):
        for h in hows:
            walls[h] = min(walls[h], timed(h, seconds, path))
    return walls


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "g.csv")
        walls = interleaved(("track", "pytrack", "float", "nothing"), args.seconds, path,
                            args.reps)
    ticks = args.seconds * 1000
    print(f"experiment 1's track, {args.seconds:g} s simulated at 1 kHz (best of {args.reps}, "
          f"interleaved; wall s):")
    for h in ("track", "pytrack"):
        print(f"  {h:<8} {walls[h]:8.3f} s   {args.seconds / walls[h]:7.1f} x real time")
    print(f"  the Python law costs {1e6 * (walls['pytrack'] - walls['track']) / ticks:.1f} us "
          f"per tick more than the built-in")
    print(f"the call itself: a Python controller returning a fixed array against float: "
          f"{1e6 * (walls['nothing'] - walls['float']) / ticks:.2f} us per tick "
          f"({walls['nothing']:.3f} s against {walls['float']:.3f} s)")


if __name__ == "__main__":
    main()
