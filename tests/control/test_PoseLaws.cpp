// The lab's operational laws on the public interface (control/PoseLaws.h, issue 41): each law's
// torques are its formula, recomputed here from the model quantities (F from the PD law or the
// velocity saturation at the tip's pose and twist, then Jᵀ(ΛF + μ + p) or JᵀF + G, the lab's
// fallback at a wrist singularity); the laws registered as controllers of one's own give the
// built-in commands' gather files byte for byte (the built-ins run them) and `wforce`'s F.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "control/Controllers.h"
#include "control/PoseLaws.h"
#include "control/UserControllers.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

struct Plant6 {
    Plant6() : plant(loadModelFile(kitModelPath())), data(plant) {}
    void at(const VectorXd& q, const VectorXd& dq) {
        q_ = q;
        computeOperationalSpace(plant, realizedState(plant, q, dq), data);
        report = computeSingularities(data, kDefaultSbound);
    }
    Plant plant;
    OpSpaceData data;
    VectorXd q_;
    SingularityReport report;
};

// The formula's F and Γ, from the model quantities alone.
Vector6d expectedForce(const std::string& law, const OpSpaceData& d, Representation rep,
                       const OperationalVector& goal, const Vector6d& twist_d, const Gains& g,
                       const MotionLimits& limits) {
    const int k = parameterCount(rep);
    const OrientationParams ref = goal.tail(k);
    OperationalVector x(3 + k);
    x << d.p_WT, toParameters(rep, d.R_WT, &ref);
    const Vector6d v = d.J * d.dq;
    const Vector6d e = poseError(rep, x, goal);
    if (law == "goto") {
        Vector6d xd = -(g.kp / g.kv) * e;
        if (xd.head<3>().norm() > limits.vmax) xd.head<3>() *= limits.vmax / xd.head<3>().norm();
        if (xd.tail<3>().norm() > limits.wmax) xd.tail<3>() *= limits.wmax / xd.tail<3>().norm();
        return -g.kv * (v - xd);
    }
    return -g.kp * e - g.kv * (v - twist_d);
}

TEST(PoseLaws, EachLawsTorquesAreItsFormulaAtRandomStates) {
    Plant6 p;
    std::mt19937 rng(41);
    const Gains gains{250.0, 30.0};
    MotionLimits limits;
    limits.vmax = 0.2;
    limits.wmax = 0.5;
    const auto policy = std::make_shared<NoFallbackPolicy>();
    ControllerParameters params;
    int saturated = 0;
    for (const Representation rep :
         {Representation::Quaternion, Representation::EulerZYZ, Representation::RotationVector}) {
        params.representation = rep;
        for (int trial = 0; trial < 8; ++trial) {
            do {
                p.at(randomRegularQ(rng), randomVector(rng, 6, -0.6, 0.6));
            } while (p.report.singular());
            const ControlInput in{0.7, p.data, p.q_, p.report};
            const ControllerInputView view(in, params, policy.get());
            // A goal 5 to 40 cm and up to 0.8 rad away.
            OperationalVector goal = currentPose(rep, p.data);
            const Eigen::Vector3d dp = randomVector(rng, 3, -0.2, 0.2);
            goal.head<3>() += dp;
            const Eigen::Matrix3d Rg =
                p.data.R_WT *
                Eigen::AngleAxisd(0.8 * (trial + 1) / 8.0,
                                  Eigen::Vector3d(randomVector(rng, 3, -1, 1)).normalized())
                    .toRotationMatrix();
            goal.tail(parameterCount(rep)) = toParameters(rep, Rg);
            const OperationalSpline spline(rep, currentPose(rep, p.data), goal, limits, 0.0);
            const OperationalSample s = spline.evaluate(0.7);
            for (const bool dynamic : {true, false}) {
                const OperationalHoldLaw hold(goal, dynamic, rep, gains);
                const OperationalGotoLaw go(goal, dynamic, rep, gains, limits.vmax, limits.wmax);
                const OperationalTrackLaw track(spline, dynamic, gains, false);
                struct Case {
                    const OperationalLaw& law;
                    std::string name;
                    OperationalVector goal;
                    Vector6d twist_d;
                };
                for (const Case& c : {Case{hold, "hold", goal, Vector6d::Zero()},
                                      Case{go, "goto", goal, Vector6d::Zero()},
                                      Case{track, "track", s.x, s.twist}}) {
                    const Vector6d F =
                        expectedForce(c.name, p.data, rep, c.goal, c.twist_d, gains, limits);
                    if (c.name == "goto" &&
                        (-(gains.kp / gains.kv) * poseError(rep, currentPose(rep, p.data), goal))
                                .head<3>()
                                .norm() > limits.vmax)
                        ++saturated;
                    Vector6d F_law;
                    ASSERT_TRUE(c.law.operationalForce(view, F_law));
                    EXPECT_LT(relErr(F_law, F), 1e-12) << c.name << " " << representationName(rep);
                    ControllerOutput out;
                    out.tau = VectorXd::Zero(6);
                    c.law.torques(view, out);
                    const VectorXd expected =
                        dynamic ? VectorXd(p.data.J.transpose() *
                                           (p.data.Lambda * F + p.data.mu + p.data.p))
                                : VectorXd(p.data.J.transpose() * F + p.data.G);
                    EXPECT_LT(relErr(out.tau, expected), 1e-10)
                        << (dynamic ? "" : "n") << c.name << " " << representationName(rep);
                    EXPECT_FALSE(out.fallback);
                }
            }
        }
    }
    EXPECT_GT(saturated, 10);  // goto's saturation was exercised, not only its linear part
}

