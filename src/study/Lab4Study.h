#pragma once
// The Lab 4 study: both experiments of the assignment run end to end through the shell's scripts
// (data/experiments/, every setting in lab4/settings.osc), analysed from their gather files and
// sidecars, plotted with gnuplot, and reported. The laws and rules are the assignment's; the
// study adds osclab's feed-forward as an extra pair of experiment 1 (to attribute the gap between
// track and ntrack), experiment 1 with saturating actuators, and experiment 2 under the other
// typed sign and osclab's tie rule (to show what decides the half-turn).

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "study/Study.h"
#include "trajectory/CubicSpline.h"

namespace osclab {

constexpr double kNotReached = std::numeric_limits<double>::quiet_NaN();

/// Experiment 1, one run: from A to B.
struct Exp1Metrics {
    std::string controller;  ///< the run's label: "ngoto" … "xtrack", "track + feed-forward"
    std::string command;     ///< the command typed: "xtrack"
    std::string mode;        ///< the mode it ran under (the gather's): "jtrack" for xtrack
    bool feedforward = false;
    bool ok = false;
    std::string error;                          ///< why the run failed, when it did
    double time_to_reach = kNotReached;         ///< s until within 1 mm and 0.01 rad of B for good
    double peak_v = 0, peak_a = 0, peak_w = 0;  ///< m/s, m/s², rad/s
    double over_v = 0, over_a = 0, over_w = 0;  ///< fraction of the time above vmax, amax, wmax
    double max_line_distance = 0;               ///< m from the straight line A-B
    /// A spline run (track, ntrack, xtrack): its planned start and duration (s, the sidecar's),
    /// and |p − p_d| over the rows within it, RMS and peak (m). NaN for goto and ngoto.
    bool tracks = false;
    double spline_t0 = kNotReached, spline_duration = kNotReached;
    double rms_error = kNotReached, peak_error = kNotReached;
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
    double duration = 0;         ///< s, the planned spline's (the sidecar's)
    std::string binding;         ///< the limit that set it
    double planned_peak_w = 0;   ///< rad/s, of the planned path
    double peak_w = 0;           ///< rad/s, of the tip
    double angle_travelled = 0;  ///< rad, ∫|ω| dt of the tip
    double angle_desired = 0;    ///< rad, ∫|ω_d| dt of the planned path
    double geodesic = 0;         ///< rad between the start and goal orientations
};

/// Metrics from a gather file (pure: the same numbers from the same file). With a window
/// (t0, duration), the tracking error is taken over the rows with t0 ≤ t ≤ t0 + duration.
Exp1Metrics analyzeExperiment1(const GatherFile& g, const MotionLimits& limits,
                               const Eigen::Vector3d& p_B, const Eigen::Vector4d& q_B,
                               double window_t0 = kNotReached,
                               double window_duration = kNotReached);
Exp2Metrics analyzeExperiment2(const GatherFile& g);
/// The largest angle between the two runs' tip orientations at equal times, rad.
double maxAngularDistance(const GatherFile& a, const GatherFile& b);
/// The same between their desired orientations.
double maxDesiredDistance(const GatherFile& a, const GatherFile& b);

/// RMS |e| of the decoupled error loop ë + kv ė + kp e = −a_d(t) over the samples `times`: what
/// track's position error is under the assignment's law when Λ, μ and p decouple the arm
/// exactly (no feed-forward: the loop lags the spline's acceleration a_d). Integrated by RK4 at
/// 0.1 ms from e = ė = 0 at the spline's start.
double decoupledLoopRms(const OperationalSpline& spline, double kp, double kv,
                        const std::vector<double>& times);

/// Experiment 2's half-turn: the start and goal orientations a half-turn apart (q_f·q_i = 0 up to
/// rounding), so the slerp's axis is decided by the sign rule.
struct HalfTurn {
    double q_dot = 0;      ///< q_f·q_i of the run (the sidecar's): a rounding residue
    bool negated = false;  ///< the handout's rule negated q_f
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< the slerp's axis, base frame
    double to_taken = 0;  ///< rad: largest angle, at equal times, Euler tip to the slerp taken
    double to_other = 0;  ///< rad: the same to the geodesic about the opposite axis
    /// Rows of the desired path that differ (in any printed digit of the desired orientation)
    /// between the typed goal's run and the run with its other sign typed, under the handout's
    /// rule, of `rows` compared (−1 when that run failed)
    long other_sign_rows = -1, rows = 0;
    /// rad: the same between the handout's run and the same goal under `tie typed`
    double tie_typed = kNotReached;
    double exact_duration = 0;  ///< s: osclab's exact rule for the same slerp
    /// The quaternion run's sidecar records the planned spline (false for a law of one's own,
    /// which plans its own: the values above from the plan are then not known).
    bool planned = true;
};

/// From the quaternion run (its desired slerp path, whose mirror about the opposite axis is the
/// other geodesic) and the Euler run (its tip). Also writes t, the angle to the taken and to the
/// other geodesic (deg) to `derived` when given.
HalfTurn analyzeHalfTurn(const GatherFile& quaternion, const GatherFile& euler,
                         const std::string& derived = "");

/// quick: integrator accuracy 1e-5 instead of 1e-6; integrator empty: rkm; accuracy 0: by quick.
struct StudyOptions : study::Options {
    StudyOptions() { out_dir = "out/lab4"; }
    std::string scripts_dir;  ///< the experiment scripts (empty: data/experiments)
    /// Controller plugins or modules every run loads, and whether their laws replace the
    /// built-ins they name (`--controllers LIB.so --replace`: a student's laws, osclab check
    /// lab4's experiments); the report says whose laws ran.
    std::vector<std::string> controllers;
    bool replace = false;
};

/// Seconds during which some joint's applied torque is at its limit (|Γ_i| ≥ limit_i − 1e-9 N m),
/// counted over the gather file's rows.
double timeAtTorqueLimit(const GatherFile& g, const std::vector<double>& torque_limits);

struct StudyResult : study::Result {
    /// Experiment 1: the assignment's five controllers, then track and ntrack with osclab's
    /// feed-forward (labels "ntrack + feed-forward", "track + feed-forward").
    std::vector<Exp1Metrics> exp1;
    /// track's RMS error as the decoupled loop predicts it (decoupledLoopRms), m.
    double track_predicted_rms = kNotReached;
    /// The assignment's five again with the actuators saturating (`torqlim on`), and each run's
    /// time at a torque limit (s); the same order.
    std::vector<Exp1Metrics> exp1_saturated;
    std::vector<double> time_at_limit;
    std::vector<Exp2Metrics> exp2;
    double exp2_max_distance = 0;
    HalfTurn half_turn;
    std::string claims_json;
};

/// Runs the study, writing everything under options.out_dir; one progress line per run on
/// `progress`. A failed run is reported in the tables and the report, and the others still run.
/// Throws std::runtime_error when the output cannot be written or gnuplot fails.
StudyResult runLab4Study(const StudyOptions& options, std::ostream& progress);

}  // namespace osclab
