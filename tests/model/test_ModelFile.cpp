// Loading model files: the shipped ones load with the values of the reference table, and every
// kind of broken file gets one message naming the file, the line, the key and what is wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

TEST(ModelFile, KitModelHasTheTableValues) {
    const RobotModel m = loadModelFile(kitModelPath());
    ASSERT_EQ(m.dof(), 6);
    EXPECT_EQ(m.convention, DhConvention::Modified);
    EXPECT_DOUBLE_EQ(m.joints[1].dh.alpha, -M_PI / 2);
    EXPECT_DOUBLE_EQ(m.joints[1].dh.d, 0.2435);
    EXPECT_DOUBLE_EQ(m.joints[2].dh.a, 0.4318);
    EXPECT_DOUBLE_EQ(m.joints[2].dh.d, -0.0934);
    EXPECT_DOUBLE_EQ(m.joints[3].dh.a, -0.0203);
    EXPECT_DOUBLE_EQ(m.joints[3].dh.d, 0.4331);
    EXPECT_DOUBLE_EQ(m.joints[0].link.mass, 34.40);
    EXPECT_DOUBLE_EQ(m.joints[2].link.inertia_com(2, 2), 0.212);
    EXPECT_DOUBLE_EQ(m.joints[1].link.com.x(), 0.068);
    const double motor[6] = {1.140, 4.710, 0.830, 0.200, 0.179, 0.193};
    const double torque[6] = {97.6, 186.4, 89.4, 24.2, 20.1, 21.3};
    for (int i = 0; i < 6; ++i) {
        EXPECT_DOUBLE_EQ(m.joints[i].motor_inertia, motor[i]);
        EXPECT_DOUBLE_EQ(m.joints[i].torque_limit, torque[i]);
    }
    EXPECT_DOUBLE_EQ(m.joints[0].friction.viscous, 10.0);
    EXPECT_DOUBLE_EQ(m.joints[0].friction.coulomb_neg, 2.5);
    EXPECT_DOUBLE_EQ(m.joints[0].friction.static_level, 5.0);
    EXPECT_DOUBLE_EQ(m.joints[5].q_max, 4.6425718888);
    EXPECT_TRUE(m.tool.has_body);
    EXPECT_DOUBLE_EQ(m.tool.T_last_tool(2, 3), 0.06);
    EXPECT_DOUBLE_EQ(m.tool.p_tool_op.z(), 0.1);
    // Links 1 and 3 are not realizable as printed: one warning each, naming the joint.
    ASSERT_EQ(m.warnings.size(), 2u);
    EXPECT_NE(m.warnings[0].find("joint 1"), std::string::npos);
    EXPECT_NE(m.warnings[1].find("joint 3"), std::string::npos);
}

TEST(ModelFile, CorkeModelReflectsMotorSideData) {
    const RobotModel m = loadModelFile(corkeModelPath());
    ASSERT_EQ(m.dof(), 6);
    EXPECT_EQ(m.convention, DhConvention::Standard);
    // Reflected inertia Jm·G², link-side viscous B·G², Coulomb |G|·Tc.
    EXPECT_NEAR(m.joints[0].motor_inertia, 200e-6 * 62.6111 * 62.6111, 1e-15);
    EXPECT_NEAR(m.joints[1].friction.viscous, 0.817e-3 * 107.815 * 107.815, 1e-12);
    EXPECT_NEAR(m.joints[0].friction.coulomb_pos, 0.395 * 62.6111, 1e-12);
    EXPECT_NEAR(m.joints[0].friction.coulomb_neg, 0.435 * 62.6111, 1e-12);
    EXPECT_NEAR(m.joints[1].q_max, 225 * M_PI / 180, 1e-15);
    EXPECT_FALSE(m.tool.has_body);
}

struct BrokenCase {
    const char* name;
    const char* find;     // text in the kit model file to replace
    const char* replace;  // its replacement
    const char* key;      // expected in the message
    const char* what;     // expected in the message
};

