// OpDynamics policies near the wrist singularity: the damped policy equals the dynamic law away
// from it and where its damping vanishes, stays continuous where the lab's switch jumps, and keeps
// the torques bounded where the undamped law does not.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "control/Controllers.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

struct Evaluator {
    Evaluator() : plant(loadModelFile(kitModelPath())), data(plant) {}
    // Γ of a policy at configuration q (at rest) for a fixed operational force F.
    VectorXd torque(const OpDynamicsPolicy& policy, const VectorXd& q, const Vector6d& F,
                    bool* fallback = nullptr) {
        const SimTK::State s = realizedState(plant, q, VectorXd::Zero(6));
        computeOperationalSpace(plant, s, data);
        const SingularityReport sing = computeSingularities(data, kDefaultSbound);
        const ControlInput in{0.0, data, q, sing};
        bool fb = false;
        VectorXd tau = policy.torque(in, F, fb);
        if (fallback) *fallback = fb;
        return tau;
    }
    Plant plant;
    OpSpaceData data;
};

VectorXd wristQ(double q5) {
    VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, q5, -0.2;
    return q;
}

const Vector6d kForce = (Vector6d() << 1.0, -2.0, 0.5, 0.3, -0.2, 0.4).finished();

TEST(OpDynamicsPolicies, DampedEqualsTheDynamicLawWhereItsDampingVanishes) {
    Evaluator ev;
    const NoFallbackPolicy dynamic;
    // Away from singularities: untouched.
    const DampedLambdaPolicy damped;
    bool active = true;
    const VectorXd a = ev.torque(damped, wristQ(0.8), kForce, &active);
    EXPECT_FALSE(active);
    EXPECT_LT(relErr(a, ev.torque(dynamic, wristQ(0.8), kForce)), 1e-14);
    // Forced into its damped branch with ε² = 0: its own formula, Jᵀ Λ (F − J̇q̇) + b + G, must
    // equal Jᵀ(Λ F + μ + p).
    const DampedLambdaPolicy undamped(1e9, 0.0);
    const VectorXd b = ev.torque(undamped, wristQ(0.8), kForce, &active);
    EXPECT_TRUE(active);
    EXPECT_LT(relErr(b, ev.torque(dynamic, wristQ(0.8), kForce)), 1e-9);
}

TEST(OpDynamicsPolicies, DampedIsContinuousAndBoundedThroughTheWristSingularity) {
    Evaluator ev;
    const LabFallbackPolicy lab;
    const NoFallbackPolicy none;
    const DampedLambdaPolicy damped;
    double jump_lab = 0, jump_damped = 0, peak_none = 0, peak_damped = 0;
    VectorXd prev_lab, prev_damped;
    for (int i = 0; i <= 600; ++i) {
        const double q5 = 0.2 * (1.0 - i / 600.0) + 1e-4;  // 0.2 down to 1e-4 rad
        const VectorXd tl = ev.torque(lab, wristQ(q5), kForce);
        const VectorXd td = ev.torque(damped, wristQ(q5), kForce);
        const VectorXd tn = ev.torque(none, wristQ(q5), kForce);
        ASSERT_TRUE(tl.allFinite() && td.allFinite() && tn.allFinite()) << q5;
        if (i > 0) {
            jump_lab = std::max(jump_lab, (tl - prev_lab).norm());
            jump_damped = std::max(jump_damped, (td - prev_damped).norm());
        }
        prev_lab = tl;
        prev_damped = td;
        peak_none = std::max(peak_none, tn.norm());
        peak_damped = std::max(peak_damped, td.norm());
    }
    RecordProperty("jump_lab", std::to_string(jump_lab));
    RecordProperty("jump_damped", std::to_string(jump_damped));
    RecordProperty("peak_none", std::to_string(peak_none));
    RecordProperty("peak_damped", std::to_string(peak_damped));
    EXPECT_LT(jump_damped * 10, jump_lab);   // the lab's switch jumps at |sin q5| = sbound
    EXPECT_LT(peak_damped * 10, peak_none);  // the undamped law grows without bound
    // At q5 = 0 exactly every policy stays finite.
    for (const OpDynamicsPolicy* p :
         std::initializer_list<const OpDynamicsPolicy*>{&lab, &none, &damped}) {
        EXPECT_TRUE(ev.torque(*p, wristQ(0.0), kForce).allFinite()) << p->name();
    }
}

