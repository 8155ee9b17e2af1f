#pragma once
// A Session: what one shell session owns, as a typed C++ API. The model and its chain, the
// controller's model and the true arm the plant simulates (payload, perturbations, another
// model file), the control parameters (held here once), the mode and its goal, the servo and the
// integrator. Every shell command is one method (docs/api.md lists them side by side); the shell
// (shell/Shell.h) parses a line and calls it.
//
// Units: SI, angles in rad, except where a Pose says otherwise (a Pose knows its orientation's
// representation and whether its angles are in degrees). Bad input throws SessionError with the
// one line the shell prints for it (the shell adds FILE:LINE), and changes nothing. A run that
// ends early leaves the state where it stopped and throws what stopped it: SessionError for an
// interrupt, and otherwise the simulation's own error (simulation/SimulationErrors.h):
// DivergenceError, ForceBoundExceeded, or SimulationError when the integrator failed.
//
// This header and the others a library user includes (session/Pose.h, session/Recorder.h,
// model/RobotModel.h, model/ModelFile.h, trajectory/*) include neither Simbody nor SUNDIALS: a
// program built with -DNDEBUG, -O3 or C++20 compiles against them (the Simbody parts stay
// behind a pointer, see the package test).

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/ContactReading.h"
#include "contact/ForceSensor.h"
#include "contact/Scene.h"
#include "control/ForceTask.h"
#include "control/TaskSpace.h"
#include "control/UserController.h"
#include "model/ModelPerturbation.h"
#include "model/RobotModel.h"
#include "session/Pose.h"
#include "simulation/SimulationErrors.h"
#include "trajectory/CubicSpline.h"
#include "trajectory/Orientation.h"

