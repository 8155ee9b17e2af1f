"""The Lab 4 starter kit's names in Python (docs/teaching.md): a student's controllers written as
the course's kit has them -- functions reading and writing the kit's globals -- run on osclab's
plant. The student's lab4.py defines

    def OpDynamics(force): ...            # sets kit.g_tau
    def initNholdControl(): ...           # and nholdControl, and the same for ngoto, ntrack,
    def nholdControl(): ...               # hold, goto, track

and ends with

    def osclab_controllers():
        return osclab.lab4.controllers(sys.modules[__name__])

so that `osclab shell --controllers lab4.py --replace` runs its laws under the lab's command names
and `osclab check lab4 DIR` grades them. Before each call the kit fills `kit` (numpy arrays, SI
units, copies the student may keep): g_time, g_q, g_dq, g_x ([p; theta], theta aliased to the
desired pose last set), g_dx ([v; w]), g_goal (the command's x_f), g_E ((3+k) x 6), g_Einverse
(6 x (3+k)), g_J, g_Lambda, g_M (the mass matrix), g_mu, g_p, g_G, g_kp, g_kv, g_dxmax (vmax), g_wmax, g_ddxmax (amax),
g_singularities, g_orientation (the representation's name), g_quaternion; the student's code
sets g_tau (n torques, N m) and may set g_xd, g_dxd (the gather file's desired columns).
"""
import numpy as np

import osclab


class _Kit:
    """The kit's globals (one run at a time per process, as in the course's kit)."""

    def __init__(self):
        self.g_xd = None
        self.g_dxd = None
        self.g_goal = None
        self.g_tau = None


kit = _Kit()


def Einverse(x, orientation=None):
    """E+(theta) of a pose x = [p; theta], 6 x (3+k), in the session's representation."""
    rep = orientation or kit.g_orientation
    x = np.asarray(x, dtype=float)
    ep = osclab.Eplus(rep, x[3:])
    out = np.zeros((6, len(x)))
    out[:3, :3] = np.eye(3)
    out[3:, 3:] = ep
    return out


def E(x, orientation=None):
    """E(theta) of a pose x = [p; theta], (3+k) x 6."""
    rep = orientation or kit.g_orientation
    x = np.asarray(x, dtype=float)
    e = osclab.E(rep, x[3:])
    out = np.zeros((len(x), 6))
    out[:3, :3] = np.eye(3)
    out[3:, 3:] = e
    return out


def _load(input):
    p = input.parameters
    kit.g_time = input.t
    kit.g_q = np.array(input.q)
    kit.g_dq = np.array(input.dq)
    kit.g_orientation = p.representation
    kit.g_quaternion = p.representation == "quaternion"
    x = np.array(input.pose())
    k = len(x) - 3
    xd = kit.g_xd
    if xd is not None and len(xd) == 3 + k and np.all(np.isfinite(xd)):
        x = np.array(input.pose(np.asarray(xd, dtype=float)[3:]))
    kit.g_x = x
    kit.g_dx = np.array(input.twist)
    kit.g_E = E(x)
    kit.g_Einverse = Einverse(x)
    kit.g_J = np.array(input.J)
    kit.g_Lambda = np.array(input.Lambda)
    kit.g_M = np.array(input.M)
    kit.g_mu = np.array(input.mu)
    kit.g_p = np.array(input.p)
    kit.g_G = np.array(input.G)
    kit.g_kp, kit.g_kv = p.kp, p.kv
    kit.g_dxmax, kit.g_wmax, kit.g_ddxmax = p.vmax, p.wmax, p.amax
    kit.g_singularities = 1 if input.singular["any"] else 0
    kit.g_tau = np.zeros(input.dof)


def _torques(function, n):
    tau = kit.g_tau
    try:
        tau = np.asarray(tau, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{function} left g_tau as a {type(kit.g_tau).__name__}, "
                         "not n numbers") from None
    if tau.shape != (n,):
        raise ValueError(f"{function} left g_tau with the shape {tau.shape}, the arm has "
                         f"{n} joints")
    return tau


class _KitLaw(osclab.Controller):
    def __init__(self, module, name, arguments, init, servo, help):
        self.module, self.name = module, name
        self.arguments, self.help = arguments, help
        self.init, self.servo = init, servo

    def start(self, start):
        self.goal = None if start.goal is None else np.array(start.goal)
        kit.g_goal = self.goal
        kit.g_xd = None
        _load(start.now)
        kit.g_xd = kit.g_x.copy()
        kit.g_dxd = np.zeros(6)
        getattr(self.module, self.init)()

    def torques(self, input):
        kit.g_goal = self.goal
        _load(input)
        getattr(self.module, self.servo)()
        return _torques(self.servo, input.dof)

    def desired(self, t):
        xd, dxd = kit.g_xd, kit.g_dxd
        if xd is None or not 3 <= len(xd) <= 12:
            return None
        d = {"x": np.asarray(xd, dtype=float)}
        if dxd is not None and len(dxd) == 6:
            d["twist"] = np.asarray(dxd, dtype=float)
        return d


class _OpDynamicsProbe(osclab.Controller):
    arguments = "numbers"
    numbers = [{"name": n, "unit": "", "low": -1e6, "high": 1e6, "to_si": 1.0}
               for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
    help = "Lab 4's OpDynamics(F), the student's, with F constant (m/s^2, rad/s^2)"

    def __init__(self, module):
        self.module = module

    def start(self, start):
        self.force = np.array(start.numbers, dtype=float)

    def torques(self, input):
        kit.g_goal = None
        kit.g_xd = None
        _load(input)
        self.module.OpDynamics(self.force.copy())
        return _torques("OpDynamics", input.dof)


_LAWS = [
    ("nhold", "none", "initNholdControl", "nholdControl",
     "Lab 4's nhold, the student's: PD hold, Gamma = J^T F + G"),
    ("ngoto", "pose", "initNgotoControl", "ngotoControl",
     "Lab 4's ngoto, the student's: velocity saturation, non-dynamic"),
    ("ntrack", "pose", "initNtrackControl", "ntrackControl",
     "Lab 4's ntrack, the student's: cubic spline, non-dynamic"),
    ("hold", "none", "initHoldControl", "holdControl",
     "Lab 4's hold, the student's: PD hold through OpDynamics"),
    ("goto", "pose", "initGotoControl", "gotoControl",
     "Lab 4's goto, the student's: velocity saturation through OpDynamics"),
    ("track", "pose", "initTrackControl", "trackControl",
     "Lab 4's track, the student's: cubic spline through OpDynamics"),
]


def controllers(module):
    """The kit's controllers over the student's module: {name: controller} for
    osclab_controllers(). Every function the handout names must be there."""
    missing = [f for _, _, i, s, _ in _LAWS for f in (i, s) if not callable(getattr(module, f, None))]
    if not callable(getattr(module, "OpDynamics", None)):
        missing.insert(0, "OpDynamics")
    if missing:
        raise AttributeError("the kit's functions are missing: " + ", ".join(missing))
    out = {name: _KitLaw(module, name, args, init, servo, help)
           for name, args, init, servo, help in _LAWS}
    out["opdynamics"] = _OpDynamicsProbe(module)
    return out
