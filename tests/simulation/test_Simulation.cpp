// The simulation driver and the lab's controllers on the Simbody plant: modes reach their goals,
// goto's speed limits and straight line, track against ntrack on the lab's experiment-1 motion,
// push rejection, the singularity fallback, the zero-order hold, integrators by name.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <utility>

#include "simulation/Simulation.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

OperationalVector pose7(double x, double y, double z, double w, double a, double b, double c) {
    OperationalVector v(7);
    v << x, y, z, w, a, b, c;
    return v;
}

const OperationalVector kPoseA = pose7(.4, .2, .7, .8, 0, .6, 0);
const OperationalVector kPoseB = pose7(.9, -.2, -.1, .5, .5, .5, .5);

VectorXd regularStart() {
    VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    return q;
}

double positionError(const Simulation& sim, const OperationalVector& goal) {
    return (sim.model().p_WT - goal.head<3>()).norm();
}

double orientationError(const Simulation& sim, const OperationalVector& goal) {
    return rotationError(sim.model().R_WT, toRotation(Representation::Quaternion, goal.tail(4)))
        .norm();
}

// The joint configuration at pose A, reached once by a dynamic goto and shared by the tests.
const VectorXd& configurationAtA() {
    static const VectorXd qA = [] {
        Simulation sim(loadModelFile(kitModelPath()));
        sim.setConfiguration(regularStart());
        sim.setController(makeOperationalGoto(kPoseA, true, sim.parameters(), sim.policy()));
        sim.advance(6.0);
        EXPECT_LT(positionError(sim, kPoseA), 1e-9);
        return VectorXd(sim.plant().q(sim.state()));
    }();
    return qA;
}

TEST(Simulation, FloatConservesEnergyWithFrictionOff) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(regularStart());  // at rest, not at equilibrium: it falls
    const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
    double drift = 0.0;
    for (int i = 0; i < 20; ++i) {
        sim.advance(0.05);
        drift = std::max(drift, std::abs(sim.kineticEnergy() + sim.potentialEnergy() - E0));
    }
    EXPECT_GT(sim.kineticEnergy(), 1.0);  // it really moved
    EXPECT_LT(drift, 1e-4) << "E0 = " << E0;
}

// Settling times: the dynamic modes are critically damped in every direction (kp = 400,
// kv = 40 on a unit mass); the non-dynamic ones apply F as a force on the arm's inertia Λ
// (10 to 100 kg here), so some directions are lightly damped (ζ ≈ 0.1) and settle slowly.
struct ModeCase {
    ControlMode mode;
    double settle;  // s
};

class ModesReachGoals : public ::testing::TestWithParam<ModeCase> {};

