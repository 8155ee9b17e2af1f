"""Lab 4, the reference solution written as a student writes it: in the kit's names, through the
starter kit (osclab lab4 init --python). For instructors: `osclab check lab4` passes every item
on it, and its mutants (tests/lab4/mutants.json) fail the items they should."""
import math
import sys

import numpy as np

import osclab.lab4
from osclab.lab4 import kit


def pd_force(xd, vd):
    """F = -kp E+(x - x_d) - kv (v - v_d)."""
    return -kit.g_kp * (kit.g_Einverse @ (kit.g_x - xd)) - kit.g_kv * (kit.g_dx - vd)


def saturated_force(goal):
    """Velocity saturation: dx_d = -(kp/kv) E+(x - x_d), scaled to vmax and wmax."""
    vd = -(kit.g_kp / kit.g_kv) * (kit.g_Einverse @ (kit.g_x - goal))
    v, w = np.linalg.norm(vd[:3]), np.linalg.norm(vd[3:])
    if v > kit.g_dxmax:
        vd[:3] *= kit.g_dxmax / v
    if w > kit.g_wmax:
        vd[3:] *= kit.g_wmax / w
    kit.g_xd, kit.g_dxd = goal, vd
    return -kit.g_kv * (kit.g_dx - vd)


def qmul(a, b):
    return np.concatenate([[a[0] * b[0] - a[1:] @ b[1:]],
                           a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])])


class Spline:
    """The cubic spline with zero end velocities, slerp for quaternions."""

    def plan(self, x0, xf):
        self.x0, self.xf, self.t0 = x0.copy(), xf.copy(), kit.g_time
        self.u, self.phi = np.array([0.0, 0.0, 1.0]), 0.0
        if kit.g_quaternion:
            qi = self.x0[3:] / np.linalg.norm(self.x0[3:])
            qf = self.xf[3:] / np.linalg.norm(self.xf[3:])
            if qf @ qi < 0:
                qf = -qf  # the short way around
            self.xf[3:] = qf
            qif = qmul(qi * [1, -1, -1, -1], qf)
            s = np.linalg.norm(qif[1:])
            self.phi = 2 * math.atan2(s, qif[0])
            if s > 1e-12:
                self.u = qif[1:] / s
        dp = np.linalg.norm(self.xf[:3] - self.x0[:3])
        dtheta = np.linalg.norm((kit.g_Einverse @ (self.xf - self.x0))[3:])
        self.T = max(1.5 * dp / kit.g_dxmax, math.sqrt(6 * dp / kit.g_ddxmax),
                     1.5 * dtheta / kit.g_wmax)

    def evaluate(self):
        tau = min(max((kit.g_time - self.t0) / self.T, 0.0), 1.0) if self.T > 0 else 1.0
        s = 3 * tau ** 2 - 2 * tau ** 3
        ds = 6 * tau * (1 - tau) / self.T if self.T > 0 else 0.0
        xd = self.x0 + s * (self.xf - self.x0)
        dxd = ds * (self.xf - self.x0)
        if kit.g_quaternion:
            qi = self.x0[3:] / np.linalg.norm(self.x0[3:])
            a = s * self.phi
            qn = np.concatenate([[math.cos(a / 2)], self.u * math.sin(a / 2)])
            dqn = np.concatenate([[-math.sin(a / 2) / 2], self.u * math.cos(a / 2) / 2])
            xd[3:] = qmul(qi, qn)
            dxd[3:] = qmul(qi, dqn) * (self.phi * ds)
        return xd, osclab.lab4.Einverse(xd) @ dxd


spline = Spline()
hold_pose = None


def nondynamic(force):
    """The non-dynamic law: Gamma = J^T F + G."""
    kit.g_tau = kit.g_J.T @ force + kit.g_G


def track_force():
    xd, vd = spline.evaluate()
    kit.g_xd, kit.g_dxd = xd, vd
    return pd_force(xd, vd)


def OpDynamics(force):
    """Gamma = J^T (Lambda F + mu + p); near a singularity Gamma = J^T F + G."""
    if kit.g_singularities != 0:
        kit.g_tau = kit.g_J.T @ force + kit.g_G
    else:
        kit.g_tau = kit.g_J.T @ (kit.g_Lambda @ force + kit.g_mu + kit.g_p)


def initNholdControl():
    global hold_pose
    hold_pose = kit.g_x.copy()


def nholdControl():
    kit.g_xd = hold_pose
    nondynamic(pd_force(hold_pose, np.zeros(6)))


def initNgotoControl():
    kit.g_xd = kit.g_goal


def ngotoControl():
    nondynamic(saturated_force(kit.g_goal))


def initNtrackControl():
    spline.plan(kit.g_x, kit.g_goal)


def ntrackControl():
    nondynamic(track_force())


def initHoldControl():
    global hold_pose
    hold_pose = kit.g_x.copy()


def holdControl():
    kit.g_xd = hold_pose
    OpDynamics(pd_force(hold_pose, np.zeros(6)))


def initGotoControl():
    kit.g_xd = kit.g_goal


def gotoControl():
    OpDynamics(saturated_force(kit.g_goal))


def initTrackControl():
    spline.plan(kit.g_x, kit.g_goal)


def trackControl():
    OpDynamics(track_force())


def osclab_controllers():
    return osclab.lab4.controllers(sys.modules[__name__])
