// The Simbody plant: the Release build runs, the dynamics conserve energy, and each plant
// effect (friction, torque limits, joint stops) does what it says and only when switched on.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "contact/Scene.h"
#include "model/Friction.h"
#include "support/Fixtures.h"
#include "support/ReferenceDynamics.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

// (A build with NDEBUG cannot get here: src/model/Simbody.h refuses to compile.)
TEST(Plant, ReleaseBuildIsOptimizedAndRuns) {
#if defined(OSCLAB_RELEASE_BUILD) && !defined(__OPTIMIZE__)
    FAIL() << "Release build is not optimized";
#endif
    const Plant plant(loadModelFile(kitModelPath()));
    SimTK::State s = plant.makeState();  // realizeTopology
    plant.system().realize(s, SimTK::Stage::Acceleration);
    EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Acceleration);
}

// Total mechanical energy, with the kinetic energy of M_add that Simbody's bodies do not hold.
double totalEnergy(const Plant& plant, const SimTK::State& s) {
    const VectorXd dq = plant.dq(s);
    const VectorXd p_add = plant.M_add() * dq;
    return plant.system().calcEnergy(s) + 0.5 * dq.dot(p_add);
}

TEST(Plant, FloatingArmConservesEnergy) {
    // No torque, friction off: E = KE + ½q̇ᵀM_add q̇ + PE is constant. A wrong M_add force
    // (not inertial) would do work and break this.
    for (const std::string& path : {kitModelPath(), corkeModelPath()}) {
        const Plant plant(loadModelFile(path));
        SimTK::State s = plant.makeState();
        VectorXd q(6), dq(6);
        q << 0.3, -0.6, 0.9, 0.5, 1.0, -0.4;
        dq << 0.5, -1.0, 1.5, 2.0, -1.0, 3.0;
        plant.setJointState(s, q, dq);
        plant.system().realize(s, SimTK::Stage::Velocity);
        const double E0 = totalEnergy(plant, s);
        SimTK::RungeKuttaMersonIntegrator integ(plant.system());
        integ.setAccuracy(1e-9);
        SimTK::TimeStepper ts(plant.system(), integ);
        ts.initialize(s);
        double drift = 0.0;
        for (int k = 1; k <= 10; ++k) {
            ts.stepTo(0.1 * k);
            drift = std::max(drift, std::abs(totalEnergy(plant, integ.getState()) - E0));
        }
        EXPECT_LT(drift, 1e-6 * std::max(1.0, std::abs(E0))) << path << " E0=" << E0;
        // And it really moved.
        EXPECT_GT((plant.q(integ.getState()) - q).norm(), 0.1);
    }
}

TEST(Plant, FrictionActsOnlyWhenOnAndMatchesTheLaw) {
    const Plant plant(loadModelFile(kitModelPath()));
    const VectorXd q = VectorXd::Constant(6, 0.3);
    VectorXd dq(6);
    dq << 0.2, -0.1, 0.05, 1.0, -2.0, 0.001;
    SimTK::State s = realizedState(plant, q, dq);
    EXPECT_FALSE(plant.frictionEnabled(s));
    const VectorXd tau = VectorXd::Constant(6, 1.0);
    const VectorXd ddq_off = forwardDynamics(plant, s, tau);
    plant.setFrictionEnabled(s, true);
    EXPECT_TRUE(plant.frictionEnabled(s));
    const VectorXd ddq_on = forwardDynamics(plant, s, tau);
    const Eigen::MatrixXd M = referenceMassMatrix(plant.model(), q);
    // M (q̈_on − q̈_off) = −τ_f(q̇)
    const VectorXd tau_f = plant.frictionTorque(dq);
    EXPECT_LT(relErr(VectorXd(M * (ddq_on - ddq_off)), VectorXd(-tau_f)), 1e-10);
    // The law itself: viscous plus Coulomb (the static bump has decayed at 2 rad/s).
    const Friction& f5 = plant.model().joints[4].friction;
    EXPECT_NEAR(tau_f[4], -(f5.viscous * 2.0 + f5.coulomb_neg), 1e-9);
    EXPECT_GT(std::abs(tau_f[5]), 0.0);  // smooth through zero velocity
    EXPECT_LT(std::abs(tau_f[5]), plant.model().joints[5].friction.static_level);
}

TEST(Plant, TorqueLimitsClampOnlyWhenOn) {
    const Plant plant(loadModelFile(kitModelPath()));
    SimTK::State s = realizedState(plant, VectorXd::Constant(6, 0.2), VectorXd::Zero(6));
    VectorXd tau(6);
    tau << 500, -500, 10, 30, -25, 1;
    const VectorXd ddq_free = forwardDynamics(plant, s, tau);
    plant.setTorqueLimitsEnabled(s, true);
    VectorXd clamped(6);
    clamped << 97.6, -186.4, 10, 24.2, -20.1, 1;
    plant.setCommandedTorque(s, tau);
    EXPECT_LT((plant.appliedTorque(s) - clamped).norm(), 1e-12);
    const VectorXd ddq_lim = forwardDynamics(plant, s, tau);
    plant.setTorqueLimitsEnabled(s, false);
    const VectorXd ddq_ref = forwardDynamics(plant, s, clamped);
    EXPECT_LT((ddq_lim - ddq_ref).norm(), 1e-12);
    EXPECT_GT((ddq_free - ddq_lim).norm(), 1.0);
}