TEST_P(ModesReachGoals, FromSeededStarts) {
    const ControlMode mode = GetParam().mode;
    const bool dynamic = isDynamic(mode);
    std::mt19937 rng(31);
    for (int trial = 0; trial < 2; ++trial) {
        Simulation sim(loadModelFile(kitModelPath()));
        const VectorXd q0 = regularStart() + randomVector(rng, 6, -0.2, 0.2);
        sim.setConfiguration(q0);
        const ControlParameters& p = sim.parameters();
        // Goal: 8 cm and about 10 degrees away (operational), or the joint equivalent.
        const OperationalVector x0 = currentPose(p.representation, sim.model());
        OperationalVector x_goal = x0;
        x_goal.head<3>() += 0.08 * randomVector(rng, 3, -1, 1).normalized();
        const Eigen::Matrix3d R_goal =
            expRotation(0.17 * randomVector(rng, 3, -1, 1).normalized()) * sim.model().R_WT;
        const OrientationParams th0 = x0.tail(4);
        x_goal.tail(4) = toParameters(p.representation, R_goal, &th0);
        const VectorXd q_goal = q0 + randomVector(rng, 6, -0.3, 0.3);
        switch (mode) {
            case ControlMode::NJHold:
            case ControlMode::JHold:
                sim.setController(makeJointHold(q_goal, dynamic, p));
                break;
            case ControlMode::NJGoto:
            case ControlMode::JGoto:
                sim.setController(makeJointGoto(q_goal, dynamic, p));
                break;
            case ControlMode::NJTrack:
            case ControlMode::JTrack: {
                const JointSpline s(q0, q_goal, VectorXd::Constant(6, p.dqmax),
                                    VectorXd::Constant(6, p.ddqmax), sim.time());
                sim.setController(makeJointTrack(s, dynamic, p));
                break;
            }
            case ControlMode::NHold:
            case ControlMode::Hold:
                sim.setController(makeOperationalHold(x_goal, dynamic, p, sim.policy()));
                break;
            case ControlMode::NGoto:
            case ControlMode::Goto:
                sim.setController(makeOperationalGoto(x_goal, dynamic, p, sim.policy()));
                break;
            case ControlMode::NTrack:
            case ControlMode::Track: {
                const OperationalSpline s(p.representation, x0, x_goal, p.limits, sim.time());
                sim.setController(makeOperationalTrack(s, dynamic, p, sim.policy()));
                break;
            }
            case ControlMode::User:  // not in this test's list of modes
            case ControlMode::Float:
                break;
        }
        sim.advance(GetParam().settle);
        if (isOperational(mode)) {
            EXPECT_LT(positionError(sim, x_goal), 1e-3) << modeName(mode) << " trial " << trial;
            EXPECT_LT(orientationError(sim, x_goal), 0.01) << modeName(mode) << " trial " << trial;
        } else {
            EXPECT_LT((sim.plant().q(sim.state()) - q_goal).cwiseAbs().maxCoeff(), 1e-3)
                << modeName(mode) << " trial " << trial;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Lab, ModesReachGoals,
    ::testing::Values(ModeCase{ControlMode::JHold, 3}, ModeCase{ControlMode::JGoto, 4},
                      ModeCase{ControlMode::JTrack, 4}, ModeCase{ControlMode::Hold, 3},
                      ModeCase{ControlMode::Goto, 4}, ModeCase{ControlMode::Track, 4},
                      ModeCase{ControlMode::NJHold, 8}, ModeCase{ControlMode::NJGoto, 8},
                      ModeCase{ControlMode::NJTrack, 8}, ModeCase{ControlMode::NHold, 25},
                      ModeCase{ControlMode::NGoto, 15}, ModeCase{ControlMode::NTrack, 15}),
    [](const ::testing::TestParamInfo<ModeCase>& param_info) {
        return modeName(param_info.param.mode);
    });

TEST(Simulation, GotoIsStraightAtBoundedSpeedOnExperimentOne) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(configurationAtA());
    const ControlParameters& p = sim.parameters();
    sim.setController(makeOperationalGoto(kPoseB, true, p, sim.policy()));
    const Eigen::Vector3d a = kPoseA.head<3>(), ab = (kPoseB.head<3>() - a).normalized();
    double max_v = 0, max_w = 0, max_dev = 0;
    for (int i = 0; i < 7000; ++i) {
        sim.advance(0.001);
        const OpSpaceData& d = sim.model();
        const Vector6d twist = d.J * d.dq;
        max_v = std::max(max_v, twist.head<3>().norm());
        max_w = std::max(max_w, twist.tail<3>().norm());
        const Eigen::Vector3d r = d.p_WT - a;
        max_dev = std::max(max_dev, (r - r.dot(ab) * ab).norm());
    }
    EXPECT_LE(max_v, p.limits.vmax * 1.02);
    EXPECT_LE(max_w, p.limits.wmax * 1.02);
    EXPECT_GT(max_v, p.limits.vmax * 0.98);  // it moved at the limit
    RecordProperty("goto_exp1_max_line_deviation_m", std::to_string(max_dev));
    EXPECT_LT(max_dev, 1e-4);  // bound met: 0.1 mm from the line A-B
    EXPECT_LT(positionError(sim, kPoseB), 1e-6);
    EXPECT_LT(orientationError(sim, kPoseB), 1e-6);
}

// Peak linear and angular speed of a (n)goto from the configuration q0 to `goal`.
std::pair<double, double> gotoPeaks(const VectorXd& q0, const OperationalVector& goal, bool dynamic,
                                    double duration) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(q0);
    sim.setController(makeOperationalGoto(goal, dynamic, sim.parameters(), sim.policy()));
    double max_v = 0, max_w = 0;
    for (int i = 0; i < static_cast<int>(duration * 1000); ++i) {
        sim.advance(0.001);
        const Vector6d twist = sim.model().J * sim.model().dq;
        max_v = std::max(max_v, twist.head<3>().norm());
        max_w = std::max(max_w, twist.tail<3>().norm());
    }
    return {max_v, max_w};
}

