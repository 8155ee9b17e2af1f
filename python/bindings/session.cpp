// The Session (every control mode and setting, run, status), typed poses, and the Recorder
// (rows in memory as numpy arrays, or the gather file and its sidecar as the shell writes them).
// Long calls release the GIL; Ctrl-C stops a run between the integrator's steps.
#include "session/Session.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <csignal>
#include <mutex>

#include "Bindings.h"
#include "PyModel.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"

namespace py = pybind11;
using Eigen::VectorXd;

namespace osclab::python {

namespace {

// ---- Ctrl-C: while any run is under way, SIGINT raises the one flag every session reads ----

std::atomic<bool> g_interrupt{false};
std::mutex g_signal_mutex;
int g_running = 0;
struct sigaction g_python_handler;

// In a Python controller's code, Ctrl-C is Python's KeyboardInterrupt there (it may never
// return to osclab); elsewhere the flag the run reads between steps.
extern "C" void onSigint(int) {
    if (!interruptsController()) g_interrupt.store(true);
}

// Installs the handler for the length of a run (from any thread; the first installs, the last
// restores Python's). A Ctrl-C that came after the run had ended is given back to Python.
class InterruptScope {
  public:
    InterruptScope() {
        std::lock_guard<std::mutex> lock(g_signal_mutex);
        if (g_running++ == 0) {
            struct sigaction ours {};
            ours.sa_handler = onSigint;
            sigemptyset(&ours.sa_mask);
            sigaction(SIGINT, &ours, &g_python_handler);
        }
    }
    ~InterruptScope() {
        std::lock_guard<std::mutex> lock(g_signal_mutex);
        if (--g_running == 0) {
            sigaction(SIGINT, &g_python_handler, nullptr);
            if (g_interrupt.exchange(false)) {
                py::gil_scoped_acquire gil;
                PyErr_SetInterrupt();
            }
        }
    }
};

// A long call: the GIL released, Ctrl-C stopping it.
template <typename F>
auto longCall(F&& f) {
    InterruptScope scope;
    py::gil_scoped_release release;
    return f();
}

// A session reading the one flag Ctrl-C raises.
std::unique_ptr<Session> newSession(RobotModel model) {
    auto s = std::make_unique<Session>(std::move(model));
    s->useInterruptFlag(g_interrupt);
    return s;
}

Law law(const std::string& name) {
    if (name == "dynamic") return Law::Dynamic;
    if (name == "non-dynamic" || name == "nondynamic") return Law::NonDynamic;
    raiseError("law: expected 'dynamic' or 'non-dynamic', got '" + name + "'");
}

GainFamily family(const std::string& name) {
    if (name == "both") return GainFamily::Both;
    if (name == "joint") return GainFamily::Joint;
    if (name == "operational") return GainFamily::Operational;
    if (name == "posture") return GainFamily::Posture;
    raiseError("gains: expected 'both', 'joint', 'operational' or 'posture', got '" + name + "'");
}

Session::Policy policy(const std::string& name) {
    if (name == "lab") return Session::Policy::Lab;
    if (name == "none") return Session::Policy::None;
    if (name == "damped") return Session::Policy::Damped;
    raiseError("policy: expected 'lab', 'none' or 'damped', got '" + name + "'");
}

// Without a representation the values are in the session's (`orientation NAME`), as a shell
// line's are.
Pose makePose(const Eigen::Vector3d& position, const std::optional<std::vector<double>>& values,
              const std::optional<std::string>& representation, bool degrees) {
    Pose p = Pose::point(position);
    if (values) {
        const AngleUnit unit = degrees ? AngleUnit::Degree : AngleUnit::Radian;
        p.orientation = representation
                            ? Orientation::of(parseRepresentation(*representation), *values, unit)
                            : Orientation::inSessionRepresentation(*values, unit);
    }
    return p;
}

constexpr const char* kLawDoc = " law: 'dynamic' (the default) or 'non-dynamic' (the n* command).";

void bindPose(py::module_& m) {
    py::class_<Pose>(m, "Pose",
                     "A goal pose: the tip's position (m, base frame) and optionally an "
                     "orientation as values in a representation (angles in rad, or degrees "
                     "with degrees=True); without a representation, the values are in that of "
                     "the session that takes the pose (its `orientation`, a quaternion by "
                     "default). Without an orientation it is a point: a position task's goal.")
        .def(py::init(&makePose), py::arg("position"), py::arg("orientation") = py::none(),
             py::arg("representation") = py::none(), py::arg("degrees") = false)
        .def_property_readonly(
            "position", [](const Pose& p) { return p.position; }, "The tip's position (m).")
        .def_property_readonly(
            "orientation",
            [](const Pose& p) -> py::object {
                if (!p.orientation) return py::none();
                return py::cast(p.orientation->values);
            },
            "The orientation's values (None: a point).")
        .def_property_readonly(
            "representation",
            [](const Pose& p) -> py::object {
                if (!p.orientation || p.orientation->session_representation) return py::none();
                return py::cast(representationName(p.orientation->representation));
            },
            "The orientation's representation (None: a point, or the session's).")
        .def_property_readonly(
            "degrees",
            [](const Pose& p) { return p.orientation && p.orientation->unit == AngleUnit::Degree; },
            "Whether its angles are in degrees.");
}

void bindModes(py::class_<Session>& s) {
    // ---- the control modes ----
    s.def("float_arm", &Session::floatArm, "float: no torque.");
    s.def(
        "joint_hold", [](Session& x, const std::string& l) { x.jointHold(law(l)); },
        py::arg("law") = "dynamic", (std::string("jhold / njhold.") + kLawDoc).c_str());
    s.def(
        "joint_goto",
        [](Session& x, const VectorXd& q, const std::string& l) { x.jointGoto(q, law(l)); },
        py::arg("q"), py::arg("law") = "dynamic",
        (std::string("jgoto / njgoto q (rad).") + kLawDoc).c_str());
    s.def(
        "joint_track",
        [](Session& x, const VectorXd& q, const std::string& l) { return x.jointTrack(q, law(l)); },
        py::arg("q"), py::arg("law") = "dynamic",
        (std::string("jtrack / njtrack q (rad): the joint spline; returns its duration (s).") +
         kLawDoc)
            .c_str());
    s.def(
        "hold", [](Session& x, const std::string& l) { x.hold(law(l)); },
        py::arg("law") = "dynamic",
        (std::string("hold / nhold: the tip pose now.") + kLawDoc).c_str());
    s.def(
        "goto", [](Session& x, const Pose& p, const std::string& l) { x.gotoPose(p, law(l)); },
        py::arg("pose"), py::arg("law") = "dynamic",
        (std::string("goto / ngoto pose, with velocity saturation.") + kLawDoc).c_str());
    s.def(
        "track",
        [](Session& x, const Pose& p, const std::string& l) {
            const TrackPlan plan = x.track(p, law(l));
            py::dict r;
            r["duration"] = plan.duration;
            r["binding"] = plan.binding;
            return r;
        },
        py::arg("pose"), py::arg("law") = "dynamic",
        (std::string("track / ntrack pose: the operational spline; returns {'duration': s, "
                     "'binding': 'vmax' | 'amax' | 'wmax'}.") +
         kLawDoc)
            .c_str());
    s.def(
        "xtrack",
        [](Session& x, const Pose& p, const std::string& l) { return x.xtrack(p, law(l)); },
        py::arg("pose"), py::arg("law") = "dynamic",
        (std::string("xtrack / nxtrack pose: its IK, then the joint spline; returns its duration "
                     "(s).") +
         kLawDoc)
            .c_str());
}

void bindSettings(py::class_<Session>& s) {
    // ---- gains, limits, laws and rules ----
    s.def(
        "set_kp", [](Session& x, double v, const std::string& f) { x.setKp(v, family(f)); },
        py::arg("kp"), py::arg("family") = "both",
        "kp (1/s^2) of 'both' mode families, 'joint', 'operational' or 'posture'.");
    s.def(
        "set_kv", [](Session& x, double v, const std::string& f) { x.setKv(v, family(f)); },
        py::arg("kv"), py::arg("family") = "both", "kv (1/s), as set_kp.");
    s.def(
        "set_gains",
        [](Session& x, double kp, double kv, const std::string& f) {
            x.setGains(kp, kv, family(f));
        },
        py::arg("kp"), py::arg("kv"), py::arg("family") = "both", "kp (1/s^2) and kv (1/s).");
    s.def("set_vmax", &Session::setVmax, py::arg("v"), "vmax (m/s).");
    s.def("set_amax", &Session::setAmax, py::arg("a"), "amax (m/s^2).");
    s.def("set_wmax", &Session::setWmax, py::arg("w"), "wmax (rad/s).");
    s.def("set_dqmax", &Session::setDqmax, py::arg("dq"), "dqmax (rad/s).");
    s.def("set_ddqmax", &Session::setDdqmax, py::arg("ddq"), "ddqmax (rad/s^2).");
    s.def("set_limits", &Session::setLimits, py::arg("vmax"), py::arg("amax"), py::arg("wmax"),
          "vmax (m/s), amax (m/s^2), wmax (rad/s) at once.");
    s.def("set_sbound", &Session::setSbound, py::arg("sbound"),
          "The singularity threshold (dimensionless).");
    s.def(
        "set_duration_rule",
        [](Session& x, const std::string& r) { x.setDurationRule(parseDurationRule(r)); },
        py::arg("rule"), "spline 'lab' (the assignment's) | 'exact'.");
    s.def("set_feedforward", &Session::setFeedforward, py::arg("on"),
          "feedforward on|off (osclab's option; off is the assignment's law).");
    s.def("set_matched_stiffness", &Session::setMatchedStiffness, py::arg("on"),
          "nstiffness lambda (True) | unit.");
    s.def(
        "set_tie_rule", [](Session& x, const std::string& r) { x.setTieRule(parseTieRule(r)); },
        py::arg("rule"), "tie 'handout' | 'typed' (the slerp's quaternion sign).");
    s.def(
        "set_alias_rule",
        [](Session& x, const std::string& r) { x.setAliasRule(parseAliasRule(r)); },
        py::arg("rule"), "alias 'typed' | 'nearest'.");
    s.def("set_elbow", &Session::setElbow, py::arg("bits"),
          "The kit PUMA's IK branch bits 0..7, or None: the current branch.");
    s.def(
        "set_policy",
        [](Session& x, const std::string& p, double sigma0, double eps2max) {
            x.setPolicy(policy(p), sigma0, eps2max);
        },
        py::arg("policy"), py::arg("sigma0") = 0.05, py::arg("eps2max") = 0.01,
        "policy 'lab' | 'none' | 'damped': what OpDynamics does near singularities.");
    s.def(
        "set_orientation",
        [](Session& x, const std::string& r) { x.setOrientation(parseRepresentation(r)); },
        py::arg("representation"),
        "The representation the operational modes plan in (e.g. 'quaternion', 'euler-zyz').");

    // ---- the task and the null space ----
    s.def(
        "set_task",
        [](Session& x, const std::string& t, std::vector<std::string> levels) {
            x.setTask(parseTaskSpace(t), std::move(levels));
        },
        py::arg("task"), py::arg("levels") = std::vector<std::string>{},
        "task 'pose' | 'position' | 'hierarchy' (with its levels).");
    s.def("set_posture", py::overload_cast<bool>(&Session::setPosture), py::arg("on"),
          "posture on: the configuration at each task's start.");
    s.def("set_posture", py::overload_cast<const VectorXd&>(&Session::setPosture), py::arg("q"),
          "A fixed posture (rad).");
    s.def(
        "set_null_space",
        [](Session& x, const std::string& p) { x.setNullSpace(parseNullSpacePolicy(p)); },
        py::arg("policy"), "null 'dynamic' | 'kinematic' | 'none'.");
    s.def("set_limit_avoidance", &Session::setLimitAvoidance, py::arg("on"),
          py::arg("margin") = py::none(), "Joint-limit avoidance in the null space (margin, rad).");
}

void bindArmAndTime(py::class_<Session>& s) {
    // ---- the arm and the plant ----
    s.def("set_q", &Session::setQ, py::arg("q"), "At rest at q (rad), under float.");
    s.def("set_x", &Session::setX, py::arg("pose"), "At rest at the pose's IK, under float.");
    s.def("set_payload", &Session::setPayload, py::arg("mass"),
          py::arg("com") = Eigen::Vector3d::Zero(),
          "An unmodelled load at the tool, in the plant only (kg; m in the tool frame).");
    s.def(
        "perturb",
        [](Session& x, int joint, const std::string& property, double factor) {
            x.perturb(joint, parseLinkProperty(property), factor);
        },
        py::arg("joint"), py::arg("property"), py::arg("factor"),
        "Scales link `joint`'s (0-based) 'mass', 'com' or 'inertia' in the plant only.");
    s.def("set_plant", &Session::setPlant, py::arg("file"),
          "The true arm from another model file ('' : the model again).");
    s.def("set_friction", &Session::setFriction, py::arg("on"),
          "friction on|off: the model's joint friction in the plant.");
    s.def("set_torque_limits", &Session::setTorqueLimits, py::arg("on"),
          "torqlim on|off: the actuators saturate at the model's torque limits.");
    s.def("set_joint_limits", &Session::setJointLimits, py::arg("on"),
          "jlimit on|off: the joints' stops in the plant.");
    s.def("reset", &Session::reset, "Back to the initial state and the default parameters.");

    // ---- time and integration ----
    s.def(
        "run", [](Session& x, double seconds) { longCall([&] { x.run(seconds); }); },
        py::arg("seconds"),
        "wait: advances simulated time by `seconds`, recording through every attached "
        "Recorder. Releases the GIL; Ctrl-C stops it (KeyboardInterrupt, the recording whole "
        "up to there); a divergence raises osclab.DivergenceError.");
    s.def(
        "settle",
        [](Session& x, double tol, double timeout) { longCall([&] { x.settle(tol, timeout); }); },
        py::arg("tol") = 1e-3, py::arg("timeout") = 20.0,
        "Runs until the tip is within tol (m) of its goal and slower than tol m/s, the motion "
        "finished; osclab.Error after timeout (s).");
    s.def("set_integrator", &Session::setIntegrator, py::arg("name"),
          py::arg("accuracy") = py::none(),
          "integrator NAME [ACCURACY] (e.g. 'rkm', 'cvode-bdf').");
    s.def("set_servo_rate", &Session::setServoRate, py::arg("hz"),
          "The controller sampled at hz (zero-order hold).");
    s.def("set_servo_delay", &Session::setServoDelay, py::arg("ticks"),
          "servo delay N: each tick's command applied N ticks later (0 to 1000; sampled only).");
    s.def("set_continuous", &Session::setContinuous,
          "The controller evaluated at every force evaluation.");
    s.def("set_pace", &Session::setPace, py::arg("rate"),
          "simspeed: at most rate x real time (0: as fast as it can); changes nothing in the run.");
    s.def_property_readonly("pace", &Session::pace, "The pace set (0: none).");
    s.def_property_readonly("measured_speed", &Session::measuredSpeed,
                            "Simulated s per wall s of the last run (0: none yet).");
}

void bindReadings(py::class_<Session>& s) {
    // ---- what the arm is doing ----
    s.def_property_readonly("time", &Session::time, "Simulated time (s).");
    s.def_property_readonly("dof", &Session::dof, "The number of joints.");
    s.def_property_readonly("q", &Session::q, "Joint angles (rad).");
    s.def_property_readonly("dq", &Session::dq, "Joint rates (rad/s).");
    s.def_property_readonly("torque", &Session::torque, "The torques applied now (N m).");
    s.def_property_readonly("mode", &Session::modeName, "The control mode's command name.");
    s.def(
        "pose",
        [](const Session& x, const std::string& rep) { return x.pose(parseRepresentation(rep)); },
        py::arg("representation") = "quaternion", "The tip's pose [p (m); theta (rad)].");
    s.def("goal_distance", &Session::goalDistance, "The tip's distance from its goal (m).");
    s.def(
        "command",
        [](const Session& x, const VectorXd& q, const VectorXd& dq, std::optional<double> t) {
            bool fallback = false;
            const VectorXd tau = x.commandAt(t ? *t : x.time(), q, dq, &fallback);
            py::dict d;
            d["tau"] = tau;
            d["fallback"] = fallback;
            return d;
        },
        py::arg("q"), py::arg("dq"), py::arg("t") = py::none(),
        "The active controller's command at the joint state q (rad), dq (rad/s) and time t (s; "
        "None: the session's time): {'tau' (N m), 'fallback'}. The servo's own computation, on "
        "the controller's model: a loop of your own can drive its plant with it (docs/"
        "python.md). Changes nothing.");
    s.def("pose_shown", &Session::poseShown,
          "xpos: the tip's pose in the session's representation, angles in degrees.");
    s.def(
        "operational_force",
        [](const Session& x) -> py::object {
            Eigen::Matrix<double, 6, 1> F;
            if (!x.operationalForce(F)) return py::none();
            return py::cast(Vector6d(F));
        },
        "F as the mode's law commands it now (N, N m), or None outside the operational modes.");
    s.def(
        "tip_wrench", [](const Session& x) { return Vector6d(x.tipWrench()); },
        "wforce: the wrench at the operational point beyond gravity's compensation, "
        "f = Jbar^T (tau - G) (N, N m).");
    s.def(
        "desired_tip",
        [](const Session& x) -> py::object {
            Eigen::Vector3d p;
            Eigen::Matrix3d R;
            Eigen::Matrix<double, 6, 1> twist;
            if (!x.desiredTip(p, R, &twist)) return py::none();
            py::dict d;
            d["p"] = p;
            d["R"] = R;
            d["twist"] = Vector6d(twist);
            return d;
        },
        "The controller's desired tip now: {'p' (m), 'R', 'twist' [v; w]}, or None without one.");
    s.def("status", &Session::status, "What `status` prints.");
    s.def(
        "settings",
        [](const Session& x) {
            return py::module_::import("json").attr("loads")(x.settingsJson());
        },
        "Every setting of the physics and the control, as the sidecar records it (SI, rad).");
    s.def(
        "command_log",
        [](const Session& x) {
            py::list out;
            for (const LoggedCommand& c : x.commandLog()) {
                py::dict d;
                d["t"] = c.t;
                d["t_end"] = c.t_end;
                d["line"] = c.line;
                d["error"] = c.error;
                out.append(d);
            }
            return out;
        },
        "The shell line of every command so far (what the sidecar and `osclab rerun` use).");
    s.def("attach", &Session::attach, py::arg("recorder"),
          "Records through `recorder` from now on (its first row now).");
    s.def("detach", &Session::detach, py::arg("recorder"),
          "Stops recording through it (a file's sidecar final).");
}

void bindRecorder(py::module_& m) {
    py::class_<Recorder>(
        m, "Recorder",
        "Gather rows of a session's run at a rate: in memory (Recorder(session, rate)) or to a "
        "gather file with its sidecar, as the shell's startgather writes them (Recorder(session, "
        "path, rate, overwrite)). Attach it to start.")
        .def(py::init<const Session&, double>(), py::arg("session"), py::arg("rate") = 0.0,
             py::keep_alive<1, 2>(), "Rows in memory at rate Hz (0: the servo rate).")
        .def(py::init<const Session&, const std::string&, double, bool>(), py::arg("session"),
             py::arg("path"), py::arg("rate"), py::arg("overwrite") = false, py::keep_alive<1, 2>(),
             "Rows to the gather file `path` (sidecar PATH.json) at rate Hz (0: the servo rate).")
        .def_property_readonly("rate", &Recorder::rate, "Hz.")
        .def_property_readonly("path", &Recorder::path, "The gather file ('' in memory).")
        .def_property_readonly("row_count", &Recorder::rowCount, "Rows recorded so far.")
        .def_property_readonly("columns", &Recorder::columns,
                               "The gather file's column names (docs/shell.md).")
        .def_property_readonly("finished", &Recorder::finished,
                               "Whether the recording ended (detached, failed, session gone).")
        .def("rows", &Recorder::rows,
             "The memory rows as a 2-D array, one column per name ('mode' is NaN here).")
        .def("column", &Recorder::column, py::arg("name"), "One column's values.");
}

}  // namespace

void bindSession(py::module_& m) {
    bindPose(m);
    py::class_<Session> s(
        m, "Session",
        "One arm under the lab's control modes: what a shell session owns, as methods (docs/"
        "python.md lists the shell command of each). SI units, angles in rad. Bad input raises "
        "osclab.Error with the shell's one line and changes nothing. Each command is logged as "
        "its shell line, so a gather file recorded here reruns with `osclab rerun`.");
    s.def(py::init([](const PyModel& model) { return newSession(model.model); }), py::arg("model"),
          "The arm of `model` at q = 0, at rest, under float, with the assignment's laws and "
          "default parameters, the rkm integrator at 1e-6 and a 1000 Hz sampled servo.");
    s.def(py::init([] { return newSession(loadModelFile(defaultModelPath())); }),
          "The kit PUMA 560 (osclab.default_model_path()).");
    bindModes(s);
    bindSettings(s);
    bindArmAndTime(s);
    bindReadings(s);
    bindForce(s);
    bindController(m, s);
    bindRecorder(m);
}

}  // namespace osclab::python