TEST(Plant, JointStopsPushBackPastTheLimitOnlyWhenOn) {
    const Plant plant(loadModelFile(kitModelPath()));
    VectorXd q = VectorXd::Zero(6);
    q[4] = plant.model().joints[4].q_max + 0.01;  // 0.01 rad past wrist2's upper limit
    SimTK::State s = realizedState(plant, q, VectorXd::Zero(6));
    const VectorXd off = forwardDynamics(plant, s, VectorXd::Zero(6));
    plant.setJointLimitsEnabled(s, true);
    EXPECT_TRUE(plant.jointLimitsEnabled(s));
    const VectorXd on = forwardDynamics(plant, s, VectorXd::Zero(6));
    const Eigen::MatrixXd M = referenceMassMatrix(plant.model(), q);
    const VectorXd stop_torque = M * (on - off);
    EXPECT_NEAR(stop_torque[4], -plant.model().joint_stops.stiffness * 0.01, 1e-6);
    EXPECT_LT(stop_torque.head<4>().norm(), 1e-9);
}

// Plant reads and writes the State's Q and U directly (joint i's at [i]); Simbody's own
// per-mobilizer accessors must see the same values, on arms with and without a tool body and
// with a contact scene's bodies in the system.
TEST(Plant, JointStateIsWhatEachMobilizerHolds) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    std::vector<std::unique_ptr<Plant>> plants;
    for (const std::string& path : {kitModelPath(), fr3ModelPath(), iiwaModelPath()})
        plants.push_back(std::make_unique<Plant>(loadModelFile(path)));
    plants.push_back(std::make_unique<Plant>(loadModelFile(kitModelPath()),
                                             loadScene(dataDirectory() + "/scenes/table.yaml")));
    for (const auto& plant : plants) {
        SimTK::State s = plant->makeState();
        const int n = plant->dof();
        VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) q[i] = u(rng), dq[i] = u(rng);
        plant->setJointState(s, q, dq);
        for (int i = 0; i < n; ++i) {
            EXPECT_EQ(plant->jointBody(i).getOneQ(s, SimTK::MobilizerQIndex(0)), q[i]) << i;
            EXPECT_EQ(plant->jointBody(i).getOneU(s, SimTK::MobilizerUIndex(0)), dq[i]) << i;
        }
        EXPECT_EQ(plant->q(s), q);
        EXPECT_EQ(plant->dq(s), dq);
        // And the other way: written through Simbody's accessors, read by Plant.
        for (int i = 0; i < n; ++i) {
            plant->jointBody(i).setOneQ(s, SimTK::MobilizerQIndex(0), -q[i]);
            plant->jointBody(i).setOneU(s, SimTK::MobilizerUIndex(0), -dq[i]);
        }
        EXPECT_EQ(plant->q(s), -q);
        EXPECT_EQ(plant->dq(s), -dq);
    }
}

TEST(Plant, RejectsWrongSizes) {
    const Plant plant(loadModelFile(kitModelPath()));
    SimTK::State s = plant.makeState();
    EXPECT_THROW(plant.setJointState(s, VectorXd::Zero(5), VectorXd::Zero(6)),
                 std::invalid_argument);
    EXPECT_THROW(plant.setCommandedTorque(s, VectorXd::Zero(7)), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing

namespace osclab::testing {
namespace {

// The constraint diagnostic on a system that has a constraint: a two-link planar pendulum whose
// tip is tied to a point by a rod. An inconsistent state shows errors; Simbody's projection
// brings them below the tolerance; the PUMA plant has no constraints and reports zeros.
TEST(Plant, ConstraintErrorsMeasureHowWellConstraintsHold) {
    using namespace SimTK;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    const Body::Rigid link(
        SimTK::MassProperties(1.0, Vec3(0), UnitInertia::cylinderAlongY(0.05, 0.5)));
    MobilizedBody::Pin a(matter.Ground(), Transform(), link, Transform(Vec3(0, 0.5, 0)));
    MobilizedBody::Pin b(a, Transform(Vec3(0, -0.5, 0)), link, Transform(Vec3(0, 0.5, 0)));
    // the tip of b at (0.5, -0.5) when both pins are at the closed configuration below
    Constraint::Rod rod(matter.Ground(), Vec3(1.0, -0.5, 0), b, Vec3(0, -0.5, 0), 0.5);
    system.realizeTopology();
    State s = system.getDefaultState();
    a.setOneQ(s, 0, -0.3);
    b.setOneQ(s, 0, 1.2);
    a.setOneU(s, 0, 2.0);
    const ConstraintErrors before = constraintErrors(system, s);
    EXPECT_EQ(before.constraints, 1);
    EXPECT_GT(before.position, 1e-2);
    EXPECT_GT(before.velocity, 1e-2);
    system.project(s, 1e-10);
    const ConstraintErrors after = constraintErrors(system, s);
    EXPECT_LT(after.position, 1e-9);
    EXPECT_LT(after.velocity, 1e-9);
    rod.disable(s);
    EXPECT_EQ(constraintErrors(system, s).constraints, 0);

    const Plant plant(loadModelFile(kitModelPath()));
    std::mt19937 rng(3);
    const ConstraintErrors puma =
        plant.constraintErrors(realizedState(plant, randomRegularQ(rng), Eigen::VectorXd::Ones(6)));
    EXPECT_EQ(puma.constraints, 0);
    EXPECT_EQ(puma.position, 0.0);
    EXPECT_EQ(puma.velocity, 0.0);
}

}  // namespace
}  // namespace osclab::testing