namespace osclab {

class Simulation;             // simulation/Simulation.h
struct ControlParameters;     // control/Controllers.h
class PumaInverseKinematics;  // model/PumaInverseKinematics.h
class Recorder;               // session/Recorder.h

/// A value or a request the session cannot take (nothing changed), or a run interrupted (the
/// state is the last one reached; a divergence, the force bound and the integrator's failure
/// throw the errors of simulation/SimulationErrors.h instead). what() is one line, starting with
/// the shell command's name ("goto: goal out of reach: …").
class SessionError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A failure outside the input: a file the disk does not take. Its recording is whole up to its
/// last row (exit code 1 in the programs, not the 2 of bad input).
class SessionFailure : public SessionError {
  public:
    using SessionError::SessionError;
};

/// settle's timeout passed before the arm settled: the run went on to it, the state is the last
/// one reached (not bad input: nothing was refused). what() says how far it was.
class NotSettled : public SimulationError {
  public:
    using SimulationError::SimulationError;
};

/// The two families of laws: the non-dynamic (the shell's n* commands: Γ = JᵀF + G, G′ + G) and
/// the dynamic (Γ = Jᵀ(ΛF + μ + p), M G′ + b + G).
enum class Law { NonDynamic, Dynamic };

/// Whose gains a setKp/setKv sets.
enum class GainFamily { Both, Joint, Operational, Posture };

/// The IK branch setX and xtrack use on the kit PUMA (its closed-form IK): the kit's bits, 1 the
/// shoulder back, 2 the elbow down, 4 the wrist flipped. None: the arm's current branch.
using ElbowBits = std::optional<int>;

/// What the session tells a watcher (the live 3-D view) after every command and every chunk of
/// simulated time (at most 10 ms): base frame W, SI units.
struct SessionFrame {
    double t = 0;                       ///< s
    const RobotModel* model = nullptr;  ///< the plant's model
    Eigen::VectorXd q;                  ///< rad
    bool has_desired = false;           ///< the controller has a desired tip pose
    Eigen::Vector3d p_WD = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_WD = Eigen::Matrix3d::Identity();
    std::string mode;
    bool fallback = false;
};

/// Watches a run without changing it: frame() reads, it never steps or realizes the simulation.
class SessionWatcher {
  public:
    virtual ~SessionWatcher() = default;
    virtual void frame(const SessionFrame& f) = 0;
};

/// One command of the session (a query is not one), as its sidecar records it and `osclab
/// rerun` runs it again (shell/Rerun.h): the simulated time when it started and ended, the line
/// as run (paths resolved), why it ended early when it did after moving time on, and what a
/// spline command planned (JSON text: its start, duration, binding limit, the slerp's tie, …).
struct LoggedCommand {
    double t = 0, t_end = 0;  ///< s
    std::string line;
    std::string error;  ///< empty when it completed
    bool interrupted = false;
    std::string planned;
};

/// The error of a Ctrl-C noticed between two commands (a script's lines), at time t (s): what
/// isInterruption recognises.
inline std::string interruptedNow(double t) {
    return "interrupted at t = " + std::to_string(t) + " s (Ctrl-C, between two lines)";
}

/// Whether a command's error says that its run was interrupted (Ctrl-C, a raised interrupt
/// flag): "interrupted at t = …", alone or after the command's name.
inline bool isInterruption(const std::string& error) {
    return error.rfind("interrupted at", 0) == 0 ||
           error.find(": interrupted at") != std::string::npos;
}

/// What a track planned: its duration (s) and the limit that set it ("vmax", "amax", "wmax").
struct TrackPlan {
    double duration = 0;
    std::string binding;
};

/// The commands that start a control mode (float, njhold, …, xtrack): what a sidecar lists
/// under "modes".
const std::vector<std::string>& sessionModeCommands();

class Session {
  public:
    /// The arm of `model` at q = 0, at rest, under float, with the default parameters (the
    /// assignment's laws and rules), the rkm integrator at 1e-6 and a 1000 Hz sampled servo,
    /// torque limits on. Throws SessionError when Simbody cannot build the model's plant.
    explicit Session(RobotModel model);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    // ---- controllers of one's own (control/UserController.h; docs/controllers.md) ----
    /// Registers `declaration`: its name becomes a command of its own (the shell's `NAME ARGS..`,
    /// startController). Throws SessionError, nothing registered, for a name that is not
    /// lowercase letters, digits and '_' starting with a letter, a built-in mode's name, one
    /// already registered, no factory, or number arguments without a valid range.
    /// With `replace`, the name may be one of the lab's built-in laws (njhold .. xtrack; the
    /// shell's --replace): that command and its Session method (hold, gotoPose, track, ...) then
    /// start this controller, which must declare the built-in's arguments; status, help and the
    /// sidecar say whose law runs.
    void addController(ControllerDeclaration declaration, bool replace = false);
    /// Loads the plugin library `library` (control/ControllerPlugin.h) and registers its
    /// controllers, each with the library's absolute path and SHA-256 as its origin and source;
    /// returns their names. Throws SessionError in one line, nothing registered, when the file is
    /// not a plugin, was built for another plugin ABI, changed since this process loaded it, or
    /// a controller refuses registration (`replace` as addController's). A library stays loaded
    /// for the process's life (its code may run in any session).
    /// A controller module (a Python file, `isControllerModule`) is read by the process's
    /// module loader instead (setControllerModuleLoader), with the same checks; without one
    /// (a C++ program: the programs hand such a command line to Python first, docs/
    /// controllers.md "From the command line") it is refused in one line.
    std::vector<std::string> loadControllers(const std::string& library, bool replace = false);
    /// Reads a controller module of another language: given the module's canonical path, its
    /// SHA-256 and the session loading it, returns its controllers' declarations, each with its
    /// origin and source set (a fresh instance of each controller per call: sessions share
    /// none). Throws SessionError (one line) to refuse the module.
    using ControllerModuleLoader = std::function<std::vector<ControllerDeclaration>(
        const std::string& path, const std::string& sha256, Session& session)>;
    /// Installs the process's loader of controller modules: the Python module osclab installs
    /// its own when it is imported. Not thread-safe against loads under way: install it first.
    static void setControllerModuleLoader(ControllerModuleLoader loader);
    static bool canLoadControllerModules();
    /// Whether `path` names a controller module (ends in .py) rather than a plugin library.
    static bool isControllerModule(const std::string& path);
    /// The shell's command words, which addController refuses (but the lab's laws under
    /// `replace`).
    static const std::vector<std::string>& shellCommandWords();
    /// The controllers of one's own registered, as a JSON array (name, origin, kind, file,
    /// sha256, class, arguments, replaces_built_in: the sidecar's "controllers"); "" for none.
    std::string controllersJson() const;
    /// Whether `name` is a built-in command whose law a controller of one's own replaces.
    bool replacesBuiltIn(const std::string& name) const;
    bool hasController(const std::string& name) const;
    /// The registered declaration `name`; throws SessionError naming the registered ones.
    const ControllerDeclaration& controllerDeclaration(const std::string& name) const;
    std::vector<std::string> controllerNames() const;  ///< sorted
    /// What a controller's command is given, as its declaration's arguments say: a goal pose
    /// (Pose), joint angles (Joints, rad) or numbers (Numbers, in their declared units).
    struct ControllerCall {
        std::optional<Pose> pose;
        Eigen::VectorXd q;
        std::vector<double> numbers;
    };
    /// Starts the registered controller `name` now, as its shell line does (logged as that line):
    /// the arguments checked (a pose reachable, joints within their limits, numbers within their
    /// ranges), then the declaration's factory called with the state and parameters now. Throws
    /// SessionError naming the controller, nothing changed, when any of that refuses.
    void startController(const std::string& name, const ControllerCall& call = {});
    /// The active controller's origin ("built-in", or a user controller's declaration's).
    std::string controllerOrigin() const;

