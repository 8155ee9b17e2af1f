// The force task on the kit PUMA pressing on the table scene (data/scenes/table.yaml), through
// the Session: at rest the sensed force is the desired one and what statics predicts from the
// joint torques; the energy balance closes through impact, holding and sliding; sliding, the
// tangential force is the friction law's; the phases switch as documented; the saturation and the
// safety bound hold; without a scene nothing changes.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <functional>

#include "contact/ContactLaw.h"
#include "control/ForceLaws.h"
#include "control/MotionForce.h"
#include "control/PoseLaws.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::Vector3d;

const Pose kAbove = Pose::with({0.6, 0.1, 0.15}, Orientation::quaternion(0, 1, 0, 0));

// The arm at rest 4 cm above the table (its top at z = 0.1, the tool a 1 cm sphere).
std::unique_ptr<Session> aboveTheTable(double accuracy = 1e-6, bool force_control = true) {
    auto s = std::make_unique<Session>(loadModelFile(kitModelPath()));
    s->setTorqueLimits(false);
    s->setElbow(2);
    s->setX(kAbove);
    s->setScene(dataDirectory() + "/scenes/table.yaml");
    s->setIntegrator("rkm", accuracy);
    s->setForceControl(force_control);
    return s;
}

// The force task's laws on the public interface (control/ForceLaws.h), registered as a
// controller of one's own over the lab's hold (MotionForceLaw over OperationalHoldLaw, with the
// session's force task), give the built-in `fcontrol on` hold's recording bit for bit through
// the approach, the impact, the contact and the release, every column but the mode's name: the
// built-in runs the same law, and the memory (phase, integral) passes through the interface.
TEST(SessionForce, TheForceLawsOnThePublicInterfaceAreTheBuiltInsBitForBit) {
    for (const ForceLaw law : allForceLaws()) {
        for (const bool dynamic : {true, false}) {
            if (law == ForceLaw::ImpedanceShaped && !dynamic) continue;  // needs Λ (below)
            Eigen::MatrixXd rows[2];
            std::vector<std::string> columns;
            for (int own = 0; own < 2; ++own) {
                auto s = aboveTheTable(1e-6, own == 0);
                s->setForceLaw(law);
                Recorder rec(*s, 1000.0);
                s->attach(rec);
                if (own) {
                    ControllerDeclaration d;
                    d.name = "forcehold";
                    const ForceTask task = s->forceTask();
                    d.make = [task, dynamic](const ControllerStart& start) {
                        const ControllerParameters& p = start.parameters;
                        auto hold = std::make_shared<OperationalHoldLaw>(
                            start.now.pose(), dynamic, p.representation, p.operational);
                        return std::make_unique<MotionForceLaw>(hold, task);
                    };
                    s->addController(d);
                    s->startController("forcehold", {});
                } else {
                    s->hold(dynamic ? Law::Dynamic : Law::NonDynamic);
                }
                s->run(1.6);  // approach, impact at ~1.1 s, contact
                EXPECT_EQ(s->contactPhase(), "contact");
                s->setDesiredForce(13);  // live: the controller of one's own takes it too
                if (law == ForceLaw::Unified) s->setForceGains(0.1, 2, 80);
                if (law == ForceLaw::Direct) s->setForceGains(0.6, 12, 500);
                s->run(0.3);
                s->release();
                s->run(0.4);
                s->detach(rec);
                rows[own] = rec.rows();
                columns = rec.columns();
            }
            const auto mode = std::find(columns.begin(), columns.end(), "mode") - columns.begin();
            ASSERT_LT(mode, rows[0].cols());
            ASSERT_EQ(rows[0].rows(), rows[1].rows());
            rows[0].col(mode).setZero();
            rows[1].col(mode).setZero();
            const std::string what = forceLawName(law) + (dynamic ? " hold" : " nhold");
            EXPECT_TRUE(rows[0] == rows[1]) << what;
            EXPECT_GT(rows[0].rows(), 1500) << what;
        }
    }
    // The shaped impedance over a non-dynamic law is refused in one line, as `fcontrol` refuses it.
    ForceTask shaped;
    shaped.law = ForceLaw::ImpedanceShaped;
    OperationalVector x(7);
    x << 0.6, 0.1, 0.15, 0, 1, 0, 0;
    try {
        MotionForceLaw(
            std::make_shared<OperationalHoldLaw>(x, false, Representation::Quaternion, Gains{}),
            shaped);
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()),
                  "the shaped impedance needs a dynamic law (hold, goto, track), got a "
                  "non-dynamic law");
    }
}

