// The rk4 integrator (one fixed RK4 step per servo period on osclab's dynamics of the plant):
// agreement with Runge-Kutta-Merson on the Simbody plant, the energy balance, fourth-order
// convergence in the servo period, and the plant effects it refuses.
#include <gtest/gtest.h>

#include <memory>

#include "simulation/Simulation.h"
#include "support/SimulationRuns.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

TEST(Rk4Stepper, AgreesWithRungeKuttaMersonOnThePlant) {
    const auto ref = gotoRun("rkm", 1e-12);
    const auto rk4 = gotoRun("rk4", 1e-6);
    ref->advance(0.3);
    rk4->advance(0.3);
    const double diff = (stateOf(*rk4) - stateOf(*ref)).cwiseAbs().maxCoeff();
    RecordProperty("rk4_vs_rkm", std::to_string(diff));
    EXPECT_LT(diff, 1e-9);
    EXPECT_EQ(rk4->integratorStatistics().steps, 300);  // one per servo tick
    EXPECT_EQ(rk4->integratorStatistics().evaluations, 1200);
    EXPECT_NEAR(rk4->time(), 0.3, 1e-12);
}

TEST(Rk4Stepper, FourthOrderInTheServoPeriod) {
    // The same law sampled at 250 and 500 Hz: each run against rkm at the same rate; halving
    // the step divides the error by about 2^4.
    double err[2];
    const double rates[2] = {250.0, 500.0};
    for (int k = 0; k < 2; ++k) {
        const auto ref = gotoRun("rkm", 1e-12, rates[k]);
        const auto rk4 = gotoRun("rk4", 1e-6, rates[k]);
        ref->advance(0.2);
        rk4->advance(0.2);
        err[k] = (stateOf(*rk4) - stateOf(*ref)).cwiseAbs().maxCoeff();
    }
    RecordProperty("error_ratio", std::to_string(err[0] / err[1]));
    EXPECT_GT(err[0] / err[1], 10.0);
    EXPECT_LT(err[0] / err[1], 25.0);
}

TEST(Rk4Stepper, EnergyBalanceHolds) {
    const auto sim = gotoRun("rk4", 1e-6);
    double work = 0;
    const double worst = worstEnergyResidual(*sim, 30, 0.01, &work);
    EXPECT_GT(std::abs(work), 1e-2);  // the actuators did work
    EXPECT_LT(worst, 1e-8);
}

TEST(Rk4Stepper, RefusesWhatItDoesNotModel) {
    const auto sim = gotoRun("rk4", 1e-6);
    EXPECT_THROW(sim->setFriction(true), std::invalid_argument);
    EXPECT_THROW(sim->setJointLimits(true), std::invalid_argument);
    EXPECT_THROW(sim->setSampled(false), std::invalid_argument);
    EXPECT_FALSE(sim->plant().frictionEnabled(sim->state()));  // nothing changed
    EXPECT_TRUE(sim->options().sampled);
    const auto rkm = gotoRun("rkm", 1e-6);
    rkm->setFriction(true);
    try {
        rkm->setIntegrator("rk4", 1e-6);
        FAIL() << "rk4 accepted friction";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos) << e.what();
    }
    EXPECT_EQ(rkm->options().integrator, "rkm");
}

}  // namespace
}  // namespace osclab::testing