    // ---- the control modes (each starts now; run() moves time on) ----
    void floatArm();                                                   ///< float: no torque
    void jointHold(Law law = Law::Dynamic);                            ///< jhold, njhold
    void jointGoto(const Eigen::VectorXd& q, Law law = Law::Dynamic);  ///< jgoto (rad)
    /// jtrack (rad): the joint cubic spline under dqmax, ddqmax; returns its duration (s).
    double jointTrack(const Eigen::VectorXd& q, Law law = Law::Dynamic);
    void hold(Law law = Law::Dynamic);                        ///< hold, nhold: the tip pose now
    void gotoPose(const Pose& goal, Law law = Law::Dynamic);  ///< goto, ngoto
    /// track, ntrack: the operational cubic spline; returns its duration and binding limit.
    TrackPlan track(const Pose& goal, Law law = Law::Dynamic);
    /// xtrack, nxtrack: the goal's IK, then the joint spline; returns its duration (s).
    double xtrack(const Pose& goal, Law law = Law::Dynamic);

    // ---- gains and limits ----
    void setKp(double kp, GainFamily family = GainFamily::Both);  ///< 1/s²
    void setKv(double kv, GainFamily family = GainFamily::Both);  ///< 1/s
    void setGains(double kp, double kv, GainFamily family = GainFamily::Both);
    void setVmax(double v);      ///< m/s
    void setAmax(double a);      ///< m/s²
    void setWmax(double w);      ///< rad/s
    void setDqmax(double dq);    ///< rad/s
    void setDdqmax(double ddq);  ///< rad/s²
    /// vmax, amax, wmax at once (m/s, m/s², rad/s).
    void setLimits(double vmax, double amax, double wmax);
    void setSbound(double sbound);  ///< the singularity threshold (dimensionless)

    // ---- laws and rules (the assignment's by default; the others are osclab's options) ----
    void setDurationRule(DurationRule rule);  ///< spline lab|exact
    void setFeedforward(bool on);
    void setMatchedStiffness(bool on);  ///< nstiffness lambda (on) | unit
    void setTieRule(TieRule rule);
    void setAliasRule(AliasRule rule);
    void setElbow(ElbowBits bits);  ///< the kit PUMA only; 0..7 or none (current)
    /// policy lab|none|damped SIGMA0 EPS2MAX: what OpDynamics does near singularities.
    enum class Policy { Lab, None, Damped };
    void setPolicy(Policy policy, double sigma0 = 0.05, double eps2max = 0.01);
    /// The representation the operational modes plan in (and poseShown, the shell's typed
    /// poses and xpos use); axis-angle plans as a quaternion. A goal Pose in another
    /// representation is converted to this one (its rotation: a quaternion goal under Euler
    /// angles plans in the Euler angles of that rotation, their principal values).
    void setOrientation(Representation rep);

    // ---- the task and the null space ----
    void setTask(TaskSpace task, std::vector<std::string> levels = {});  ///< levels: hierarchy
    void setPosture(bool on);                   ///< on: the configuration at each task's start
    void setPosture(const Eigen::VectorXd& q);  ///< a fixed posture (rad)
    void setNullSpace(NullSpacePolicy policy);
    void setLimitAvoidance(bool on, std::optional<double> margin = std::nullopt);  ///< rad