TEST(Simulation, NGotoSpeedBounds) {
    // Non-dynamic control (Γ = Jᵀ F + G) compensates neither Λ nor μ, so the saturated velocity
    // command is not the velocity obtained. Bounds met: within 2 % on a 0.3 m move; on the
    // lab's 1.1 m experiment-1 motion the peak is 8.5 % over vmax (0.325 m/s), asserted < 10 %.
    const ControlParameters p;
    Simulation probe(loadModelFile(kitModelPath()));
    probe.setConfiguration(regularStart());
    OperationalVector goal = currentPose(p.representation, probe.model());
    goal.head<3>() += 0.3 * Eigen::Vector3d(0.6, -0.48, -0.64);
    const auto [v_short, w_short] = gotoPeaks(regularStart(), goal, false, 4.0);
    EXPECT_LE(v_short, p.limits.vmax * 1.02);
    EXPECT_LE(w_short, p.limits.wmax * 1.02);
    const auto [v_exp1, w_exp1] = gotoPeaks(configurationAtA(), kPoseB, false, 6.0);
    RecordProperty("ngoto_exp1_peak_v", std::to_string(v_exp1));
    EXPECT_LE(v_exp1, p.limits.vmax * 1.10);
    EXPECT_LE(w_exp1, p.limits.wmax * 1.02);
}

// RMS ‖p − p_d‖ over experiment 1's spline (sampled every 1 ms), under track or ntrack, with or
// without the feed-forward a_d.
double trackRms(bool dynamic, bool feedforward) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(configurationAtA());
    ControlParameters p = sim.parameters();
    p.feedforward = feedforward;
    const OperationalSpline s(p.representation, currentPose(p.representation, sim.model()), kPoseB,
                              p.limits, sim.time());
    sim.setController(makeOperationalTrack(s, dynamic, p, sim.policy()));
    double se = 0;
    int n = 0;
    while (sim.time() < s.endTime()) {
        sim.advance(0.001);
        se += (sim.model().p_WT - s.evaluate(sim.time()).p).squaredNorm();
        ++n;
    }
    return std::sqrt(se / n);
}

// What track's error should be under the assignment's law (no feed-forward): with the inertia
// decoupled, the position error e = p − p_d obeys ë + kv ė + kp e = −a_d(t), a_d the spline's
// acceleration. Integrated here by RK4 (0.1 ms), independently of the simulation.
double decoupledLoopRms(double kp, double kv) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(configurationAtA());
    const ControlParameters& p = sim.parameters();
    const OperationalSpline s(p.representation, currentPose(p.representation, sim.model()), kPoseB,
                              p.limits, 0.0);
    using V = Eigen::Matrix<double, 6, 1>;  // [e; ė]
    auto f = [&](double t, const V& y) {
        V d;
        d.head<3>() = y.tail<3>();
        d.tail<3>() = -kp * y.head<3>() - kv * y.tail<3>() - s.evaluate(t).accel;
        return d;
    };
    V y = V::Zero();
    const double h = 1e-4;
    double se = 0;
    int n = 0;
    for (int k = 0; k * h < s.endTime() - 1e-12; ++k) {
        const double t = k * h;
        const V k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                k4 = f(t + h, y + h * k3);
        y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        if ((k + 1) % 10 == 0) {
            se += y.head<3>().squaredNorm();
            ++n;
        }
    }
    return std::sqrt(se / n);
}