// Holding a pose where the damping is active (the arm nearly stretched, σ_min(J) < σ₀): the
// damped policy compensates b and G in joint space, so the arm returns to the pose after a push
// with no steady-state error. (Damping the whole law, gravity included, left 3.6 mm.)
TEST(OpDynamicsPolicies, DampedHoldsAPoseInsideItsDampedRegion) {
    Simulation sim(loadModelFile(kitModelPath()));
    VectorXd q(6);
    q << 0, deg(-60), deg(91), 0, deg(30), 0;
    sim.setConfiguration(q);
    sim.setPolicy(std::make_shared<DampedLambdaPolicy>());
    const OperationalVector goal = currentPose(sim.parameters().representation, sim.model());
    sim.setController(makeOperationalHold(goal, true, sim.parameters(), sim.policy()));
    Vector6d push;
    push << 0.5, -0.3, 0.4, 0, 0, 0;
    sim.applyTipImpulse(push);
    sim.advance(0.05);
    EXPECT_TRUE(sim.usedFallback());  // the damping is active
    EXPECT_LT(sim.singularity().sigma_min, 0.05);
    sim.advance(4.0);
    const double error = (sim.model().p_WT - goal.head<3>()).norm();
    RecordProperty("hold_error_m", std::to_string(error));
    EXPECT_LT(error, 1e-5);
}

}  // namespace
}  // namespace osclab::testing

namespace osclab::testing {
namespace {

// The tracking laws with and without feed-forward, at one mid-spline instant of a moving state:
// the assignment's law has none, and `feedforward on` adds exactly the desired acceleration,
// Jᵀ Λ [a_d; ω̇_d] under OpDynamics, Jᵀ [a_d; ω̇_d] under Jᵀ F + G, M q̈_d in jtrack and q̈_d in
// njtrack. So the difference of the two commands is computed here from the spline alone.
TEST(TrackingLaws, FeedforwardAddsExactlyTheDesiredAcceleration) {
    Evaluator ev;
    std::mt19937 rng(25);
    const VectorXd q = randomRegularQ(rng), dq = randomVector(rng, 6, -0.5, 0.5);
    const SimTK::State s = realizedState(ev.plant, q, dq);
    computeOperationalSpace(ev.plant, s, ev.data);
    const SingularityReport sing = computeSingularities(ev.data, kDefaultSbound);
    ASSERT_FALSE(sing.singular());
    const double t = 0.8;
    const ControlInput in{t, ev.data, q, sing};
    ControlParameters off, on;
    on.feedforward = true;
    EXPECT_FALSE(off.feedforward);  // the assignment's law is the default

    OperationalVector goal = currentPose(off.representation, ev.data);
    goal.head<3>() += Eigen::Vector3d(0.1, -0.05, 0.08);
    const OperationalSpline spline(off.representation, currentPose(off.representation, ev.data),
                                   goal, off.limits, 0.0);
    const OperationalSample d = spline.evaluate(t);
    Vector6d a_d;
    a_d << d.accel, d.alpha;
    ASSERT_GT(a_d.norm(), 1e-3);
    const auto policy = std::make_shared<NoFallbackPolicy>();
    for (const bool dynamic : {true, false}) {
        const VectorXd diff = makeOperationalTrack(spline, dynamic, on, policy)->command(in).tau -
                              makeOperationalTrack(spline, dynamic, off, policy)->command(in).tau;
        const VectorXd expected = dynamic ? VectorXd(ev.data.J.transpose() * ev.data.Lambda * a_d)
                                          : VectorXd(ev.data.J.transpose() * a_d);
        EXPECT_LT(relErr(diff, expected), 1e-9) << (dynamic ? "track" : "ntrack");
    }
    const JointSpline js(q - VectorXd::Constant(6, 0.3), q + VectorXd::Constant(6, 0.2),
                         VectorXd::Constant(6, 1.0), VectorXd::Constant(6, 2.0), 0.0);
    const VectorXd ddq_d = js.evaluate(t).ddq;
    ASSERT_GT(ddq_d.norm(), 1e-3);
    for (const bool dynamic : {true, false}) {
        const VectorXd diff = makeJointTrack(js, dynamic, on)->command(in).tau -
                              makeJointTrack(js, dynamic, off)->command(in).tau;
        const VectorXd expected = dynamic ? VectorXd(ev.data.M * ddq_d) : ddq_d;
        EXPECT_LT(relErr(diff, expected), 1e-12) << (dynamic ? "jtrack" : "njtrack");
    }
}

}  // namespace
}  // namespace osclab::testing

