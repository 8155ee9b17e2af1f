#include "trajectory/CubicSpline.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace osclab {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

void checkPositive(const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v)) {
        std::ostringstream msg;
        msg << name << " must be a positive number, got " << v;
        throw std::invalid_argument(msg.str());
    }
}

}  // namespace

std::string durationRuleName(DurationRule r) { return r == DurationRule::Lab ? "lab" : "exact"; }

DurationRule parseDurationRule(const std::string& name) {
    if (name == "exact") return DurationRule::Exact;
    if (name == "lab") return DurationRule::Lab;
    throw std::invalid_argument("unknown duration rule '" + name + "' (expected exact or lab)");
}

std::string tieRuleName(TieRule r) { return r == TieRule::Typed ? "typed" : "handout"; }

TieRule parseTieRule(const std::string& name) {
    if (name == "handout") return TieRule::Handout;
    if (name == "typed") return TieRule::Typed;
    throw std::invalid_argument("unknown tie rule '" + name + "' (expected handout or typed)");
}

double tieThreshold(TieRule r) { return r == TieRule::Typed ? -1e-9 : 0.0; }

std::string aliasRuleName(AliasRule r) { return r == AliasRule::Nearest ? "nearest" : "typed"; }

AliasRule parseAliasRule(const std::string& name) {
    if (name == "typed") return AliasRule::Typed;
    if (name == "nearest") return AliasRule::Nearest;
    throw std::invalid_argument("unknown alias rule '" + name + "' (expected typed or nearest)");
}

std::string bindingLimitName(BindingLimit b) {
    switch (b) {
        case BindingLimit::LinearVelocity:
            return "vmax";
        case BindingLimit::LinearAcceleration:
            return "amax";
        case BindingLimit::AngularVelocity:
            return "wmax";
        case BindingLimit::None:
            break;
    }
    return "none";
}

TimeScaling cubicTimeScaling(double tau) {
    if (tau <= 0.0) return {0.0, 0.0, 0.0};
    if (tau >= 1.0) return {1.0, 0.0, 0.0};
    return {tau * tau * (3.0 - 2.0 * tau), 6.0 * tau * (1.0 - tau), 6.0 - 12.0 * tau};
}

OperationalSpline::OperationalSpline(Representation rep, const OperationalVector& x0,
                                     const OperationalVector& xf, const MotionLimits& limits,
                                     double t0)
    : rep_(rep), x0_(x0), xf_(xf), t0_(t0) {
    if (rep == Representation::AxisAngle) {
        throw std::invalid_argument("axis-angle poses must be converted before planning");
    }
    const int k = parameterCount(rep);
    if (x0.size() != 3 + k || xf.size() != 3 + k) {
        std::ostringstream msg;
        msg << "OperationalSpline: " << representationName(rep) << " poses have " << 3 + k
            << " entries, got " << x0.size() << " and " << xf.size();
        throw std::invalid_argument(msg.str());
    }
    checkPositive("vmax", limits.vmax);
    checkPositive("amax", limits.amax);
    checkPositive("wmax", limits.wmax);

    R0_ = toRotation(rep, x0_.tail(k));  // both checked here (a zero quaternion, a zero axis)
    R1_ = toRotation(rep, xf_.tail(k));
    if (rep == Representation::Quaternion) {
        // The assignment's slerp, from the quaternions as given: q_f negated by the tie rule
        // (q_f·q_i summed λ0 first, as written), then q_if = q̄_i q_f = (cos φ/2, u sin φ/2).
        q_dot_ = x0_[3] * xf_[3] + x0_[4] * xf_[4] + x0_[5] * xf_[5] + x0_[6] * xf_[6];
        q_dot_ /= x0_.tail(4).norm() * xf_.tail(4).norm();
        const Eigen::Quaterniond qi =
            Eigen::Quaterniond(x0_[3], x0_[4], x0_[5], x0_[6]).normalized();
        Eigen::Quaterniond qf = Eigen::Quaterniond(xf_[3], xf_[4], xf_[5], xf_[6]).normalized();
        if (q_dot_ < tieThreshold(limits.tie)) {
            qf.coeffs() *= -1.0;
            goal_changed_ = true;
        }
        x0_.tail(4) << qi.w(), qi.x(), qi.y(), qi.z();
        xf_.tail(4) << qf.w(), qf.x(), qf.y(), qf.z();
        const Eigen::Quaterniond rel = qi.conjugate() * qf;
        const double sin_half = rel.vec().norm();
        angle_ = 2.0 * std::atan2(sin_half, rel.w());
        if (sin_half > 0.0) axis_i_ = rel.vec() / sin_half;
        axis_W_ = R0_ * axis_i_;
    } else if (limits.alias == AliasRule::Nearest && rep != Representation::DirectionCosines) {
        const OrientationParams typed = xf_.tail(k);
        xf_.tail(k) = alias(rep, typed, x0_.tail(k));
        goal_changed_ = xf_.tail(k) != typed;
    }
    const OrientationParams th0 = x0_.tail(k);
    R1_ = toRotation(rep, xf_.tail(k));
    geodesic_ = logRotation(R0_.transpose() * R1_).norm();

    // Duration: the largest of the three bounds.
    const double dp = (xf_.head<3>() - x0_.head<3>()).norm();
    const double T_v = 1.5 * dp / limits.vmax;
    const double T_a = std::sqrt(6.0 * dp / limits.amax);
    const double best = peakUnitRate();
    peak_rate_ = best;
    // The lab's rule: the orientation change as a chord through E⁺ at the start.
    const double T_w =
        limits.rule == DurationRule::Exact
            ? best / limits.wmax
            : 1.5 * (orientationEplus(rep, th0) * (xf_.tail(k) - th0)).norm() / limits.wmax;
    path_angle_ = integratedAngle();

    T_ = std::max({T_v, T_a, T_w});
    if (T_ <= 0.0) {
        binding_ = BindingLimit::None;
        T_ = 0.0;
    } else if (T_ == T_v) {
        binding_ = BindingLimit::LinearVelocity;
    } else if (T_ == T_a) {
        binding_ = BindingLimit::LinearAcceleration;
    } else {
        binding_ = BindingLimit::AngularVelocity;
    }
}

