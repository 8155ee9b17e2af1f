#pragma once
// The redundancy study: Lab 4's experiment-1 motion scaled to the Franka FR3 and the KUKA iiwa 14
// (data/experiments/redundancy/*.osc), under track and goto, with the null space handled four
// ways (the posture task through the dynamically consistent projector, damping alone, no
// null-space torque, the posture task through the kinematic projector), and a three-level
// hierarchy (tip position, tip orientation, posture) whose lowest level is only partly
// achievable. It answers, from the gather files: does the null-space torque disturb the task
// (dynamic consistency, by how much under each projector and at a real servo rate); how far
// does the elbow drift without null-space control, and where does the posture task stop it;
// how much energy do the null-space torques put in or take out; and does a hierarchy's lower
// level leave the higher ones alone.

#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Study.h"

namespace osclab {

/// One run: an arm, a controller (track, goto) and a variant (the null-space settings).
struct RedundancyMetrics {
    std::string arm, controller, variant;
    bool ok = false;
    std::string error;
    double rms_position_error = 0, peak_position_error = 0;        ///< m, ‖p − p_d‖
    double rms_orientation_error = 0, peak_orientation_error = 0;  ///< rad, angle(R, R_d)
    double final_position_error = 0;                               ///< m, at the end
    double start_posture_error = 0, final_posture_error = 0;       ///< rad, ‖q − q_p‖
    double peak_self_motion = 0;                                   ///< rad/s, largest ‖N q̇‖
    double final_self_motion = 0;   ///< rad/s, ‖N q̇‖ at the end
    double peak_null_torque = 0;    ///< N m, largest ‖NᵀΓ₀‖
    double null_energy_in = 0;      ///< J, ∫ max((NᵀΓ₀)·q̇, 0) dt
    double null_energy_out = 0;     ///< J, ∫ min((NᵀΓ₀)·q̇, 0) dt (≤ 0)
    double null_energy_net = 0;     ///< J, ∫ (NᵀΓ₀)·q̇ dt
    double actuator_work = 0;       ///< J, W(end) − W(0)
    double peak_torque = 0;         ///< N m, largest ‖Γ‖
    double final_joint_travel = 0;  ///< rad, ‖q(end) − q(0)‖ (not the path)
    double joint_path_length = 0;   ///< rad, ∫‖q̇‖ dt (the path the joints take)
    double final_hierarchy_posture_distance = 0;  ///< rad, ‖q(end) − q_p‖, the hierarchy's q_p
    double wall = 0;                              ///< s
    // Against the run this variant is compared with (RedundancyComparison): filled by the study.
    double task_difference = 0;         ///< m, largest ‖p − p_ref‖ at equal times
    double orientation_difference = 0;  ///< rad, largest angle(R, R_ref)
    double elbow_difference = 0;        ///< m, largest distance between the elbows (joint 4)
    double final_elbow_difference = 0;  ///< m, at the end
};

/// Metrics of one gather file (pure). Throws std::runtime_error for a file too short.
RedundancyMetrics analyzeRedundancyRun(const GatherFile& g);

/// How two runs of one arm differ at equal times: the tip's position (m) and orientation (rad),
/// and the elbow's position (m, the origin of link 4, from the model's kinematics at each row's
/// q). Throws std::runtime_error when the files have different times.
struct RunDifference {
    double position = 0, orientation = 0, elbow = 0, final_elbow = 0;
};
RunDifference compareRuns(const GatherFile& a, const GatherFile& b,
                          const std::vector<Eigen::Vector3d>& elbow_a,
                          const std::vector<Eigen::Vector3d>& elbow_b);

/// quick: integrator accuracy 1e-8 instead of 1e-10; integrator empty: rkm; accuracy 0: by quick.
struct RedundancyStudyOptions : study::Options {
    RedundancyStudyOptions() { out_dir = "out/redundancy"; }
};

/// complete: every run ok.
struct RedundancyStudyResult : study::Result {
    std::vector<RedundancyMetrics> runs;
};

/// The arms (their model files in data/models) and the variants, in order.
const std::vector<std::string>& redundancyArms();      ///< fr3, iiwa
const std::vector<std::string>& redundancyVariants();  ///< per controller, see the .cpp
const std::vector<std::string>& hierarchyVariants();   ///< the hierarchy runs (track)

/// Runs the study under options.out_dir; one progress line per run. A failed run is reported in
/// the tables and the report, and the others still run. Throws std::runtime_error when output
/// cannot be written or gnuplot fails.
RedundancyStudyResult runRedundancyStudy(const RedundancyStudyOptions& options,
                                         std::ostream& progress);

}  // namespace osclab
