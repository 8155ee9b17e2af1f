// The force task's laws (control/MotionForce.h) against the closed loop they are meant to make:
// with the plant's q̈ = M⁻¹(Γ + Jᵀ F_ext − b − G) the tip's acceleration ẍ = J q̈ + J̇ q̇ must be
// what each law states (Khatib's Λ ẍ = Λ Ω F*_m + Ω̃ F_d + Λ Ω̃ F*_f + F_ext, the direct law's
// Λ ẍ = Λ Ω F*_m + Ω̃ F*_f + F_ext, the shaped impedance ẍ = M_d⁻¹(−K e − D ė + f_ext)), computed
// here from the formulas, not from the controller. And the memory's phases switch as documented.
#include <gtest/gtest.h>

#include <random>

#include "control/ForceLaws.h"
#include "control/MotionForce.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

struct Instant {
    Instant() : plant(loadModelFile(kitModelPath())), data(plant) {
        std::mt19937 rng(11);
        q = randomRegularQ(rng);
        std::uniform_real_distribution<double> u(-0.3, 0.3);
        dq = VectorXd::NullaryExpr(6, [&](Eigen::Index) { return u(rng); });
        computeOperationalSpace(plant, q, dq, data);
        sing = computeSingularities(data, kDefaultSbound);
        wrench << 0.4, -0.3, 12.0, 0.0, 0.0, 0.0;  // the surface pushes the tool up
        goal = currentPose(params.representation, data);
        goal.head<3>() += Vector3d(0.01, -0.02, 0.005);
        memory.phase = ContactPhase::Contact;
        memory.integral = 0.3;
        memory.p_contact = data.p_WT + Vector3d(0, 0, 0.002);
        memory.direction = task.direction;
    }
    ControlInput input() const { return ControlInput{0.0, data, q, sing, &wrench, &memory}; }
    // ẍ = J q̈ + J̇ q̇ under Γ and the external wrench on the tool.
    Vector6d acceleration(const VectorXd& tau) const {
        const VectorXd ddq =
            data.M.llt().solve(tau + data.J.transpose() * wrench - data.b - data.G);
        return data.J * ddq + data.Jdot_qdot;
    }
    std::unique_ptr<Controller> law(bool dynamic) const {
        return makeMotionForce(makeOperationalHold(goal, dynamic, params, policy), task, params);
    }
    Vector6d motionForce(bool dynamic) const {
        Vector6d F;
        makeOperationalHold(goal, dynamic, params, policy)->operationalForce(input(), F);
        return F;
    }
    double vn() const { return task.direction.dot((data.J * dq).head<3>()); }

    Plant plant;
    OpSpaceData data;
    VectorXd q, dq;
    SingularityReport sing;
    Vector6d wrench;
    ControlParameters params;
    OperationalVector goal;
    ForceTask task;
    ControllerMemory memory;
    std::shared_ptr<const OpDynamicsPolicy> policy = std::make_shared<LabFallbackPolicy>();
};

// Ω̃ (6×6) for the direction d.
Matrix6d forceSelection(const Vector3d& d) {
    Matrix6d S = Matrix6d::Zero();
    S.topLeftCorner<3, 3>() = d * d.transpose();
    return S;
}

// The direct laws' force command f (N): sat(F_d + k_fp e + k_fi ∫e − k_vf d·v).
double directForce(const Instant& at) {
    const ForceTask& f = at.task;
    const double fs = -f.direction.dot(at.wrench.head<3>());
    return std::clamp(f.force + f.direct.kfp * (f.force - fs) + f.direct.kfi * at.memory.integral -
                          f.direct.kvf * at.vn(),
                      -f.fmax, f.fmax);
}

// Khatib's F*_f along d (m/s^2): sat(k_fp e + k_fi ∫e − k_vf d·v), the saturation holding
// F_d + λ F*_f within ±F_max with λ = dᵀ A d (A: Λ, or S).
double khatibAcceleration(const Instant& at, const Matrix6d& A) {
    const ForceTask& f = at.task;
    const Vector3d& d = f.direction;
    const double fs = -d.dot(at.wrench.head<3>()), lambda = d.dot(A.topLeftCorner<3, 3>() * d);
    return std::clamp(f.unified.kfp * (f.force - fs) + f.unified.kfi * at.memory.integral -
                          f.unified.kvf * at.vn(),
                      (-f.fmax - f.force) / lambda, (f.fmax - f.force) / lambda);
}

