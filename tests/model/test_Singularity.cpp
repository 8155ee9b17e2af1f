// Each named singularity measure vanishes exactly where J loses rank, and the flags follow the
// threshold.
#include <gtest/gtest.h>

#include "model/Singularity.h"
#include "support/Fixtures.h"

namespace osclab::testing {
namespace {

using Eigen::VectorXd;

class SingularityTest : public ::testing::Test {
  protected:
    SingularityTest() : plant_(loadModelFile(kitModelPath())), d_(plant_) {}
    SingularityReport at(const VectorXd& q, double sbound = kDefaultSbound) {
        const SimTK::State s = realizedState(plant_, q, VectorXd::Zero(6), SimTK::Stage::Position);
        computeKinematics(plant_, s, d_);
        return computeSingularities(d_, sbound);
    }
    // The q_j (others fixed) minimizing `measure`, by a fine scan and golden-section refinement.
    double minimize(VectorXd q, int j, double lo, double hi,
                    double (*measure)(const SingularityReport&)) {
        double best = lo, best_v = 1e9;
        for (int k = 0; k <= 2000; ++k) {
            q[j] = lo + (hi - lo) * k / 2000.0;
            const double v = measure(at(q));
            if (v < best_v) best_v = v, best = q[j];
        }
        double a = best - (hi - lo) / 2000.0, b = best + (hi - lo) / 2000.0;
        for (int it = 0; it < 100; ++it) {
            const double m1 = b - 0.618 * (b - a), m2 = a + 0.618 * (b - a);
            q[j] = m1;
            const double v1 = measure(at(q));
            q[j] = m2;
            const double v2 = measure(at(q));
            (v1 < v2) ? b = m2 : a = m1;
        }
        return 0.5 * (a + b);
    }
    Plant plant_;
    OpSpaceData d_;
};

TEST_F(SingularityTest, WristAtQ5Zero) {
    VectorXd q(6);
    q << 0.3, -0.5, 0.4, 0.7, 0.0, -0.2;
    const SingularityReport r = at(q);
    EXPECT_NEAR(r.wrist, 0.0, 1e-12);
    EXPECT_TRUE(r.wrist_lock);
    EXPECT_TRUE(r.singular());
    EXPECT_LT(r.sigma_min, 1e-12);
    q[4] = 0.5;
    EXPECT_NEAR(at(q).wrist, std::sin(0.5), 1e-12);  // |sin q5| on the PUMA
    EXPECT_FALSE(at(q).wrist_lock);
}

TEST_F(SingularityTest, ElbowMeasureVanishesWhereJacobianIsSingular) {
    VectorXd q(6);
    q << 0.2, -0.7, 0.0, 0.3, 0.8, 0.1;
    const double q3 = minimize(q, 2, -M_PI / 2 - 0.5, -M_PI / 2 + 0.5,
                               [](const SingularityReport& r) { return r.elbow; });
    q[2] = q3;
    const SingularityReport r = at(q);
    EXPECT_LT(r.elbow, 1e-8);
    EXPECT_TRUE(r.elbow_lock);
    EXPECT_FALSE(r.wrist_lock);
    EXPECT_LT(r.sigma_min, 1e-7);  // J really is singular there
    q[2] = q3 + 0.3;
    EXPECT_FALSE(at(q).elbow_lock);
    EXPECT_GT(at(q).sigma_min, 1e-3);
}

TEST_F(SingularityTest, HeadMeasureVanishesWhereJacobianIsSingular) {
    VectorXd q(6);
    q << 0.0, 0.0, 0.4, 0.3, 0.8, 0.1;
    // Shoulder angle that brings the wrist centre into the plane of axis 1 parallel to axis 2.
    const double q2 = minimize(q, 1, -3.0, 0.5, [](const SingularityReport& r) { return r.head; });
    q[1] = q2;
    const SingularityReport r = at(q);
    EXPECT_LT(r.head, 1e-8);
    EXPECT_TRUE(r.head_lock);
    EXPECT_LT(r.sigma_min, 1e-7);
}

TEST_F(SingularityTest, RegularConfigurationsAreNotFlagged) {
    std::mt19937 rng(3);
    for (int k = 0; k < 50; ++k) {
        const SingularityReport r = at(randomRegularQ(rng), 0.0);
        EXPECT_FALSE(r.singular());
        EXPECT_GT(r.sigma_min, 0.0);
        EXPECT_NEAR(r.condition, r.sigma_max / r.sigma_min, 1e-9 * r.condition);
    }
}

TEST_F(SingularityTest, ThresholdIsChecked) {
    EXPECT_THROW(at(VectorXd::Zero(6), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