TEST(SessionForce, AtRestTheSensedForceIsTheDesiredOneAndTheStaticsOfTheTorques) {
    for (const Law law : {Law::Dynamic, Law::NonDynamic}) {
        auto s = aboveTheTable(1e-8);
        s->hold(law);
        s->run(3.0);
        // Until at rest (the non-dynamic law's soft tangential spring settles slowly).
        for (int i = 0; i < 30 && s->dq().norm() > 1e-8; ++i) s->run(1.0);
        ASSERT_EQ(s->contactPhase(), "contact");
        const Eigen::Matrix<double, 6, 1> w = s->sensedWrench();  // the table's push, up
        EXPECT_NEAR(w[2], 10.0, 1e-5) << (law == Law::Dynamic ? "hold" : "nhold");
        // Statics: Jᵀ F_arm = Γ − G, the arm's wrench on the surface minus the contact's on it.
        const Simulation& sim = s->simulation();
        const OpSpaceData& d = sim.model();
        EXPECT_LT(d.dq.norm(), 1e-8);
        const Vector6d F_arm = d.J.transpose().fullPivLu().solve(sim.appliedTorque() - d.G);
        const ContactReading c = s->contact();
        EXPECT_LT((F_arm + c.wrench_T).norm(), 1e-4) << F_arm.transpose();
        // The true force is the sensed one (ideal sensor), the contact's depth Hertz's.
        EXPECT_LT((c.wrench_T - w).norm(), 1e-6);  // (sampled one tick before)
        const Scene& scene = s->scene();
        const contact::PairLaw pair =
            contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
        EXPECT_NEAR(c.depth, contact::depthAtForce(pair, scene.tool.radius, c.wrench_T[2]), 1e-12);
    }
}

TEST(SessionForce, TheEnergyBalanceClosesThroughImpactHoldingAndSliding) {
    auto s = aboveTheTable(1e-8);
    Recorder rec(*s, 1000.0);
    s->attach(rec);
    s->hold();
    s->run(1.5);  // approach, impact at ~1.1 s, holding
    s->track(Pose::with({0.6, -0.1, 0.11}, Orientation::quaternion(0, 1, 0, 0)));
    s->run(1.5);  // sliding
    s->release();
    s->run(1.0);  // lift-off
    s->detach(rec);
    const Eigen::MatrixXd rows = rec.rows();
    const auto col = [&](const std::string& name) {
        const auto& c = rec.columns();
        return static_cast<Eigen::Index>(std::find(c.begin(), c.end(), name) - c.begin());
    };
    double worst = 0, dissipated = 0;
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
        worst = std::max(worst, std::abs(rows(i, col("ebal"))));
        dissipated = rows(i, col("ediss"));
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(dissipated, 0.1);  // the balance is not closing trivially: sliding dissipated it
}

