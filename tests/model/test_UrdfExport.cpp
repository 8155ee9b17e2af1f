// Any model as URDF (src/model/UrdfExport.cpp, `osclab export-urdf`): loaded back, the export is
// the same arm in every quantity `osclab inspect` prints, for the kit PUMA (modified DH, a tool
// body), Corke's PUMA (standard DH, X_ML as a fixed link) and the URDF arms themselves; the
// shipped puma560.urdf is the export of puma560.yaml; and the comparison catches a change.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <random>

#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Singularity.h"
#include "model/UrdfExport.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::VectorXd;

// max |a − b| / max(1, max |a|): relative to the quantity.
template <typename A, typename B>
double rel(const A& a, const B& b) {
    const Eigen::ArrayXXd x = a, y = b;
    return (x - y).abs().maxCoeff() / std::max(1.0, x.abs().maxCoeff());
}

// The largest difference between two models in what inspect prints (pose, J, J̇q̇, M, G, b,
// friction, Λ, μ, p, the singularity measures), each relative to the quantity, on `states`
// seeded states: the PUMA's regular ones (randomRegularQ: near a singularity Λ is known only to
// ε·cond(Λ), and two computations of it differ by that), any within 90 % of the joint ranges for
// the 7-joint arms.
double worstDifference(const RobotModel& a, const RobotModel& b, int states) {
    EXPECT_EQ(a.dof(), b.dof());
    const Plant pa(a), pb(b);
    OpSpaceData da(pa), db(pb);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0;
    for (int k = 0; k < states; ++k) {
        VectorXd q(a.dof()), dq(a.dof());
        if (a.dof() == 6) q = randomRegularQ(rng);
        for (int i = 0; i < a.dof(); ++i) {
            const Joint& j = a.joints[i];
            const double lo = std::isfinite(j.q_min) ? j.q_min : -M_PI;
            const double hi = std::isfinite(j.q_max) ? j.q_max : M_PI;
            if (a.dof() != 6) q[i] = 0.5 * (lo + hi) + 0.45 * (hi - lo) * u(rng);
            dq[i] = 1.5 * u(rng);
        }
        computeOperationalSpace(pa, realizedState(pa, q, dq), da);
        computeOperationalSpace(pb, realizedState(pb, q, dq), db);
        const SingularityReport sa = computeSingularities(da, 0.05);
        const SingularityReport sb = computeSingularities(db, 0.05);
        EXPECT_EQ(sa.names(), sb.names());
        for (double d :
             {rel(da.p_WT, db.p_WT), rel(da.R_WT, db.R_WT), rel(da.J, db.J),
              rel(da.Jdot_qdot, db.Jdot_qdot), rel(da.M, db.M), rel(da.G, db.G), rel(da.b, db.b),
              rel(pa.frictionTorque(dq), pb.frictionTorque(dq)), rel(da.Lambda, db.Lambda),
              rel(da.mu, db.mu), rel(da.p, db.p), std::abs(sa.sigma_min - sb.sigma_min),
              std::abs(sa.wrist - sb.wrist), std::abs(sa.elbow - sb.elbow),
              std::abs(sa.head - sb.head), std::abs(sa.sigma_scaled - sb.sigma_scaled)})
            worst = std::max(worst, d);
    }
    return worst;
}

// `model` exported into a fresh folder and loaded back through its overlay.
RobotModel roundTrip(const RobotModel& model, const std::string& name) {
    const std::string dir = tempDir("export_" + name);
    const UrdfExport e = exportUrdf(model, name + ".urdf");
    std::ofstream(dir + "/" + name + ".urdf") << e.urdf;
    std::ofstream(dir + "/" + name + "_urdf.yaml") << e.overlay;
    return loadModelFile(dir + "/" + name + "_urdf.yaml");
}