// Khatib's closed loop: Λ ẍ = Λ Ω F*_m + Ω̃ F_d + Λ Ω̃ F*_f + F_ext, so that along d
// ẍ = F*_f + Λ⁻¹(F_d d + F_ext): computed here from the plant's q̈.
TEST(MotionForce, KhatibsUnifiedLawMakesLambdaXddItsForces) {
    Instant at;
    ASSERT_EQ(at.task.law, ForceLaw::Unified);  // the default
    const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
    const Vector3d& d = at.task.direction;
    const Matrix6d St = forceSelection(d), S = Matrix6d::Identity() - St;
    const Matrix6d& L = at.data.Lambda;
    Vector6d u = Vector6d::Zero();
    u.head<3>() = d * khatibAcceleration(at, L);
    Vector6d expected = L * S * at.motionForce(true) + L * u + at.wrench;
    expected.head<3>() += d * at.task.force;
    EXPECT_LT(relErr(L * xdd, expected), 1e-9);
    // decoupled: along d the acceleration is F*_f plus Λ⁻¹ of the force error only
    Vector6d error = at.wrench;
    error.head<3>() += d * at.task.force;
    EXPECT_NEAR(d.dot(xdd.head<3>()),
                khatibAcceleration(at, L) + d.dot((L.inverse() * error).head<3>()), 1e-9);
}

// The direct law: Λ ẍ = Λ Ω F*_m + Ω̃ F*_f + F_ext, and the projected one Λ ẍ = Ω Λ Ω F*_m +
// Ω̃ F*_f + F_ext.
TEST(MotionForce, TheDirectLawsAddTheForceCommandAsAForce) {
    for (const ForceLaw law : {ForceLaw::Direct, ForceLaw::DirectProjected}) {
        Instant at;
        at.task.law = law;
        const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
        const Matrix6d St = forceSelection(at.task.direction), S = Matrix6d::Identity() - St;
        const Matrix6d& L = at.data.Lambda;
        Vector6d expected = (law == ForceLaw::Direct ? Matrix6d(L * S) : Matrix6d(S * L * S)) *
                                at.motionForce(true) +
                            at.wrench;
        expected.head<3>() += at.task.direction * directForce(at);
        EXPECT_LT(relErr(L * xdd, expected), 1e-9) << forceLawName(law);
    }
}

// The non-dynamic forms: Λ → S in each (the identity, or a matched stiffness), plus G.
TEST(MotionForce, TheNonDynamicLawsAreTheSameLawsWithLambdaReplacedByS) {
    for (const bool matched : {false, true}) {
        for (const ForceLaw law :
             {ForceLaw::Unified, ForceLaw::Direct, ForceLaw::DirectProjected}) {
            Instant at;
            at.task.law = law;
            if (matched) at.params.stiffness_scale = at.data.Lambda;
            const Matrix6d& A = at.params.stiffness_scale;
            const VectorXd tau = at.law(false)->command(at.input()).tau;
            const Vector3d& d = at.task.direction;
            const Matrix6d St = forceSelection(d), S = Matrix6d::Identity() - St;
            const Vector6d Fm = at.motionForce(false);
            Vector6d expected;
            if (law == ForceLaw::Unified) {
                Vector6d u = Vector6d::Zero();
                u.head<3>() = d * khatibAcceleration(at, A);
                expected = A * S * Fm + A * u;
                expected.head<3>() += d * at.task.force;
            } else {
                expected = (law == ForceLaw::Direct ? Matrix6d(A * S) : Matrix6d(S * A * S)) * Fm;
                expected.head<3>() += d * directForce(at);
            }
            const Vector6d F = at.data.J.transpose().fullPivLu().solve(tau - at.data.G);
            EXPECT_LT(relErr(F, expected), 1e-9)
                << forceLawName(law) << (matched ? ", S = Λ" : ", S = 1");
        }
    }
}