class BrokenModel : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenModel, GivesOneClearMessage) {
    const BrokenCase& c = GetParam();
    std::string text = readAll(kitModelPath());
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.find;
    text.replace(at, std::string(c.find).size(), c.replace);
    try {
        parseModelText(text, "broken.yaml");
        FAIL() << "no error for " << c.name;
    } catch (const ModelError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("broken.yaml:", 0), 0u) << msg;  // file first, then the line
        EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    }
}

const BrokenCase kBroken[] = {
    {"MissingKey", "      mass: 17.40\n", "", "joints[1].link.mass", "missing key"},
    {"WrongType", "mass: 6.04", "mass: heavy", "joints[2].link.mass", "expected a number"},
    {"WrongCount", "com: [0, 0, -0.019]", "com: [0, -0.019]", "joints[3].link.com",
     "expected a list of 3 numbers, got 2"},
    {"NotFinite", "mass: 0.34", "mass: inf", "joints[4].link.mass", "must be finite"},
    {"NotANumber", "d: 0.4331", "d: nan", "joints[3].dh.d", "must be finite"},
    {"NegativeMass", "mass: 34.40", "mass: -34.40", "joints[0].link.mass", "must be >= 0"},
    {"NegativePrincipalMoment", "{xx: 0.0018, yy: 0.0018, zz: 0.0013}",
     "{xx: -0.0018, yy: 0.0018, zz: 0.0013}", "joints[3].link.inertia",
     "negative principal moment"},
    {"UnrealizableAcrossAxis", "{xx: 0.0018, yy: 0.0018, zz: 0.0013}",
     "{xx: 0.0100, yy: 0.0018, zz: 0.0013}", "joints[3].link.inertia", "cannot make it"},
    {"UnknownConvention", "convention: modified", "convention: craig", "convention",
     "unknown convention 'craig'"},
    {"UnknownKey", "mass: 0.82", "mas: 0.82", "joints[3].link.mas", "unknown key"},
    {"NotYaml", "joints:\n", "joints: [\n", "", "not valid YAML"},
    {"EmptyJoints", "joints:\n", "joints: []\nx:\n", "", "unknown key"},
    {"LimitsReversed", "q_min: -0.6981311111, q_max: 4.1887866666",
     "q_min: 4.1887866666, q_max: -0.6981311111", "joints[2].limits", "q_min must be below"},
    {"BothMotorForms", "motor: {reflected_inertia: 0.200}",
     "motor: {reflected_inertia: 0.2, rotor_inertia: 1e-4, gear_ratio: 50}", "joints[3].motor",
     "not both"},
    {"MotorFrictionWithoutGear", "friction: {side: link, viscous: 0.5, coulomb: 0.1, static: 0.2}",
     "friction: {side: motor, viscous: 0.5}", "joints[4].friction.side", "gear_ratio"},
    {"BadAngle", "alpha: -pi/2, a: 0, d: 0.2435", "alpha: -pie/2, a: 0, d: 0.2435",
     "joints[1].dh.alpha", "got '-pie/2'"},
    {"NegativeTorqueLimit", "torque: 97.6", "torque: -97.6", "joints[0].limits.torque",
     "must be > 0"},
    // Issue 13: what YAML keeps silently, and values no arm has (before Simbody sees them).
    {"DuplicateKey", "      mass: 6.04\n", "      mass: 6.04\n      mass: -6.04\n",
     "joints[2].link.mass", "duplicate key (also at line 38)"},
    {"NullValue", "alpha: pi/2, a: 0, d: 0, theta_offset: 0}\n    link:\n      mass: 0.09",
     "alpha: pi/2, a: 0, d: 0, theta_offset: ~}\n    link:\n      mass: 0.09",
     "joints[5].dh.theta_offset", "has no value"},
    {"NullSection", "    motor: {reflected_inertia: 0.193}", "    motor: ~", "joints[5].motor",
     "has no value"},
    // A quoted key with a line break in it: the message stays one line (the fuzzer, seed 1).
    {"KeyWithALineBreak", "      mass: 6.04\n", "      mass: 6.04\n      \"ma\\nss\": 1\n",
     "joints[2].link.ma\\nss", "unknown key"},
    {"HugeMass", "mass: 6.04", "mass: 1e308", "joints[2].link.mass",
     "must be within +-10000 kg, got 1e+308"},
    // Issue 26: a subnormal mass made Simbody's inertia per unit mass a NaN.
    {"SubnormalMass", "mass: 6.04", "mass: 4.9e-324", "joints[2].link.mass",
     "is 0 or at least 1e-09 kg, got 4.94066e-324"},
    {"HugeCom", "com: [0, 0, -0.019]", "com: [0, 0, 1e308]", "joints[3].link.com[2]",
     "must be within +-10 m"},
    {"HugeInertia", "{xx: 0.00015, yy: 0.00015, zz: 0.00004}", "{xx: 1e308, yy: 1e308, zz: 1e308}",
     "joints[5].link.inertia.xx", "must be within +-10000 kg m^2"},
    {"HugeGearRatio", "motor: {reflected_inertia: 0.193}",
     "motor: {rotor_inertia: 1e-4, gear_ratio: -1e308}", "joints[5].motor.gear_ratio",
     "must be within +-10000, got -1e+308"},
    {"HugeOperationalPoint", "operational_point: [0, 0, 0.1]", "operational_point: [0, 0, 1e300]",
     "end_effector.operational_point[2]", "must be within +-10 m"},
    {"HugeLength", "d: 0.4331", "d: 1e300", "joints[3].dh.d", "must be within +-10 m"},
    {"HugeTorqueLimit", "torque: 97.6", "torque: 1e300", "joints[0].limits.torque",
     "must be within +-1e+06 N m"},
    {"ToolNegativeMoment", "inertia: {xx: 0.01, yy: 0.01, zz: 0.02}",
     "inertia: {xx: 0.01, yy: 0.01, zz: -0.02}", "end_effector.inertia",
     "not the inertia of a rigid body"},
    {"ToolTriangle", "inertia: {xx: 0.01, yy: 0.01, zz: 0.02}",
     "inertia: {xx: 0.01, yy: 0.01, zz: 0.05}", "end_effector.inertia",
     "not the inertia of a rigid body"},
    {"MasslessToolWithInertia", "  mass: 0.20\n", "  mass: 0\n", "end_effector.inertia",
     "a body of mass 0 has no inertia"},
};

