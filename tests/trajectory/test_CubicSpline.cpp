// Splines: endpoints and zero end velocities; sampled peaks within their limits with the binding
// one reached (within 1 %); slerp's unit norm, fixed axis, cubic angle and short way; derivatives
// against finite differences; evaluation outside the interval.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "trajectory/CubicSpline.h"

namespace osclab {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

OperationalVector pose7(double x, double y, double z, double w, double qx, double qy, double qz) {
    OperationalVector v(7);
    v << x, y, z, w, qx, qy, qz;
    return v;
}

struct Peaks {
    double v = 0, a = 0, w = 0;
};

Peaks samplePeaks(const OperationalSpline& s, int n = 4000) {
    Peaks p;
    for (int i = 0; i <= n; ++i) {
        const OperationalSample x = s.evaluate(s.startTime() + s.duration() * i / n);
        p.v = std::max(p.v, x.twist.head<3>().norm());
        p.a = std::max(p.a, x.accel.norm());
        p.w = std::max(p.w, x.twist.tail<3>().norm());
    }
    return p;
}

// The lab's experiment 1 and 2 motions and random ones, in several representations.
struct Case {
    Representation rep;
    OperationalVector from, to;
};

std::vector<Case> cases() {
    const double d = M_PI / 180;
    std::vector<Case> out;
    out.push_back({Representation::Quaternion, pose7(.4, .2, .7, .8, 0, .6, 0),
                   pose7(.9, -.2, -.1, .5, .5, .5, .5)});
    out.push_back({Representation::Quaternion, pose7(.58, .1501, .43, .7071068, 0, .7071068, 0),
                   pose7(.41, -.02, .43, .5, .5, -.5, .5)});
    OperationalVector a(6), b(6);
    a << .58, .1501, .43, 0, 90 * d, 0;
    b << .41, -.02, .43, -90 * d, 90 * d, -180 * d;
    out.push_back({Representation::EulerZYZ, a, b});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (const Representation rep :
         {Representation::Quaternion, Representation::EulerZYZ, Representation::EulerZXZ,
          Representation::RollPitchYaw, Representation::RotationVector,
          Representation::DirectionCosines}) {
        for (int i = 0; i < 6; ++i) {
            const Vector3d p0(u(rng), u(rng), u(rng)),
                p1 = p0 + 0.3 * Vector3d(u(rng), u(rng), u(rng));
            Matrix3d R0 = Eigen::AngleAxisd(2 * u(rng), Vector3d(u(rng), u(rng), 1).normalized())
                              .toRotationMatrix();
            Matrix3d R1 =
                Eigen::AngleAxisd(1.2 * u(rng), Vector3d(1, u(rng), u(rng)).normalized()) * R0;
            const OrientationParams t0 = toParameters(rep, R0);
            const OrientationParams t1 = toParameters(rep, R1, &t0);
            if (singularityMeasure(rep, t0) < 0.2 || singularityMeasure(rep, t1) < 0.2) continue;
            OperationalVector x0(3 + t0.size()), x1(3 + t1.size());
            x0 << p0, t0;
            x1 << p1, t1;
            out.push_back({rep, x0, x1});
        }
    }
    return out;
}

TEST(OperationalSpline, EndpointsAndZeroEndVelocities) {
    for (const Case& c : cases()) {
        const OperationalSpline s(c.rep, c.from, c.to, MotionLimits{}, 1.5);
        const int k = parameterCount(c.rep);
        const OperationalSample a = s.evaluate(1.5), b = s.evaluate(s.endTime());
        EXPECT_LT((a.p - c.from.head<3>()).norm(), 1e-12);
        EXPECT_LT((b.p - c.to.head<3>()).norm(), 1e-12);
        EXPECT_LT(Eigen::AngleAxisd(a.R.transpose() * toRotation(c.rep, c.from.tail(k))).angle(),
                  1e-9);
        EXPECT_LT(Eigen::AngleAxisd(b.R.transpose() * toRotation(c.rep, c.to.tail(k))).angle(),
                  1e-9);
        EXPECT_LT(a.twist.norm(), 1e-12);
        EXPECT_LT(b.twist.norm(), 1e-12);
        // Outside the interval: the start before, the goal after, at rest.
        EXPECT_LT((s.evaluate(-10).p - a.p).norm(), 1e-15);
        EXPECT_LT((s.evaluate(1e3).p - b.p).norm(), 1e-15);
        EXPECT_LT(s.evaluate(1e3).twist.norm() + s.evaluate(-10).accel.norm(), 1e-15);
    }
}

// Under osclab's exact rule every sampled peak is within its limit and the binding one is
// reached.
TEST(OperationalSpline, PeaksWithinLimitsAndBindingLimitReached) {
    for (MotionLimits lim : {MotionLimits{}, MotionLimits{0.05, 1.0, 1.0},
                             MotionLimits{1.0, 0.05, 2.0}, MotionLimits{1.0, 1.0, 0.2}}) {
        lim.rule = DurationRule::Exact;
        for (const Case& c : cases()) {
            const OperationalSpline s(c.rep, c.from, c.to, lim);
            const Peaks p = samplePeaks(s);
            EXPECT_LE(p.v, lim.vmax * 1.0001) << representationName(c.rep);
            EXPECT_LE(p.a, lim.amax * 1.0001) << representationName(c.rep);
            EXPECT_LE(p.w, lim.wmax * 1.0001) << representationName(c.rep);
            double reached = 0;
            switch (s.binding()) {
                case BindingLimit::LinearVelocity:
                    reached = p.v / lim.vmax;
                    break;
                case BindingLimit::LinearAcceleration:
                    reached = p.a / lim.amax;
                    break;
                case BindingLimit::AngularVelocity:
                    reached = p.w / lim.wmax;
                    break;
                case BindingLimit::None:
                    reached = 1;
                    break;
            }
            EXPECT_GT(reached, 0.99)
                << representationName(c.rep) << " " << bindingLimitName(s.binding());
        }
    }
}

// The default is the assignment's rule, computed here from its formula with the handout's E⁺
// for quaternions: T = max(1.5|Δp|/vmax, √(6|Δp|/amax), 1.5|E⁺(λ₀)(λ_f − λ₀)|/wmax), λ_f the
// alias with λ_f·λ₀ ≥ 0. Its linear peaks keep vmax and amax (those bounds are exact).
TEST(OperationalSpline, TheDefaultDurationIsTheAssignmentsRule) {
    EXPECT_EQ(MotionLimits{}.rule, DurationRule::Lab);
    for (const MotionLimits lim : {MotionLimits{}, MotionLimits{0.05, 1.0, 1.0},
                                   MotionLimits{1.0, 0.05, 2.0}, MotionLimits{1.0, 1.0, 0.2}}) {
        for (const Case& c : cases()) {
            if (c.rep != Representation::Quaternion) continue;
            const OperationalSpline s(c.rep, c.from, c.to, lim);
            const Eigen::Vector4d li = c.from.tail(4).normalized();
            const double l0 = li[0], l1 = li[1], l2 = li[2], l3 = li[3];
            Eigen::Matrix<double, 3, 4> Eplus;          // the assignment's E⁺, rows 4 to 6
            Eplus << -2 * l1, 2 * l0, -2 * l3, 2 * l2,  //
                -2 * l2, 2 * l3, 2 * l0, -2 * l1,       //
                -2 * l3, -2 * l2, 2 * l1, 2 * l0;
            Eigen::Vector4d lf = c.to.tail(4).normalized();
            if (lf.dot(li) < 0) lf = -lf;
            const double dp = (c.to.head<3>() - c.from.head<3>()).norm();
            const double T = std::max({1.5 * dp / lim.vmax, std::sqrt(6 * dp / lim.amax),
                                       1.5 * (Eplus * (lf - li)).norm() / lim.wmax});
            EXPECT_NEAR(s.duration(), T, 1e-12 * T);
            const Peaks p = samplePeaks(s);
            EXPECT_LE(p.v, lim.vmax * 1.0001);
            EXPECT_LE(p.a, lim.amax * 1.0001);
        }
    }
}

TEST(OperationalSpline, VelocitiesAreDerivativesOfThePath) {
    // v = dp/dt, ω from dR/dt Rᵀ, a = dv/dt, ω̇ = dω/dt, ẋ = dx/dt: central differences in t.
    const double h = 1e-6;
    for (const Case& c : cases()) {
        const OperationalSpline s(c.rep, c.from, c.to, MotionLimits{});
        for (const double frac : {0.13, 0.37, 0.5, 0.81}) {
            const double t = s.duration() * frac;
            const OperationalSample m = s.evaluate(t - h), x = s.evaluate(t), p = s.evaluate(t + h);
            EXPECT_LT((x.twist.head<3>() - (p.p - m.p) / (2 * h)).norm(), 1e-7);
            const Vector3d w = logRotation(p.R * m.R.transpose()) / (2 * h);
            EXPECT_LT((x.twist.tail<3>() - w).norm(), 1e-6) << representationName(c.rep);
            EXPECT_LT((x.accel - (p.twist.head<3>() - m.twist.head<3>()) / (2 * h)).norm(), 1e-6);
            // Direction cosines: ω and ω̇ are themselves numerical derivatives of the SVD path.
            const double alpha_tol = c.rep == Representation::DirectionCosines ? 2e-3 : 1e-4;
            EXPECT_LT((x.alpha - (p.twist.tail<3>() - m.twist.tail<3>()) / (2 * h)).norm(),
                      alpha_tol)
                << representationName(c.rep);
            if (c.rep != Representation::DirectionCosines) {  // ẋ of the parameters themselves
                EXPECT_LT((x.xdot - (p.x - m.x) / (2 * h)).norm(), 1e-6)
                    << representationName(c.rep);
            }
        }
    }
}

TEST(OperationalSpline, SlerpFollowsTheGreatCircle) {
    const Case c = cases()[0];
    const OperationalSpline s(c.rep, c.from, c.to, MotionLimits{});
    const Matrix3d R0 = toRotation(c.rep, c.from.tail(4));
    const Vector3d r_total = logRotation(toRotation(c.rep, c.to.tail(4)) * R0.transpose());
    const double phi = r_total.norm();
    EXPECT_NEAR(s.rotationAngle(), phi, 1e-12);
    for (int i = 0; i <= 50; ++i) {
        const double tau = i / 50.0;
        const OperationalSample x = s.evaluate(tau * s.duration());
        EXPECT_NEAR(x.x.tail(4).norm(), 1.0, 1e-12);  // unit quaternion everywhere
        const Vector3d r = logRotation(x.R * R0.transpose());
        const double expected = phi * (3 * tau * tau - 2 * tau * tau * tau);  // cubic scaling
        EXPECT_NEAR(r.norm(), expected, 1e-9);
        if (r.norm() > 1e-6) {
            EXPECT_LT((r.normalized() - r_total.normalized()).norm(), 1e-9);  // fixed axis
        }
    }
}

TEST(OperationalSpline, SlerpTakesTheShortWay) {
    // The goal given as −q: same rotation; the spline must not go the long way round.
    const OperationalVector from = pose7(0, 0, 0, 1, 0, 0, 0);
    const double a = 0.3;
    const OperationalVector to = pose7(0, 0, 0, -std::cos(a / 2), 0, 0, -std::sin(a / 2));
    const OperationalSpline s(Representation::Quaternion, from, to, MotionLimits{});
    EXPECT_NEAR(s.rotationAngle(), a, 1e-12);
    EXPECT_GE(s.goal().tail(4).dot(s.start().tail(4)), 0.0);
}

// By default the angles are interpolated as typed (the assignment's linear interpolation): from
// 359° to 1° is a 358° move. `alias nearest` makes it the 2° one, and says it changed the goal.
TEST(OperationalSpline, EulerGoalAsTypedUnlessAliasNearest) {
    const double d = M_PI / 180;
    OperationalVector a(6), b(6);
    a << 0, 0, 0, 359 * d, 30 * d, 0;
    b << 0, 0, 0, 1 * d, 30 * d, 0;
    const OperationalSpline typed(Representation::EulerZYZ, a, b, MotionLimits{});
    EXPECT_EQ(typed.goal(), b);
    EXPECT_FALSE(typed.goalChanged());
    EXPECT_NEAR(typed.pathAngle(), 358 * d, 1e-6);
    MotionLimits nearest;
    nearest.alias = AliasRule::Nearest;
    const OperationalSpline s(Representation::EulerZYZ, a, b, nearest);
    EXPECT_NEAR(s.rotationAngle(), 2 * d, 1e-9);
    EXPECT_NEAR(s.goal()[3], 361 * d, 1e-12);
    EXPECT_NEAR(s.pathAngle(), 2 * d, 1e-9);
    EXPECT_TRUE(s.goalChanged());
    EXPECT_EQ(parseAliasRule("nearest"), AliasRule::Nearest);
    EXPECT_THROW(parseAliasRule("closest"), std::invalid_argument);
}

// Experiment 2's typed Z-Y-Z goal keeps its −180°: ψ runs from 0 to −180, not to +180.
TEST(OperationalSpline, ExperimentTwosEulerGoalKeepsItsTypedAngles) {
    const double d = M_PI / 180;
    OperationalVector a(6), b(6);
    a << .58, .1501, .43, 0, 90 * d, 0;
    b << .41, -.02, .43, -90 * d, 90 * d, -180 * d;
    const OperationalSpline s(Representation::EulerZYZ, a, b, MotionLimits{});
    EXPECT_EQ(s.goal()[5], -M_PI);
    EXPECT_NEAR(s.evaluate(s.duration() / 2).x[5], -M_PI / 2, 1e-12);  // halfway: −90°
}

// The assignment's slerp at an exact half-turn (q_f·q_i = 0): both aliases pass its test, so the
// goal's typed sign decides the axis. From the identity to (0, 1, 0, 0) and to (0, −1, 0, 0):
// two geodesics, each the one the rule names, with the midpoint ∝ q_i + q_f.
TEST(OperationalSpline, AnExactHalfTurnFollowsTheTypedSign) {
    for (const double sign : {1.0, -1.0}) {
        const OperationalVector from = pose7(0, 0, 0, 1, 0, 0, 0);
        const OperationalVector to = pose7(0, 0, 0, 0, sign, 0, 0);
        const OperationalSpline s(Representation::Quaternion, from, to, MotionLimits{});
        EXPECT_FALSE(s.goalChanged());
        EXPECT_NEAR(s.slerpAngle(), M_PI, 1e-15);
        const Eigen::Vector4d mid = s.evaluate(s.duration() / 2).x.tail(4);
        const Eigen::Vector4d expected =
            (from.tail(4) + to.tail(4)).normalized();  // (1, ±1, 0, 0)/√2
        EXPECT_LT((mid - expected).norm(), 1e-12) << sign;
        EXPECT_LT((s.slerpAxis() - sign * Vector3d::UnitX()).norm(), 1e-15) << sign;
    }
}

// The handout's rule negates q_f when q_f·q_i < 0, by however little (a rounding residue
// decides a near half-turn); `tie typed` keeps the typed sign within 1e-9 of a half-turn.
TEST(OperationalSpline, TieRules) {
    const double e = 1e-12;  // q_f·q_i = −e
    const OperationalVector from = pose7(0, 0, 0, 1, 0, 0, 0);
    const OperationalVector to = pose7(0, 0, 0, -e, std::sqrt(1 - e * e), 0, 0);
    const OperationalSpline handout(Representation::Quaternion, from, to, MotionLimits{});
    EXPECT_TRUE(handout.goalChanged());
    EXPECT_NEAR(handout.quaternionDot(), -e, 1e-20);
    EXPECT_LT((handout.slerpAxis() + Vector3d::UnitX()).norm(), 1e-12);  // about −x
    MotionLimits typed;
    typed.tie = TieRule::Typed;
    const OperationalSpline t(Representation::Quaternion, from, to, typed);
    EXPECT_FALSE(t.goalChanged());
    EXPECT_LT((t.slerpAxis() - Vector3d::UnitX()).norm(), 1e-12);  // about +x, as typed
    EXPECT_NEAR(t.slerpAngle(), M_PI + 2 * e, 1e-15);  // the long way by 2e: a tie within 1e-9
    // Past the threshold the typed rule takes the short way too.
    const OperationalVector far = pose7(0, 0, 0, -1e-6, std::sqrt(1 - 1e-12), 0, 0);
    EXPECT_TRUE(OperationalSpline(Representation::Quaternion, from, far, typed).goalChanged());
    EXPECT_EQ(parseTieRule("typed"), TieRule::Typed);
    EXPECT_THROW(parseTieRule("short"), std::invalid_argument);
}

TEST(OperationalSpline, ZeroMoveAndBadInput) {
    const OperationalVector x = pose7(.1, .2, .3, 1, 0, 0, 0);
    const OperationalSpline s(Representation::Quaternion, x, x, MotionLimits{});
    EXPECT_EQ(s.duration(), 0.0);
    EXPECT_EQ(s.binding(), BindingLimit::None);
    EXPECT_LT(s.evaluate(0.5).twist.norm(), 1e-15);
    EXPECT_THROW(OperationalSpline(Representation::Quaternion, x, x, MotionLimits{0, 1, 1}),
                 std::invalid_argument);
    EXPECT_THROW(OperationalSpline(Representation::EulerZYZ, x, x, MotionLimits{}),
                 std::invalid_argument);
}

// The two duration rules on a half-turn by slerp (experiment 2's quaternions): the exact rule
// keeps the planned |ω| at wmax; the assignment's chord rule, 1.5|E⁺(q₀)(q_f − q₀)|/wmax, takes
// the chord 2 rad for the π-rad arc, so its duration is 2/π as long and its |ω| peaks π/2 times
// over wmax. Both planned peaks are checked against the sampled path.
TEST(OperationalSpline, DurationRulesOnAHalfTurn) {
    OperationalVector x0(7), xf(7);
    x0 << .58, .1501, .43, std::sqrt(0.5), 0, std::sqrt(0.5), 0;
    xf << .41, -.02, .43, 0, -std::sqrt(0.5), 0, std::sqrt(0.5);  // q_f · q_0 = 0
    MotionLimits exact, lab;
    exact.rule = DurationRule::Exact;
    const OperationalSpline se(Representation::Quaternion, x0, xf, exact);
    const OperationalSpline sl(Representation::Quaternion, x0, xf, lab);
    EXPECT_NEAR(se.rotationAngle(), M_PI, 1e-9);
    EXPECT_NEAR(se.pathAngle(), M_PI, 1e-6);  // slerp travels the geodesic
    EXPECT_NEAR(se.duration(), 1.5 * M_PI / exact.wmax, 1e-6);
    EXPECT_NEAR(sl.duration(), 1.5 * 2.0 / lab.wmax, 1e-9);
    EXPECT_NEAR(se.peakAngularSpeed(), exact.wmax, 1e-6);
    EXPECT_NEAR(sl.peakAngularSpeed(), M_PI / 2 * lab.wmax, 1e-6);
    for (const OperationalSpline* s : {&se, &sl}) {
        double peak = 0;
        for (int i = 0; i <= 1000; ++i)
            peak = std::max(peak, s->evaluate(s->duration() * i / 1000.0).twist.tail<3>().norm());
        EXPECT_NEAR(peak, s->peakAngularSpeed(), 1e-5);
    }
    EXPECT_EQ(parseDurationRule("lab"), DurationRule::Lab);
    EXPECT_THROW(parseDurationRule("chord"), std::invalid_argument);
}

// Experiment 2 in Z-Y-Z: the interpolated angles turn through more than the geodesic; the path
// angle is ∫|ω| dt of the sampled path.
TEST(OperationalSpline, PathAngleOfTheEulerPathIsItsIntegratedAngularSpeed) {
    OperationalVector x0(6), xf(6);
    x0 << .58, .1501, .43, 0, M_PI / 2, 0;
    xf << .41, -.02, .43, -M_PI / 2, M_PI / 2, -M_PI;
    const OperationalSpline s(Representation::EulerZYZ, x0, xf, MotionLimits{});
    double integral = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double t = s.duration() * (i + 0.5) / n;
        integral += s.evaluate(t).twist.tail<3>().norm() * s.duration() / n;
    }
    EXPECT_NEAR(s.pathAngle(), integral, 1e-6);
    EXPECT_GT(s.pathAngle(), s.rotationAngle() + 0.3);  // 201° against the 180° geodesic
    EXPECT_NEAR(s.rotationAngle(), M_PI, 1e-9);
}

