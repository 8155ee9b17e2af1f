#pragma once
// The skeleton every study follows (docs/architecture.md): build its runs with the Session API
// (study/Motion.h; the Lab 4 study runs the lab's scripts, shell/RunScript.h),
// analyse the gather files into metrics (pure functions of the files), plot, tabulate and
// narrate, each its own step; the steps share what is here.

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Report.h"
#include "view/ViewerPage.h"

namespace osclab::study {

/// What every study takes (each study's options derive from it): the folder it writes under,
/// the reduced run of the tests and CI, and the integrator and its accuracy (empty, 0: the
/// study's own choice). A study that runs every integrator itself refuses the last two.
struct Options {
    std::string out_dir;
    bool quick = false;
    std::string integrator;
    double accuracy = 0;
};

/// What every study gives back (each study's result derives from it): the figures and the
/// report it wrote, and whether everything it ran went as it should (a program's exit code 0,
/// else 1: a run that failed is in the tables and the report, and the others still ran).
struct Result {
    std::vector<std::string> plots;  ///< PNG and SVG files written
    std::string report_md, report_html;
    bool complete = true;
};

/// Runs `run()` and returns the wall time it took (s): the one clock of the studies' per-run
/// timings.
template <class Run>
double runTimed(Run&& run) {
    const auto start = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// What the process writes to stderr (fd 2) while it lives, held in a temporary file and read
/// back by text() rather than shown: for a library that prints its own failures (CPODES), in a
/// study, which runs one run at a time. Off (`on` false): nothing captured, text() "". Stderr is
/// the process's as it was after the destructor.
class CapturedStderr {
  public:
    explicit CapturedStderr(bool on);
    ~CapturedStderr();
    CapturedStderr(const CapturedStderr&) = delete;
    CapturedStderr& operator=(const CapturedStderr&) = delete;
    /// What was written so far (at most 1 MB of it).
    std::string text();

  private:
    int saved_ = -1;
    std::FILE* file_ = nullptr;
};

/// The folders a study writes: DIR, DIR/plots and (with `runs`) DIR/runs, created here. Throws
/// std::filesystem::filesystem_error when they cannot be made.
struct Dirs {
    explicit Dirs(const std::filesystem::path& out, bool runs = true);
    std::filesystem::path out, runs, plots;
};

/// One progress line, "[k/total] what: status (S s)", flushed.
void progress(std::ostream& os, std::size_t k, std::size_t total, const std::string& what,
              const std::string& status, double seconds);

/// A gather row's parts as 3-vectors: tip linear and angular velocity, desired ones.
inline Eigen::Vector3d velocity(const GatherRow& r) { return r.twist.head<3>(); }
inline Eigen::Vector3d omega(const GatherRow& r) { return r.twist.tail<3>(); }
inline Eigen::Vector3d desiredVelocity(const GatherRow& r) { return r.twist_d.head<3>(); }
inline Eigen::Vector3d desiredOmega(const GatherRow& r) { return r.twist_d.tail<3>(); }
/// Actuator power Γ·q̇ at a row, W (summed joint by joint).
double power(const GatherRow& r);

/// The motion of one run for plotting, as CSV: t (the run's own, as gathered), |v|, |a|, |ω|,
/// x, y, z, the angle from the start orientation (deg), the tool's approach axis (z), ω's
/// components, the desired position xd, yd, zd, and the tracking errors |p − p_d| (m) and the
/// angle between the orientation and the desired one (deg; 0 without one). Throws
/// std::runtime_error when the file cannot be written.
void writeMotionSeries(const GatherFile& g, const std::filesystem::path& path, double t_origin = 0);

/// gnuplot plot clauses for DIR/NAME.derived.csv of each name, `using_` columns; each curve
/// gets its own dash pattern and colour (colors[i], default view::runColors()[i], the 3-D
/// view's for the same run) and its title (titles[i], default the name), so that curves lying
/// on each other stay visible and a run looks the same in every figure.
std::string series(const std::filesystem::path& dir, const std::vector<std::string>& names,
                   const std::string& using_, const char* style = "lines lw 2",
                   const std::vector<std::string>& colors = {},
                   const std::vector<std::string>& titles = {});

/// The angle between two unit quaternions' rotations (w x y z), rad.
double angleBetween(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

/// A 3-D view of gather files (one run each, labelled by `labels`, coloured by `colors`, default
/// view::runColors() by the file's place), on `model`. A file that is missing or has no rows (a
/// run that failed before gathering) is left out, the others keeping their colours; a view with
/// no runs left has none (the report then skips it).
view::View gatherView(const std::string& id, const std::string& title, const RobotModel& model,
                      const std::vector<std::filesystem::path>& files,
                      const std::vector<std::string>& labels, view::Layout layout,
                      bool tool_axes = false, const std::vector<std::string>& colors = {});

/// What a gather file's sidecar says its spline command planned (the last spline command at or
/// before the file's start, or during it): shell/Shell.h LoggedCommand::planned.
struct PlannedSpline {
    bool found = false;
    std::string command;          ///< the line, e.g. "track .9 -.2 -.1 .5 .5 .5 .5"
    double t0 = 0, duration = 0;  ///< s
    std::string binding, rule;    ///< "vmax", "lab"
    double geodesic = 0, path_angle = 0, peak_w = 0;  ///< rad, rad, rad/s (operational)
    double q_dot = 0;                                 ///< q_f·q_i (quaternion)
    bool goal_changed = false;  ///< q_f negated by the tie rule, angles by the alias rule
    Eigen::Vector3d slerp_axis = Eigen::Vector3d::Zero();  ///< base frame (quaternion)
    double slerp_angle = 0;                                ///< rad
    std::vector<double> start, goal;  ///< x as planned (the goal after the rules)
};
/// Throws std::runtime_error naming the sidecar when it cannot be read.
PlannedSpline plannedSpline(const std::filesystem::path& gather_csv);

/// The sidecar of a gather file as JSON text (FILE.json). Throws std::runtime_error naming it
/// when it is missing.
std::string sidecarText(const std::filesystem::path& gather_csv);

/// A study's --controllers LIB.so --controller NAME, checked once before any run: the plugin
/// loads on `model` and declares NAME taking a pose (`like`: "as track does"). Throws
/// std::invalid_argument (or SessionError from the loader) in one line.
void requirePoseController(const RobotModel& model, const std::string& library,
                           const std::string& name, const char* like);

/// A report's parameters table from the runs' sidecars: model, gains, limits, servo,
/// integrator, the plant's switches, the laws and rules, each with its value (and, where the
/// runs differ, every value with the runs it holds for) and its source (the assignment's, the
/// kit's, osclab's default or option). `extra` rows (parameter, value, source) follow.
report::Table parametersTable(const std::vector<std::filesystem::path>& gather_csvs,
                              const std::vector<std::vector<std::string>>& extra = {});

}  // namespace osclab::study
