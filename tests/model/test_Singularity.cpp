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

// The servo's flags-only report (no SVD of J where no flag needs it) has the same measures and
// flags as the full one, at configurations near each singularity and away from them, on the PUMA
// (named measures) and the FR3 (the scaled σ_min decides its flag).
void expectFlagsMatch(const Plant& plant, const VectorXd& q, double sbound) {
    OpSpaceData d(plant);
    computeOperationalSpace(plant, q, VectorXd::Zero(plant.dof()), d);
    const SingularityReport all = computeSingularities(d, sbound);
    const SingularityReport flags = computeSingularityFlags(d, sbound);
    EXPECT_EQ(flags.has_named, all.has_named);
    EXPECT_EQ(flags.wrist, all.wrist);
    EXPECT_EQ(flags.elbow, all.elbow);
    EXPECT_EQ(flags.head, all.head);
    EXPECT_EQ(flags.sigma_scaled, all.sigma_scaled);
    EXPECT_EQ(flags.names(), all.names());
    EXPECT_EQ(flags.singular(), all.singular());
    EXPECT_EQ(flags.sigma_min, 0.0);  // not computed
    EXPECT_GT(all.sigma_min, 0.0);
    // The same from axis lines (another simulator's model, bench/sim_speed.cpp's MuJoCo loop).
    const AxisLines axes{d.chain.origin, d.chain.axis};
    const SingularityReport lines = classifySingularityFlags(axes, d.J, sbound);
    EXPECT_EQ(lines.names(), all.names());
    EXPECT_EQ(lines.wrist, all.wrist);
    EXPECT_EQ(lines.sigma_scaled, all.sigma_scaled);
}

TEST_F(SingularityTest, FlagsAloneEqualTheFullReport) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> near(-0.04, 0.04);
    int singular = 0;
    for (int k = 0; k < 40; ++k) {
        VectorXd q = randomRegularQ(rng);
        if (k % 4 == 1) q[4] = near(rng);  // the wrist
        if (k % 4 == 2) q[2] = near(rng);  // towards the elbow's stretched arm
        expectFlagsMatch(plant_, q, kDefaultSbound);
        OpSpaceData d(plant_);
        computeOperationalSpace(plant_, q, VectorXd::Zero(6), d);
        singular += computeSingularityFlags(d, kDefaultSbound).singular() ? 1 : 0;
    }
    EXPECT_GT(singular, 5);  // the comparison saw set flags
    EXPECT_LT(singular, 40);
    const Plant fr3(loadModelFile(fr3ModelPath()));
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    int fr3_singular = 0;
    for (int k = 0; k < 40; ++k) {
        VectorXd q(7);
        for (int i = 0; i < 7; ++i) q[i] = u(rng);
        if (k % 2) q[5] = 0.02 * u(rng);  // the FR3's wrist joint near stretched
        const double sbound = 0.1;
        expectFlagsMatch(fr3, q, sbound);
        OpSpaceData d(fr3);
        computeOperationalSpace(fr3, q, VectorXd::Zero(7), d);
        fr3_singular += computeSingularityFlags(d, sbound).sigma_lock ? 1 : 0;
    }
    EXPECT_GT(fr3_singular, 0);
}

TEST_F(SingularityTest, ThresholdIsChecked) {
    EXPECT_THROW(at(VectorXd::Zero(6), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace osclab::testing
