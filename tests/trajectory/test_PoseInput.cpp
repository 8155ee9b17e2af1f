// Typed poses: degrees converted once, quaternions and matrices checked, every bad input named.
#include <gtest/gtest.h>

#include <sstream>

#include "support/CaseName.h"
#include "trajectory/PoseInput.h"

namespace osclab {
namespace {

TEST(PoseInput, DegreesBecomeRadians) {
    const TypedPose p = parseTypedPose(Representation::EulerZYZ, {.58, .1501, .43, 0, 90, 0}, true);
    EXPECT_EQ(p.representation, Representation::EulerZYZ);
    EXPECT_NEAR(p.x[4], M_PI / 2, 1e-15);
    // Rz(0) Ry(90°) Rz(0): the tool's z axis along base x.
    EXPECT_NEAR(p.R(0, 2), 1.0, 1e-15);
}

TEST(PoseInput, NearUnitQuaternionIsNormalizedWithWarning) {
    const TypedPose p =
        parseTypedPose(Representation::Quaternion, {.58, .135, .43, .71, 0, .71, 0}, true);
    EXPECT_NEAR(p.x.tail(4).norm(), 1.0, 1e-15);
    ASSERT_EQ(p.warnings.size(), 1u);
    EXPECT_NE(p.warnings[0].find("scaled to unit length"), std::string::npos);
    EXPECT_TRUE(
        parseTypedPose(Representation::Quaternion, {0, 0, 0, 1, 0, 0, 0}, true).warnings.empty());
}

TEST(PoseInput, AxisAngleIsPlannedAsQuaternion) {
    const TypedPose p = parseTypedPose(Representation::AxisAngle, {0, 0, 0, 0, 0, 2, 90}, true);
    EXPECT_EQ(p.representation, Representation::Quaternion);
    EXPECT_NEAR(p.x[3], std::cos(M_PI / 4), 1e-15);
    EXPECT_NEAR(p.x[6], std::sin(M_PI / 4), 1e-15);
}

struct Bad {
    Representation rep;
    std::vector<double> values;
    const char* message;
};

class PoseInputBad : public ::testing::TestWithParam<Bad> {};

TEST_P(PoseInputBad, OneClearMessage) {
    try {
        parseTypedPose(GetParam().rep, GetParam().values, true);
        FAIL();
    } catch (const PoseInputError& e) {
        EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    Table, PoseInputBad,
    ::testing::Values(
        Bad{Representation::Quaternion, {1, 2, 3, 1, 0, 0}, "(7 numbers), got 6"},
        Bad{Representation::EulerZYZ, {1, 2, 3, 1, 0, 0, 0}, "(6 numbers), got 7"},
        Bad{Representation::DirectionCosines, {0, 0, 0, 1, 0, 0}, "(12 numbers), got 6"},
        Bad{Representation::Quaternion, {0, 0, 0, 0, 0, 0, 0}, "length 0"},
        Bad{Representation::Quaternion, {0, 0, 0, 2, 0, 0, 0}, "length 2"},
        Bad{Representation::Quaternion, {0, 0, 0, 1, kNaN, 0, 0}, "value 5 is not a finite"},
        Bad{Representation::EulerZYZ, {0, kInf, 0, 0, 0, 0}, "value 2 is not a finite"},
        Bad{Representation::DirectionCosines,
            {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2},
            "not a rotation matrix"},
        Bad{Representation::DirectionCosines,
            {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1},
            "not a rotation matrix"},
        Bad{Representation::AxisAngle, {0, 0, 0, 0, 0, 0, 30}, "axis is zero"}),
    [](const ::testing::TestParamInfo<Bad>& param_info) {
        std::string values;
        for (const double v : param_info.param.values) {
            std::ostringstream o;
            o << v;
            values += " " + o.str();
        }
        return testing::caseName(representationName(param_info.param.rep) + values);
    });

}  // namespace
}  // namespace osclab