// Peak of 6τ(1−τ)|w(s(τ))| over τ (the angular speed per 1/T): dense samples, then
// golden-section refinement.
double OperationalSpline::peakUnitRate() const {
    auto rate = [&](double tau) {
        const TimeScaling ts = cubicTimeScaling(tau);
        return ts.ds * angularRate(ts.s).norm();
    };
    double best_tau = 0.5, best = rate(0.5);
    constexpr int kSamples = 200;
    for (int i = 1; i < kSamples; ++i) {
        const double tau = static_cast<double>(i) / kSamples;
        const double r = rate(tau);
        if (r > best) best = r, best_tau = tau;
    }
    double lo = std::max(0.0, best_tau - 1.0 / kSamples);
    double hi = std::min(1.0, best_tau + 1.0 / kSamples);
    for (int it = 0; it < 60; ++it) {
        const double m1 = hi - 0.618033988749895 * (hi - lo);
        const double m2 = lo + 0.618033988749895 * (hi - lo);
        (rate(m1) < rate(m2)) ? lo = m1 : hi = m2;
    }
    return std::max(best, rate(0.5 * (lo + hi)));
}

// ∫₀¹ |w(s)| ds by Simpson's rule: the angle the path turns through.
double OperationalSpline::integratedAngle() const {
    constexpr int kIntervals = 2000;
    double integral = angularRate(0.0).norm() + angularRate(1.0).norm();
    for (int i = 1; i < kIntervals; ++i) {
        integral += (i % 2 ? 4.0 : 2.0) * angularRate(static_cast<double>(i) / kIntervals).norm();
    }
    return integral / (3.0 * kIntervals);
}

OrientationParams OperationalSpline::paramsAt(double s) const {
    const int k = parameterCount(rep_);
    return x0_.tail(k) + s * (xf_.tail(k) - x0_.tail(k));
}

Matrix3d OperationalSpline::orientationAt(double s) const {
    switch (rep_) {
        case Representation::Quaternion:
            // q_n = q_i ⊗ (cos(φ_n/2), u sin(φ_n/2)): R_n = R_i Rot(u, s φ) = Rot(R_i u, s φ) R_i.
            return expRotation(s * angle_ * axis_W_) * R0_;
        case Representation::DirectionCosines:
            return orthonormalize(R0_ + s * (R1_ - R0_));
        default:
            return toRotation(rep_, paramsAt(s));
    }
}

Vector3d OperationalSpline::angularRate(double s) const {
    switch (rep_) {
        case Representation::Quaternion:
            return angle_ * axis_W_;
        case Representation::DirectionCosines: {
            // ω/ṡ = vee(dR/ds Rᵀ), by a central difference of the orthonormalized path.
            const double h = 1e-6;
            const double a = std::max(0.0, s - h), b = std::min(1.0, s + h);
            return logRotation(orientationAt(b) * orientationAt(a).transpose()) / (b - a);
        }
        default: {
            const int k = parameterCount(rep_);
            const OrientationParams d = xf_.tail(k) - x0_.tail(k);
            return orientationEplus(rep_, paramsAt(s)) * d;
        }
    }
}

