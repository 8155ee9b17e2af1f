#pragma once
// The lab's command shell (the CS225A course kit's commands) over a Session (session/Session.h):
// one command per line, degrees for angles typed by a person, SI units in files. Each command's
// handler parses its line and calls one Session method. A bad line throws ShellError with one
// line naming the command and what is wrong, and changes nothing.

#include <array>
#include <atomic>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "session/Recorder.h"
#include "session/Session.h"
#include "simulation/Simulation.h"

namespace osclab {

class LivePlot;  // shell/LivePlot.h

/// Bad input (nothing changed), or a run that ended early: the session's error, one line
/// naming the command. ShellFailure: a file the disk does not take (exit code 1, not 2).
using ShellError = SessionError;
using ShellFailure = SessionFailure;
/// What the shell shows a watcher of the run (the live 3-D view): the session's frames.
using ShellFrame = SessionFrame;
using ShellWatcher = SessionWatcher;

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
        bool interrupted = false;   ///< Ctrl-C stopped it between two lines
    };
    /// As runScript, reporting the first failure apart; with `setup_only` it stops before the
    /// first startgather, in the script or in one it loads.
    ScriptStatus runScriptLines(const std::string& path, std::ostream& err, bool keep_going,
                                bool setup_only);

    /// The session the commands run on.
    const Session& session() const { return *session_; }
    Session& session() { return *session_; }
    const Simulation& simulation() const { return session_->simulation(); }
    /// For a study that sets a run up with commands and then drives the simulation itself.
    Simulation& simulation() { return session_->simulation(); }
    /// Warnings (a normalized quaternion, a spline over wmax) and the progress of long waits go
    /// here, apart from results; stderr by default.
    void setNotes(std::ostream& notes) { session_->setNotes(notes); }
    /// A watcher told of every frame (null: none); not owned.
    void setWatcher(ShellWatcher* watcher) { session_->setWatcher(watcher); }
    /// A wait longer than this (s of simulated time) reports its progress.
    static constexpr double kLongWait = Session::kLongRun;

    /// This shell's interrupt flag (its session's): raised by a SIGINT handler, a long command
    /// (wait, settle) stops between the integrator's internal steps.
    std::atomic<bool>& interruptFlag() { return session_->interruptFlag(); }

    /// One command the session ran (a query or `help` is not one): session/Session.h.
    using LoggedCommand = osclab::LoggedCommand;
    /// The commands since the session started (or since the last `reset`).
    const std::vector<LoggedCommand>& commandLog() const { return session_->commandLog(); }
    /// Every setting that changes the physics or the control, as the sidecar records it (SI
    /// units, angles in rad).
    std::string settingsText() const;

    /// One command of the table: its name, usage, one line of help and its handler.
    struct Command;
    static const std::vector<Command>& commands();
    /// The table's entry for the first word of `line` (case-insensitive, before any `#`); null
    /// for an unknown word, `word` (when given) set to it lowercased; empty for a blank line.
    static const Command* findCommand(const std::string& line, std::string* word = nullptr);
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
    // The two halves of settingCommands() (ShellTable.cpp).
    static std::vector<Command> parameterCommands();
    static std::vector<Command> sessionCommands();
    static std::vector<Command> forceCommands();  // ShellForce.cpp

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
    double number(const Args& a, std::size_t i) const;
    // Argument i, within its range (ValueRanges.h) for this command's `value`.
    double ranged(const Args& a, std::size_t i, const char* value) const;
    double angle(const Args& a, std::size_t i) const;
    double rangedAngle(const Args& a, std::size_t i, const char* value) const;
    double rangedAngleValue(const Args& a, const char* value) const;
    // The one argument of a one-value command, within its range.
    double rangedValue(const Args& a, const char* value) const;
    bool onOff(const Args& a) const;
    // The one file argument of `plant` or `scene`: as typed, or relative to the running script
    // when not found here; empty for `none_word` (same, none).
    std::string fileArgument(const Args& a, const char* none_word) const;
    // The line the command records for its file: the path made absolute (a rerun from anywhere).
    void recordFileLine(const Args& a, const std::string& file);
    Eigen::VectorXd jointGoal(const Args& a) const;  // n angles (deg) → rad
    Pose typedPose(const Args& a) const;             // x y z and the orientation typed
    Law law(const Args& a) const;                    // the n* variant is the non-dynamic one
    // A name among `names` (the parse functions of the rules), or one line naming the command.
    template <class Parse>
    auto parsed(const Args& a, Parse&& parse) const -> decltype(parse(std::string()));

    // ---- the commands, one handler each (a non-dynamic n* variant shares its handler) ----
    void cmdFloat(const Args& a);
    void cmdJointHold(const Args& a);
    void cmdJointGoto(const Args& a);
    void cmdJointTrack(const Args& a);  // njtrack, jtrack
    void cmdXtrack(const Args& a);      // nxtrack, xtrack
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
    void cmdUserController(const Args& a);
    void cmdZerotime(const Args& a);
    void cmdStep(const Args& a);
    void cmdWforce(const Args& a);
    void cmdSimspeed(const Args& a);
    void cmdDivergence(const Args& a);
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
    // contact and force (ShellForce.cpp)
    void cmdScene(const Args& a);
    void cmdFcontrol(const Args& a);
    void cmdFlaw(const Args& a);
    void cmdFdir(const Args& a);
    void cmdFdes(const Args& a);
    void cmdFprofile(const Args& a);
    void cmdFaxes(const Args& a);
    void cmdFgains(const Args& a);
    void cmdFapproach(const Args& a);
    void cmdFlift(const Args& a);
    void cmdFmax(const Args& a);
    void cmdFbound(const Args& a);
    void cmdImpedance(const Args& a);
    void cmdFsensor(const Args& a);
    void cmdRelease(const Args& a);
    void cmdFread(const Args& a);

    // Closes the open gather file, its sidecar final.
    void closeGather();

    std::ostream& out_;
    std::string out_dir_;
    std::unique_ptr<Session> session_;
    std::unique_ptr<Recorder> gather_;  // the open gather file's recorder
    std::unique_ptr<LivePlot> plot_;
    double plot_rate_ = 5.0;                // live plot redraws per wall second
    std::string record_line_;               // a handler's own record of its line (a resolved path)
    std::vector<std::string> script_dirs_;  // the scripts being run, innermost last
    bool setup_only_ = false;         // runScriptLines(setup_only) is running: stop at a gather
    bool stopped_at_gather_ = false;  // and it reached one (in this script or one it loads)
    static constexpr std::size_t kMaxScriptDepth = 16;
};

}  // namespace osclab
