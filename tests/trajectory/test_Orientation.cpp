// Orientation representations: round trips on thousands of seeded random rotations (and near each
// representation's singularities), E against finite differences along random motions, E⁺E = 1,
// aliasing, singular cases reported as such.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "trajectory/Orientation.h"

namespace osclab {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

const Representation kAll[] = {Representation::Quaternion,     Representation::EulerZYZ,
                               Representation::EulerZXZ,       Representation::RollPitchYaw,
                               Representation::RotationVector, Representation::DirectionCosines};

Matrix3d randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    return q.toRotationMatrix();
}

double angleBetween(const Matrix3d& A, const Matrix3d& B) {
    return Eigen::AngleAxisd(A * B.transpose()).angle();
}

class EachRepresentation : public ::testing::TestWithParam<Representation> {};

TEST_P(EachRepresentation, RoundTripRandomRotations) {
    const Representation rep = GetParam();
    std::mt19937 rng(1);
    for (int i = 0; i < 5000; ++i) {
        const Matrix3d R = randomRotation(rng);
        const OrientationParams theta = toParameters(rep, R);
        ASSERT_EQ(theta.size(), parameterCount(rep));
        EXPECT_LT(angleBetween(toRotation(rep, theta), R), 1e-10) << i;
        // And with a random reference: the same rotation whatever equivalent is chosen.
        const OrientationParams ref = toParameters(rep, randomRotation(rng));
        EXPECT_LT(angleBetween(toRotation(rep, toParameters(rep, R, &ref)), R), 1e-10) << i;
    }
}

TEST_P(EachRepresentation, RoundTripNearSingularities) {
    const Representation rep = GetParam();
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-M_PI, M_PI);
    for (int i = 0; i < 2000; ++i) {
        // Middle angle at and near 0, π (proper Euler) and ±π/2 (roll-pitch-yaw); rotations near
        // 0 and π (rotation vector, quaternion).
        const double eps = (i % 4 == 0) ? 0.0 : std::pow(10.0, -(i % 12));
        const double a = u(rng), c = u(rng);
        Matrix3d R;
        if (rep == Representation::RollPitchYaw) {
            const double pitch = ((i % 2) ? M_PI / 2 : -M_PI / 2) + eps;
            R = Eigen::AngleAxisd(a, Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
                Eigen::AngleAxisd(c, Vector3d::UnitX());
        } else if (rep == Representation::EulerZXZ) {
            const double mid = ((i % 2) ? 0.0 : M_PI) + eps;
            R = Eigen::AngleAxisd(a, Vector3d::UnitZ()) *
                Eigen::AngleAxisd(mid, Vector3d::UnitX()) * Eigen::AngleAxisd(c, Vector3d::UnitZ());
        } else if (rep == Representation::EulerZYZ) {
            const double mid = ((i % 2) ? 0.0 : M_PI) + eps;
            R = Eigen::AngleAxisd(a, Vector3d::UnitZ()) *
                Eigen::AngleAxisd(mid, Vector3d::UnitY()) * Eigen::AngleAxisd(c, Vector3d::UnitZ());
        } else {
            const double angle = ((i % 2) ? 0.0 : M_PI) + ((i % 2) ? eps : -eps);
            R = Eigen::AngleAxisd(angle, randomRotation(rng).col(0)).toRotationMatrix();
        }
        const OrientationParams theta = toParameters(rep, R);
        EXPECT_TRUE(theta.allFinite());
        EXPECT_LT(angleBetween(toRotation(rep, theta), R), 1e-9) << i << " eps " << eps;
    }
}

TEST_P(EachRepresentation, EMapsAngularVelocityToParameterRates) {
    // Along R(t) = exp([ω]t) R0 (ω in the base frame): θ̇ by a central difference of the aliased
    // parameters equals E(θ) ω, and E⁺ θ̇ = ω.
    const Representation rep = GetParam();
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    const double h = 1e-6;
    int checked = 0;
    for (int i = 0; i < 500; ++i) {
        const Matrix3d R0 = randomRotation(rng);
        const Vector3d w(n(rng), n(rng), n(rng));
        const OrientationParams th = toParameters(rep, R0);
        if (singularityMeasure(rep, th) < 1e-2) continue;  // E blows up there; see below
        const OrientationParams thp = toParameters(rep, expRotation(w * h) * R0, &th);
        const OrientationParams thm = toParameters(rep, expRotation(-w * h) * R0, &th);
        const OrientationParams rate = (thp - thm) / (2 * h);
        const OrientationE E = orientationE(rep, th);
        EXPECT_LT((E * w - rate).norm(), 1e-6 * std::max(1.0, rate.norm())) << i;
        EXPECT_LT((orientationEplus(rep, th) * rate - w).norm(), 1e-6 * w.norm()) << i;
        ++checked;
    }
    EXPECT_GT(checked, 400);
}

