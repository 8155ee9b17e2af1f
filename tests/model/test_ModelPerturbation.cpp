// The true arm beside the controller's model (src/model/ModelPerturbation.cpp), cross-checked:
// a payload's point mass adds m J_cᵀJ_c to M and −m J_cᵀg to G (J_c its point's Jacobian); a
// link's mass or inertia scaled enters M and G linearly. In simulation the controller keeps
// computing from its own model (the first command is the unperturbed one, to the bit) while the
// plant's energy balance stays exact.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "model/ModelPerturbation.h"
#include "session/Gather.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Dynamics {
    MatrixXd M, J;
    VectorXd G;
};

Dynamics dynamicsAt(const RobotModel& model, const VectorXd& q) {
    const Plant plant(model);
    OpSpaceData d(plant);
    computeOperationalSpace(plant, q, VectorXd::Zero(model.dof()), d);
    return {d.M, d.J, d.G};
}

class Payload : public ::testing::TestWithParam<std::string> {};

TEST_P(Payload, AddsThePointMassThroughItsJacobian) {
    const RobotModel model = loadModelFile(GetParam());
    // At the operational point, so that its Jacobian is the tip's linear rows.
    const Eigen::Vector3d at = model.tool.p_tool_op;
    const double m = 2.5;
    const RobotModel loaded = withPayload(model, m, at);
    std::mt19937 rng(9);
    double worst = 0;
    for (int k = 0; k < 8; ++k) {
        VectorXd q(model.dof());
        for (int i = 0; i < model.dof(); ++i) {
            const Joint& j = model.joints[static_cast<std::size_t>(i)];
            const double lo = std::isfinite(j.q_min) ? j.q_min : -M_PI;
            const double hi = std::isfinite(j.q_max) ? j.q_max : M_PI;
            q[i] =
                lo + (hi - lo) * (0.05 + 0.9 * std::uniform_real_distribution<double>(0, 1)(rng));
        }
        const Dynamics a = dynamicsAt(model, q), b = dynamicsAt(loaded, q);
        const auto Jc = a.J.topRows<3>();
        const MatrixXd dM = m * Jc.transpose() * Jc;
        const VectorXd dG = -m * Jc.transpose() * model.gravity;
        worst = std::max({worst, relErr(MatrixXd(b.M - a.M), dM, a.M.norm()),
                          relErr(VectorXd(b.G - a.G), dG, a.G.norm())});
    }
    ::testing::Test::RecordProperty("worst", sci(worst));
    EXPECT_LT(worst, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Arms, Payload, ::testing::Values(kitModelPath(), fr3ModelPath()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             return std::string(p.param == fr3ModelPath() ? "FR3" : "KitPuma");
                         });

// Mass (with the inertia) and inertia alone enter M and G linearly: M(3) − M(1) = 2 (M(2) − M(1)).
TEST(PerturbedLink, MassAndInertiaEnterLinearly) {
    const RobotModel model = loadModelFile(kitModelPath());
    std::mt19937 rng(2);
    for (LinkProperty p : {LinkProperty::Mass, LinkProperty::Inertia}) {
        for (int joint : {1, 2, 4}) {
            const VectorXd q = randomRegularQ(rng);
            const Dynamics d1 = dynamicsAt(withPerturbedLink(model, joint, p, 1.0), q),
                           d2 = dynamicsAt(withPerturbedLink(model, joint, p, 2.0), q),
                           d3 = dynamicsAt(withPerturbedLink(model, joint, p, 3.0), q);
            EXPECT_LT(relErr(MatrixXd(d3.M - d1.M), MatrixXd(2 * (d2.M - d1.M)), d1.M.norm()),
                      1e-12)
                << linkPropertyName(p) << " " << joint;
            EXPECT_LT(relErr(VectorXd(d3.G - d1.G), VectorXd(2 * (d2.G - d1.G)), d1.G.norm()),
                      1e-12);
            EXPECT_GT((d2.M - d1.M).norm(), 1e-6) << "the perturbation changes M";
        }
    }
    // A centre of mass moved changes gravity's torque; x1 changes nothing.
    const VectorXd q = randomRegularQ(rng);
    EXPECT_EQ(dynamicsAt(withPerturbedLink(model, 1, LinkProperty::Com, 1.0), q).G,
              dynamicsAt(model, q).G);
    EXPECT_GT((dynamicsAt(withPerturbedLink(model, 1, LinkProperty::Com, 1.3), q).G -
               dynamicsAt(model, q).G)
                  .norm(),
              1e-3);
    EXPECT_THROW(withPerturbedLink(model, 6, LinkProperty::Mass, 2), std::invalid_argument);
    EXPECT_THROW(withPerturbedLink(model, 1, LinkProperty::Mass, 0), std::invalid_argument);
    EXPECT_THROW(withPayload(model, -1, Eigen::Vector3d::Zero()), std::invalid_argument);
    EXPECT_THROW(parseLinkProperty("colour"), std::invalid_argument);
    EXPECT_EQ(jointIndex(model, "2"), 1);
    EXPECT_EQ(jointIndex(model, model.joints[3].name), 3);
    EXPECT_EQ(jointIndex(model, "7"), -1);
}

// A hold on the kit PUMA with an unmodelled 3 kg payload: the controller's first command is the
// unloaded run's to the bit (it computes from its model), the loaded arm droops, the energy
// balance of the true plant stays exact, and `plant same` brings the model back.
TEST(PerturbedLink, TheControllerKeepsItsModelWhileThePlantCarriesTheLoad) {
    const std::string dir = tempDir("payload_hold");
    auto run = [&](const std::string& name, const std::string& plant) {
        std::ofstream(dir + "/" + name + ".osc")
            << plant << "\nsetq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nstartgather " << name
            << ".csv 100\nwait 2\nstopgather\n";
        const CommandResult r = runOsclab("run " + dir + "/" + name + ".osc --out " + dir);
        EXPECT_EQ(r.code, 0) << r.err;
        return GatherFile(dir + "/" + name + ".csv");
    };
    const GatherFile none = run("none", ""), loaded = run("loaded", "payload 3 0 0 0.05"),
                     back = run("back", "payload 3 0 0 0.05\nplant same");
    EXPECT_EQ(loaded[0].tau, none[0].tau) << "the controller does not know the load";
    const double droop = (loaded.rows().back().p - loaded.rows().back().p_d).norm();
    ::testing::Test::RecordProperty("droop_m", sci(droop));
    EXPECT_GT(droop, 1e-3);
    EXPECT_LT((none.rows().back().p - none.rows().back().p_d).norm(), 1e-6);
    EXPECT_EQ(back.rows().back().p, none.rows().back().p);
    for (const GatherRow& r : loaded.rows()) EXPECT_LT(std::abs(r.ebal), 1e-9);
    const std::string sidecar = readAll(dir + "/loaded.csv.json");
    EXPECT_NE(sidecar.find("\"payload_kg\": 3.0"), std::string::npos) << sidecar;
    EXPECT_NE(readAll(dir + "/back.csv.json").find("\"plant\": \"same\""), std::string::npos);
    // --plant FILE is the shell's `plant FILE` before the script: the same gather file.
    std::ofstream(dir + "/flag.osc") << "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nstartgather "
                                        "flag.csv 100\nwait 2\nstopgather\n";
    std::ofstream(dir + "/line.osc") << "plant " << corkeModelPath()
                                     << "\nsetq 10.8 -32.2 23.5 -10.5 82.3 -1.6\nhold\nstartgather "
                                        "line.csv 100\nwait 2\nstopgather\n";
    EXPECT_EQ(
        runOsclab("run " + dir + "/flag.osc --plant " + corkeModelPath() + " --out " + dir).code,
        0);
    EXPECT_EQ(runOsclab("run " + dir + "/line.osc --out " + dir).code, 0);
    EXPECT_EQ(readAll(dir + "/flag.csv"), readAll(dir + "/line.csv"));
    EXPECT_EQ(runOsclab("run " + dir + "/flag.osc --plant /nonexistent.yaml").code, 2);
    // One line each: an arm of another joint count, a change while a gather file is open.
    std::ofstream(dir + "/bad.osc") << "plant " << fr3ModelPath() << "\n";
    const CommandResult seven = runOsclab("run " + dir + "/bad.osc");
    EXPECT_EQ(seven.code, 2);
    EXPECT_NE(seven.err.find("has 7 joints, the model 6"), std::string::npos) << seven.err;
    std::ofstream(dir + "/gathering.osc") << "startgather g.csv\npayload 1\n";
    const CommandResult gathering = runOsclab("run " + dir + "/gathering.osc --out " + dir);
    EXPECT_EQ(gathering.code, 2);
    EXPECT_NE(gathering.err.find("payload: stop the gather first"), std::string::npos)
        << gathering.err;
}

}  // namespace
}  // namespace osclab::testing