// Several axes (ForceAxes): pressing along d with the tool free to turn about the surface's x
// and y (zero moment) and a force along x: Λ ẍ = Λ Ω F*_m + Ω̃ W_d + Λ Ω̃ F*_f + F_ext with
// Ω̃ = blockdiag(R S_f Rᵀ, R S_m Rᵀ), computed here from the formulas.
TEST(MotionForce, SeveralAxesAndMomentsAreKhatibsLawOnTheirSelection) {
    Instant at;
    at.wrench << 0.4, -0.3, 12.0, 0.05, -0.02, 0.01;
    at.task.axes.on = true;
    at.task.axes.frame = ForceFrame::Surface;
    at.task.axes.force = {true, false, true};
    at.task.axes.moment = {true, true, false};
    at.task.axes.force_other = Vector3d(2.0, 0, 0);
    at.memory.wrench_integral << 0.01, 0, 0.3, 0.002, -0.001, 0;
    at.task.fmax = 1e4;  // unsaturated here (the state's speeds are the fixture's random ones)
    const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
    // the surface frame: z = d, x the base's x made normal to d
    const Vector3d z = at.task.direction, x = (Vector3d::UnitX() - z * z.x()).normalized(),
                   y = z.cross(x);
    Matrix6d St = Matrix6d::Zero();
    St.topLeftCorner<3, 3>() = x * x.transpose() + z * z.transpose();
    St.bottomRightCorner<3, 3>() = x * x.transpose() + y * y.transpose();
    const Matrix6d S = Matrix6d::Identity() - St;
    const Matrix6d& L = at.data.Lambda;
    Vector6d W_d = Vector6d::Zero();
    W_d.head<3>() = at.task.force * z + 2.0 * x;
    const Vector6d e = St * (W_d + at.wrench);  // W_s = −sensed
    const Vector6d v = at.data.J * at.dq;
    const ForceGains &f = at.task.unified, &m = at.task.moment;
    Vector6d u;
    u.head<3>() =
        f.kfp * e.head<3>() + f.kfi * at.memory.wrench_integral.head<3>() - f.kvf * v.head<3>();
    u.tail<3>() =
        m.kfp * e.tail<3>() + m.kfi * at.memory.wrench_integral.tail<3>() - m.kvf * v.tail<3>();
    u = St * u;
    ASSERT_LT((St * W_d + L * u).head<3>().norm(), at.task.fmax);  // not saturated here
    const Vector6d expected = L * S * at.motionForce(true) + St * W_d + L * u + at.wrench;
    EXPECT_LT(relErr(L * xdd, expected), 1e-9);
    // saturated: the force part along the task's axes held at F_max
    at.task.fmax = 20.0;
    const Vector6d sat = at.acceleration(at.law(true)->command(at.input()).tau);
    EXPECT_NEAR((L * sat - at.wrench - L * S * at.motionForce(true)).head<3>().norm(), 20.0, 1e-9);
    // the law's own functions say the same selection
    EXPECT_LT((::osclab::forceSelection(at.task, at.data.R_WT) - St).norm(), 1e-12);
    // refused: another law, or d not among the force axes
    ForceTask bad = at.task;
    bad.law = ForceLaw::Direct;
    EXPECT_THROW(
        makeMotionForce(makeOperationalHold(at.goal, true, at.params, at.policy), bad, at.params),
        std::invalid_argument);
    bad = at.task;
    bad.axes.force = {true, true, false};
    EXPECT_THROW(
        makeMotionForce(makeOperationalHold(at.goal, true, at.params, at.policy), bad, at.params),
        std::invalid_argument);
}

