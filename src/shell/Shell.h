#pragma once
// The lab's command shell (the CS225A course kit's commands) over a Simulation: one command per
// line, degrees for angles typed by a person, SI units in files. A bad line throws ShellError
// with one line naming the command and what is wrong, and changes nothing.

#include <array>
#include <atomic>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/ModelPerturbation.h"
#include "model/PumaInverseKinematics.h"
#include "shell/Gather.h"
#include "simulation/Simulation.h"
#include "trajectory/PoseInput.h"

namespace osclab {

class LivePlot;  // shell/LivePlot.h

class ShellError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A command that failed for a reason outside its input: a gather file or sidecar the disk
/// cannot take. The run stops (exit code 1, not the 2 of bad input); every file it wrote is
/// whole up to its last row.
class ShellFailure : public ShellError {
  public:
    using ShellError::ShellError;
};

/// What the shell shows a watcher of the run (the live 3-D view, view/LiveView.h) after every
/// command and every chunk of simulated time (at most 10 ms): base frame W, SI units.
struct ShellFrame {
    double t = 0;                       ///< s
    const RobotModel* model = nullptr;  ///< the model loaded now
    Eigen::VectorXd q;                  ///< rad
    bool has_desired = false;           ///< the controller has a desired tip pose
    Eigen::Vector3d p_WD = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_WD = Eigen::Matrix3d::Identity();
    std::string mode;
    bool fallback = false;
};

/// Watches a run without changing it: frame() reads, it never steps or realizes the simulation.
class ShellWatcher {
  public:
    virtual ~ShellWatcher() = default;
    virtual void frame(const ShellFrame& f) = 0;
};

class Shell {
  public:
    /// `out` receives query results and messages; relative gather and load paths are taken in
    /// `out_dir` (and load paths also relative to the current script).
    Shell(RobotModel model, std::ostream& out, std::string out_dir = ".");
    ~Shell();

    /// Executes one line (comments and blank lines do nothing). Returns false after quit/exit.
    /// Throws ShellError, one line naming the command: for bad input (nothing changed), and when
    /// the integrator fails, the motion diverges or Ctrl-C interrupts (the state is then the
    /// last one reached).
    bool execute(const std::string& line);

    /// Runs a script: each line through execute(). Errors are reported as
    /// "FILE:LINE: message" on `err`; the script stops at the first unless keep_going. Returns
    /// the number of failed lines; -1 if the file cannot be read.
    int runScript(const std::string& path, std::ostream& err, bool keep_going);

    /// What runScriptLines did: failed lines (-1: unreadable) and the first failure.
    struct ScriptStatus {
        int failed = 0;
        std::string first_where;    ///< "FILE:LINE"
        std::string first_message;  ///< the error's message
        bool failure = false;       ///< a ShellFailure stopped the script (whatever keep_going)
    };
    /// As runScript, reporting the first failure apart; with `setup_only` it stops before the
    /// first startgather, in the script or in one it loads.
    ScriptStatus runScriptLines(const std::string& path, std::ostream& err, bool keep_going,
                                bool setup_only);

    const Simulation& simulation() const { return *sim_; }
    /// For a study that sets a run up with commands and then drives the simulation itself.
    Simulation& simulation() { return *sim_; }
    /// Warnings (a normalized quaternion, a spline over wmax) and the progress of long waits go
    /// here, apart from results; stderr by default.
    void setNotes(std::ostream& notes) { notes_ = &notes; }
    /// A watcher told of every frame (null: none); not owned.
    void setWatcher(ShellWatcher* watcher) { watcher_ = watcher; }
    /// A wait longer than this (s of simulated time) reports its progress.
    static constexpr double kLongWait = 60.0;

    /// Set by a SIGINT handler: a long command (wait, settle) stops between the integrator's
    /// internal steps (Simulation::setInterruptFlag).
    static std::atomic<bool>& interrupted();

    /// One command the session ran (a query or `help` is not one): the simulated time when it
    /// started and when it ended, the line as run (paths resolved), and why it ended early when
    /// it did after moving time on (a settle that timed out, a divergence, Ctrl-C). The sidecar
    /// of every gather file holds the session's commands up to the file's end, and `osclab
    /// rerun` runs them again (shell/Rerun.h).
    struct LoggedCommand {
        double t = 0, t_end = 0;  ///< s
        std::string line;
        std::string error;  ///< empty when it completed
        bool interrupted = false;
        /// What a spline command planned (JSON object text, empty for others): its start and
        /// duration, the limit and rule that set it, and for an operational spline the path's
        /// angles, peak |ω| and the slerp's tie (q_f·q_i, the axis, whether q_f was negated).
        std::string planned;
    };
    /// The commands since the session started (or since the last `reset`).
    const std::vector<LoggedCommand>& commandLog() const { return log_; }
    /// Every setting that changes the physics or the control, as the sidecar records it (SI
    /// units, angles in rad).
    std::string settingsText() const;

