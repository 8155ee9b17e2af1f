#pragma once
// Cubic splines with zero end velocities, in operational space and in joint space. Immutable
// values evaluated at any time t: before the start they hold the start, after the end the goal;
// no step counters, so a variable-step integrator may evaluate them at trial times.
//
// Time scaling: τ = (t − t0)/T ∈ [0, 1], s(τ) = 3τ² − 2τ³, ṡ = 6τ(1 − τ)/T, s̈ = (6 − 12τ)/T².
// Peak ṡ = 1.5/T at τ = ½, peak |s̈| = 6/T² at the ends. Formulas: docs/orientation.md.

#include <Eigen/Core>
#include <string>

#include "trajectory/Orientation.h"

namespace osclab {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// How the angular limit turns into a duration (OperationalSpline):
///  - Lab (the default): the assignment's T ≥ 1.5·|E⁺(θ₀)(θ_f − θ₀)| / wmax. It takes the
///    orientation change as a chord at the start; where the path turns more than that (a
///    half-turn by slerp, Euler angles whose E⁺ changes along the way) the planned |ω| exceeds
///    wmax;
///  - Exact (osclab's option): T ≥ max over the path of 6τ(1−τ)|w(s(τ))| / wmax, so the planned
///    |ω| never exceeds wmax.
enum class DurationRule { Exact, Lab };
std::string durationRuleName(DurationRule r);  ///< "exact", "lab"
/// "exact" or "lab"; throws std::invalid_argument naming both otherwise.
DurationRule parseDurationRule(const std::string& name);

/// Which alias of a quaternion goal q_f the slerp heads for:
///  - Handout (the default): the assignment's step 2, q_f negated when q_f·q_i < 0. At an exact
///    half-turn (q_f·q_i = 0) both aliases pass, and the typed sign of q_f decides the axis; at a
///    half-turn up to rounding, the sign of the rounding residue decides;
///  - Typed (osclab's option): q_f negated only when q_f·q_i < −1e-9, so that within rounding of
///    a half-turn the sign as typed decides.
enum class TieRule { Handout, Typed };
std::string tieRuleName(TieRule r);  ///< "handout", "typed"
/// "handout" or "typed"; throws std::invalid_argument naming both otherwise.
TieRule parseTieRule(const std::string& name);
/// The threshold on q_f·q_i below which the rule negates q_f: 0 (handout), −1e-9 (typed).
double tieThreshold(TieRule r);

/// What becomes of a 3-parameter goal (Euler angles, roll-pitch-yaw, rotation vector) before
/// the linear interpolation:
///  - Typed (the default): the angles as typed, the assignment's linear interpolation from the
///    start's parameters;
///  - Nearest (osclab's option, the assignment's "consider how the angles are aliased"): the
///    goal's equivalent closest to the start (each angle moved by 2πk, the other Euler branch
///    when closer; docs/orientation.md, "Aliasing"), so 359° → 1° is a 2° move.
enum class AliasRule { Typed, Nearest };
std::string aliasRuleName(AliasRule r);  ///< "typed", "nearest"
/// "typed" or "nearest"; throws std::invalid_argument naming both otherwise.
AliasRule parseAliasRule(const std::string& name);

/// Cartesian limits: linear speed (m/s), linear acceleration (m/s²), angular speed (rad/s), and
/// the rules a spline applies them with: the duration rule for the angular part, the quaternion
/// tie rule and the 3-parameter goal's aliasing. The defaults are the assignment's.
struct MotionLimits {
    double vmax = 0.3;
    double amax = 1.0;
    double wmax = M_PI / 3;
    DurationRule rule = DurationRule::Lab;
    TieRule tie = TieRule::Handout;
    AliasRule alias = AliasRule::Typed;
};

/// Which limit set the duration.
enum class BindingLimit { None, LinearVelocity, LinearAcceleration, AngularVelocity };
std::string bindingLimitName(BindingLimit b);  ///< "none", "vmax", "amax", "wmax"

/// The desired motion at one time.
struct OperationalSample {
    OperationalVector x;     ///< x_d = [p; θ] in the spline's representation
    OperationalVector xdot;  ///< ẋ_d = [v; θ̇] = E [v; ω]
    Vector6d twist;          ///< [v_d; ω_d] = E⁺ ẋ_d (base frame)
    Eigen::Vector3d accel;   ///< desired linear acceleration a_d
    Eigen::Vector3d alpha;   ///< desired angular acceleration ω̇_d
    Eigen::Vector3d p;       ///< desired position
    Eigen::Matrix3d R;       ///< desired orientation
};

/// How the orientation is interpolated, from the representation:
///  - Quaternion: the assignment's slerp. q_i is the start as given and q_f the goal as given
///    (both normalized); q_f is negated by the tie rule (q_f·q_i < 0 for the handout's);
///    q_if = q̄_i q_f = (cos φ/2, u sin φ/2) gives the axis u and the angle φ = 2 atan2(|v|, w)
///    from the quaternion itself (so the signs decide a half-turn's axis); q_n = q_i (cos φ_n/2,
///    u sin φ_n/2) with φ_n = s(τ) φ about the fixed axis;
///  - Euler angles, roll-pitch-yaw, rotation vector: linear in the parameters from the start's
///    to the goal's, as typed (AliasRule::Typed) or the goal's equivalent closest to the start
///    (AliasRule::Nearest);
///  - direction cosines: linear in the 9 entries, re-orthonormalized by SVD.
/// Axis-angle is an input form: convert it (to a quaternion) before planning.
class OperationalSpline {
  public:
    /// From x0 to xf (size 3 + k) starting at t0. Duration: the smallest T with
    ///   T ≥ 1.5|Δp|/vmax,  T ≥ √(6|Δp|/amax),  and the angular bound of limits.rule:
    ///   Lab: T ≥ 1.5|E⁺(θ₀)(θ_f − θ₀)| / wmax;  Exact: T ≥ max_τ 6τ(1−τ)|w(s(τ))| / wmax,
    /// where w(s) = dω/dṡ is the angular rate per unit of s along the orientation path (for slerp
    /// its norm is φ; for linear interpolation |E⁺(θ(s))Δθ|). Throws std::invalid_argument on bad
    /// sizes, non-positive limits, or AxisAngle.
    OperationalSpline(Representation rep, const OperationalVector& x0, const OperationalVector& xf,
                      const MotionLimits& limits, double t0 = 0.0);

