// CVODE on the Simbody plant: agreement with Runge-Kutta-Merson, convergence, energy
// conservation, statistics, and a failure reported clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "simulation/CvodeStepper.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

VectorXd start() {
    VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    return q;
}

// A simulation of the kit arm at rest at start() with the given integrator.
std::unique_ptr<Simulation> makeSim(const std::string& integrator, double accuracy, bool sampled) {
    SimulationOptions opt;
    opt.integrator = integrator;
    opt.accuracy = accuracy;
    opt.sampled = sampled;
    auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), opt);
    sim->setConfiguration(start());
    return sim;
}

VectorXd finalState(const Simulation& sim) {
    VectorXd x(12);
    x << sim.plant().q(sim.state()), sim.plant().dq(sim.state());
    return x;
}

// A short controlled run (dynamic goto; sampled at 1 kHz, or continuous): the final (q, q̇).
VectorXd controlledRun(const std::string& integrator, double accuracy, bool sampled = true) {
    const auto sim = makeSim(integrator, accuracy, sampled);
    OperationalVector goal = currentPose(sim->parameters().representation, sim->model());
    goal.head<3>() += Eigen::Vector3d(0.05, -0.03, 0.04);
    sim->setController(makeOperationalGoto(goal, true, sim->parameters(), sim->policy()));
    sim->advance(0.3);
    return finalState(*sim);
}

TEST(CvodeStepper, AgreesWithRungeKuttaMerson) {
    const VectorXd ref = controlledRun("rkm", 1e-11);
    for (const std::string name : {"cvode-bdf", "cvode-adams"}) {
        EXPECT_LT((controlledRun(name, 1e-10) - ref).cwiseAbs().maxCoeff(), 1e-6) << name;
    }
}

// The falling arm (float, continuous: the integrator chooses every step) after 1 s.
VectorXd fallingRun(const std::string& integrator, double accuracy) {
    const auto sim = makeSim(integrator, accuracy, false);
    sim->advance(1.0);
    return finalState(*sim);
}

TEST(CvodeStepper, BothConvergeAsTheAccuracyTightens) {
    const VectorXd ref = fallingRun("rkm", 1e-12);
    for (const std::string name : {"rkm", "cvode-bdf", "cvode-adams"}) {
        const double e2 = (fallingRun(name, 1e-2) - ref).norm();
        const double e5 = (fallingRun(name, 1e-5) - ref).norm();
        const double e8 = (fallingRun(name, 1e-8) - ref).norm();
        RecordProperty(name + "_errors",
                       std::to_string(e2) + " " + std::to_string(e5) + " " + std::to_string(e8));
        EXPECT_LT(e5, e2) << name;
        EXPECT_LT(e8, e5) << name;
        EXPECT_LT(e8, 1e-5) << name;
    }
}

TEST(CvodeStepper, FloatConservesEnergyOverFiveSeconds) {
    for (const std::string name : {"rkm", "cvode-bdf"}) {
        // float: no torque to sample, so continuous (no servo restarts)
        const auto owned = makeSim(name, 1e-8, false);
        Simulation& sim = *owned;
        const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
        double drift = 0;
        for (int i = 0; i < 50; ++i) {
            sim.advance(0.1);
            drift = std::max(drift, std::abs(sim.kineticEnergy() + sim.potentialEnergy() - E0));
        }
        RecordProperty(name + "_float_drift_relative", std::to_string(drift / std::abs(E0)));
        EXPECT_LT(drift, 1e-6 * std::abs(E0)) << name << " E0 = " << E0;
        EXPECT_GT(sim.integratorStatistics().steps, 10) << name;
        EXPECT_GT(sim.integratorStatistics().evaluations, sim.integratorStatistics().steps) << name;
    }
}

// A law that fails from t_bad on (it throws), so no step can cross t_bad.
class FailsAfter : public Controller {
  public:
    explicit FailsAfter(double t_bad) : t_bad_(t_bad) {}
    ControlMode mode() const override { return ControlMode::Float; }
    void command(const ControlInput& in, ControllerWorkspace&, Command& out) const override {
        if (in.t >= t_bad_) throw std::runtime_error("no law past t_bad");
        out.tau.setZero(6);
        out.fallback = false;
    }
    DesiredState desired(double) const override { return {}; }

  private:
    double t_bad_;
};

TEST(CvodeStepper, FailureIsReportedWithTheTime) {
    SimulationOptions opt;
    opt.integrator = "cvode-adams";
    opt.accuracy = 1e-16;  // at the edge of what double precision can deliver
    opt.sampled = false;
    Simulation sim(loadModelFile(kitModelPath()), opt);
    sim.setConfiguration(start());
    sim.setController(std::make_unique<FailsAfter>(0.02));  // and a law that fails at 0.02 s
    try {
        sim.advance(0.5);
        FAIL() << "no failure";
    } catch (const SimulationError& e) {
        const std::string msg = e.what();
        std::ostringstream at;  // the time in the message is the state's time
        at << "integrator cvode-adams failed at t = " << sim.time() << " s";
        EXPECT_NE(msg.find(at.str()), std::string::npos) << msg;
        EXPECT_NE(msg.find("CV_"), std::string::npos) << msg;  // CVODE's flag name
    }
    EXPECT_TRUE(sim.plant().q(sim.state()).allFinite());
}

// After a failure the state is the last step CVODE accepted, not the trial point of its last
// right-hand-side evaluation: here the first trial past t = 0.05 s fails, CVODE gives up, and
// the state must be before 0.05 s and finite. (Before this was mended the state kept the last
// trial (t, y), past 0.05 s.)
TEST(CvodeStepper, AfterAFailureTheStateIsTheLastAcceptedStep) {
    // (cvode-adams creeps up to 0.05 s in ever shorter steps until its step limit instead: the
    // same property, at 100000 steps.)
    for (const std::string name : {"cvode-bdf"}) {
        const auto sim = makeSim(name, 1e-6, false);  // continuous: the law at every trial
        sim->setController(std::make_unique<FailsAfter>(0.05));
        EXPECT_THROW(sim->advance(0.1), SimulationError) << name;
        EXPECT_LT(sim->time(), 0.05) << name;
        EXPECT_GT(sim->time(), 0.02) << name;
        EXPECT_TRUE(finalState(*sim).allFinite()) << name;
        EXPECT_TRUE(sim->appliedTorque().allFinite()) << name;
    }
}

// A step limit: the state is where CVODE stopped, realized, and the counters agree.
TEST(CvodeStepper, AStepLimitStopsAtAnAcceptedStep) {
    const Plant plant(loadModelFile(kitModelPath()));
    SimTK::State s0 = plant.makeState();
    plant.setJointState(s0, start(), VectorXd::Zero(6));
    CvodeStepper failing(plant.system(), true, 1e-9, 1e-9);
    failing.setMaxSteps(25);  // the arm falls for 1 s: far more than 25 steps
    failing.initialize(s0);
    EXPECT_THROW(failing.advanceTo(1.0, 1.0), std::runtime_error);
    EXPECT_GT(failing.state().getTime(), 0.0);
    EXPECT_LT(failing.state().getTime(), 1.0);
    EXPECT_EQ(failing.cvodeStatistics().steps, 25);
    EXPECT_EQ(failing.state().getSystemStage(), SimTK::Stage::Velocity);
}

}  // namespace
}  // namespace osclab::testing