// Under the assignment's law both controllers lack the feed-forward; track's Λ decouples the
// arm, so its error is the decoupled loop's response to a_d (predicted above, within 3 %), and
// ntrack's is larger by the inertia it ignores. Adding a_d (feedforward on) leaves track only
// the servo's and the integrator's error, orders of magnitude less.
TEST(Simulation, TrackFollowsTenTimesBetterThanNTrackOnExperimentOne) {
    const double rms_track = trackRms(true, false), rms_ntrack = trackRms(false, false);
    const double rms_ff = trackRms(true, true);
    const double predicted = decoupledLoopRms(400, 40);
    RecordProperty("rms_track_m", std::to_string(rms_track));
    RecordProperty("rms_ntrack_m", std::to_string(rms_ntrack));
    RecordProperty("rms_track_feedforward_m", std::to_string(rms_ff));
    RecordProperty("rms_decoupled_loop_m", std::to_string(predicted));
    EXPECT_LT(rms_track * 10, rms_ntrack) << rms_track << " vs " << rms_ntrack;
    EXPECT_NEAR(rms_track, predicted, 0.03 * predicted);
    EXPECT_LT(rms_ff * 100, rms_track) << rms_ff << " vs " << rms_track;
}

TEST(Simulation, HoldRejectsAPush) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setConfiguration(regularStart());
    const OperationalVector x0 = currentPose(sim.parameters().representation, sim.model());
    sim.setController(makeOperationalHold(x0, true, sim.parameters(), sim.policy()));
    sim.advance(0.2);
    Vector6d impulse;
    impulse << 4.0, -2.0, 3.0, 0, 0, 0.1;  // N·s, N·m·s
    sim.applyTipImpulse(impulse);
    double max_dev = 0;
    for (int i = 0; i < 200; ++i) {
        sim.advance(0.01);
        max_dev = std::max(max_dev, positionError(sim, x0));
    }
    EXPECT_GT(max_dev, 0.01);  // the push moved it by more than a centimetre
    EXPECT_LT(positionError(sim, x0), 1e-3);
    EXPECT_LT(orientationError(sim, x0), 0.01);
}

TEST(Simulation, WristSingularityTripsTheFallbackAndStaysFinite) {
    Simulation sim(loadModelFile(kitModelPath()));
    VectorXd q = regularStart();
    q[4] = 0.02;  // |sin q5| < sbound = 0.05
    sim.setConfiguration(q);
    const OperationalVector x0 = currentPose(sim.parameters().representation, sim.model());
    OperationalVector goal = x0;
    goal.head<3>() += Eigen::Vector3d(0.02, 0, 0);
    sim.setController(makeOperationalGoto(goal, true, sim.parameters(), sim.policy()));
    EXPECT_TRUE(sim.singularity().wrist_lock);
    EXPECT_TRUE(sim.usedFallback());
    EXPECT_TRUE(sim.appliedTorque().allFinite());
    sim.advance(0.5);
    EXPECT_TRUE(sim.appliedTorque().allFinite());
    EXPECT_TRUE(sim.plant().q(sim.state()).allFinite());
    // Away from it the dynamic law is used.
    q[4] = 0.8;
    sim.setConfiguration(q);
    sim.setController(makeOperationalHold(currentPose(sim.parameters().representation, sim.model()),
                                          true, sim.parameters(), sim.policy()));
    EXPECT_FALSE(sim.usedFallback());
}