    // ---- the arm and the plant ----
    void setQ(const Eigen::VectorXd& q);  ///< at rest at q (rad), under float
    void setX(const Pose& pose);          ///< at rest at the pose's IK, under float
    /// An unmodelled load at the tool, in the plant only (kg; m in the tool frame).
    void setPayload(double mass, const Eigen::Vector3d& com = Eigen::Vector3d::Zero());
    /// Scales link `joint`'s (0-based) mass, centre of mass or inertia in the plant only.
    void perturb(int joint, LinkProperty property, double factor);
    /// The true arm from another model file (its path as given), or the model again (empty).
    void setPlant(const std::string& file);
    void setFriction(bool on);
    void setTorqueLimits(bool on);
    void setJointLimits(bool on);
    /// Back to the initial state and the default parameters (the model kept).
    void reset();

    // ---- contact and force (docs/control.md; osclab's, beyond the lab) ----
    /// scene FILE: the surfaces the tool can touch (contact/Scene.h), the plant rebuilt with them
    /// as the true-arm commands rebuild it (the arm at rest where it is, time at 0, under float;
    /// refused while gathering). Empty: none (free space).
    void setScene(const std::string& file);
    const Scene& scene() const;
    /// fcontrol on|off: the operational modes (hold, goto, track and their non-dynamic forms)
    /// started from now on take the force task (control/MotionForce.h).
    void setForceControl(bool on);
    bool forceControl() const;
    /// The force task's settings apply to the task running now from its next servo tick on
    /// (flaw, fdes and its profiles, fgains, fapproach, flift, fmax, impedance), and to the
    /// tasks started after; fdir is refused while a force task runs (its Ω̃ and its contact).
    void setForceLaw(ForceLaw law);                    ///< flaw unified|direct|...
    void setForceDirection(const Eigen::Vector3d& d);  ///< fdir: normalized here
    void setDesiredForce(double newtons);              ///< fdes, N (a profile ends)
    /// fdes ramp F T: F_d from its value now to `newtons` in `seconds`, linearly, then held.
    void setForceRamp(double newtons, double seconds);
    /// fprofile: F_d through the (t, F) points, t from now (s, non-decreasing, from 0), linear
    /// between them, the last held; 2 to 100000 points.
    void setForceProfile(const std::vector<std::pair<double, double>>& points);
    /// fgains: the force loop's gains, of the law now (ForceGains: unified 1/kg, 1/(kg·s), 1/s;
    /// direct −, 1/s, N·s/m); refused under the impedance laws.
    void setForceGains(double kfp, double kfi, double kvf);
    void setApproach(double speed, double detect);  ///< fapproach: m/s, N
    void setLift(double height);                    ///< flift, m
    /// faxes FRAME FX FY FZ MX MY MZ [F1 F2 F3] | faxes off: several force and moment axes (each
    /// flag 0 or 1) of the base, tool or surface frame under Khatib's law (ForceAxes), with the
    /// desired force on the force axes other than d's (N, frame axes; default 0); off: d alone.
    /// Refused during a force task, under another flaw, or with d not among the force axes.
    void setForceAxes(const ForceAxes& axes);
    /// fgains moment KMP KMI KMV: Khatib's moment gains through Λ, 1/(kg m²), 1/(kg m² s), 1/s.
    void setMomentGains(double kmp, double kmi, double kmv);
    void setForceLimit(double newtons);  ///< fmax: the force command's saturation
    void setForceBound(double newtons);  ///< fbound: the sensed force's safety bound
    void setImpedance(double stiffness, double damping, std::optional<double> mass = {});
    void setSensor(const SensorModel& model);  ///< fsensor
    /// release: the force task lifts off (Simulation::releaseContact).
    void release();
    const ForceTask& forceTask() const;
    /// The sensed contact wrench on the tool, [f; m at the operational point], base frame.
    Eigen::Matrix<double, 6, 1> sensedWrench() const;
    /// The force task's desired force now (zero outside contact), N, base frame.
    Eigen::Vector3d desiredForce() const;
    /// The force task's phase: "none", "approach", "contact", "release".
    std::string contactPhase() const;
    /// The true contact now (all zero without a scene).
    ContactReading contact() const;

