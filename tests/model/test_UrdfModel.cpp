// Arms from URDF (src/model/UrdfModel.cpp): the shipped FR3 and iiwa against the poses, masses
// and centres of mass published with their parameters (../shared/reference/arms.md, section 4),
// fixed links merged exactly, branches frozen, the 7-joint arms simulated, and one line with
// exit code 2 for every broken file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/UrdfModel.h"
#include "shell/Shell.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// The whole arm's centre of mass at q, with the fixed link 0 (mass m0 at c0, base frame).
Vector3d centreOfMass(const RobotModel& m, const VectorXd& q, double m0, const Vector3d& c0) {
    const ChainPoses p = computeChainPoses(m, q);
    double mass = m0;
    Vector3d h = m0 * c0;
    for (int i = 0; i < m.dof(); ++i) {
        mass += m.joints[i].link.mass;
        h += m.joints[i].link.mass * (p.link[i] * m.joints[i].link.com);
    }
    return h / mass;
}

TEST(UrdfModel, Fr3HasThePublishedPosesMassAndCentreOfMass) {
    const RobotModel m = loadModelFile(fr3ModelPath());
    ASSERT_EQ(m.dof(), 7);
    EXPECT_EQ(m.geometry, Geometry::JointFrames);
    double moving = 0;
    for (const Joint& j : m.joints) moving += j.link.mass;
    EXPECT_NEAR(moving, 15.49480103, 1e-8);  // the sheet rounds to 8 decimals
    // arms.md 4.1: q = 0 and q_check.
    const ChainPoses zero = computeChainPoses(m, VectorXd::Zero(7));
    EXPECT_LT((zero.p_op - Vector3d(0.088, 0, 0.926)).norm(), 1e-9);
    EXPECT_LT((zero.link[6].translation() - Vector3d(0.088, 0, 1.033)).norm(), 1e-9);
    Matrix3d R0;
    R0 << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    EXPECT_LT((zero.tool.linear() - R0).cwiseAbs().maxCoeff(), 1e-12);
    VectorXd q(7);
    q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
    const ChainPoses check = computeChainPoses(m, q);
    EXPECT_LT((check.p_op - Vector3d(0.306890567, 0, 0.590282052)).norm(), 1e-9);
    Matrix3d R;
    R << 0.707107, -0.707107, 0, -0.707107, -0.707107, 0, 0, 0, -1;
    EXPECT_LT((check.tool.linear() - R).cwiseAbs().maxCoeff(), 1e-6);
    const Vector3d c0(-0.0172, 0.0004, 0.0745);
    EXPECT_LT(
        (centreOfMass(m, VectorXd::Zero(7), 2.3966, c0) - Vector3d(0.017773, 0.003710, 0.566101))
            .cwiseAbs()
            .maxCoeff(),
        1e-6);
    EXPECT_LT((centreOfMass(m, q, 2.3966, c0) - Vector3d(0.007433, 0.003687, 0.471788))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    // Limits and the URDF's <dynamics>.
    EXPECT_DOUBLE_EQ(m.joints[3].q_max, -0.1518);
    EXPECT_DOUBLE_EQ(m.joints[4].velocity_limit, 5.26);
    EXPECT_DOUBLE_EQ(m.joints[6].torque_limit, 12.0);
    EXPECT_DOUBLE_EQ(m.joints[0].friction.viscous, 0.003);
    EXPECT_DOUBLE_EQ(m.joints[0].friction.coulomb_pos, 0.2);
}

TEST(UrdfModel, IiwaHasThePublishedPosesMassCentreOfMassAndRotors) {
    const RobotModel m = loadModelFile(iiwaModelPath());
    ASSERT_EQ(m.dof(), 7);
    double moving = 0;
    for (const Joint& j : m.joints) moving += j.link.mass;
    EXPECT_NEAR(moving, 25.61, 1e-12);
    const ChainPoses zero = computeChainPoses(m, VectorXd::Zero(7));
    EXPECT_LT((zero.p_op - Vector3d(0, 0, 1.306)).norm(), 1e-9);
    EXPECT_LT((zero.tool.linear() - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    VectorXd q(7);
    q << 0, M_PI / 4, 0, -M_PI / 2, 0, M_PI / 4, 0;
    const ChainPoses check = computeChainPoses(m, q);
    EXPECT_LT((check.p_op - Vector3d(0.579827561, 0, 0.248142136)).norm(), 1e-9);
    Matrix3d R;
    R << -1, 0, 0, 0, 1, 0, 0, 0, -1;
    EXPECT_LT((check.tool.linear() - R).cwiseAbs().maxCoeff(), 1e-12);
    const Vector3d c0(-0.1, 0, 0.07);
    EXPECT_LT((centreOfMass(m, VectorXd::Zero(7), 5, c0) - Vector3d(-0.016408, 0.000233, 0.565447))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
    EXPECT_LT(
        (centreOfMass(m, q, 5, c0) - Vector3d(0.170551, 0.000233, 0.371685)).cwiseAbs().maxCoeff(),
        1e-6);
    // Reflected rotor inertia = rotor inertia × gear ratio² (the overlay's motors).
    EXPECT_NEAR(m.joints[0].motor_inertia, 0.0001321 * 160 * 160, 1e-12);
    EXPECT_NEAR(m.joints[4].motor_inertia, 0.0001321 * 100 * 100, 1e-12);
    EXPECT_NEAR(m.joints[6].motor_inertia, 0.0000454 * 160 * 160, 1e-12);
    EXPECT_DOUBLE_EQ(m.joints[2].friction.viscous, 0.5);
}

// A URDF text: a two-joint arm whose second link is split in two halves by a fixed joint (with
// rotated inertial frames), or whole. Merging must give the same dynamics.
std::string twoLinkArm(bool split, const std::string& extra = "") {
    std::ostringstream u;
    u << "<robot name='t'>\n<link name='base'/>\n"
         "<link name='a'><inertial><origin xyz='0.1 0 0' rpy='0.3 -0.2 0.5'/><mass value='2'/>"
         "<inertia ixx='0.02' ixy='0.001' ixz='0' iyy='0.03' iyz='0.002' "
         "izz='0.025'/></inertial></link>\n"
         "<joint name='j1' type='revolute'><parent link='base'/><child link='a'/>"
         "<origin xyz='0 0 0.3' rpy='0 0 0'/><axis xyz='0 0 1'/>"
         "<limit lower='-3' upper='3' effort='50' velocity='2'/></joint>\n";
    if (split) {
        // Two 1.5 kg point-ish halves at x = 0.1 and 0.3 of link b (plus their own inertias).
        u << "<link name='b'><inertial><origin xyz='0.1 0 0' rpy='0 0.4 0'/><mass value='1.5'/>"
             "<inertia ixx='0.004' ixy='0' ixz='0' iyy='0.005' iyz='0' "
             "izz='0.006'/></inertial></link>\n"
             "<link name='b2'><inertial><origin xyz='0.1 0 0' rpy='0.7 0 0'/><mass value='1.5'/>"
             "<inertia ixx='0.004' ixy='0' ixz='0' iyy='0.005' iyz='0' "
             "izz='0.006'/></inertial></link>\n"
             "<joint name='fix' type='fixed'><parent link='b'/><child link='b2'/>"
             "<origin xyz='0.2 0 0' rpy='0 0 0'/></joint>\n";
    } else {
        // The same body written as one: m = 3 at x = 0.2; I = R1 I1 R1ᵀ + R2 I2 R2ᵀ + 2·1.5·0.1²
        // about y and z (built by the test from the same pieces).
        u << "<link name='b'>" << extra << "</link>\n";
    }
    u << "<joint name='j2' type='revolute'><parent link='a'/><child link='b'/>"
         "<origin xyz='0.4 0 0' rpy='1.5707963267948966 0 0'/><axis xyz='0 1 1'/>"
         "<limit lower='-3' upper='3' effort='50' velocity='2'/></joint>\n</robot>\n";
    return u.str();
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

TEST(UrdfModel, FixedLinksMergeExactly) {
    const std::string dir = tempDir("urdf_merge");
    // The whole link b, from the two halves by hand.
    auto rot = [](double r, double p, double y) {
        return (Eigen::AngleAxisd(y, Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Vector3d::UnitY()) *
                Eigen::AngleAxisd(r, Vector3d::UnitX()))
            .toRotationMatrix();
    };
    const Matrix3d I = Vector3d(0.004, 0.005, 0.006).asDiagonal();
    Matrix3d whole = rot(0, 0.4, 0) * I * rot(0, 0.4, 0).transpose() +
                     rot(0.7, 0, 0) * I * rot(0.7, 0, 0).transpose();
    whole(1, 1) += 2 * 1.5 * 0.01;
    whole(2, 2) += 2 * 1.5 * 0.01;
    char inertial[400];
    std::snprintf(inertial, sizeof inertial,
                  "<inertial><origin xyz='0.2 0 0' rpy='0 0 0'/><mass value='3'/><inertia "
                  "ixx='%.17g' ixy='%.17g' ixz='%.17g' iyy='%.17g' iyz='%.17g' izz='%.17g'/>"
                  "</inertial>",
                  whole(0, 0), whole(0, 1), whole(0, 2), whole(1, 1), whole(1, 2), whole(2, 2));
    const RobotModel split = loadModelFile(writeFile(dir, "split.urdf", twoLinkArm(true)));
    const RobotModel one = loadModelFile(writeFile(dir, "one.urdf", twoLinkArm(false, inertial)));
    ASSERT_EQ(split.dof(), 2);
    EXPECT_NEAR(split.joints[1].link.mass, 3.0, 1e-15);
    EXPECT_LT((split.joints[1].link.com - Vector3d(0.2, 0, 0)).norm(), 1e-15);
    EXPECT_LT((split.joints[1].link.inertia_com - whole).cwiseAbs().maxCoeff(), 1e-15);
    const Plant a(split), b(one);
    OpSpaceData da(a), db(b);
    std::mt19937 rng(3);
    for (int k = 0; k < 8; ++k) {
        const VectorXd q = randomVector(rng, 2, -2, 2), dq = randomVector(rng, 2, -2, 2);
        computeJointSpaceDynamics(a, q, dq, da);
        computeJointSpaceDynamics(b, q, dq, db);
        EXPECT_LT((da.M - db.M).cwiseAbs().maxCoeff(), 1e-14);
        EXPECT_LT((da.b - db.b).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((da.G - db.G).cwiseAbs().maxCoeff(), 1e-13);
    }
    // The axis (0 1 1) is normalized.
    EXPECT_NEAR(split.joints[1].frame.axis.norm(), 1.0, 1e-15);
}

TEST(UrdfModel, ABranchIsFrozenAndMergedWithAWarning) {
    const std::string dir = tempDir("urdf_branch");
    std::string text = twoLinkArm(true);
    text.insert(text.find("</robot>"),
                "<link name='finger'><inertial><origin xyz='0 0 0'/><mass value='0.5'/>"
                "<inertia ixx='0.001' ixy='0' ixz='0' iyy='0.001' iyz='0' izz='0.001'/>"
                "</inertial></link>\n<joint name='slide' type='prismatic'><parent link='b'/>"
                "<child link='finger'/><origin xyz='0 0.1 0'/><axis xyz='0 1 0'/>"
                "<limit lower='0.01' upper='0.04' effort='10' velocity='0.1'/></joint>\n");
    // Two leaves now (b2 and finger): the tip must be named.
    try {
        loadModelFile(writeFile(dir, "branch.urdf", text));
        FAIL() << "no throw";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("2 leaves (b2, finger)"), std::string::npos)
            << e.what();
    }
    const RobotModel m = loadUrdfChain(dir + "/branch.urdf", {"", "b2"});
    EXPECT_NEAR(m.joints[1].link.mass, 3.5, 1e-15);
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("<joint name='slide'> is off the chain: frozen at q = 0.01"),
              std::string::npos)
        << m.warnings[0];
    // The finger frozen at 0.01 m (its lower limit), 0.1 + 0.01 along y of b.
    const Vector3d c = (3.0 * Vector3d(0.2, 0, 0) + 0.5 * Vector3d(0, 0.11, 0)) / 3.5;
    EXPECT_LT((m.joints[1].link.com - c).norm(), 1e-15);
}

TEST(UrdfModel, ASevenJointArmFloatsConservingEnergyAndHoldsInJointSpace) {
    for (const std::string& path : {fr3ModelPath(), iiwaModelPath()}) {
        SimulationOptions o;
        o.accuracy = 1e-8;
        Simulation sim(loadModelFile(path), o);
        VectorXd q(7);
        q << 0.2, -0.5, 0.3, -2.0, 0.4, 1.6, 0.5;
        sim.setConfiguration(q);  // under float
        const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
        sim.advance(5.0);
        const double E1 = sim.kineticEnergy() + sim.potentialEnergy();
        EXPECT_LT(std::abs(E1 - E0), 1e-6 * std::abs(E0)) << path << " E0 = " << E0;
        EXPECT_GT((sim.plant().q(sim.state()) - q).norm(), 0.5) << "it fell";
    }
}

TEST(UrdfModel, AFrankaRunWritesACompleteSevenJointGatherFile) {
    const std::string dir = tempDir("urdf_run");
    std::ofstream(dir + "/s.osc") << "setq 0 -45 0 -135 0 90 45\njhold\nstartgather g.csv 100\n"
                                     "jgoto 10 -40 5 -120 5 95 40\nwait 2\nstopgather\njpos\n";
    const CommandResult r =
        runOsclab("run " + dir + "/s.osc --model " + fr3ModelPath() + " --out " + dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const GatherFile g(dir + "/g.csv");
    EXPECT_EQ(g.joints(), 7);
    EXPECT_EQ(g.size(), 201u);
    // jgoto reached its goal and held it (deg on stdout).
    std::istringstream last(r.out);
    VectorXd got(7);
    for (int i = 0; i < 7; ++i) last >> got[i];
    VectorXd goal(7);
    goal << 10, -40, 5, -120, 5, 95, 40;
    EXPECT_LT((got - goal).cwiseAbs().maxCoeff(), 0.1) << r.out;
}

// --base and --tip choose the chain on the command line, over the model file's: a 5-joint FR3
// (joints 6 and 7 frozen) through inspect and run; the sidecar records the chain, and view
// finds the same arm from it without being told.
TEST(UrdfModel, TheChainChosenOnTheCommandLineRunsAndIsRecorded) {
    const std::string dir = tempDir("urdf_chain");
    const CommandResult five =
        runOsclab("inspect --model " + fr3ModelPath() + " --tip fr3_link5 --q 0 0 0 -1.5 0 --json");
    ASSERT_EQ(five.code, 0) << five.err;
    EXPECT_NE(five.err.find("fr3_joint6"), std::string::npos) << "the frozen joint is named";
    const CommandResult seven =
        runOsclab("inspect --model " + fr3ModelPath() + " --tip fr3_link5 --q 0 0 0 -1.5 0 0.5 0");
    EXPECT_EQ(seven.code, 2);
    EXPECT_NE(seven.err.find("expected 5 numbers"), std::string::npos) << seven.err;
    const CommandResult base =
        runOsclab("inspect --model " + fr3ModelPath() + " --base fr3_link2 --q 0 -1.5 0 1.5 0.7");
    EXPECT_EQ(base.code, 0) << base.err;

    std::ofstream(dir + "/s.osc") << "setq 0 -45 0 -135 0\njhold\nstartgather g.csv 100\n"
                                     "jgoto 10 -40 5 -120 5\nwait 1\nstopgather\n";
    const CommandResult r = runOsclab("run " + dir + "/s.osc --model " + fr3ModelPath() +
                                      " --tip fr3_link5 --out " + dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(GatherFile(dir + "/g.csv").joints(), 5);
    const SidecarModel side = sidecarModel(dir + "/g.csv");
    EXPECT_EQ(side.path, fr3ModelPath());
    EXPECT_EQ(side.chain.base, "base");
    EXPECT_EQ(side.chain.tip, "fr3_link5");
    const CommandResult v = runOsclab("view " + dir + "/g.csv --out " + dir + "/v.html");
    EXPECT_EQ(v.code, 0) << v.err;

    // A DH model has no chain to choose: one line, exit 2.
    const CommandResult dh = runOsclab("inspect --tip tool --q 0 0 0 0 0 0");
    EXPECT_EQ(dh.code, 2);
    EXPECT_EQ(std::count(dh.err.begin(), dh.err.end(), '\n'), 1) << dh.err;
    EXPECT_NE(dh.err.find("DH table"), std::string::npos) << dh.err;
}

// Broken URDF files: one line naming the file and the element, exit code 2, from any command.
struct BadUrdf {
    const char* name;
    const char* from;  // replaced in twoLinkArm(true) ("" : the whole file becomes `to`)
    const char* to;
    const char* says;
};

class BrokenUrdf : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(BrokenUrdf, OneLineExitTwo) {
    const BadUrdf& c = GetParam();
    std::string text = twoLinkArm(true);
    if (std::string(c.from).empty()) {
        text = c.to;
    } else {
        const std::size_t at = text.find(c.from);
        ASSERT_NE(at, std::string::npos) << c.from;
        text.replace(at, std::string(c.from).size(), c.to);
    }
    const std::string dir = tempDir(std::string("urdf_bad_") + c.name);
    const std::string path = writeFile(dir, "arm.urdf", text);
    const CommandResult r = runOsclab("inspect --model " + path + " --q 0 0");
    EXPECT_EQ(r.code, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
}

const BadUrdf kBadUrdf[] = {
    {"Empty", "", "", "the XML"},
    {"XmlSyntax", "<link name='a'>", "<link name='a'", "the XML"},
    {"NotUrdf", "", "<html><body/></html>", "the XML"},
    {"NoMassAtAll", "",
     "<robot name='t'><link name='base'/><link name='a'/><joint name='j1' type='revolute'>"
     "<parent link='base'/><child link='a'/><axis xyz='0 0 1'/>"
     "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>",
     "no link that moves has mass"},
    {"NegativeMass", "<mass value='2'/>", "<mass value='-2'/>",
     "line 3: <mass value='-2'>: value: must be >= 0, got -2"},
    {"NotPositiveDefinite", "ixx='0.02' ixy='0.001'", "ixx='-0.02' ixy='0.001'",
     "is not positive semi-definite"},
    {"UnknownJointType", "type='revolute'>", "type='spherical'>", "j1"},
    {"Loop", "<joint name='fix'",
     "<joint name='loop' type='fixed'><parent link='b2'/><child "
     "link='a'/></joint>\n<joint name='fix'",
     "is the child of two joints"},
    {"Mimic", "<axis xyz='0 1 1'/>", "<axis xyz='0 1 1'/><mimic joint='j1'/>", "mimic"},
    {"NotANumber", "xyz='0.4 0 0'", "xyz='nan 0 0'",
     "line 8: <origin xyz='nan 0 0'>: xyz: 'nan' is not a finite number"},
    // Numbers urdfdom reads as 0 (issue 26): each parsed whole, with the line, element, attribute.
    {"MassWithUnit", "<mass value='2'/>", "<mass value='1.5kg'/>",
     "line 3: <mass value='1.5kg'>: value: '1.5kg' is not a number"},
    {"MassAbc", "<mass value='2'/>", "<mass value='abc'/>", "value: 'abc' is not a number"},
    {"MassEmpty", "<mass value='2'/>", "<mass value=''/>", "value: expected a number, got 0"},
    {"MassHex", "<mass value='2'/>", "<mass value='0x10'/>", "value: '0x10' is not a number"},
    {"MassSuffix", "<mass value='2'/>", "<mass value='0.0l'/>", "value: '0.0l' is not a number"},
    {"NanEntity", "<mass value='2'/>", "<mass value='&#110;an'/>",
     "value: 'nan' is not a finite number"},
    {"TwoNumbersForThree", "xyz='0.4 0 0'", "xyz='0.4 0'", "xyz: expected 3 numbers, got 2"},
    {"InertiaWord", "ixx='0.02'", "ixx='big'", "<inertia ixx='big'>: ixx: 'big' is not a number"},
    {"EffortWord", "effort='50' velocity='2'/></joint>\n</robot>",
     "effort='fifty' velocity='2'/></joint>\n</robot>", "effort: 'fifty' is not a number"},
    // The magnitudes table of the YAML models.
    {"FarOrigin", "xyz='0.4 0 0'", "xyz='0 0 1e300'",
     "line 8: <origin xyz='0 0 1e300'>: xyz: must be within +-10 m, got 1e+300"},
    {"HugeMass", "<mass value='2'/>", "<mass value='1e300'/>",
     "value: must be within +-10000 kg, got 1e+300"},
    {"SubnormalMass", "<mass value='2'/>", "<mass value='4.9e-324'/>",
     "value: is 0 or at least 1e-09 kg, got 4.94066e-324"},
    {"HugeInertia", "izz='0.025'", "izz='1e9'", "izz: must be within +-10000 kg m^2, got 1e+09"},
    {"HugeLimit", "lower='-3' upper='3' effort='50' velocity='2'/></joint>\n</robot>",
     "lower='-3' upper='300' effort='50' velocity='2'/></joint>\n</robot>",
     "upper: must be within +-12.5664 rad, got 300"},
    {"HugeEffort", "effort='50' velocity='2'/></joint>\n</robot>",
     "effort='1e9' velocity='2'/></joint>\n</robot>", "effort: must be within +-1e+06"},
    {"HugeRpy", "rpy='0.3 -0.2 0.5'", "rpy='0.3 -0.2 1e20'", "rpy: must be within +-12.5664 rad"},
    {"OutOfRange", "<mass value='2'/>", "<mass value='1e999'/>",
     "'1e999' is out of a double's range"},
    {"ZeroAxis", "<axis xyz='0 1 1'/>", "<axis xyz='0 0 0'/>", "<axis>: is zero"},
    {"Floating", "type='revolute'><parent link='base'/>", "type='floating'><parent link='base'/>",
     "floating"},
    {"LimitsReversed", "lower='-3' upper='3' effort='50' velocity='2'/></joint>\n</robot>",
     "lower='3' upper='-3' effort='50' velocity='2'/></joint>\n</robot>",
     "lower must be below upper"},
    {"NegativeEffort", "effort='50' velocity='2'/></joint>\n</robot>",
     "effort='-50' velocity='2'/></joint>\n</robot>", "effort: must be >= 0, got -50"},
    {"TwoLeaves", "</robot>",
     "<link name='c'/><joint name='jc' type='fixed'><parent link='a'/><child link='c'/></joint>"
     "</robot>",
     "name the tip link"},
    {"NoMovingJoint", "",
     "<robot name='t'><link name='base'/><link name='a'><inertial><mass value='1'/><inertia "
     "ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link><joint name='j1' "
     "type='fixed'><parent link='base'/><child link='a'/></joint></robot>",
     "has no revolute, continuous or prismatic joint"},
    {"InfiniteAngle", "<inertial><origin xyz='0.1 0 0' rpy='0.3 -0.2 0.5'/>",
     "<inertial><origin xyz='0.1 0 0' rpy='0.3 -0.2 inf'/>",
     "line 3: <origin rpy='0.3 -0.2 inf'>: rpy: 'inf' is not a finite"},
};

INSTANTIATE_TEST_SUITE_P(Table, BrokenUrdf, ::testing::ValuesIn(kBadUrdf),
                         [](const ::testing::TestParamInfo<BadUrdf>& i) { return i.param.name; });

// A chain of `n` continuous joints, each link 1 kg.
std::string longChain(int n) {
    std::ostringstream u;
    u << "<robot name='long'>\n<link name='l0'/>\n";
    for (int i = 1; i <= n; ++i)
        u << "<link name='l" << i << "'><inertial><mass value='1'/><inertia ixx='0.01' ixy='0' "
          << "ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>\n<joint name='j" << i
          << "' type='continuous'><parent link='l" << i - 1 << "'/><child link='l" << i
          << "'/><origin xyz='0 0 0.01'/><axis xyz='0 0 1'/></joint>\n";
    return u.str() + "</robot>\n";
}

// Depth and size are bounded before any XML parser reads the file (50000 nested elements
// overflowed tinyxml's stack: exit 139; 2000 joints loaded in 81 s), one line each, exit 2.
TEST(UrdfModel, DepthAndSizeAreBoundedBeforeParsing) {
    const std::string dir = tempDir("urdf_size");
    std::string deep = "<robot name='t'>";
    for (int i = 0; i < 50000; ++i) deep += "<a>";
    for (int i = 0; i < 50000; ++i) deep += "</a>";
    deep += "</robot>\n";
    const std::pair<std::string, std::string> cases[] = {
        {deep, "line 1: elements nested more than 64 deep"},
        {longChain(2000), "more than 256 <joint> elements"},
        {longChain(100), "the chain: has 100 moving joints; osclab takes up to 64"},
    };
    int k = 0;
    for (const auto& [text, says] : cases) {
        const std::string path = writeFile(dir, "big" + std::to_string(k++) + ".urdf", text);
        const CommandResult r = runOsclab("inspect --model " + path + " --q 0");
        EXPECT_EQ(r.code, 2) << says << ": " << r.err.substr(0, 300);
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err.substr(0, 300);
        EXPECT_NE(r.err.find(says), std::string::npos) << r.err.substr(0, 300);
    }
    // 64 moving joints still load.
    EXPECT_EQ(loadModelFile(writeFile(dir, "ok.urdf", longChain(64))).joints.size(), 64u);
}

// A base or tip that is not a link, or a tip not below the base, from the overlay.
TEST(UrdfModel, BaseAndTipMustBeLinksOnOnePath) {
    const std::string dir = tempDir("urdf_chain");
    writeFile(dir, "arm.urdf", twoLinkArm(true));
    for (const auto& [keys, says] : std::vector<std::pair<std::string, std::string>>{
             {"tip: nowhere", "tip 'nowhere': is not a link of the file"},
             {"base: nowhere", "base 'nowhere': is not a link of the file"},
             {"base: b\ntip: a", "tip 'a': is not below the base 'b'"}}) {
        const std::string path = writeFile(dir, "m.yaml", "urdf: arm.urdf\n" + keys + "\n");
        try {
            loadModelFile(path);
            ADD_FAILURE() << keys;
        } catch (const ModelError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace osclab::testing