    /// One command of the table: its name, usage, one line of help and its handler.
    struct Command;
    static const std::vector<Command>& commands();
    static std::vector<Command> modeCommands();     // the table's first part: the control modes
    static std::vector<Command> settingCommands();  // and the rest
    /// The commands' names, in the table's order; the control modes' alone.
    static std::vector<std::string> commandNames();
    static std::vector<std::string> modeCommandNames();
    /// The commands by theme, as `help` lists them: (theme, names), every command in one.
    static const std::vector<std::pair<std::string, std::vector<std::string>>>& commandThemes();
    /// Up to `count` command names nearest to `word` (edit distance at most 2, nearest first):
    /// what a terminal suggests for an unknown command.
    static std::vector<std::string> nearestCommands(const std::string& word, std::size_t count = 3);

  private:
    /// A parsed line: the command's table entry and its arguments.
    struct Args {
        const Command& command;
        std::string command_name;
        std::vector<std::string> words;
        const std::string& name() const { return command_name; }
        std::size_t size() const { return words.size(); }
        const std::string& operator[](std::size_t i) const { return words[i]; }
    };

    // ---- argument helpers (each throws ShellError naming the command) ----
    void expectArgs(const Args& a, std::size_t lo, std::size_t hi) const;
    std::vector<double> numbers(const Args& a, std::size_t from) const;
    double number(const Args& a, std::size_t i) const;
    // Argument i, within its range (ValueRanges.h) for this command's `value`.
    double ranged(const Args& a, std::size_t i, const char* value) const;
    // The one argument of a one-value command, within its range.
    double rangedValue(const Args& a, const char* value) const;
    bool onOff(const Args& a) const;
    Eigen::VectorXd jointGoal(const Args& a) const;  // n angles (deg) → rad
    TypedPose typedPose(const Args& a);              // a pose in the typed representation
    Eigen::VectorXd inverseKinematics(const Args& a, const TypedPose& pose) const;
    // Throws unless some configuration within the joint limits reaches the pose (goto, track).
    void requireTaskFits(const Args& a) const;
    TypedPose positionGoal(const Args& a);
    void requireReachable(const Args& a, const TypedPose& pose) const;

    // ---- the commands, one handler each (a non-dynamic n* variant shares its handler) ----
    void cmdFloat(const Args& a);
    void cmdJointHold(const Args& a);
    void cmdJointGoto(const Args& a);
    void cmdJointTrack(const Args& a);  // njtrack, jtrack, nxtrack, xtrack
    void cmdHold(const Args& a);
    void cmdGoto(const Args& a);
    void cmdTrack(const Args& a);
    void cmdGain(const Args& a);  // kp, kv
    void cmdVmax(const Args& a);
    void cmdAmax(const Args& a);
    void cmdWmax(const Args& a);
    void cmdDqmax(const Args& a);
    void cmdDdqmax(const Args& a);
    void cmdSbound(const Args& a);
    void cmdSpline(const Args& a);
    void cmdFeedforward(const Args& a);
    void cmdStiffness(const Args& a);  // nstiffness
    void cmdTie(const Args& a);
    void cmdAlias(const Args& a);
    void cmdElbow(const Args& a);
    void cmdPolicy(const Args& a);
    void cmdPosture(const Args& a);
    void cmdNull(const Args& a);
    void cmdTask(const Args& a);
    void cmdLimitAvoid(const Args& a);
    void cmdPayload(const Args& a);
    void cmdPerturb(const Args& a);
    void cmdPlant(const Args& a);
    /// The true arm the plant simulates, as changes to the model (or another file).
    struct TrueArm {
        struct Perturbation {
            int joint;
            LinkProperty property;
            double factor;
        };
        std::string file;  ///< empty: the model itself
        double payload_mass = 0;
        Eigen::Vector3d payload_com = Eigen::Vector3d::Zero();
        std::vector<Perturbation> perturbations;
        bool same() const { return file.empty() && payload_mass == 0 && perturbations.empty(); }
        RobotModel build(const RobotModel& model) const;
    };
    void installTrueArm(const std::string& command, const TrueArm& next);
    void warnIfDampingUnstable(const std::string& command);
    const ControlParameters& taskParameters();
    std::string nullSpaceStatus() const;
    void cmdOrientation(const Args& a);
    void cmdSetq(const Args& a);
    void cmdSetx(const Args& a);
    void cmdWait(const Args& a);
    void cmdSettle(const Args& a);
    void cmdJpos(const Args& a);
    void cmdJvel(const Args& a);
    void cmdTorq(const Args& a);
    void cmdXpos(const Args& a);
    void cmdCurtime(const Args& a);
    void cmdWforce(const Args& a);
    void cmdSimspeed(const Args& a);
    void cmdStatus(const Args& a);
    void cmdStartGather(const Args& a);
    void cmdStopGather(const Args& a);
    void cmdStartPlot(const Args& a);
    void cmdStopPlot(const Args& a);
    void cmdPlotRate(const Args& a);
    void cmdIntegrator(const Args& a);
    void cmdServo(const Args& a);
    void cmdPlantEffect(const Args& a);  // friction, torqlim, jlimit
    void cmdLoad(const Args& a);
    void cmdReset(const Args& a);
    void cmdHelp(const Args& a);