    // ---- time and integration ----
    /// Advances simulated time by `seconds`, recording through every attached Recorder.
    void run(double seconds);
    /// Runs until the tip is within `tol` (m) of its goal, slower than `tol` m/s and the desired
    /// motion finished; throws NotSettled (a SimulationError: the state is the last reached)
    /// after `timeout` s, SessionError for a bad tol or timeout.
    void settle(double tol = 1e-3, double timeout = 20.0);
    void setIntegrator(const std::string& name, std::optional<double> accuracy = std::nullopt);
    void setServoRate(double hz);  ///< sampled at hz (zero-order hold)
    /// servo delay N: each tick's command applied N ticks later (the computation delay of a
    /// real servo; 0 default, the lab's); the sampled servo only.
    void setServoDelay(int ticks);
    /// `divergence SPEED|limits`: a run whose joint passes `rad_per_s` stops as diverged
    /// (DivergenceError); default 1000 rad/s; 0 (`limits`): each joint's own bound, ten times its
    /// velocity limit (1000 rad/s for a joint without one). SPEED in [0.1, 1e5] rad/s. Not
    /// the limits by default: a correct simulation passes them (the FR3 falling under `float`
    /// whips its light last joint to 106 rad/s within 0.8 s); past its limit a joint is warned
    /// of instead.
    void setDivergence(double rad_per_s);
    double divergence() const;  ///< rad/s; 0: limits
    /// One line a run warned of (a joint past its velocity limit, at most once a joint and
    /// run), since the session started or reset; on the notes as it happens, and in every
    /// gather file's sidecar ("warnings").
    const std::vector<std::string>& warnings() const;
    void setContinuous();  ///< the controller evaluated at every force evaluation
    /// At most `rate` × real time (0: as fast as it can); changes nothing in the run.
    void setPace(double rate);
    double pace() const;
    /// Simulated s per wall s of the last run (0: none yet).
    double measuredSpeed() const;

    /// `zerotime`: sets the simulated clock to 0, everything else (state, mode, settings, log)
    /// kept, so that the next gather starts at t = 0. Refused (SessionError, nothing changed)
    /// while a Recorder is attached (its rows would run back in time) and under a mode that
    /// reads the clock: a trajectory (jtrack, ntrack, track, xtrack, a spline's end hold) or a
    /// controller with a memory (the force task); hold, goto and float are the same at any t.
    void zeroTime();
    /// The plant directly, for a loop of one's own (another controller's, a learner's): holds
    /// the joint torques `tau` (N·m, n finite values, |tau_i| <= 1e6) for one servo period
    /// (the shell's `step T1..Tn`, logged as that line), under the plant's torque limits, with
    /// the same recording, energy columns and divergence guard as a run; the mode is then
    /// `step`. Returns the state reached.
    struct JointState {
        double t = 0;        ///< s
        Eigen::VectorXd q;   ///< rad
        Eigen::VectorXd dq;  ///< rad/s
    };
    JointState step(const Eigen::VectorXd& tau);

    // ---- what the arm is doing (SI units, rad) ----
    double time() const;
    int dof() const;
    Eigen::VectorXd q() const;
    Eigen::VectorXd dq() const;
    Eigen::VectorXd torque() const;  ///< the torques applied now (N·m)
    /// The tip's pose in `rep` ([p; θ], rad).
    Eigen::VectorXd pose(Representation rep) const;
    /// The tip's pose in the session's representation, angles in degrees: what xpos prints.
    Eigen::VectorXd poseShown() const;
    /// F as the mode's law commands it now (false outside the operational modes), and the
    /// wrench at the operational point beyond gravity's compensation, f = J̄ᵀ(Γ − G) (N, N·m).
    bool operationalForce(Eigen::Matrix<double, 6, 1>& F) const;
    Eigen::Matrix<double, 6, 1> tipWrench() const;
    /// The controller's desired tip pose now (base frame): x_d in the operational modes, the
    /// kinematics of q_d in the joint modes; with `twist_d`, its twist [v; ω]. False, leaving
    /// the outputs, without one (float, a hold of the joints' own q).
    bool desiredTip(Eigen::Vector3d& p_d, Eigen::Matrix3d& R_d,
                    Eigen::Matrix<double, 6, 1>* twist_d = nullptr) const;
    std::string modeName() const;
    /// Throws SessionError "COMMAND: …" unless q (rad) has one finite angle per joint within
    /// the joints' ranges; `typed` (the angles as a person typed them, in degrees) names a
    /// value in the message as it was typed.
    void requireJointGoal(const std::string& command, const Eigen::VectorXd& q,
                          const std::vector<std::string>& typed = {}) const;
    /// The torques (N m) the active controller commands at time t (s) and the joint state q,
    /// q̇ (rad, rad/s): the servo's computation, on the controller's model, for a loop of one's
    /// own (docs/python.md). `fallback`: whether the singularity fallback or damping made it.
    /// Changes nothing; SessionError "command: …" unless q and q̇ have n finite values.
    Eigen::VectorXd commandAt(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                              bool* fallback = nullptr) const;
    /// The tip's distance from the controller's goal (m).
    double goalDistance() const;
    /// What `status` prints: mode, law and rules, parameters, integrator, plant effects,
    /// singularity (several lines, each ending in a newline).
    std::string status() const;
    /// Every setting that changes the physics or the control, as the sidecar records it (JSON,
    /// SI units, angles in rad).
    std::string settingsJson() const;