TEST_P(EachRepresentation, EplusTimesEIsIdentity) {
    const Representation rep = GetParam();
    std::mt19937 rng(4);
    for (int i = 0; i < 500; ++i) {
        const OrientationParams th = toParameters(rep, randomRotation(rng));
        if (singularityMeasure(rep, th) < 1e-3) continue;
        const Matrix3d I = orientationEplus(rep, th) * orientationE(rep, th);
        EXPECT_LT((I - Matrix3d::Identity()).norm(), 1e-9) << i;
        // The full operational E⁺E = 1₆ with the identity block for the linear part.
        OperationalVector x(3 + th.size());
        x << 0.1, 0.2, 0.3, th;
        const Eigen::Matrix<double, 6, 6> I6 = operationalEplus(rep, x) * operationalE(rep, x);
        EXPECT_LT((I6 - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-9);
    }
}

INSTANTIATE_TEST_SUITE_P(All, EachRepresentation, ::testing::ValuesIn(kAll),
                         [](const ::testing::TestParamInfo<Representation>& param_info) {
                             std::string name = representationName(param_info.param);
                             for (char& c : name) c = c == '-' ? '_' : c;
                             return name;
                         });

TEST(Orientation, QuaternionMatricesAreTheAssignments) {
    // The 7×6 E and 6×7 E⁺ printed in the lab assignment, entry by entry.
    const double l0 = 0.8, l1 = 0.0, l2 = 0.6, l3 = 0.0;
    OperationalVector x(7);
    x << 0.4, 0.2, 0.7, l0, l1, l2, l3;
    const OperationalE E = operationalE(Representation::Quaternion, x);
    Eigen::Matrix<double, 7, 6> E_lab;
    E_lab << 1, 0, 0, 0, 0, 0,  //
        0, 1, 0, 0, 0, 0,       //
        0, 0, 1, 0, 0, 0,       //
        0, 0, 0, -l1 / 2, -l2 / 2, -l3 / 2, 0, 0, 0, l0 / 2, l3 / 2, -l2 / 2, 0, 0, 0, -l3 / 2,
        l0 / 2, l1 / 2, 0, 0, 0, l2 / 2, -l1 / 2, l0 / 2;
    EXPECT_LT((E - E_lab).norm(), 1e-15);
    const OperationalEplus Ep = operationalEplus(Representation::Quaternion, x);
    Eigen::Matrix<double, 6, 7> Ep_lab;
    Ep_lab << 1, 0, 0, 0, 0, 0, 0,  //
        0, 1, 0, 0, 0, 0, 0,        //
        0, 0, 1, 0, 0, 0, 0,        //
        0, 0, 0, -2 * l1, 2 * l0, -2 * l3, 2 * l2, 0, 0, 0, -2 * l2, 2 * l3, 2 * l0, -2 * l1, 0, 0,
        0, -2 * l3, -2 * l2, 2 * l1, 2 * l0;
    EXPECT_LT((Ep - Ep_lab).norm(), 1e-15);
}

TEST(Orientation, EulerSingularityIsReportedNotNaN) {
    OrientationParams zyz(3);
    zyz << 0.3, 0.0, -0.2;  // θ = 0: z axes line up
    EXPECT_THROW(orientationE(Representation::EulerZYZ, zyz), RepresentationSingular);
    EXPECT_TRUE(orientationEplus(Representation::EulerZYZ, zyz).allFinite());
    OrientationParams rpy(3);
    rpy << 0.1, M_PI / 2, 0.4;
    EXPECT_THROW(orientationE(Representation::RollPitchYaw, rpy), RepresentationSingular);
    try {
        orientationE(Representation::EulerZYZ, zyz);
    } catch (const RepresentationSingular& e) {
        EXPECT_NE(std::string(e.what()).find("euler-zyz is singular"), std::string::npos);
    }
    // Rotation vector: E exists through |r| = π and is singular at 2π.
    OrientationParams r(3);
    r << M_PI, 0, 0;
    EXPECT_TRUE(orientationE(Representation::RotationVector, r).allFinite());
    r << 2 * M_PI, 0, 0;
    EXPECT_THROW(orientationE(Representation::RotationVector, r), RepresentationSingular);
}

TEST(Orientation, SingularEulerTakesFreeAngleFromReference) {
    // At θ = 0 only φ + ψ is determined; with a reference the split keeps ψ = ψ_ref.
    const Matrix3d R = Eigen::AngleAxisd(1.0, Vector3d::UnitZ()).toRotationMatrix();
    OrientationParams ref(3);
    ref << 0.0, 0.0, 0.7;
    const OrientationParams th = toParameters(Representation::EulerZYZ, R, &ref);
    EXPECT_NEAR(th[2], 0.7, 1e-12);
    EXPECT_NEAR(th[0] + th[2], 1.0, 1e-12);
}

TEST(Orientation, Aliasing) {
    const double deg = M_PI / 180;
    // 359° → 1° is a 2° move.
    OrientationParams from(3), to(3);
    from << 359 * deg, 20 * deg, 0;
    to << 1 * deg, 20 * deg, 0;
    const OrientationParams a = alias(Representation::EulerZYZ, to, from);
    EXPECT_NEAR(a[0], 361 * deg, 1e-12);
    EXPECT_NEAR((a - from).norm(), 2 * deg, 1e-12);
    // q and −q: the one with q·q_ref ≥ 0.
    OrientationParams q(4), qref(4);
    q << -0.5, -0.5, -0.5, -0.5;
    qref << 0.5, 0.5, 0.5, 0.5;
    EXPECT_LT((alias(Representation::Quaternion, q, qref) - qref).norm(), 1e-15);
    // Rotation vectors: 179° about x next to a reference at −179° about x (2° apart).
    OrientationParams r(3), rref(3);
    r << 179 * deg, 0, 0;
    rref << -179 * deg, 0, 0;
    const OrientationParams ra = alias(Representation::RotationVector, r, rref);
    EXPECT_NEAR(ra[0], -181 * deg, 1e-12);
    EXPECT_LT(angleBetween(toRotation(Representation::RotationVector, ra),
                           toRotation(Representation::RotationVector, r)),
              1e-12);
}

TEST(Orientation, ErrorsAgreeForSmallRotations) {
    // E⁺(θ − θ_d) approximates log(R R_dᵀ) to second order.
    std::mt19937 rng(5);
    for (const Representation rep : kAll) {
        for (int i = 0; i < 200; ++i) {
            const Matrix3d Rd = randomRotation(rng);
            const Vector3d e(1e-4, -2e-4, 1.5e-4);
            const Matrix3d R = expRotation(e) * Rd;
            EXPECT_LT((rotationError(R, Rd) - e).norm(), 1e-12);
            const OrientationParams th = toParameters(rep, R);
            const double measure = singularityMeasure(rep, th);
            if (measure < 1e-2) continue;
            // Second order in |e|, worse near the representation's singularity.
            const OrientationParams thd = toParameters(rep, Rd, &th);
            EXPECT_LT((labOrientationError(rep, th, thd) - e).norm(),
                      20 * e.squaredNorm() / measure)
                << representationName(rep);
        }
    }
}

TEST(Orientation, NamesAndBadInput) {
    EXPECT_EQ(parseRepresentation("euler-y"), Representation::EulerZYZ);
    EXPECT_EQ(parseRepresentation("Quaternion"), Representation::Quaternion);
    EXPECT_THROW(parseRepresentation("eulr"), std::invalid_argument);
    EXPECT_THROW(toRotation(Representation::Quaternion, OrientationParams::Zero(4)),
                 std::invalid_argument);
    EXPECT_THROW(toRotation(Representation::EulerZYZ, OrientationParams::Zero(4)),
                 std::invalid_argument);
    EXPECT_THROW(orientationE(Representation::AxisAngle, OrientationParams::Zero(4)),
                 std::logic_error);
}

}  // namespace
}  // namespace osclab