INSTANTIATE_TEST_SUITE_P(Table, BrokenModel, ::testing::ValuesIn(kBroken),
                         [](const ::testing::TestParamInfo<BrokenCase>& param_info) {
                             return std::string(param_info.param.name);
                         });

// A byte-order mark (an editor's) does not hide the first key; a folder is named as such.
TEST(ModelFile, ByteOrderMarkAndFolder) {
    const std::string text = "\xEF\xBB\xBF" + readAll(kitModelPath());
    EXPECT_EQ(parseModelText(text, "bom.yaml").dof(), 6);
    try {
        loadModelFile(dataDirectory());
        FAIL() << "a folder loaded";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("is a folder, not a model file"), std::string::npos)
            << e.what();
    }
}

TEST(ModelFile, MessageCarriesTheLineNumber) {
    std::string text = readAll(kitModelPath());
    const auto at = text.find("mass: 6.04");
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    text.replace(at, 10, "mass: -1");
    try {
        parseModelText(text, "m.yaml");
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("m.yaml:" + std::to_string(line) + ":", 0), 0u)
            << e.what();
    }
}

TEST(ModelFile, MissingFile) { EXPECT_THROW(loadModelFile("/nonexistent/model.yaml"), ModelError); }

TEST(ModelFile, AngleForms) {
    std::string text = readAll(kitModelPath());
    const auto at = text.find("alpha: -pi/2, a: 0, d: 0.2435");
    text.replace(at, 12, "alpha: -90 deg");
    EXPECT_DOUBLE_EQ(parseModelText(text, "x").joints[1].dh.alpha, -M_PI / 2);
}

}  // namespace
}  // namespace osclab::testing
