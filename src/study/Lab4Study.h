#pragma once
// The Lab 4 study: both experiments of the assignment run end to end through the shell's scripts
// (data/experiments/), analysed from their gather files, plotted with gnuplot, and reported.

#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "shell/Gather.h"
#include "trajectory/CubicSpline.h"

namespace osclab {

constexpr double kNotReached = std::numeric_limits<double>::quiet_NaN();

/// Experiment 1, one controller: from A to B.
struct Exp1Metrics {
    std::string controller;
    bool ok = false;
    std::string error;                          ///< why the run failed, when it did
    double time_to_reach = kNotReached;         ///< s until within 1 mm and 0.01 rad of B for good
    double peak_v = 0, peak_a = 0, peak_w = 0;  ///< m/s, m/s², rad/s
    double over_v = 0, over_a = 0, over_w = 0;  ///< fraction of the time above vmax, amax, wmax
    double max_line_distance = 0;               ///< m from the straight line A-B
    /// m, |p − p_d| against the controller's own desired motion: the spline for track,
    /// ntrack and xtrack (a tracking error), the fixed goal B for goto and ngoto.
    double rms_error = 0, peak_error = 0;
    bool tracks = false;  ///< the desired motion moves (a spline): rms_error is a tracking error
    double rms_distance_to_B = 0;                                  ///< m, |p − p_B| over the run
    double final_position_error = 0, final_orientation_error = 0;  ///< m, rad
    double peak_torque = 0;                                        ///< N m, over joints and time
    std::vector<double> peak_joint_torque;                         ///< N m, max |Γ_i| per joint
    /// Energy (J) from the gather file: the net actuator work W(end) − W(0) (integrated as a
    /// state), its positive and negative parts ∫max(Γ·q̇, 0) dt and ∫min(Γ·q̇, 0) dt (from the
    /// rows), the friction work W_f(end) − W_f(0) (≤ 0), and the largest |energy-balance
    /// residual| E − E₀ − ΔW − ΔW_f.
    double net_work = 0, positive_work = 0, negative_work = 0, friction_work = 0;
    double energy_residual = 0;
};

/// Experiment 2, one notation.
struct Exp2Metrics {
    std::string notation;
    bool ok = false;
    std::string error;
    double duration = 0;         ///< s, while the desired motion moves
    double peak_w = 0;           ///< rad/s
    double angle_travelled = 0;  ///< rad, ∫|ω| dt of the tip
    double angle_desired = 0;    ///< rad, ∫|ω_d| dt of the desired trajectory
    double geodesic = 0;         ///< rad between the start and goal orientations
};

/// Metrics from gather files (pure: the same numbers from the same files).
Exp1Metrics analyzeExperiment1(const GatherFile& g, const MotionLimits& limits,
                               const Eigen::Vector3d& p_B, const Eigen::Vector4d& q_B);
Exp2Metrics analyzeExperiment2(const GatherFile& g);
/// The largest angle between the two runs' tip orientations at equal times, rad.
double maxAngularDistance(const GatherFile& a, const GatherFile& b);

/// Experiment 2's half-turn: the two geodesics from the start to the goal orientation when they
/// are a half-turn apart (q_f·q_0 = 0: two 180° rotations about opposite axes, equally short),
/// against the Euler run.
struct HalfTurn {
    bool tie = false;         ///< |q_f·q_0| < 1e-9: the slerp's direction is a tie
    double q_dot = 0;         ///< q_f·q_0 of the quaternion run's desired path
    double to_taken = 0;      ///< rad: largest angle, at equal times, Euler tip to the slerp taken
    double to_other = 0;      ///< rad: the same to the geodesic about the opposite axis
    double lab_duration = 0;  ///< s: the assignment's duration rule for the quaternion run
    double lab_peak_w = 0;    ///< rad/s: the |ω| that duration plans
};

/// From the quaternion run (its desired slerp path, whose mirror about the opposite axis is the
/// other geodesic) and the Euler run (its tip), with the limits for the lab rule's figures. Also
/// writes t, the angle to the taken and to the other geodesic (deg) to `derived` when given.
HalfTurn analyzeHalfTurn(const GatherFile& quaternion, const GatherFile& euler,
                         const MotionLimits& limits, const std::string& derived = "");

struct StudyOptions {
    std::string out_dir = "out/lab4";
    bool quick = false;       ///< integrator accuracy 1e-5 instead of 1e-6
    std::string integrator;   ///< empty: rkm (see integratorNames())
    double accuracy = 0;      ///< 0: by quick
    std::string scripts_dir;  ///< the experiment scripts (empty: data/experiments)
};

/// Seconds during which some joint's applied torque is at its limit (|Γ_i| ≥ limit_i − 1e-9 N m),
/// counted over the gather file's rows.
double timeAtTorqueLimit(const GatherFile& g, const std::vector<double>& torque_limits);

struct StudyResult {
    std::vector<Exp1Metrics> exp1;
    /// Experiment 1 again with the actuators saturating (`torqlim on`), and each run's time at a
    /// torque limit (s); same order as exp1.
    std::vector<Exp1Metrics> exp1_saturated;
    std::vector<double> time_at_limit;
    std::vector<Exp2Metrics> exp2;
    double exp2_max_distance = 0;
    HalfTurn half_turn;
    std::vector<std::string> plots;  ///< PNG and SVG files written
    std::string report_md, report_html;
};

/// Runs the study, writing everything under options.out_dir; one progress line per run on
/// `progress`. A failed run is reported in the tables and the report, and the others still run.
/// Throws std::runtime_error when the output cannot be written or gnuplot fails.
StudyResult runLab4Study(const StudyOptions& options, std::ostream& progress);

}  // namespace osclab