TEST(SessionForce, SlidingTheTangentialForceIsTheFrictionLaw) {
    auto s = aboveTheTable();
    s->hold();
    s->run(2.0);
    s->track(Pose::with({0.6, -0.1, 0.11}, Orientation::quaternion(0, 1, 0, 0)));
    s->run(0.55);  // mid-slide: the spline's speed near its peak
    const ContactReading c = s->contact();
    ASSERT_GT(c.slip, 0.05);
    const Scene& scene = s->scene();
    const contact::PairLaw pair = contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
    const double fn = c.wrench_T[2];
    const double ft = c.wrench_T.head<2>().norm();
    EXPECT_NEAR(ft, contact::frictionForce(pair, scene.transition_velocity, fn, c.slip), 1e-9 * fn);
    EXPECT_NEAR(ft / fn, 0.3, 1e-6);  // μ_d, well past the transition velocity
}

TEST(SessionForce, ThePhasesApproachDetectPressAndLiftOff) {
    auto s = aboveTheTable();
    s->hold();
    s->run(0.5);
    EXPECT_EQ(s->contactPhase(), "approach");
    const Vector6d v = s->simulation().model().J * s->dq();
    EXPECT_NEAR(-v[2], s->forceTask().approach_speed, 1e-4);  // down at the approach speed
    s->run(1.5);
    EXPECT_EQ(s->contactPhase(), "contact");
    const Vector3d p_contact = s->simulation().controllerMemory().p_contact;
    EXPECT_NEAR(p_contact.z(), 0.11, 1e-3);  // the sphere's centre a radius above the table
    EXPECT_NEAR(s->desiredForce().z(), -10.0, 1e-15);
    s->release();
    s->run(2.0);
    EXPECT_EQ(s->contactPhase(), "release");
    EXPECT_EQ(s->contact().contacts, 0);
    EXPECT_NEAR(s->simulation().model().p_WT.z(), p_contact.z() + s->forceTask().lift, 1e-4);
    EXPECT_EQ(s->desiredForce().norm(), 0.0);
}

TEST(SessionForce, TheSaturationBoundsThePressAndTheSafetyBoundStopsTheRun) {
    auto s = aboveTheTable();
    s->setForceLimit(6.0);
    s->hold();
    s->run(3.0);
    // The force command saturated at 6 N (without it the press reaches 10 N); what is left
    // (0.54 N) is the motion law's share along the normal through Λ's coupling, which the
    // saturated integral cannot take out.
    EXPECT_NEAR(s->sensedWrench()[2], 6.0, 1.0);
    auto t = aboveTheTable();
    t->setForceBound(8.0);
    t->hold();
    try {
        t->run(3.0);
        ADD_FAILURE() << "the run went past the safety bound";
    } catch (const ForceBoundExceeded& e) {
        EXPECT_NE(std::string(e.what()).find("passed the safety bound of 8 N"), std::string::npos)
            << e.what();
    }
    EXPECT_LT(t->time(), 3.0);
    EXPECT_GT(t->sensedWrench()[2], 8.0);
}

// nstiffness lambda under the force task (issue 43's bug: the force law took the session's
// parameters, not the task's, so it applied Λ₀ F_m but removed only the unscaled d-part, and
// nhold stalled 0.8 mm above its start): the matched non-dynamic law approaches, presses and
// holds 10 N as the dynamic one does.
TEST(SessionForce, TheMatchedStiffnessNonDynamicLawPressesAsTheDynamicOne) {
    auto s = aboveTheTable(1e-6);
    s->setMatchedStiffness(true);
    s->hold(Law::NonDynamic);
    s->run(0.5);
    ASSERT_EQ(s->contactPhase(), "approach");
    const Vector6d v = s->simulation().model().J * s->dq();
    EXPECT_NEAR(-v[2], s->forceTask().approach_speed, 1e-3);  // down at the approach speed
    s->run(2.5);
    ASSERT_EQ(s->contactPhase(), "contact");
    EXPECT_NEAR(s->sensedWrench()[2], 10.0, 0.05);
}