TEST(JointSpline, LimitsEndpointsAndBinding) {
    Eigen::VectorXd q0(3), qf(3), dqmax(3), ddqmax(3);
    q0 << 0, 1, -1;
    qf << 1, 1, 0.5;
    dqmax << 1, 1, 0.5;
    ddqmax << 10, 10, 10;
    const JointSpline s(q0, qf, dqmax, ddqmax, 2.0);
    EXPECT_EQ(s.bindingJoint(), 2);  // 1.5·1.5/0.5 = 4.5 s
    EXPECT_TRUE(s.bindingIsSpeed());
    EXPECT_NEAR(s.duration(), 4.5, 1e-12);
    EXPECT_LT((s.evaluate(2.0).q - q0).norm(), 1e-15);
    EXPECT_LT((s.evaluate(s.endTime()).q - qf).norm(), 1e-12);
    double peak = 0;
    for (int i = 0; i <= 1000; ++i) {
        const JointSpline::Sample x = s.evaluate(2.0 + s.duration() * i / 1000);
        for (int j = 0; j < 3; ++j) {
            EXPECT_LE(std::abs(x.dq[j]), dqmax[j] * 1.0001);
            EXPECT_LE(std::abs(x.ddq[j]), ddqmax[j] * 1.0001);
        }
        peak = std::max(peak, std::abs(x.dq[2]));
    }
    EXPECT_GT(peak, 0.99 * dqmax[2]);
    EXPECT_THROW(JointSpline(q0, qf, -dqmax, ddqmax), std::invalid_argument);
}

}  // namespace
}  // namespace osclab