    void resetSimulation();
    // With `progress` (a command's name), a line of progress on the notes stream every 5 s.
    void advance(double duration, const char* progress = nullptr);
    void gatherRow();
    // The watcher's frame, when there is one.
    void watchFrame() const;
    // ---- recording (ShellRecord.cpp) ----
    // The settings as JSON (nlohmann::ordered_json's text), and the sidecar of the open gather
    // file: the settings when it started, the commands so far, its rows.
    std::string settingsJson() const;
    // The open gather file's record: the settings when it started, its first row's time, the
    // index in log_ of the startgather that opened it (pushed when that command returns), and
    // the mode it started under.
    struct GatherRecord {
        std::string settings;
        double t0 = 0;
        std::size_t command = 0;
        std::string mode_at_start;
        std::string file;  ///< the path as opened
        double rate = 0;   ///< Hz
    };
    // `stopped`: why a gather ended before its stopgather (its sidecar then says so).
    std::string sidecar(const GatherRecord& record, const GatherWriter* writer,
                        const std::string& stopped = "") const;
    // The disk did not take a gather row: the gather ends there (its file whole up to its last
    // row, its sidecar saying why) and the command stops with a ShellFailure.
    [[noreturn]] void gatherFailed(const io::FileError& e);
    // The sidecar rewritten (whole) after a command while a gather file is open.
    void updateSidecar();
    // Closes the open gather file, its sidecar final.
    void closeGather();
    // The law and rules in force, for status ("the assignment's" or "osclab's option").
    std::string lawStatus() const;
    /// The distance of the tip from the controller's goal (m), for settle.
    double goalDistance() const;

    RobotModel model_;  // the controller's model (and the plant's, unless true_arm_ says more)
    TrueArm true_arm_;
    std::ostream& out_;
    std::ostream* notes_;  // warnings and progress: stderr unless setNotes
    ShellWatcher* watcher_ = nullptr;
    std::string out_dir_;
    std::unique_ptr<Simulation> sim_;
    std::unique_ptr<PumaInverseKinematics> ik_;  // null when the model is not a kit PUMA
    ControlParameters params_;
    ControlParameters task_params_;  // the current operational task's (its posture)
    Representation typed_rep_ = Representation::Quaternion;
    std::unique_ptr<GatherWriter> gather_;
    double next_gather_ = 0.0;
    GatherRecord gather_record_;  // the open gather file's
    std::vector<LoggedCommand> log_;
    std::string record_line_;        // a handler's own record of its line (a resolved path), if any
    std::string record_planned_;     // a spline command's plan, for its log entry
    std::string model_digest_;       // of the controller's model (shell/Rerun.h, modelDigest)
    std::optional<IkBranch> elbow_;  // the IK branch setx and xtrack use; none: the current one
    bool matched_stiffness_ = false;  // nstiffness lambda
    double pace_ = 0.0;               // simspeed: at most this × real time; 0: as fast as it can
    double measured_speed_ = 0.0;     // simulated s per wall s of the last advance
    std::unique_ptr<LivePlot> plot_;
    double plot_rate_ = 5.0;                 // live plot redraws per wall second
    std::array<double, 3> gather_energy_{};  // E, W, W_f when the gather started
    std::string integrator_ = "rkm";
    double accuracy_ = 1e-6;
    double servo_ = 1000.0;
    std::vector<std::string> script_dirs_;  // the scripts being run, innermost last
    bool setup_only_ = false;         // runScriptLines(setup_only) is running: stop at a gather
    bool stopped_at_gather_ = false;  // and it reached one (in this script or one it loads)
    static constexpr std::size_t kMaxScriptDepth = 16;
};

}  // namespace osclab