// The force settings during a task take effect at the next servo tick: fdes, a ramp and a
// profile in the recorded desired force and, after a while, in the sensed one; fgains and flaw
// in the command; fdir is refused in one line while the task runs.
TEST(SessionForce, ForceSettingsDuringATaskTakeEffectAtTheNextTick) {
    auto s = aboveTheTable(1e-6);
    s->hold();
    s->run(2.0);
    ASSERT_EQ(s->contactPhase(), "contact");
    ASSERT_NEAR(s->sensedWrench()[2], 10.0, 0.05);
    s->setDesiredForce(20);
    s->run(1e-3);  // one tick
    EXPECT_EQ(s->desiredForce().z(), -20.0);
    s->run(1.0);
    EXPECT_NEAR(s->sensedWrench()[2], 20.0, 0.05);
    // a ramp from 20 N to 10 N in 0.5 s: half way at 15 N
    const double t0 = s->time();
    s->setForceRamp(10, 0.5);
    s->run(0.25);
    // (the last tick's value: at most one tick, 0.02 N, old)
    EXPECT_NEAR(s->desiredForce().z(), -(20 - 10 * (s->time() - t0) / 0.5), 0.02 + 1e-9);
    s->run(1.0);
    EXPECT_EQ(s->desiredForce().z(), -10.0);
    // a profile: 10 N, a step to 14 N at 0.2 s, held
    s->setForceProfile({{0, 10}, {0.2, 10}, {0.2, 14}});
    s->run(0.1);
    EXPECT_EQ(s->desiredForce().z(), -10.0);
    s->run(0.2);
    EXPECT_EQ(s->desiredForce().z(), -14.0);
    // gains and law: the running controller's task from the next tick on
    s->setForceGains(0.2, 1, 60);
    const ForceTask* running = runningForceTask(s->simulation().controller());
    ASSERT_NE(running, nullptr);
    EXPECT_EQ(running->unified.kfp, 0.2);
    EXPECT_EQ(running->unified.kvf, 60.0);
    s->run(0.5);
    EXPECT_NEAR(s->sensedWrench()[2], 14.0, 0.05);
    s->setForceLaw(ForceLaw::Direct);
    EXPECT_EQ(running->law, ForceLaw::Direct);
    EXPECT_EQ(s->forceTask().gains().kfp, 0.5);  // the direct law's own gains
    s->run(0.5);
    EXPECT_NEAR(s->sensedWrench()[2], 14.0, 0.1);
    try {
        s->setForceDirection({0, 0.1, -1});
        ADD_FAILURE() << "fdir accepted during the task";
    } catch (const SessionError& e) {
        EXPECT_EQ(std::string(e.what()).substr(0, 43),
                  "fdir: a force task is running along 0 0 -1;");
    }
    try {
        s->setForceLaw(ForceLaw::ImpedanceShaped);
        s->hold(Law::NonDynamic);
        ADD_FAILURE() << "the shaped impedance over nhold accepted";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("needs a dynamic law"), std::string::npos) << e.what();
    }
    // bad profiles: one line each, nothing changed
    for (const auto& [points, said] :
         std::vector<std::pair<std::vector<std::pair<double, double>>, std::string>>{
             {{{0, 10}}, "expected 2 to 100000"},
             {{{0, 10}, {-1, 12}}, "point 2: t -1 s must be in [0, 1e6]"},
             {{{0, 10}, {1, 900}}, "point 2: F 900 N is outside"}}) {
        try {
            s->setForceProfile(points);
            ADD_FAILURE() << "accepted: " << said;
        } catch (const SessionError& e) {
            EXPECT_NE(std::string(e.what()).find(said), std::string::npos) << e.what();
        }
    }
}