TEST(Simulation, ServoHoldsTheTorqueOverThePeriod) {
    for (const bool sampled : {true, false}) {
        SimulationOptions opt;
        opt.sampled = sampled;
        Simulation sim(loadModelFile(kitModelPath()), opt);
        sim.setConfiguration(regularStart());
        sim.setController(makeJointHold(VectorXd::Zero(6), true, sim.parameters()));
        sim.advance(0.0103);
        const VectorXd a = sim.appliedTorque();
        sim.advance(0.0004);  // same servo period (10 ms to 11 ms)
        const VectorXd b = sim.appliedTorque();
        sim.advance(0.0006);  // next period
        const VectorXd c = sim.appliedTorque();
        if (sampled) {
            EXPECT_EQ((a - b).norm(), 0.0);
            EXPECT_GT((b - c).norm(), 1e-6);
        } else {
            EXPECT_GT((a - b).norm(), 1e-6);  // continuous: evaluated at every state
        }
    }
}

// E(t) − E(0) − W − W_f, the energy balance residual, J.
double balance(const Simulation& sim, double E0) {
    return sim.kineticEnergy() + sim.potentialEnergy() - E0 - sim.actuatorWork() -
           sim.frictionWork();
}

TEST(Simulation, EnergyBalanceHoldsUnderTrackAndCatchesAnUnaccountedPush) {
    for (const bool friction : {false, true}) {
        SimulationOptions opt;
        opt.accuracy = 1e-10;
        Simulation sim(loadModelFile(kitModelPath()), opt);
        sim.setConfiguration(configurationAtA());
        sim.setFriction(friction);
        const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
        const ControlParameters& p = sim.parameters();
        const OperationalSpline s(p.representation, currentPose(p.representation, sim.model()),
                                  kPoseB, p.limits, sim.time());
        sim.setController(makeOperationalTrack(s, true, p, sim.policy()));
        double worst = 0;
        for (int i = 0; i < 60; ++i) {
            sim.advance(0.1);
            worst = std::max(worst, std::abs(balance(sim, E0)));
        }
        EXPECT_GT(std::abs(sim.actuatorWork()), 1.0);  // the actuators really worked
        if (friction) {
            EXPECT_LT(sim.frictionWork(), -1.0);
        }
        EXPECT_LT(worst, 1e-5) << "friction " << friction;
        // A push the balance does not know about shows up in the residual.
        Vector6d impulse;
        impulse << 2.0, -1.0, 1.5, 0, 0, 0;
        sim.applyTipImpulse(impulse);
        sim.advance(0.1);
        EXPECT_GT(std::abs(balance(sim, E0)), 1e-2) << "friction " << friction;
    }
}

// Every integrator by name runs a joint goto for 0.2 s through the one tick loop: time reaches
// the end exactly, the arm moves, it agrees with a tight reference, and the steps are counted.
TEST(Simulation, IntegratorsByName) {
    EXPECT_EQ(integratorNames().size(), 12u);  // Simbody's eight, CVODE's two, rk4 and dopri5
    auto run = [](const std::string& name, double accuracy) {
        SimulationOptions opt;
        opt.integrator = name;
        opt.accuracy = accuracy;
        auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), opt);
        sim->setConfiguration(regularStart());
        VectorXd goal = regularStart();
        goal.head<3>() += VectorXd::Constant(3, 0.2);
        sim->setController(makeJointGoto(goal, true, sim->parameters()));
        sim->advance(0.2);
        return sim;
    };
    const auto ref = run("rkm", 1e-11);
    const VectorXd q_ref = ref->plant().q(ref->state());
    ASSERT_GT((q_ref - regularStart()).norm(), 0.05);  // the goto moves the arm
    for (const std::string& name : integratorNames()) {
        const auto sim = run(name, 1e-5);
        EXPECT_NEAR(sim->time(), 0.2, 1e-12) << name;
        EXPECT_LT((sim->plant().q(sim->state()) - q_ref).norm(), 1e-3) << name;
        EXPECT_GE(sim->integratorStatistics().steps, 200) << name;  // at least one per tick
        EXPECT_GT(sim->integratorStatistics().evaluations, 0) << name;
    }
    EXPECT_THROW(Simulation(loadModelFile(kitModelPath()), SimulationOptions{"rk45"}),
                 std::invalid_argument);
}