TEST(MotionForce, TheForceCommandSaturatesAtFmax) {
    for (const ForceLaw law : {ForceLaw::Unified, ForceLaw::Direct}) {
        Instant at;
        at.task.law = law;
        at.task.fmax = 3.0;
        at.task.force = 50.0;
        const VectorXd tau = at.law(false)->command(at.input()).tau;
        const Vector6d F = at.data.J.transpose().fullPivLu().solve(tau - at.data.G);
        const Vector6d Fm = at.motionForce(false);
        const Matrix6d St = forceSelection(at.task.direction);
        EXPECT_NEAR(at.task.direction.dot(F.head<3>() - (Fm - St * Fm).head<3>()), 3.0, 1e-9)
            << forceLawName(law);
    }
}

// The impedance's reference: the hold's goal, its d component at the contact point pushed F_d/K
// further along d.
Vector3d reference(const Instant& at) {
    const Vector3d& d = at.task.direction;
    Vector3d p_r = at.goal.head<3>();
    p_r += d * (d.dot(at.memory.p_contact) + at.task.force / at.task.stiffness - d.dot(p_r));
    return p_r;
}

TEST(MotionForce, TheShapedImpedanceGivesTheTargetInertia) {
    Instant at;
    at.task.law = ForceLaw::ImpedanceShaped;
    const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
    const Vector3d e = at.data.p_WT - reference(at), edot = (at.data.J * at.dq).head<3>();
    const Vector3d target =
        (-at.task.stiffness * e - at.task.damping * edot + at.wrench.head<3>()) / at.task.mass;
    EXPECT_LT(relErr(xdd.head<3>(), target), 1e-9);
    // The rotation follows the motion law, decoupled.
    EXPECT_LT(relErr(xdd.tail<3>(), at.motionForce(true).tail<3>()), 1e-9);
}

TEST(MotionForce, TheNaturalImpedanceIsASpringAtTheArmsOwnInertia) {
    Instant at;
    at.task.law = ForceLaw::ImpedanceNatural;
    const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
    Vector6d F = Vector6d::Zero();
    F.head<3>() = -at.task.stiffness * (at.data.p_WT - reference(at)) -
                  at.task.damping * (at.data.J * at.dq).head<3>();
    Vector6d angular = Vector6d::Zero();
    angular.tail<3>() = at.motionForce(true).tail<3>();
    EXPECT_LT(relErr(at.data.Lambda * xdd, F + at.data.Lambda * angular + at.wrench), 1e-9);
}

TEST(MotionForce, ApproachAndReleaseAreVelocityLawsAlongD) {
    for (const ContactPhase phase : {ContactPhase::Approach, ContactPhase::Release}) {
        Instant at;
        at.wrench.setZero();
        at.memory.phase = phase;
        const Vector6d xdd = at.acceleration(at.law(true)->command(at.input()).tau);
        const Vector3d& d = at.task.direction;
        const Gains& g = at.params.operational_gains;
        double v_goal = at.task.approach_speed;
        if (phase == ContactPhase::Release) {
            const double s_lift = d.dot(at.memory.p_contact) - at.task.lift;
            v_goal = std::clamp(-(g.kp / g.kv) * (d.dot(at.data.p_WT) - s_lift),
                                -at.task.approach_speed, at.task.approach_speed);
        }
        const Matrix6d St = forceSelection(d), S = Matrix6d::Identity() - St;
        Vector6d expected = S * at.motionForce(true);
        expected.head<3>() += d * (-g.kv * (at.vn() - v_goal));
        EXPECT_LT(relErr(xdd, expected), 1e-9) << contactPhaseName(phase);
    }
}