// URDF's R = Rz(yaw)·Ry(pitch)·Rx(roll), as urdfdom reads an rpy.
Matrix3d fromRpy(const Eigen::Vector3d& rpy) {
    return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

TEST(UrdfExport, RpyGivesBackTheRotationIncludingAtGimbalLock) {
    std::mt19937 rng(3);
    for (int k = 0; k < 200; ++k) {
        const Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d(randomVector(rng, 4, -1, 1)))
                               .normalized()
                               .toRotationMatrix();
        EXPECT_LT((fromRpy(rpyOf(R)) - R).cwiseAbs().maxCoeff(), 1e-14);
    }
    for (double pitch : {M_PI / 2, -M_PI / 2}) {
        const Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()))
                               .toRotationMatrix();
        EXPECT_LT((fromRpy(rpyOf(R)) - R).cwiseAbs().maxCoeff(), 1e-14) << "pitch " << pitch;
    }
}

TEST(UrdfExport, KitPumaLoadedBackIsTheSameArm) {
    const RobotModel kit = loadModelFile(kitModelPath());
    const RobotModel back = roundTrip(kit, "kit");
    EXPECT_EQ(back.geometry, Geometry::JointFrames);
    EXPECT_EQ(back.name, kit.name);
    EXPECT_EQ(back.chain_tip, "tool");
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(back.joints[i].name, kit.joints[i].name);
        EXPECT_EQ(back.joints[i].q_min, kit.joints[i].q_min);
        EXPECT_EQ(back.joints[i].q_max, kit.joints[i].q_max);
        EXPECT_EQ(back.joints[i].torque_limit, kit.joints[i].torque_limit);
        EXPECT_EQ(back.joints[i].velocity_limit, kit.joints[i].velocity_limit);
        EXPECT_EQ(back.joints[i].motor_inertia, kit.joints[i].motor_inertia);
        EXPECT_EQ(back.joints[i].friction.static_level, kit.joints[i].friction.static_level);
    }
    EXPECT_EQ(back.joint_stops.stiffness, kit.joint_stops.stiffness);
    EXPECT_EQ(back.friction_smoothing.stribeck_velocity, kit.friction_smoothing.stribeck_velocity);
    const double worst = worstDifference(kit, back, 32);
    ::testing::Test::RecordProperty("kit_roundtrip", sci(worst));
    EXPECT_LT(worst, 1e-12);
}

// Standard DH: each joint's X_ML is a fixed joint after it; Corke's tool has no body.
TEST(UrdfExport, CorkesStandardDhPumaLoadedBackIsTheSameArm) {
    const RobotModel corke = loadModelFile(corkeModelPath());
    const RobotModel back = roundTrip(corke, "corke");
    EXPECT_LT(worstDifference(corke, back, 32), 1e-12);
    const std::string urdf = exportUrdf(corke, "corke.urdf").urdf;
    EXPECT_NE(urdf.find("_dh\" type=\"fixed\""), std::string::npos);
}

TEST(UrdfExport, UrdfArmsLoadedBackAreTheSameArms) {
    for (const std::string& path : {fr3ModelPath(), iiwaModelPath()}) {
        const RobotModel arm = loadModelFile(path);
        EXPECT_LT(worstDifference(arm, roundTrip(arm, "arm"), 16), 1e-12) << path;
    }
}

// The comparison can fail: an export of a model with one link 0.1 % heavier is told apart.
TEST(UrdfExport, TheComparisonCatchesAChangedLink) {
    const RobotModel kit = loadModelFile(kitModelPath());
    RobotModel heavier = kit;
    heavier.joints[2].link.mass *= 1.001;
    heavier.realized = {};
    EXPECT_GT(worstDifference(kit, roundTrip(heavier, "heavier"), 8), 1e-5);
}