namespace osclab::testing {
namespace {

// osclab's matched-stiffness option: the non-dynamic law with F scaled by a fixed matrix S
// (the shell's `nstiffness lambda` puts the model's Λ at the task's start there) commands
// Γ = Jᵀ S F + G, which is the dynamic law's Jᵀ Λ F + G-part where S = Λ and the arm is at rest.
TEST(TrackingLaws, TheMatchedStiffnessScalesTheNonDynamicForceByS) {
    Evaluator ev;
    std::mt19937 rng(7);
    const VectorXd q = randomRegularQ(rng);
    computeOperationalSpace(ev.plant, realizedState(ev.plant, q, VectorXd::Zero(6)), ev.data);
    const SingularityReport sing = computeSingularities(ev.data, kDefaultSbound);
    const ControlInput in{0.0, ev.data, q, sing};
    ControlParameters unit, scaled;
    scaled.stiffness_scale = ev.data.Lambda;
    OperationalVector goal = currentPose(unit.representation, ev.data);
    goal.head<3>() += Eigen::Vector3d(0.01, 0.02, -0.01);
    const auto policy = std::make_shared<LabFallbackPolicy>();
    Vector6d F;
    ASSERT_TRUE(makeOperationalHold(goal, false, unit, policy)->operationalForce(in, F));
    const VectorXd plain = makeOperationalHold(goal, false, unit, policy)->command(in).tau;
    const VectorXd matched = makeOperationalHold(goal, false, scaled, policy)->command(in).tau;
    EXPECT_LT(relErr(plain, ev.data.J.transpose() * F + ev.data.G), 1e-12);
    EXPECT_LT(relErr(matched, ev.data.J.transpose() * ev.data.Lambda * F + ev.data.G), 1e-12);
    // At rest (μ = 0 here) the dynamic hold's torque is the matched one with p for G.
    const VectorXd dynamic =
        makeOperationalHold(goal, true, unit, std::make_shared<NoFallbackPolicy>())
            ->command(in)
            .tau;
    EXPECT_LT(relErr(dynamic, matched), 1e-9);
}

// Controllers are immutable: their per-tick scratch lives in the caller's workspace, so one
// controller serves two threads at once and each gets the serial results bit for bit (with the
// scratch inside the controller, as before, the two threads would write into the same vectors).
TEST(ControllerWorkspaces, OneControllerServesTwoThreadsWithTheSerialResults) {
    const Plant plant(loadModelFile(fr3ModelPath()));
    const int n = plant.dof();
    std::vector<VectorXd> qs, dqs;
    std::vector<std::unique_ptr<OpSpaceData>> data;
    for (int k = 0; k < 40; ++k) {
        VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) {
            q[i] = 0.3 * std::sin(0.7 * k + i) + (i == 3 ? -1.8 : 0.0);
            dq[i] = 0.2 * std::cos(1.3 * k + 2 * i);
        }
        qs.push_back(q);
        dqs.push_back(dq);
        data.push_back(std::make_unique<OpSpaceData>(plant));
        computeOperationalSpace(plant, realizedState(plant, q, dq), *data.back());
    }
    ControlParameters pose, position, hierarchy;
    position.task = TaskSpace::Position;
    hierarchy.task = TaskSpace::Hierarchy;
    for (ControlParameters* p : {&pose, &position, &hierarchy}) p->posture.q_posture = qs[0];
    const auto policy = std::make_shared<LabFallbackPolicy>();
    const OperationalVector x = currentPose(pose.representation, *data[5]);
    const JointSpline js(qs[0], qs[7], VectorXd::Constant(n, 1.0), VectorXd::Constant(n, 2.0));
    std::vector<std::unique_ptr<Controller>> controllers;
    controllers.push_back(makeOperationalHold(x, true, pose, policy));
    controllers.push_back(makeOperationalGoto(x, false, position, policy));
    controllers.push_back(makeOperationalHold(x, true, hierarchy, policy));
    controllers.push_back(makeJointTrack(js, true, pose));
    for (const auto& c : controllers) {
        auto run = [&](int offset, std::vector<VectorXd>& taus) {
            ControllerWorkspace ws;
            Command out;
            for (int rep = 0; rep < 50; ++rep) {
                for (std::size_t k = 0; k < qs.size(); ++k) {
                    const std::size_t j = (k + static_cast<std::size_t>(offset)) % qs.size();
                    const SingularityReport sr = computeSingularities(*data[j], kDefaultSbound);
                    c->command(ControlInput{0.01 * static_cast<double>(j), *data[j], qs[j], sr}, ws,
                               out);
                    if (rep == 0)
                        taus[j] = out.tau;
                    else if (out.tau != taus[j])
                        taus[j].setConstant(NAN);  // not reproducible
                }
            }
        };
        std::vector<VectorXd> serial(qs.size()), a(qs.size()), b(qs.size());
        run(0, serial);
        std::thread t1([&] { run(0, a); }), t2([&] { run(17, b); });
        t1.join();
        t2.join();
        for (std::size_t k = 0; k < qs.size(); ++k) {
            ASSERT_TRUE(serial[k].allFinite()) << modeName(c->mode());
            EXPECT_TRUE(a[k] == serial[k]) << modeName(c->mode()) << " state " << k;
            EXPECT_TRUE(b[k] == serial[k]) << modeName(c->mode()) << " state " << k;
        }
    }
}

}  // namespace
}  // namespace osclab::testing