    // ---- recording and watching ----
    /// Records through `recorder` (made for this session: SessionError otherwise) from now on,
    /// its first row now; not owned. A recorder that ended is not attached again.
    void attach(Recorder& recorder);
    void detach(Recorder& recorder);
    void setWatcher(SessionWatcher* watcher);  ///< told of every frame (null: none); not owned
    /// Tells the watcher of the current frame (after a command).
    void watchFrame() const;
    /// Warnings and the progress of long runs (stderr by default); not owned.
    void setNotes(std::ostream& notes);
    std::ostream& notes() const;
    /// The session's command log (for the sidecar and `osclab rerun`): the shell line of every
    /// command since the session began (or its last reset), queries left out. By default each
    /// command method logs its own line as it returns (setKp(400) logs "kp 400", run(4) "wait
    /// 4", attaching a file Recorder "startgather PATH RATE overwrite"), its numbers written so
    /// that the shell reads back the same doubles; a call a method makes is not logged apart.
    const std::vector<LoggedCommand>& commandLog() const;
    /// Off: the methods log nothing, and the session's driver logs the lines it ran as typed
    /// (the shell does, with logCommand). On by default.
    void setCallLog(bool on);
    bool callLog() const;
    void logCommand(LoggedCommand command);
    /// What the last track, jtrack or xtrack planned (JSON text; empty after other commands).
    const std::string& lastPlan() const;
    void clearLastPlan();

    /// This session's interrupt flag: raised (from a signal handler or another thread), a run
    /// stops between the integrator's steps with SessionError "…interrupted at t = …". Lowered
    /// when a run stops on it.
    std::atomic<bool>& interruptFlag();
    /// Reads `flag` instead of its own from now on (one flag a program's SIGINT handler raises
    /// for every session it runs); not owned, it must outlive the session.
    void useInterruptFlag(std::atomic<bool>& flag);

    // ---- the parts, for the shell, the studies and the recorders ----
    const RobotModel& model() const;  ///< the controller's model
    const Simulation& simulation() const;
    Simulation& simulation();
    const ControlParameters& parameters() const;
    /// The parameters of the operational task last started (its posture, limits, stiffness).
    const ControlParameters& taskParameters() const;
    Representation orientation() const;
    bool hasClosedFormIk() const;
    ElbowBits elbow() const;
    bool matchedStiffness() const;
    /// The true arm: the model file it was loaded from (empty: the model) and its changes.
    struct TrueArm {
        struct Perturbation {
            int joint;
            LinkProperty property;
            double factor;
        };
        std::string file;
        double payload_mass = 0;
        Eigen::Vector3d payload_com = Eigen::Vector3d::Zero();
        std::vector<Perturbation> perturbations;
        bool same() const { return file.empty() && payload_mass == 0 && perturbations.empty(); }
        RobotModel build(const RobotModel& model) const;
    };
    const TrueArm& trueArm() const;
    /// The digest of the controller's model (shell/Rerun.h, modelDigest).
    const std::string& modelDigest() const;
    /// Runs `f` holding the session as a call of its own named `call` (refused, "CALL: session
    /// busy: …", while another thread is in a call): for a reader of what a run changes.
    void exclusive(const char* call, const std::function<void()>& f) const;
    /// The largest |q_i| (rad) commandAt takes.
    static constexpr double kMaxJointAngle = 1e4;
    /// The smallest payload mass (kg) other than 0: a smaller one is refused.
    static constexpr double kMinPayloadMass = 1e-6;
    /// A run longer than this (s of simulated time) reports its progress.
    static constexpr double kLongRun = 60.0;

  private:
    struct Impl;
    /// One call at a time: every method holds the session for its whole call (re-entrant on
    /// its own thread); a call from another thread meanwhile throws SessionError "METHOD:
    /// session busy: another thread is in OTHER" and changes nothing (SessionImpl.h).
    class CallGuard;
    std::unique_ptr<Impl> m_;
};

}  // namespace osclab