TEST(UrdfExport, RefusesWhatUrdfCannotSay) {
    RobotModel m = loadModelFile(iiwaModelPath());
    m.joints[1].name = m.joints[0].name;
    EXPECT_THROW(exportUrdf(m, "x.urdf"), ExportError);
    m = loadModelFile(iiwaModelPath());
    m.joints[2].frame.type = JointType::Prismatic;
    m.joints[2].q_min = -std::numeric_limits<double>::infinity();
    try {
        exportUrdf(m, "x.urdf");
        ADD_FAILURE() << "an unbounded prismatic joint was exported";
    } catch (const ExportError& e) {
        EXPECT_NE(std::string(e.what()).find(m.joints[2].name), std::string::npos) << e.what();
    }
}

// What `osclab inspect --json` prints for the YAML PUMA and the shipped URDF PUMA, number for
// number, on 8 seeded states.
TEST(UrdfExportCommand, ShippedPumaUrdfInspectsAsTheYamlPuma) {
    std::mt19937 rng(5);
    double worst = 0;
    for (int k = 0; k < 8; ++k) {
        const VectorXd q = randomRegularQ(rng), dq = randomVector(rng, 6, -1.5, 1.5);
        std::string state = "--q";
        for (int i = 0; i < 6; ++i) state += " " + std::to_string(q[i]);
        state += " --dq";
        for (int i = 0; i < 6; ++i) state += " " + std::to_string(dq[i]);
        state += " --ddq 0.1 -0.2 0.3 -0.4 0.5 -0.6 --orientation euler-zyz --json";
        const CommandResult yaml = runOsclab("inspect --model " + kitModelPath() + " " + state);
        const CommandResult urdf = runOsclab("inspect --model " + kitUrdfModelPath() + " " + state);
        ASSERT_EQ(yaml.code, 0) << yaml.err;
        ASSERT_EQ(urdf.code, 0) << urdf.err;
        // Every number in order (the texts share their layout, keys and names).
        auto numbers = [](const std::string& s) {
            std::vector<double> v;
            for (std::size_t i = 0; i < s.size();) {
                char* end = nullptr;
                const bool starts = std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '-';
                const double x = starts ? std::strtod(s.c_str() + i, &end) : 0.0;
                if (starts && end != s.c_str() + i) {
                    v.push_back(x);
                    i = static_cast<std::size_t>(end - s.c_str());
                } else {
                    ++i;
                }
            }
            return v;
        };
        const std::vector<double> a = numbers(yaml.out), b = numbers(urdf.out);
        ASSERT_EQ(a.size(), b.size());
        ASSERT_GT(a.size(), 200u);
        for (std::size_t i = 0; i < a.size(); ++i)
            worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
    }
    ::testing::Test::RecordProperty("inspect_kit_vs_urdf", sci(worst));
    EXPECT_LT(worst, 1e-12);
}

// data/models/puma560.urdf and puma560_urdf.yaml are what export-urdf writes today.
TEST(UrdfExportCommand, ShippedPumaUrdfIsTheExportOfTheYaml) {
    const std::string dir = tempDir("export_cmd");
    fs::copy_file(kitModelPath(), dir + "/puma560.yaml");
    const CommandResult r =
        runOsclab("export-urdf --model " + dir + "/puma560.yaml --out " + dir + "/puma560.urdf");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(readAll(dir + "/puma560.urdf"), readAll(dataDirectory() + "/models/puma560.urdf"));
    EXPECT_EQ(readAll(dir + "/puma560_urdf.yaml"), readAll(kitUrdfModelPath()));
}

TEST(UrdfExportCommand, BadArgumentsAreOneLineAndExit2) {
    const std::string dir = tempDir("export_bad");
    for (const std::string& args : std::vector<std::string>{
             "--out " + dir + "/x.txt", "--overlay " + kitModelPath() + " --out " + dir + "/a.urdf",
             "--out " + kitModelPath(), "--tip tool --out " + dir + "/b.urdf", "--model",
             "--frobnicate", "--model " + dir + "/missing.yaml --out " + dir + "/c.urdf"}) {
        const CommandResult r = runOsclab("export-urdf " + args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << args;
    }
    EXPECT_FALSE(fs::exists(dir + "/a.urdf"));
}

}  // namespace
}  // namespace osclab::testing