TEST(MotionForce, TheMemorySwitchesToContactAtTheThresholdAndIntegratesTheError) {
    Instant at;
    const auto law = at.law(true);
    at.wrench.setZero();
    ControllerMemory m = law->initialMemory(at.input(), ControllerMemory{});
    EXPECT_EQ(m.phase, ContactPhase::Approach);
    at.wrench[2] = at.task.detect * 0.999;  // below the threshold: still approaching
    law->updateMemory(at.input(), 1e-3, m);
    EXPECT_EQ(m.phase, ContactPhase::Approach);
    at.wrench[2] = at.task.detect * 1.001;
    law->updateMemory(at.input(), 1e-3, m);
    EXPECT_EQ(m.phase, ContactPhase::Contact);
    EXPECT_EQ(m.p_contact, at.data.p_WT);
    EXPECT_EQ(m.integral, 0.0);
    law->updateMemory(at.input(), 1e-3, m);
    EXPECT_NEAR(m.integral, 1e-3 * (at.task.force - at.wrench[2]), 1e-15);
    // Anti-windup: Khatib's k_fi ∫ stops where it alone commands F_max through λ = dᵀΛd.
    for (int i = 0; i < 100000; ++i) law->updateMemory(at.input(), 1e-3, m);
    const Vector3d& d = at.task.direction;
    const double lambda = d.dot(at.data.Lambda.topLeftCorner<3, 3>() * d);
    EXPECT_NEAR(lambda * at.task.unified.kfi * m.integral, at.task.fmax, 1e-9);
    // A new force task in the same direction carries the contact over; another direction not.
    EXPECT_EQ(at.law(false)->initialMemory(at.input(), m).phase, ContactPhase::Contact);
    at.task.direction = Vector3d(0, 0, 1);
    at.wrench.setZero();
    EXPECT_EQ(at.law(true)->initialMemory(at.input(), m).phase, ContactPhase::Approach);
}

// On a 7-joint arm the force task changes the command only within the task's range: Γ − Γ_m =
// Jᵀ ΔF, so the motion law's posture torque in the null space stays as it was.
TEST(MotionForce, OnARedundantArmTheNullSpaceTorqueIsTheMotionLaws) {
    const Plant plant(loadModelFile(fr3ModelPath()));
    OpSpaceData data(plant);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    VectorXd q(7), dq(7);
    q << 0.3, -0.4, 0.1, -2.0, 0.2, 1.8, 0.7;
    for (int i = 0; i < 7; ++i) dq[i] = u(rng);
    computeOperationalSpace(plant, q, dq, data);
    const SingularityReport sing = computeSingularities(data, kDefaultSbound);
    Vector6d wrench;
    wrench << 0.2, 0.1, 9.0, 0, 0, 0;
    ControllerMemory memory;
    memory.phase = ContactPhase::Contact;
    memory.direction = -Vector3d::UnitZ();
    memory.p_contact = data.p_WT;
    const ControlInput in{0.0, data, q, sing, &wrench, &memory};
    ControlParameters params;
    params.posture.q_posture = q + VectorXd::Constant(7, 0.2);  // a posture to pull towards
    const auto policy = std::make_shared<LabFallbackPolicy>();
    OperationalVector goal = currentPose(params.representation, data);
    goal.head<3>() += Vector3d(0.01, 0.01, 0);
    for (const bool dynamic : {true, false}) {
        const VectorXd motion = makeOperationalHold(goal, dynamic, params, policy)->command(in).tau;
        const VectorXd both =
            makeMotionForce(makeOperationalHold(goal, dynamic, params, policy), ForceTask{}, params)
                ->command(in)
                .tau;
        const VectorXd diff = both - motion;
        ASSERT_GT(diff.norm(), 1.0);  // the force task does change the command
        const Matrix6d JJt = data.J * data.J.transpose();
        const Vector6d dF = JJt.ldlt().solve(data.J * diff);
        EXPECT_LT((data.J.transpose() * dF - diff).norm(), 1e-9 * diff.norm())
            << (dynamic ? "hold" : "nhold");
    }
}

TEST(MotionForce, BadUseIsRefusedWithTheReason) {
    Instant at;
    ForceTask bad = at.task;
    bad.direction = Vector3d(0, 0, 2);
    EXPECT_THROW(
        makeMotionForce(makeOperationalHold(at.goal, true, at.params, at.policy), bad, at.params),
        std::invalid_argument);
    EXPECT_THROW(makeMotionForce(makeJointHold(at.q, true, at.params), at.task, at.params),
                 std::invalid_argument);
    ForceTask shaped = at.task;
    shaped.law = ForceLaw::ImpedanceShaped;
    EXPECT_THROW(makeMotionForce(makeOperationalHold(at.goal, false, at.params, at.policy), shaped,
                                 at.params),
                 std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
