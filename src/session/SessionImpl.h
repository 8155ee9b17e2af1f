#pragma once
// The Session's parts (session/Session.h): internal to the library, with Simbody behind it. Not
// installed.

#include <atomic>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "contact/ForceSensor.h"
#include "contact/Scene.h"
#include "control/Controllers.h"
#include "control/ForceTask.h"
#include "model/PumaInverseKinematics.h"
#include "session/Session.h"
#include "session/ValueRanges.h"
#include "simulation/Simulation.h"
#include "trajectory/PoseInput.h"

namespace osclab {

namespace detail {
std::string num(double v);  ///< "%.9g", −0 as 0
/// The shortest text that reads back as `v` (0 as "0"): a number in a logged shell line.
std::string exact(double v);
/// An angle `rad` as degrees whose text the shell turns back into `rad` exactly.
std::string degrees(double rad);
std::string degreeList(const Eigen::VectorXd& q);  ///< degrees(q_i), space-separated
inline const char* onOff(bool on) { return on ? "on" : "off"; }
}  // namespace detail

struct Session::Impl {
    explicit Impl(RobotModel model);
    ~Impl();

    // The call under way (CallGuard): its thread holds call_mutex, guard_depth counts its
    // nested calls (a recorder reading the session during a run), busy_call names the outermost.
    std::recursive_mutex call_mutex;
    int guard_depth = 0;
    std::atomic<const char*> busy_call{nullptr};

    // A new simulation: the defaults of parameters, integrator and servo (SimulationOptions).
    void resetSimulation();
    // The parameters changed: controllers made from now on take them.
    void changed() { sim->setParameters(params); }
    // `v` (SI) of `command`'s `value` within its range, `scale` converting to the typed unit.
    static double ranged(const char* command, const char* value, double v, double scale = 1.0);
    Eigen::VectorXd jointGoal(const std::string& command, const Eigen::VectorXd& q,
                              const std::vector<std::string>& typed = {}) const;
    TypedPose typedPose(const std::string& command, const Pose& pose);
    Eigen::VectorXd inverseKinematics(const std::string& command, const TypedPose& pose) const;
    void requireReachable(const std::string& command, const TypedPose& pose) const;
    void requireTaskFits(const std::string& command) const;
    TypedPose operationalGoal(const std::string& command, const Pose& goal);
    void warnIfDampingUnstable(const std::string& command) const;
    const ControlParameters& startTask();
    void start(std::unique_ptr<Controller> controller, const std::string& command);
    double jointSpline(const std::string& command, const Eigen::VectorXd& q_goal, Law law);
    TrackPlan operationalSpline(const std::string& command, const TypedPose& goal, Law law);
    void installTrueArm(const std::string& command, const TrueArm& next);
    // With `progress` (a command's name), a line of progress on the notes stream every 5 s.
    void advance(double duration, const char* progress);
    void settle(double tol, double timeout);
    double goalDistance() const;
    std::string nullSpaceStatus() const;
    bool desiredTip(Eigen::Vector3d& p_d, Eigen::Matrix3d& R_d, Vector6d* twist_d) const;
    // The watcher's frame, when there is one.
    void watch() const;
    std::string lawStatus() const;

    // ---- the session's own command log (Session::setCallLog; SessionLog.cpp) ----
    using Lines = std::vector<std::string>;
    // Runs `body`, a command method's work; when the session logs its calls and this one is not
    // made inside another, then logs `lines()` (its shell lines, made after the body), with the
    // times and, when it failed after time moved on (a run stopped by Ctrl-C, a divergence), the
    // error.
    template <class LinesFn, class Body>
    auto logged(LinesFn&& lines, Body&& body) -> decltype(body()) {
        if (!log_calls || call_depth > 0) return body();
        struct Depth {
            int& d;
            explicit Depth(int& x) : d(++x) {}
            ~Depth() { --d; }
        };
        const double t0 = sim->time();
        plan.clear();
        try {
            if constexpr (std::is_void_v<decltype(body())>) {
                {
                    const Depth depth(call_depth);
                    body();
                }
                record(t0, lines(), "");
            } else {
                auto result = [&] {
                    const Depth depth(call_depth);
                    return body();
                }();
                record(t0, lines(), "");
                return result;
            }
        } catch (const std::exception& e) {
            if (sim->time() != t0) record(t0, lines(), e.what());
            throw;
        }
    }
    void record(double t0, const Lines& lines, const std::string& error);
    void append(LoggedCommand command);  // into the log, every file recorder's sidecar rewritten
    // A setting without a range: `apply` it and log `line`.
    template <class Apply>
    void setting(const std::string& line, Apply&& apply) {
        logged([&] { return Lines{line}; }, std::forward<Apply>(apply));
    }
    void setParameter(const char* name, const char* value, double& field, double v,
                      double scale = 1.0);
    void setElbowBits(ElbowBits bits);
    void setTaskLevels(TaskSpace task, std::vector<std::string> levels);
    // The shell's text of a goal pose under the session's representation.
    std::string poseText(const Pose& pose) const;