// In continuous mode the torque applied is the controller's command at the state itself (kept in
// the state's cache), in sampled mode the command held since the last tick; both with the flag.
TEST(Simulation, AppliedTorqueIsWhatTheActuatorAppliesInBothServoModes) {
    for (const bool sampled : {false, true}) {
        SimulationOptions opt;
        opt.sampled = sampled;
        Simulation sim(loadModelFile(kitModelPath()), opt);
        VectorXd q = regularStart();
        q[4] = 0.03;  // near the wrist singularity: the lab's fallback is on
        sim.setConfiguration(q);
        OperationalVector goal = currentPose(sim.parameters().representation, sim.model());
        goal.head<3>() += Eigen::Vector3d(0.01, 0.0, 0.0);
        sim.setController(makeOperationalGoto(goal, true, sim.parameters(), sim.policy()));
        sim.advance(0.0105);  // mid-period
        // The controller's command at this very state, computed here.
        const OpSpaceData& d = sim.model();
        const SingularityReport sr = computeSingularities(d, sim.parameters().sbound);
        const Command now =
            sim.controller().command(ControlInput{sim.time(), d, sim.plant().q(sim.state()), sr});
        const double diff = (sim.appliedTorque() - now.tau).norm();
        if (sampled) {
            EXPECT_GT(diff, 1e-6);  // held since t = 10 ms
        } else {
            EXPECT_LT(diff, 1e-9 * now.tau.norm()) << "continuous";
            EXPECT_EQ(sim.usedFallback(), now.fallback);
        }
        EXPECT_TRUE(sim.usedFallback()) << sampled;
    }
}

// The clamped-tick counter counts servo ticks, not restarts: a restart (setController, setq) at
// a tick time does not count that tick again.
TEST(Simulation, ClampedTicksAreCountedOncePerTick) {
    Simulation sim(loadModelFile(kitModelPath()));
    sim.setTorqueLimits(true);
    sim.setConfiguration(regularStart());
    VectorXd far = regularStart();
    far[1] += 1.5;  // a large joint error: every tick clamps
    SimulationOptions gains;
    ControlParameters p = sim.parameters();
    p.joint_gains.kp = 5000;
    sim.setParameters(p);
    sim.setController(makeJointHold(far, true, sim.parameters()));
    sim.advance(0.01);
    const long after_ten = sim.torqueLimitTicks();
    EXPECT_EQ(after_ten, 10);  // ticks 0, 1, ..., 9 ms
    for (int k = 0; k < 5; ++k) sim.setController(makeJointHold(far, true, sim.parameters()));
    sim.advance(0.01);
    EXPECT_EQ(sim.torqueLimitTicks(), after_ten + 10);
}

TEST(Simulation, SameRunTwiceIsIdentical) {
    auto run = [] {
        Simulation sim(loadModelFile(kitModelPath()));
        sim.setConfiguration(regularStart());
        const OperationalVector x0 = currentPose(sim.parameters().representation, sim.model());
        OperationalVector goal = x0;
        goal.head<3>() += Eigen::Vector3d(0.05, 0.02, -0.03);
        sim.setController(makeOperationalGoto(goal, true, sim.parameters(), sim.policy()));
        sim.advance(0.3);
        sim.setController(makeOperationalHold(goal, false, sim.parameters(), sim.policy()));
        sim.advance(0.2);
        return VectorXd(sim.plant().q(sim.state()));
    };
    EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace osclab::testing
