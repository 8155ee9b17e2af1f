// The dopri5 integrator (Dormand-Prince 5(4) with error control on osclab's dynamics of the
// plant): agreement with Runge-Kutta-Merson on the Simbody plant, an error that follows the
// accuracy setting when the servo period is long enough for the control to take several steps,
// the energy balance, Ctrl-C between its steps, and the plant effects it refuses.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>

#include "contact/Scene.h"
#include "simulation/JointAcceleration.h"
#include "simulation/Simulation.h"
#include "support/SimulationRuns.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

// The arm falling freely (no torque) from a bent pose: a fast motion whose steps the error
// control must choose, at a servo period (0.1 s) far longer than one step can cover.
std::unique_ptr<Simulation> fallRun(const std::string& integrator, double accuracy) {
    SimulationOptions opt;
    opt.integrator = integrator;
    opt.accuracy = accuracy;
    opt.servo_rate = 10.0;
    auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), opt);
    VectorXd q(6);
    q << 0.3, 0.2, -0.9, 0.5, 1.1, 0.4;
    sim->setConfiguration(q);
    return sim;  // the float controller: Γ = 0
}

TEST(Dopri5Stepper, AgreesWithRungeKuttaMersonOnThePlant) {
    const auto ref = gotoRun("rkm", 1e-12);
    const auto dp = gotoRun("dopri5", 1e-6);
    ref->advance(0.3);
    dp->advance(0.3);
    const double diff = (stateOf(*dp) - stateOf(*ref)).cwiseAbs().maxCoeff();
    RecordProperty("dopri5_vs_rkm", std::to_string(diff));
    EXPECT_LT(diff, 1e-10);
    // At a 1 kHz servo one step per tick suffices; the first stage of each is the servo's model.
    const IntegratorStatistics st = dp->integratorStatistics();
    EXPECT_EQ(st.steps, 300);
    EXPECT_EQ(st.evaluations, 7 * 300);
    EXPECT_EQ(dp->time(), 0.3);
}

// The model of the last evaluation is offered for exactly its (q, q̇) and no other, with the
// joint-space dynamics of that state.
TEST(Dopri5Stepper, ItsLastStageIsOfferedOnlyForItsOwnState) {
    const Plant plant(loadModelFile(kitModelPath()));
    JointAcceleration acceleration(plant);
    VectorXd q(6), dq = VectorXd::Constant(6, 0.2), tau = VectorXd::Zero(6), a(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    EXPECT_EQ(acceleration.modelAt(q, dq), nullptr);  // nothing evaluated yet
    acceleration(q, dq, tau, a, "test");
    OpSpaceData* staged = acceleration.modelAt(q, dq);
    ASSERT_NE(staged, nullptr);
    OpSpaceData fresh(plant);
    computeJointSpaceDynamics(plant, q, dq, fresh);
    EXPECT_EQ(staged->M, fresh.M);
    EXPECT_EQ(staged->b, fresh.b);
    EXPECT_EQ(staged->G, fresh.G);
    VectorXd q2 = q;
    q2[3] = std::nextafter(q2[3], 1.0);  // one ulp away
    EXPECT_EQ(acceleration.modelAt(q2, dq), nullptr);
    VectorXd dq2 = dq;
    dq2[0] = -dq2[0];
    EXPECT_EQ(acceleration.modelAt(q, dq2), nullptr);
    // q̈ solved again from the staged model (its factor reused) is the same.
    VectorXd a2(6);
    acceleration.solve(*staged, tau, a2, "test");
    EXPECT_EQ(a2, a);
}

TEST(Dopri5Stepper, ErrorFollowsTheAccuracySetting) {
    const auto ref = fallRun("rkm", 1e-13);
    ref->advance(1.0);
    const VectorXd x_ref = stateOf(*ref);
    ASSERT_GT(x_ref.tail(6).cwiseAbs().maxCoeff(), 2.0);  // a fast motion, rad/s
    double previous_error = 1e9;
    long previous_steps = 0;
    for (const double accuracy : {1e-6, 1e-8, 1e-10}) {
        const auto dp = fallRun("dopri5", accuracy);
        dp->advance(1.0);
        const double error = (stateOf(*dp) - x_ref).cwiseAbs().maxCoeff();
        const long steps = dp->integratorStatistics().steps;
        RecordProperty("error_at_" + std::to_string(accuracy), std::to_string(error));
        EXPECT_LT(error, 100 * accuracy) << accuracy;  // the global error tracks the local one
        EXPECT_LT(error, previous_error / 10) << accuracy;
        EXPECT_GT(steps, previous_steps) << accuracy;  // tighter: more, shorter steps
        EXPECT_GT(steps, 10) << accuracy;              // more than one step per 0.1 s servo period
        previous_error = error;
        previous_steps = steps;
    }
}

TEST(Dopri5Stepper, EnergyBalanceHolds) {
    const auto sim = gotoRun("dopri5", 1e-10);
    double work = 0;
    const double worst = worstEnergyResidual(*sim, 30, 0.01, &work);
    EXPECT_GT(std::abs(work), 1e-2);  // the actuators did work
    EXPECT_LT(worst, 1e-9);
}

TEST(Dopri5Stepper, InterruptStopsItBetweenSteps) {
    // One servo period of 1 s at a tight accuracy: hundreds of steps in one advance, so the
    // interrupt is seen inside it (every Stepper::kWatchSteps steps), not only at the tick.
    SimulationOptions opt;
    opt.integrator = "dopri5";
    opt.accuracy = 1e-12;
    opt.servo_rate = 1.0;
    Simulation sim(loadModelFile(kitModelPath()), opt);
    sim.setConfiguration(VectorXd::Constant(6, 0.4));
    std::atomic<bool> flag{true};
    sim.setInterruptFlag(&flag);
    EXPECT_THROW(sim.advance(1.0), SimulationInterrupted);
    EXPECT_GT(sim.time(), 0.0);
    EXPECT_LT(sim.time(), 1.0);
    flag = false;
    sim.advance(1.0 - sim.time());  // continues from the last accepted step
    EXPECT_NEAR(sim.time(), 1.0, 1e-12);
}

TEST(Dopri5Stepper, RefusesWhatItDoesNotModel) {
    const auto sim = gotoRun("dopri5", 1e-6);
    EXPECT_THROW(sim->setFriction(true), std::invalid_argument);
    EXPECT_THROW(sim->setJointLimits(true), std::invalid_argument);
    EXPECT_THROW(sim->setSampled(false), std::invalid_argument);
    EXPECT_FALSE(sim->plant().frictionEnabled(sim->state()));  // nothing changed
    SimulationOptions opt;
    opt.integrator = "dopri5";
    try {
        Simulation contact(loadModelFile(kitModelPath()), opt,
                           loadScene(dataDirectory() + "/scenes/table.yaml"));
        FAIL() << "dopri5 accepted a scene";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("does not model contact"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(makeStepper(sim->plant(), "dopri5", 0.0, 14, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
