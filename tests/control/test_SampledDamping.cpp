// The servo-hold damping check (src/control/SampledDamping.cpp) against the tick map itself:
// a held damping torque maps q̇ to (1 − T M⁻¹ D) q̇ each tick, which diverges exactly when its
// spectral radius exceeds 1; and in the shell, the Franka's light wrist under the lab's
// non-dynamic kv is named while the PUMA's is not.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "control/SampledDamping.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

using Eigen::MatrixXd;

double spectralRadius(const MatrixXd& A) {
    return Eigen::EigenSolver<MatrixXd>(A).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(SampledDamping, DivergesExactlyWhereTheTickMapDoes) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    int unstable = 0, stable = 0;
    for (int k = 0; k < 200; ++k) {
        const int n = 2 + k % 6;
        MatrixXd L = MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
        const MatrixXd M = L * L.transpose() + 1e-3 * MatrixXd::Identity(n, n);
        MatrixXd B = MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
        const MatrixXd D1 = B * B.transpose();
        const double kv = 10 * (1 + u(rng)), T = 1e-3 * (1.5 + u(rng));
        const SampledDamping s = sampledDamping(M, D1, kv, T);
        const double rho = spectralRadius(MatrixXd::Identity(n, n) - T * kv * M.inverse() * D1);
        if (std::abs(s.ratio - 1) > 1e-6) {
            EXPECT_EQ(s.ratio > 1, rho > 1)
                << "case " << k << ": ratio " << s.ratio << ", rho " << rho;
            (s.ratio > 1 ? unstable : stable) += 1;
        }
        // At kv_max the tick map sits on the unit circle.
        const double rho_max =
            spectralRadius(MatrixXd::Identity(n, n) - T * s.kv_max * M.inverse() * D1);
        EXPECT_NEAR(rho_max, 1.0, 1e-6) << "case " << k;
    }
    EXPECT_GT(unstable, 20);
    EXPECT_GT(stable, 20);
}

// One joint: the hold is stable while T kv / I < 2, and the joint named is the light one.
TEST(SampledDamping, NamesTheLightJoint) {
    MatrixXd M = MatrixXd::Identity(3, 3);
    M(2, 2) = 1e-3;
    const SampledDamping s = sampledDamping(M, MatrixXd::Identity(3, 3), 40, 1e-3);
    EXPECT_EQ(s.joint, 2);
    EXPECT_NEAR(s.ratio, 0.5 * 1e-3 * 40 / 1e-3, 1e-9);
    EXPECT_NEAR(s.kv_max, 2.0, 1e-9);
}

TEST(SampledDamping, TheShellWarnsOnTheFrankaNotOnThePuma) {
    const std::string dir = tempDir("sampled_damping");
    std::ofstream(dir + "/n.osc") << "njhold\nwait 0.01\njhold\n";
    const CommandResult fr3 = runOsclab("run " + dir + "/n.osc --model " + fr3ModelPath());
    EXPECT_EQ(fr3.code, 0) << fr3.err;
    EXPECT_NE(fr3.err.find("warning: njhold: at the 1000 Hz servo the damping kv = 40 diverges "
                           "along joint 7 (fr3_joint7): it needs kv < 0.2"),
              std::string::npos)
        << fr3.err;
    EXPECT_EQ(fr3.err.find("warning: jhold"), std::string::npos)
        << "the dynamic mode scales kv by M";
    const CommandResult puma = runOsclab("run " + dir + "/n.osc");
    EXPECT_EQ(puma.code, 0);
    EXPECT_EQ(puma.err.find("warning"), std::string::npos) << puma.err;
}

}  // namespace
}  // namespace osclab::testing