OperationalSample OperationalSpline::evaluate(double t) const {
    const int k = parameterCount(rep_);
    const double tau = T_ > 0 ? (t - t0_) / T_ : 1.0;
    const TimeScaling ts = cubicTimeScaling(tau);
    const double sd = T_ > 0 ? ts.ds / T_ : 0.0;           // ṡ
    const double sdd = T_ > 0 ? ts.dds / (T_ * T_) : 0.0;  // s̈
    const Vector3d dp = xf_.head<3>() - x0_.head<3>();

    OperationalSample out;
    out.p = x0_.head<3>() + ts.s * dp;
    out.R = orientationAt(ts.s);
    const Vector3d v = sd * dp;
    const Vector3d w_s = angularRate(ts.s);
    const Vector3d w = sd * w_s;
    out.accel = sdd * dp;
    // ω̇ = (dw/ds) ṡ² + w s̈; dw/ds is zero for slerp (fixed axis, constant rate).
    Vector3d dw_ds = Vector3d::Zero();
    if (rep_ != Representation::Quaternion && sd != 0.0) {
        const double h = 1e-5;
        const double a = std::max(0.0, ts.s - h), b = std::min(1.0, ts.s + h);
        dw_ds = (angularRate(b) - angularRate(a)) / (b - a);
    }
    out.alpha = dw_ds * sd * sd + w_s * sdd;

    out.x.resize(3 + k);
    out.x.head<3>() = out.p;
    out.xdot.resize(3 + k);
    out.xdot.head<3>() = v;
    switch (rep_) {
        case Representation::Quaternion: {
            // q_n = q_i ⊗ (cos(φ_n/2), u sin(φ_n/2)), continuous from q_i to q_f.
            const double half = 0.5 * ts.s * angle_;
            const Eigen::Quaterniond qi(x0_[3], x0_[4], x0_[5], x0_[6]);
            const Eigen::Quaterniond qn =
                qi * Eigen::Quaterniond(std::cos(half), std::sin(half) * axis_i_.x(),
                                        std::sin(half) * axis_i_.y(), std::sin(half) * axis_i_.z());
            OrientationParams q(4);
            q << qn.w(), qn.x(), qn.y(), qn.z();
            out.x.tail(4) = q;
            out.xdot.tail(4) = orientationE(rep_, q) * w;  // λ̇ = E ω
            break;
        }
        case Representation::DirectionCosines: {
            const OrientationParams r = toParameters(rep_, out.R, nullptr);
            out.x.tail(9) = r;
            out.xdot.tail(9) = orientationE(rep_, r) * w;  // vec(Ṙ) = vec([ω]× R)
            break;
        }
        default:
            out.x.tail(k) = paramsAt(ts.s);
            out.xdot.tail(k) = sd * (xf_.tail(k) - x0_.tail(k));
            break;
    }
    out.twist.head<3>() = v;
    out.twist.tail<3>() = w;
    return out;
}

JointSpline::JointSpline(const Eigen::VectorXd& q0, const Eigen::VectorXd& qf,
                         const Eigen::VectorXd& dqmax, const Eigen::VectorXd& ddqmax, double t0)
    : q0_(q0), qf_(qf), t0_(t0) {
    const Eigen::Index n = q0.size();
    if (qf.size() != n || dqmax.size() != n || ddqmax.size() != n) {
        throw std::invalid_argument(
            "JointSpline: q0, qf, dqmax and ddqmax must have the same size");
    }
    for (Eigen::Index i = 0; i < n; ++i) {
        checkPositive("dqmax", dqmax[i]);
        checkPositive("ddqmax", ddqmax[i]);
        const double d = std::abs(qf[i] - q0[i]);
        const double Tv = 1.5 * d / dqmax[i];
        const double Ta = std::sqrt(6.0 * d / ddqmax[i]);
        if (std::max(Tv, Ta) > T_) {
            T_ = std::max(Tv, Ta);
            binding_joint_ = static_cast<int>(i);
            binding_speed_ = Tv >= Ta;
        }
    }
}

JointSpline::Sample JointSpline::evaluate(double t) const {
    Sample out;
    evaluate(t, out);
    return out;
}

void JointSpline::evaluate(double t, Sample& out) const {
    const double tau = T_ > 0 ? (t - t0_) / T_ : 1.0;
    const TimeScaling ts = cubicTimeScaling(tau);
    const Eigen::Index n = q0_.size();
    if (out.q.size() != n) out.q.resize(n);
    if (out.dq.size() != n) out.dq.resize(n);
    if (out.ddq.size() != n) out.ddq.resize(n);
    out.q = q0_ + ts.s * (qf_ - q0_);
    if (T_ > 0) {
        out.dq = (ts.ds / T_) * (qf_ - q0_);
        out.ddq = (ts.dds / (T_ * T_)) * (qf_ - q0_);
    } else {
        out.dq.setZero();
        out.ddq.setZero();
    }
}

}  // namespace osclab