// servo delay N: the command each tick computes is applied N ticks later. A controller whose
// torque is a function of the tick's time alone shows it exactly: after each tick the applied
// torque is the command of N ticks before; with 0 it is the tick's own. Bad use: one line.
TEST(SessionForce, AServoDelayAppliesEachTicksCommandNTicksLater) {
    struct Clock : UserController {
        void torques(const ControllerInput& in, ControllerOutput& out) const override {
            out.tau = Eigen::VectorXd::Constant(in.dof(), std::sin(100 * in.t()));
        }
    };
    for (const int delay : {0, 3}) {
        Session s(loadModelFile(kitModelPath()));
        s.setTorqueLimits(false);
        ControllerDeclaration d;
        d.name = "clock";
        d.make = [](const ControllerStart&) { return std::make_unique<Clock>(); };
        s.addController(d);
        if (delay) s.setServoDelay(delay);
        s.startController("clock", {});
        s.run(0.01);  // past the first N ticks
        int checked = 0;
        for (int k = 0; k < 20; ++k) {
            s.run(1e-3);
            // the last tick was at t − 1 ms; its command is that of N ticks before
            const double t_command = s.time() - 1e-3 * (1 + delay);
            EXPECT_NEAR(s.simulation().appliedTorque()[0], std::sin(100 * t_command), 1e-12)
                << "delay " << delay << " at t = " << s.time();
            ++checked;
        }
        EXPECT_EQ(checked, 20);
    }
    Session s(loadModelFile(kitModelPath()));
    for (const auto& [bad, said] : std::vector<std::pair<std::function<void()>, std::string>>{
             {[&] { s.setServoDelay(-1); }, "servo: N -1 is outside the allowed range [0, 1000]"},
             {[&] { s.setServoDelay(5000); }, "servo: N 5000 is outside"},
             {[&] {
                  s.setContinuous();
                  s.setServoDelay(1);
              },
              "servo delay: a delay needs the sampled servo"}}) {
        try {
            bad();
            ADD_FAILURE() << "accepted: " << said;
        } catch (const SessionError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(said, 0), 0u) << e.what();
        }
    }
}