    Representation representation() const { return rep_; }
    double startTime() const { return t0_; }
    double duration() const { return T_; }
    double endTime() const { return t0_ + T_; }
    BindingLimit binding() const { return binding_; }
    /// The angle between start and goal orientation (geodesic, in [0, π]), rad.
    double rotationAngle() const { return geodesic_; }
    /// The slerp's angle φ and axis u (base frame, R_i u): the path turns by φ about u. Zero and
    /// z for the other representations.
    double slerpAngle() const { return rep_ == Representation::Quaternion ? angle_ : 0.0; }
    const Eigen::Vector3d& slerpAxis() const { return axis_W_; }
    /// The angle the orientation turns through along the path, ∫|ω| dt = ∫₀¹|w(s)| ds, rad: the
    /// geodesic for slerp, more for a path whose axis wanders (Euler angles).
    double pathAngle() const { return path_angle_; }
    /// The peak |ω| of the planned path, rad/s (at most wmax under DurationRule::Exact).
    double peakAngularSpeed() const { return T_ > 0 ? peak_rate_ / T_ : 0.0; }
    const OperationalVector& start() const { return x0_; }
    /// The goal the path ends at: the typed goal after the tie rule (quaternion) or the alias
    /// rule (3-parameter representations), normalized.
    const OperationalVector& goal() const { return xf_; }
    /// Whether that differs from the goal as given: a quaternion negated by the tie rule, or an
    /// angle moved by the alias rule.
    bool goalChanged() const { return goal_changed_; }
    /// q_f·q_i of the normalized start and goal as given (quaternion; 0 otherwise).
    double quaternionDot() const { return q_dot_; }

    OperationalSample evaluate(double t) const;

  private:
    Eigen::Matrix3d orientationAt(double s) const;
    Eigen::Vector3d angularRate(double s) const;  // ω per unit ṡ
    double peakUnitRate() const;     // max over τ of 6τ(1−τ)|ω(s(τ))| per unit ṡ
    double integratedAngle() const;  // ∫₀¹ |ω(s)| ds
    OrientationParams paramsAt(double s) const;

    Representation rep_;
    OperationalVector x0_, xf_;  // xf_ aliased to x0_
    double t0_ = 0.0, T_ = 0.0, angle_ = 0.0, path_angle_ = 0.0, geodesic_ = 0.0;
    double q_dot_ = 0.0;
    bool goal_changed_ = false;
    double peak_rate_ = 0.0;  // max over τ of 6τ(1−τ)|w(s(τ))|: the peak |ω| times T
    BindingLimit binding_ = BindingLimit::None;
    // slerp
    Eigen::Matrix3d R0_, R1_;
    Eigen::Vector3d axis_W_ = Eigen::Vector3d::UnitZ();  // R_i u
    Eigen::Vector3d axis_i_ = Eigen::Vector3d::UnitZ();  // u, in the start frame
};

/// Joint-space cubic spline, all joints synchronized: T = max_i max(1.5|Δq_i|/dqmax_i,
/// √(6|Δq_i|/ddqmax_i)).
class JointSpline {
  public:
    struct Sample {
        Eigen::VectorXd q, dq, ddq;
    };
    /// Throws std::invalid_argument on size mismatch or non-positive limits.
    JointSpline(const Eigen::VectorXd& q0, const Eigen::VectorXd& qf, const Eigen::VectorXd& dqmax,
                const Eigen::VectorXd& ddqmax, double t0 = 0.0);
    double startTime() const { return t0_; }
    double duration() const { return T_; }
    double endTime() const { return t0_ + T_; }
    /// The joint whose limit set the duration (−1 for a zero move) and whether it was its speed.
    int bindingJoint() const { return binding_joint_; }
    bool bindingIsSpeed() const { return binding_speed_; }
    const Eigen::VectorXd& goal() const { return qf_; }
    Sample evaluate(double t) const;
    /// The same into `out` (no allocation when its vectors have the joint count).
    void evaluate(double t, Sample& out) const;

  private:
    Eigen::VectorXd q0_, qf_;
    double t0_ = 0.0, T_ = 0.0;
    int binding_joint_ = -1;
    bool binding_speed_ = false;
};

/// The cubic time scaling at τ (clamped): s, ds/dτ, d²s/dτ² (derivatives zero outside [0, 1]).
struct TimeScaling {
    double s, ds, dds;
};
TimeScaling cubicTimeScaling(double tau);

}  // namespace osclab
