// `osclab inspect` as a user runs it: the JSON has exactly the documented keys and the right
// numbers; bad input gets one message on stderr, nothing on stdout, and exit code 2.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "support/CaseName.h"
#include "support/RunCommand.h"
#include "trajectory/Orientation.h"

namespace {

using Result = osclab::testing::CommandResult;

using osclab::testing::runOsclab;

// Top-level keys of a JSON object (strings at depth 1 followed by ':').
std::set<std::string> topLevelKeys(const std::string& json) {
    std::set<std::string> keys;
    int depth = 0;
    for (std::size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (c == '{' || c == '[') ++depth;
        if (c == '}' || c == ']') --depth;
        if (c == '"') {
            const std::size_t end = json.find('"', i + 1);
            const std::string s = json.substr(i + 1, end - i - 1);
            std::size_t k = end + 1;
            while (k < json.size() && json[k] == ' ') ++k;
            if (depth == 1 && k < json.size() && json[k] == ':') keys.insert(s);
            i = end;
        }
    }
    return keys;
}

// The numbers of the array value of `key`, flattened.
std::vector<double> numbers(const std::string& json, const std::string& key) {
    std::size_t at = json.find("\"" + key + "\": ");
    at += key.size() + 4;
    std::vector<double> out;
    int depth = 0;
    for (std::size_t i = at; i < json.size(); ++i) {
        if (json[i] == '[') ++depth;
        if (json[i] == ']' && --depth == 0) break;
        if (std::isdigit(json[i]) || json[i] == '-') {
            std::size_t used = 0;
            out.push_back(std::stod(json.substr(i), &used));
            i += used - 1;
        }
    }
    return out;
}

TEST(Inspect, JsonHasExactlyTheDocumentedKeys) {
    const Result r = runOsclab("inspect --q 0.1 -0.2 0.3 0.4 0.5 0.6 --dq 1 2 3 4 5 6 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::set<std::string> expected = {
        "q",         "dq", "ddq",       "position",  "rotation",      "quaternion", "J",
        "Jdot_qdot", "M",  "G",         "b",         "tau",           "friction",   "Lambda",
        "mu",        "p",  "sigma_min", "condition", "singularities", "singular"};
    EXPECT_EQ(topLevelKeys(r.out), expected);
    EXPECT_EQ(numbers(r.out, "J").size(), 36u);
    EXPECT_EQ(numbers(r.out, "M").size(), 36u);
}

// --orientation adds θ, E_o and E⁺_o (the lab's g_E and g_Einverse) at the tip's orientation:
// θ is the rotation in that representation, and E⁺_o E_o = 1 (3×3) wherever E_o exists; at a
// singularity of the representation E is null and E⁺_o is still given.
TEST(Inspect, OrientationGivesThetaEAndEplus) {
    for (const std::string rep : {"quaternion", "euler-zyz", "euler-zxz", "rpy", "rotvec", "dcm"}) {
        const Result r =
            runOsclab("inspect --q 0.1 -0.2 0.3 0.4 0.5 0.6 --json --orientation " + rep);
        ASSERT_EQ(r.code, 0) << rep << ": " << r.err;
        const osclab::Representation R = osclab::parseRepresentation(rep);
        const int k = osclab::parameterCount(R);
        const std::vector<double> theta = numbers(r.out, "theta"), E = numbers(r.out, "E"),
                                  Ep = numbers(r.out, "Eplus"), rot = numbers(r.out, "rotation");
        ASSERT_EQ(static_cast<int>(theta.size()), k) << rep;
        ASSERT_EQ(static_cast<int>(E.size()), 3 * k) << rep;
        ASSERT_EQ(static_cast<int>(Ep.size()), 3 * k) << rep;
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rm(rot.data());
        osclab::OrientationParams th(k);
        for (int i = 0; i < k; ++i) th[i] = theta[static_cast<std::size_t>(i)];
        EXPECT_LT((osclab::toRotation(R, th) - Rm).norm(), 1e-9) << rep;
        const Eigen::MatrixXd Em = Eigen::Map<const Eigen::MatrixXd>(E.data(), 3, k).transpose();
        const Eigen::MatrixXd Epm = Eigen::Map<const Eigen::MatrixXd>(Ep.data(), k, 3).transpose();
        EXPECT_LT((Epm * Em - Eigen::Matrix3d::Identity()).norm(), 1e-9) << rep;
    }
    // Z-Y-Z at its singularity (θ2 = 0: q5 = 0 with q2 = q3 = 0 points z6 along z0).
    const Result s = runOsclab("inspect --q 0 0 0 0 0 0 --orientation euler-zyz --json");
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_NE(s.out.find("\"E\": null"), std::string::npos) << s.out;
    EXPECT_EQ(numbers(s.out, "Eplus").size(), 9u);
    const Result t = runOsclab("inspect --q 0 0 0 0 0 0 --orientation euler-zyz");
    EXPECT_NE(t.out.find("E_o (euler-zyz): none here"), std::string::npos) << t.out;
    EXPECT_EQ(runOsclab("inspect --q 0 0 0 0 0 0 --orientation axis-angle").code, 2);
}

TEST(Inspect, PublishedPoseInDegrees) {
    const Result r = runOsclab("inspect --deg --q 0 0 0 0 90 0 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<double> p = numbers(r.out, "position");
    ASSERT_EQ(p.size(), 3u);
    EXPECT_NEAR(p[0], 0.5715, 1e-12);
    EXPECT_NEAR(p[1], 0.1501, 1e-12);
    EXPECT_NEAR(p[2], 0.4331, 1e-12);
    const std::vector<double> quat = numbers(r.out, "quaternion");
    EXPECT_NEAR(quat[0], std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(quat[2], std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(numbers(r.out, "q")[4], 90.0, 1e-12);  // echoed in the unit typed
    EXPECT_NE(r.out.find("\"singular\": false"), std::string::npos);
}

TEST(Inspect, WristSingularityIsNamed) {
    const Result r = runOsclab("inspect --q 0 -0.5 0.5 0 0 0 --json");
    ASSERT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("\"singularities\": [\"wrist\"]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"singular\": true"), std::string::npos);
}

TEST(Inspect, TextOutputRuns) {
    const Result r = runOsclab("inspect --q 0 0 0 0 0 0");
    ASSERT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("Lambda"), std::string::npos);
    EXPECT_NE(r.err.find("warning:"), std::string::npos);  // the kit's non-realizable links
}

struct InspectCase {
    const char* args;
    const char* message;
};

class InspectBadInput : public ::testing::TestWithParam<InspectCase> {};

TEST_P(InspectBadInput, ExitsTwoWithOneMessage) {
    const Result r = runOsclab(GetParam().args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Table, InspectBadInput,
    ::testing::Values(InspectCase{"inspect --q 1 2 3",
                                  "--q: expected 6 numbers (one per joint), got 3"},
                      InspectCase{"inspect --q 1 2 3 4 5 x", "--q: 'x' is not a number"},
                      InspectCase{"inspect --q 1 2 3 4 5 nan", "--q: 'nan' is not finite"},
                      InspectCase{"inspect --q 0 0 0 0 0 0 --dq 1", "--dq: expected 6 numbers"},
                      InspectCase{"inspect --dq 0 0 0 0 0 0", "--q is required"},
                      InspectCase{"inspect --q 0 0 0 0 0 0 --frobnicate", "unknown argument"},
                      InspectCase{"inspect --q 0 0 0 0 0 0 --model /nonexistent.yaml",
                                  "/nonexistent.yaml: cannot read the model file"},
                      InspectCase{"frobnicate", "unknown command 'frobnicate'"}),
    [](const ::testing::TestParamInfo<InspectCase>& param_info) {
        return osclab::testing::caseName(param_info.param.args);
    });

TEST(Inspect, BrokenModelFileExitsTwo) {
    const std::string path =
        ::testing::TempDir() + "broken_model_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << "name: x\nconvention: craig\njoints: []\n";
    const Result r = runOsclab("inspect --q 0 --model " + path);
    std::remove(path.c_str());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(path + ":2: convention: unknown convention 'craig'"), std::string::npos)
        << r.err;
}

}  // namespace