// `f` throws a SessionError of one line that contains `expected`.
void refused(const std::function<void()>& f, const std::string& expected) {
    try {
        f();
        ADD_FAILURE() << "accepted: " << expected;
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
}

TEST(SessionForce, BadSettingsAreOneLineAndChangeNothing) {
    auto s = aboveTheTable();
    refused([&] { s->setForceDirection(Vector3d::Zero()); }, "fdir: expected a direction");
    refused([&] { s->setDesiredForce(-1); }, "fdes: N -1 is outside the allowed range [0, 500] N");
    refused([&] { s->setForceGains(0.5, 2000, 1); }, "fgains: KFI 2000 is outside");
    s->setForceLaw(ForceLaw::Direct);
    refused([&] { s->setForceGains(0.5, 2000, 1); }, "fgains: KFI (direct) 2000 is outside");
    s->setForceLaw(ForceLaw::ImpedanceNatural);
    refused([&] { s->setForceGains(0.5, 10, 1); }, "fgains: flaw impedance has no force loop");
    s->setForceLaw(ForceLaw::Unified);
    refused([&] { s->release(); }, "release: the mode has no force task");
    refused([&] { s->setScene("/no/such/scene.yaml"); },
            "scene: /no/such/scene.yaml: cannot read the scene file");
    refused([&] { s->setIntegrator("rk4"); }, "integrator rk4 does not model contact");
    EXPECT_EQ(s->forceTask().force, 10.0);
    EXPECT_FALSE(s->scene().empty());
    s->setScene("");
    EXPECT_TRUE(s->scene().empty());
    // reset is a fresh session: free space and the force task's defaults.
    s->setScene(dataDirectory() + "/scenes/table.yaml");
    s->setDesiredForce(20);
    s->reset();
    EXPECT_TRUE(s->scene().empty());
    EXPECT_EQ(s->forceTask().force, 10.0);
    EXPECT_FALSE(s->forceControl());
}

// faxes (several force and moment axes, issue 43): each bad selection is one line naming what,
// changes nothing, and a good one shows in status and the sidecar; a force task running refuses
// a change of axes, and flaw refuses a law other than Khatib's while they are on.
TEST(SessionForce, SeveralAxesAreCheckedAndShown) {
    auto s = aboveTheTable();
    const auto refused = [&](const std::function<void()>& f, const std::string& expected) {
        osclab::testing::refused(f, expected);
        EXPECT_FALSE(s->forceTask().axes.on) << expected;
    };
    ForceAxes a;
    a.on = true;
    a.frame = ForceFrame::Surface;  // d = −z: z down, x the base's x
    a.force = {true, false, true};
    a.force_other = Vector3d(5, 0, 0);
    ForceAxes bad = a;
    bad.force = {true, true, false};  // d's axis (z) left out
    bad.force_other = Vector3d::Zero();
    refused([&] { s->setForceAxes(bad); }, "faxes: the pressing direction d must be one of");
    bad = a;
    bad.force_other = Vector3d(0, 2, 0);
    refused([&] { s->setForceAxes(bad); }, "the force on surface y, 2 N, is on an axis not under");
    bad.force_other = Vector3d(0, 0, 3);
    refused([&] { s->setForceAxes(bad); }, "the force on surface z, 3 N, is on d's own axis");
    bad.force_other = Vector3d(600, 0, 0);
    refused([&] { s->setForceAxes(bad); },
            "the force on surface x, 600 N, is outside [-500, 500] N");
    bad.force_other = Vector3d(std::nan(""), 0, 0);
    refused([&] { s->setForceAxes(bad); }, "the force on surface x, nan N, is outside");
    s->setForceLaw(ForceLaw::Direct);
    refused([&] { s->setForceAxes(a); }, "faxes: several force axes (faxes) need flaw unified");
    s->setForceLaw(ForceLaw::Unified);
    refused([&] { s->setMomentGains(-1, 0, 40); }, "fgains: KMP (moment) -1 is outside");

    s->setForceAxes(a);
    s->setMomentGains(4, 0.5, 30);
    EXPECT_NE(s->status().find("faxes surface 1 0 1 0 0 0 5 0 0 (osclab's option"),
              std::string::npos)
        << s->status();
    EXPECT_NE(s->status().find("moment gains 4 1/(kg m^2) 0.5 1/(kg m^2 s) 30 1/s"),
              std::string::npos);
    const nlohmann::json c = nlohmann::json::parse(s->settingsJson())["contact"];
    EXPECT_EQ(c["faxes"]["frame"], "surface");
    EXPECT_EQ(c["faxes"]["forces_N"][0], 5.0);
    EXPECT_EQ(c["fgains_moment"][2], 30.0);
    try {
        s->setForceLaw(ForceLaw::ImpedanceNatural);
        ADD_FAILURE() << "flaw impedance accepted under faxes";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("flaw: several force axes (faxes surface 1 0 1 0 0 0 "
                                             "5 0 0) need flaw unified"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(s->forceTask().law, ForceLaw::Unified);
    s->hold();
    s->run(0.01);
    try {
        s->setForceAxes(ForceAxes{});
        ADD_FAILURE() << "faxes off accepted during a force task";
    } catch (const SessionError& e) {
        EXPECT_NE(std::string(e.what()).find("faxes: a force task is running"), std::string::npos);
    }
    EXPECT_TRUE(s->forceTask().axes.on);
}

TEST(SessionForce, WithoutASceneTheGatherFileAndSidecarAreAsBefore) {
    Session s(loadModelFile(kitModelPath()));
    Recorder rec(s, 100.0);
    EXPECT_EQ(rec.columns(), gatherColumns(6));
    EXPECT_EQ(s.settingsJson().find("\"contact\""), std::string::npos);
    EXPECT_EQ(s.status().find("fcontrol"), std::string::npos);
    s.setScene(dataDirectory() + "/scenes/table.yaml");
    Recorder with(s, 100.0);
    EXPECT_EQ(with.columns(), gatherColumns(6, true));
    EXPECT_NE(s.settingsJson().find("\"contact\""), std::string::npos);
}

}  // namespace
}  // namespace osclab::testing