// At the wrist singularity (q5 = 0) the dynamic laws fall back to Γ = JᵀF + G under the lab's
// policy and say so; the non-dynamic laws are that law everywhere.
TEST(PoseLaws, TheDynamicLawsFallBackAtTheWristSingularityUnderTheLabsPolicy) {
    Plant6 p;
    VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.0, -0.2;
    p.at(q, VectorXd::Constant(6, 0.1));
    ASSERT_TRUE(p.report.wrist_lock);
    const ControlInput in{0.0, p.data, p.q_, p.report};
    const auto policy = std::make_shared<LabFallbackPolicy>();
    ControllerParameters params;
    params.sbound = kDefaultSbound;
    const ControllerInputView view(in, params, policy.get());
    OperationalVector goal = currentPose(params.representation, p.data);
    goal.head<3>() += Eigen::Vector3d(0.02, -0.01, 0.03);
    const OperationalHoldLaw hold(goal, true, params.representation, params.operational);
    ControllerOutput out;
    out.tau = VectorXd::Zero(6);
    hold.torques(view, out);
    Vector6d F;
    ASSERT_TRUE(hold.operationalForce(view, F));
    EXPECT_TRUE(out.fallback);
    EXPECT_LT(relErr(out.tau, p.data.J.transpose() * F + p.data.G), 1e-12);
    // Without the policy's fallback the same hold is Jᵀ(ΛF + μ + p), far from it.
    const NoFallbackPolicy none;
    const ControllerInputView raw(in, params, &none);
    hold.torques(raw, out);
    EXPECT_FALSE(out.fallback);
    EXPECT_GT(relErr(out.tau, p.data.J.transpose() * F + p.data.G), 1e-3);
}

// A pose law's goal of the wrong size is refused in one line, naming the law and the sizes.
TEST(PoseLaws, AGoalOfTheWrongSizeIsRefused) {
    OperationalVector x(6);
    x.setZero();
    try {
        OperationalHoldLaw(x, true, Representation::Quaternion, Gains{});
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("hold: a quaternion pose has 7 entries, got 6"),
                  std::string::npos)
            << e.what();
    }
}

// ---- the laws as controllers of one's own are the built-ins -------------------------------------

ControllerDeclaration declared(const std::string& name, const std::string& law, bool dynamic) {
    ControllerDeclaration d;
    d.name = name;
    d.help = "the reference " + law;
    // hold holds the tip's pose at its start, as the built-in does; goto and track take a goal.
    d.arguments = law == "hold" ? ControllerArguments::None : ControllerArguments::Pose;
    d.make = [law, dynamic](const ControllerStart& s) -> std::unique_ptr<UserController> {
        const ControllerParameters& p = s.parameters;
        if (law == "hold")
            return std::make_unique<OperationalHoldLaw>(s.now.pose(), dynamic, p.representation,
                                                        p.operational);
        if (law == "goto")
            return std::make_unique<OperationalGotoLaw>(
                s.goal, dynamic, p.representation, p.operational, p.limits.vmax, p.limits.wmax);
        return std::make_unique<OperationalTrackLaw>(s.spline(), dynamic, p.operational, false);
    };
    return d;
}

// The gather file without its mode column.
std::string withoutMode(const std::string& path) {
    std::ifstream in(path);
    std::string line, out;
    long mode = -1;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (mode < 0) mode = std::find(cells.begin(), cells.end(), "mode") - cells.begin();
        for (long i = 0; i < static_cast<long>(cells.size()); ++i)
            if (i != mode) out += cells[i] + ",";
        out += "\n";
    }
    return out;
}

TEST(PoseLaws, RegisteredAsOnesOwnTheyGiveTheBuiltInsGatherFilesByteForByte) {
    const std::string dir = tempDir("pose_laws");
    const Pose A = Pose::with({0.4, 0.2, 0.7}, Orientation::quaternion(0.8, 0, 0.6, 0));
    const Pose B = Pose::with({0.6, -0.1, 0.3}, Orientation::quaternion(0.5, 0.5, 0.5, 0.5));
    for (const std::string law : {"hold", "goto", "track"}) {
        for (const bool dynamic : {true, false}) {
            const std::string name = (dynamic ? "" : "n") + law;
            std::string files[2];
            Vector6d F[2];
            for (int own = 0; own < 2; ++own) {
                Session s(loadModelFile(kitModelPath()));
                s.setTorqueLimits(false);
                s.setX(A);
                files[own] = dir + "/" + name + (own ? "_own" : "") + ".csv";
                Recorder r(s, files[own], 200, true);
                s.attach(r);
                s.run(0.1);  // falling under float: the law starts from a moving arm
                if (own) {
                    s.addController(declared("ref" + name, law, dynamic));
                    Session::ControllerCall call;
                    if (law != "hold") call.pose = B;
                    s.startController("ref" + name, call);
                } else if (law == "hold") {
                    s.hold(dynamic ? Law::Dynamic : Law::NonDynamic);
                } else if (law == "goto") {
                    s.gotoPose(B, dynamic ? Law::Dynamic : Law::NonDynamic);
                } else {
                    s.track(B, dynamic ? Law::Dynamic : Law::NonDynamic);
                }
                s.run(1.5);
                ASSERT_TRUE(s.operationalForce(F[own])) << name << (own ? " (own)" : "");
                s.detach(r);
            }
            EXPECT_EQ(withoutMode(files[0]), withoutMode(files[1])) << name;
            EXPECT_EQ(F[0], F[1]) << name;
        }
    }
}

}  // namespace
}  // namespace osclab::testing
