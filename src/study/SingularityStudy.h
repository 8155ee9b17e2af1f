#pragma once
// The singularity study: motions through and near the wrist singularity and towards the elbow
// singularity (data/experiments/singularity/*.osc), under goto and track, each with three
// OpDynamics policies: no fallback, the lab's fallback to the non-dynamic law, and the damped
// operational-space inertia (Controllers.h). Analysed from the gather files (every servo tick),
// plotted against time, tabulated per policy, and reported.

#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Study.h"

namespace osclab {

/// One run: a motion, a controller and a policy.
struct SingularityMetrics {
    std::string motion, controller, policy;
    bool ok = false;
    std::string error;
    double min_sigma = 0;         ///< smallest σ_min(J) reached
    double peak_cond = 0;         ///< largest condition number of Λ (inf at a singular J)
    double peak_torque = 0;       ///< N·m, largest ‖Γ‖ over the run
    double peak_torque_near = 0;  ///< N·m, largest ‖Γ‖ while σ_min(J) < 0.05
    double peak_torque_jump = 0;  ///< N·m, largest ‖Γ(k+1) − Γ(k)‖ between servo ticks
    double peak_joint_speed = 0;  ///< rad/s, largest |q̇_i|
    double energy_injected = 0;   ///< J, ∫ max(Γ·q̇, 0) dt: the work put in by the actuators
    double net_work = 0;          ///< J, W at the end (the integrated actuator work)
    double rms_tracking_error = 0, peak_tracking_error = 0;  ///< m, ‖p − p_d‖
    double peak_line_distance = 0;  ///< m, from the straight line start-goal
    double final_error = 0;         ///< m, from the goal at the end
    double time_in_fallback = 0;    ///< s with the fallback (lab) or damping (damped) active
    double peak_limit_ratio = 0;    ///< largest |Γ_i| / (joint i's torque limit)
    double time_over_limits = 0;    ///< s with some |Γ_i| above its limit (limits not enforced)
    /// The motion diverged (Simulation::advance's bounds) at `diverged_at` (s, its last row):
    /// the metrics are those of the gather file up to there, and `error` says why.
    bool diverged = false;
    double diverged_at = 0;
};

/// Metrics of one gather file (pure), with the joints' torque limits (N·m). Throws
/// std::runtime_error for a file too short to analyse.
SingularityMetrics analyzeSingularityRun(const GatherFile& g,
                                         const std::vector<double>& torque_limits);

/// quick: integrator accuracy 1e-5 instead of 1e-6; integrator empty: rkm; accuracy 0: by quick.
struct SingularityStudyOptions : study::Options {
    SingularityStudyOptions() { out_dir = "out/singularity"; }
    /// A controller of one's own beside goto and track: the plugin library (`--controllers`)
    /// and its command (`--controller NAME`, taking a pose), run on every motion under every
    /// policy; empty: none.
    std::string controllers, controller;
};

/// complete: every run ok.
struct SingularityStudyResult : study::Result {
    std::vector<SingularityMetrics> runs;
};

/// The motions, controllers and policies studied, in order.
const std::vector<std::string>& singularityMotions();
const std::vector<std::string>& singularityPolicies();  ///< shell names: none, lab, damped

/// Runs the study under options.out_dir; one progress line per run. A failed run is reported in
/// the tables and the report, and the others still run. Throws std::runtime_error when output
/// cannot be written or gnuplot fails.
SingularityStudyResult runSingularityStudy(const SingularityStudyOptions& options,
                                           std::ostream& progress);

}  // namespace osclab