    // A new simulation of `arm` under the session's scene, sensor and force bound.
    std::unique_ptr<Simulation> makeSimulation(const RobotModel& arm,
                                               const SimulationOptions& options) const;
    // Whether the session has anything of contact to record (a scene or the force task on): the
    // free-space status, sidecar and gather files stay as they were without.
    bool contactShown() const { return !scene.empty() || force_control; }
    std::string forceStatus() const;
    // A change of the force task (ForceTask), in the session and in the task running now from
    // its next tick on; refused (SessionError) where the running task cannot take it.
    void changeForce(const std::function<void(ForceTask&)>& change);

    RobotModel model;  // the controller's model (and the plant's, unless true_arm says more)
    Scene scene;       // the surfaces the tool can touch (empty: free space)
    ForceTask force;   // the force task's parameters
    bool force_control = false;  // fcontrol on: the operational modes take the force task
    SensorModel sensor;
    double force_bound = Simulation::kDefaultForceBound;
    // What the runs warned of (Session::warnings), and the joints warned of in this run.
    std::vector<std::string> warnings;
    // After a chunk of a run: a joint that passed its velocity limit, once a joint and run.
    void warnOfVelocityLimits();
    std::vector<bool> warned;
    TrueArm true_arm;
    std::string digest;
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<PumaInverseKinematics> ik;  // null when the model is not a kit PUMA
    ControlParameters params;
    ControlParameters task_params;  // the current operational task's (its posture)
    Representation typed_rep = Representation::Quaternion;
    ElbowBits elbow;                 // the IK branch setx and xtrack use; none: the current one
    bool matched_stiffness = false;  // nstiffness lambda
    double pace = 0.0;               // at most this × real time; 0: as fast as it can
    double measured_speed = 0.0;     // simulated s per wall s of the last run
    std::atomic<bool> own_interrupt{false};
    std::atomic<bool>* interrupt = &own_interrupt;  // the session's own, or one it was given
    std::ostream* notes = &std::cerr;
    SessionWatcher* watcher = nullptr;
    std::vector<Recorder*> recorders;
    std::vector<LoggedCommand> log;
    // The controllers of one's own, by name (Session::addController).
    std::map<std::string, std::shared_ptr<const ControllerDeclaration>> user_controllers;
    // The built-in commands a controller of one's own replaces (addController's replace).
    std::set<std::string> replaced;
    bool isReplaced(const std::string& command) const { return replaced.count(command) > 0; }
    // Starts the registered controller `name` (Session::startController's work, unlogged);
    // returns the duration of its desired motion from now (0: a fixed goal).
    double startUser(const std::string& name, const Session::ControllerCall& call);
    Eigen::VectorXd start_q;  // q at a user controller's start (its input's)
    // The shell's text of a user controller's arguments.
    std::string controllerArguments(const ControllerDeclaration& d,
                                    const Session::ControllerCall& call) const;
    std::string plan;       // the last spline command's, JSON
    bool log_calls = true;  // each command method logs its shell line (off: the shell logs)
    int call_depth = 0;     // > 0 inside a command method: the calls it makes are not logged
};

// Holds the session for one public call (Session.h, CallGuard). A second thread's call does not
// wait (a Python caller waiting here would hold the GIL that a running session's callbacks
// need): it is refused in one line, the session unchanged.
class Session::CallGuard {
  public:
    CallGuard(const Session& session, const char* call)
        : impl_(*session.m_), lock_(impl_.call_mutex, std::try_to_lock) {
        if (!lock_.owns_lock()) {
            const char* other = impl_.busy_call.load();
            throw SessionError(std::string(call) + ": session busy: another thread is in " +
                               (other ? other : "a call") +
                               " (a Session takes one call at a time: wait for it to return, or "
                               "give each thread its own Session)");
        }
        if (impl_.guard_depth++ == 0) impl_.busy_call = call;
    }
    ~CallGuard() {
        if (--impl_.guard_depth == 0) impl_.busy_call = nullptr;
    }
    CallGuard(const CallGuard&) = delete;
    CallGuard& operator=(const CallGuard&) = delete;

  private:
    Impl& impl_;
    std::unique_lock<std::recursive_mutex> lock_;
};

}  // namespace osclab
