// `osclab plan` as a user runs it: CSV with the documented header whose rows meet the limits and
// end at the goal; bad input gets one line on stderr and exit code 2.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/CaseName.h"
#include "support/RunCommand.h"

namespace {

using Result = osclab::testing::CommandResult;

Result run(const std::string& args) { return osclab::testing::runOsclab("plan " + args); }

std::vector<std::vector<double>> rows(const std::string& csv, std::string& header) {
    std::istringstream in(csv);
    std::getline(in, header);
    std::vector<std::vector<double>> out;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
        out.push_back(row);
    }
    return out;
}

TEST(Plan, ExperimentOneQuaternion) {
    const Result r = run("--from .4 .2 .7 .8 0 .6 0 --to .9 -.2 -.1 .5 .5 .5 .5 --rate 200");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string header;
    const auto data = rows(r.out, header);
    EXPECT_EQ(header, "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az");
    ASSERT_GT(data.size(), 100u);
    double vmax = 0;
    for (const auto& row : data) {
        ASSERT_EQ(row.size(), 17u);
        vmax = std::max(vmax, std::hypot(row[8], row[9], row[10]));
        EXPECT_NEAR(std::hypot(std::hypot(row[4], row[5]), std::hypot(row[6], row[7])), 1.0, 1e-8);
    }
    EXPECT_LE(vmax, 0.3 * 1.0001);
    EXPECT_GT(vmax, 0.3 * 0.99);  // vmax is the binding limit for this move
    const auto& last = data.back();
    EXPECT_NEAR(last[1], 0.9, 1e-9);
    EXPECT_NEAR(last[3], -0.1, 1e-9);
    EXPECT_NEAR(std::abs(last[4]), 0.5, 1e-8);
    EXPECT_NE(r.err.find("set by vmax"), std::string::npos) << r.err;
}

TEST(Plan, EulerAnglesInDegrees) {
    const Result r =
        run("--orientation euler-zyz --from .58 .1501 .43 0 90 0 "
            "--to .41 -.02 .43 -90 90 -180 --wmax 0.5");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("set by wmax"), std::string::npos) << r.err;
}

struct BadArgs {
    const char* args;
    const char* message;
};

class PlanBadInput : public ::testing::TestWithParam<BadArgs> {};

TEST_P(PlanBadInput, ExitsTwoWithOneMessage) {
    const Result r = run(GetParam().args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Table, PlanBadInput,
    ::testing::Values(
        BadArgs{"--from 0 0 0 1 0 0 --to 0 0 0 1 0 0 0",
                "--from: a quaternion pose is x y z and 4"},
        BadArgs{"--from 0 0 0 1 0 0 x --to 0 0 0 1 0 0 0", "--from: 'x' is not a number"},
        BadArgs{"--from 0 0 0 0 0 0 0 --to 0 0 0 1 0 0 0", "--from: quaternion has length 0"},
        BadArgs{"--from 0 0 0 1.2 0 0 0 --to 0 0 0 1 0 0 0", "--from: quaternion has length 1.2"},
        BadArgs{"--orientation dcm --from 0 0 0 1 0 0 0 1 0 0 0 1 --to 0 0 0 2 0 0 0 1 0 0 0 1",
                "--to: the 9 values are not a rotation matrix"},
        BadArgs{"--from 0 0 0 1 0 0 0 --to 0 0 0 1 0 0 0 --vmax 0", "--vmax: must be positive"},
        BadArgs{"--from 0 0 0 1 0 0 0 --to 0 0 0 1 0 0 0 --amax -1", "--amax: must be positive"},
        BadArgs{"--orientation eulr --from 0 0 0 0 0 0 --to 0 0 0 0 0 0",
                "unknown orientation representation 'eulr'"},
        BadArgs{"--from 0 0 0 1 0 0 0", "--to is required"},
        BadArgs{"--from 0 0 0 1 0 0 nan --to 0 0 0 1 0 0 0", "'nan' is not finite"}),
    [](const ::testing::TestParamInfo<BadArgs>& param_info) {
        return osclab::testing::caseName(param_info.param.args);
    });

}  // namespace
