// A run always ends: a motion that diverges stops with one line naming what and when (the
// physical bounds of Simulation::advance, the step collapse of SimbodyStepper), with every
// integrator; the interrupt flag stops a run between the integrator's internal steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>

#include "simulation/Simulation.h"
#include "support/CaseName.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

// A 10 Hz servo holding a 5° joint goto: the discrete loop is unstable (kv·T = 4 > 2). With ideal
// actuators the motion grows without bound at every tick; saturating ones bound it.
std::unique_ptr<Simulation> tenHertzGoto(const std::string& integrator, bool torque_limits) {
    SimulationOptions opt;
    opt.integrator = integrator;
    opt.servo_rate = 10;
    auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), opt);
    sim->setTorqueLimits(torque_limits);
    VectorXd goal = VectorXd::Zero(6);
    goal[0] = 5 * M_PI / 180;
    sim->setController(makeJointGoto(goal, true, sim->parameters()));
    return sim;
}

class UnstableServo : public ::testing::TestWithParam<std::string> {};

TEST_P(UnstableServo, EndsWithOneLineAndAFiniteState) {
    const auto owned = tenHertzGoto(GetParam(), false);
    Simulation& sim = *owned;
    try {
        sim.advance(60.0);
        FAIL() << GetParam() << ": a diverging run ended at t = " << sim.time();
    } catch (const DivergenceError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("the motion diverged at t = ", 0), 0u) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    EXPECT_LT(sim.time(), 60.0);
    EXPECT_TRUE(sim.plant().q(sim.state()).allFinite());
    EXPECT_TRUE(sim.plant().dq(sim.state()).allFinite());
}

INSTANTIATE_TEST_SUITE_P(EveryKind, UnstableServo,
                         ::testing::Values("rkm", "euler", "cpodes-bdf", "cvode-bdf", "cvode-adams",
                                           "rk4", "dopri5"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             return caseName(p.param);
                         });

// Damping of 1e9 N·m·s/rad on every joint: the speeds stay small, but an explicit integrator is
// stable only with steps below 2I/D, a fraction of a nanosecond. The steps' collapse is what
// ends it (a run that would otherwise take days).
class StiffLaw : public Controller {
  public:
    ControlMode mode() const override { return ControlMode::Float; }
    void command(const ControlInput& in, ControllerWorkspace&, Command& out) const override {
        out.tau = -1e9 * in.model.dq;
        out.fallback = false;
    }
    DesiredState desired(double) const override { return {}; }
};

TEST(Divergence, CollapsingStepsEndTheRun) {
    SimulationOptions opt;
    opt.sampled = false;  // the law at every step
    Simulation sim(loadModelFile(kitModelPath()), opt);
    sim.setController(std::make_unique<StiffLaw>());
    try {
        sim.advance(1.0);
        FAIL() << "ended at t = " << sim.time();
    } catch (const DivergenceError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("the integrator's steps collapsed to "), std::string::npos) << msg;
        EXPECT_NE(msg.find("on average over 50 steps at t = "), std::string::npos) << msg;
    }
    EXPECT_LT(sim.time(), 1e-6);
}

// A joint pushed past the speed bound is reported by number with its speed.
TEST(Divergence, ASpeedBeyondTheBoundIsNamed) {
    Simulation sim(loadModelFile(kitModelPath()));
    Vector6d impulse = Vector6d::Zero();
    impulse[5] = 1e4;  // N·m·s about the tip's z axis: the wrist spins far beyond any motor
    sim.applyTipImpulse(impulse);
    try {
        sim.advance(0.01);
        FAIL() << "no divergence; speeds " << sim.plant().dq(sim.state()).transpose();
    } catch (const DivergenceError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(" turns at "), std::string::npos) << msg;
        EXPECT_NE(msg.find("beyond the bound of 1000 rad/s"), std::string::npos) << msg;
    }
}

// Within bounds nothing is reported: the saturated actuators (torqlim on, the default) keep the
// same unstable servo in a limit cycle, which is a motion, not a divergence.
TEST(Divergence, SaturatedActuatorsDoNotDiverge) {
    EXPECT_NO_THROW(tenHertzGoto("rkm", true)->advance(3.0));
}

// A law that raises the interrupt flag once its time passes t_raise, as a Ctrl-C arriving in the
// middle of a long interval would. Its damping (continuous: 2000 N·m·s/rad) keeps an explicit
// integrator's steps short, so that an interval takes thousands of them; sampled, every tick
// stops the stepper anyway.
class RaisesFlag : public Controller {
  public:
    RaisesFlag(std::atomic<bool>& flag, double t_raise, double damping)
        : flag_(flag), t_raise_(t_raise), damping_(damping) {}
    ControlMode mode() const override { return ControlMode::Float; }
    void command(const ControlInput& in, ControllerWorkspace&, Command& out) const override {
        if (in.t > t_raise_) flag_ = true;
        out.tau = -damping_ * in.model.dq;
        out.fallback = false;
    }
    DesiredState desired(double) const override { return {}; }

  private:
    std::atomic<bool>& flag_;
    double t_raise_, damping_;
};

// The flag stops one advance() of a whole second shortly after it rises, not at its end; the
// run then continues from where it stopped.
TEST(Divergence, TheInterruptFlagStopsInsideAnInterval) {
    for (const bool sampled : {false, true}) {
        std::atomic<bool> flag{false};
        SimulationOptions opt;
        opt.sampled = sampled;
        Simulation sim(loadModelFile(kitModelPath()), opt);
        sim.setInterruptFlag(&flag);
        sim.setController(std::make_unique<RaisesFlag>(flag, 0.05, sampled ? 0.0 : 2000.0));
        try {
            sim.advance(1.0);
            FAIL() << "not interrupted";
        } catch (const SimulationInterrupted& e) {
            EXPECT_NE(std::string(e.what()).find("interrupted at t = "), std::string::npos);
        }
        EXPECT_GT(sim.time(), 0.05) << sampled;
        EXPECT_LT(sim.time(), 0.2) << sampled;
        flag = false;
        sim.setController(makeFloat(6));
        const double t = sim.time();
        sim.advance(0.1);
        EXPECT_NEAR(sim.time(), t + 0.1, 1e-9) << sampled;
    }
}

}  // namespace
}  // namespace osclab::testing
