#pragma once
// The skeleton every study follows (docs/architecture.md): run its scripts (shell/RunScript.h),
// analyse the gather files into metrics (pure functions of the files), plot, tabulate and
// narrate, each its own step; the steps share what is here.

#include <Eigen/Core>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "shell/Gather.h"
#include "view/ViewerPage.h"

namespace osclab::study {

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

/// The motion of one run for plotting, as CSV: t (from the first row), |v|, |a|, |ω|, x, y, z,
/// the angle from the start orientation (deg), the tool's approach axis (z) and ω's components.
/// Throws std::runtime_error when the file cannot be written.
void writeMotionSeries(const GatherFile& g, const std::filesystem::path& path);

/// gnuplot plot clauses for DIR/NAME.derived.csv of each name, `using_` columns; each curve
/// gets its own dash pattern, so that curves lying on each other stay visible.
std::string series(const std::filesystem::path& dir, const std::vector<std::string>& names,
                   const std::string& using_, const char* style = "lines lw 2");

/// The angle between two unit quaternions' rotations (w x y z), rad.
double angleBetween(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

/// A 3-D view of gather files (one run each, labelled by `labels`), on `model`. A file that is
/// missing or has no rows (a run that failed before gathering) is left out; a view with no runs
/// left has none (the report then skips it).
view::View gatherView(const std::string& id, const std::string& title, const RobotModel& model,
                      const std::vector<std::filesystem::path>& files,
                      const std::vector<std::string>& labels, view::Layout layout,
                      bool tool_axes = false);

}  // namespace osclab::study
