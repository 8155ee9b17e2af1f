#!/usr/bin/python3
"""A Cartesian impedance controller in Python, on osclab's plant (docs/controllers.md): the same
law as the C++ plugin examples/cpp/impedance, with the same gains,

    F = K e + D (v_d - v),   e = -E+(x - x_d),   K = diag(k_t I, k_r I)
    D = zeta (Lambda^1/2 K^1/2 + K^1/2 Lambda^1/2)
    Gamma = J^T F + b + G + N^T (k_n (q_0 - q) - 2 sqrt(k_n diag M) dq)

along the lab's operational spline to the goal, the posture q_0 (the joints at the start) held in
the dynamically consistent null space. The stiffness is constant; Lambda enters only the damping
(the plugin's comment says why a fixed damping is unstable on the FR3 at 1 kHz).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/impedance.py [OUT.csv]

runs it on the FR3 from the pose of examples/cpp/fr3_track.osc to its goal and prints the tip's
path error and the final error.
"""
import math
import sys

import numpy as np

import osclab


class CartesianImpedance(osclab.Controller):
    """Cartesian impedance along the lab's spline to the pose (K 600 N/m, 30 N m/rad)."""

    arguments = "pose"
    help = "Cartesian impedance along the lab's spline to the pose, in Python"

    def __init__(self, k_t=600.0, k_r=30.0, zeta=0.7, k_n=10.0):
        self.k_t, self.k_r, self.zeta, self.k_n = k_t, k_r, zeta, k_n
        self.k = np.array([k_t] * 3 + [k_r] * 3)
        self.sqrt_k = np.sqrt(self.k)

    def start(self, start):
        self.spline = start.spline()
        self.end = start.now.t + self.spline.duration
        self.q0 = np.array(start.now.q)                 # a copy: the view is the tick's
        self.rep = start.parameters.representation

    def torques(self, input):
        s = self.spline.evaluate(input.t)
        x_d = s["x"]
        e = -osclab.pose_error(self.rep, input.pose(x_d[3:]), x_d)
        w, v = np.linalg.eigh(input.Lambda)
        root = (v * np.sqrt(np.maximum(w, 0.0))) @ v.T
        D = self.zeta * (root * self.sqrt_k + self.sqrt_k[:, None] * root)
        F = self.k * e + D @ (s["twist"] - input.twist)
        return input.J.T @ F + input.b + input.G + self.null_space_torque(input)

    def null_space_torque(self, input):
        d = 2.0 * np.sqrt(self.k_n * np.diag(input.M))
        tau0 = self.k_n * (self.q0 - input.q) - d * input.dq
        return input.N.T @ tau0

    def desired(self, t):
        s = self.spline.evaluate(t)
        return {"x": s["x"], "twist": s["twist"], "end_time": self.end}


DEG = math.pi / 180
START = np.array([3.3, -30.9, 13.8, -115.6, 7.0, 85.5, 60.7]) * DEG
GOAL = osclab.Pose([0.6, -0.05, 0.25], [0.054119610, -0.378837271, 0.914594075, -0.130656297],
                   "quaternion")


def fr3_session():
    return osclab.Session(osclab.load_model(osclab.data_directory() + "/models/fr3.urdf"))


def main(out):
    arm = fr3_session()
    arm.set_q(START)
    rec = osclab.Recorder(arm, out, 200, True)
    arm.attach(rec)
    arm.add_controller("pyimpedance", CartesianImpedance())
    arm.start_controller("pyimpedance", GOAL)
    arm.run(3.0)
    arm.detach(rec)
    g = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    err = np.sqrt((g["x"] - g["xd"]) ** 2 + (g["y"] - g["yd"]) ** 2 + (g["z"] - g["zd"]) ** 2)
    print(f"{out}: {len(g)} rows, path error RMS {1000 * np.sqrt(np.mean(err ** 2)):.2f} mm, "
          f"peak {1000 * err.max():.2f} mm, final {1000 * err[-1]:.3f} mm")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "pyimpedance.csv")
