// The PD and velocity-saturation laws: the lab's formulas, saturation bounds, and the kinematic
// straight line that saturation produces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "control/OperationalLaws.h"

namespace osclab {
namespace {

OperationalVector pose7(double x, double y, double z, double w, double qx, double qy, double qz) {
    OperationalVector v(7);
    v << x, y, z, w, qx, qy, qz;
    return v;
}

TEST(OperationalLaws, PdIsTheLabsFormula) {
    const OperationalVector x = pose7(.4, .2, .7, .8, 0, .6, 0);
    const OperationalVector xd = pose7(.5, .1, .6, 1, 0, 0, 0);
    Vector6d v, vd, ff;
    v << .1, .2, .3, .4, .5, .6;
    vd << .05, 0, 0, 0, 0, .1;
    ff << 1, 2, 3, 4, 5, 6;
    const Gains g{400, 40};
    const Vector6d F = pdForce(Representation::Quaternion, x, v, xd, vd, ff, g);
    const OperationalEplus Ep = operationalEplus(Representation::Quaternion, x);
    const Vector6d expected = -400 * (Ep * (x - xd)) - 40 * (v - vd) + ff;
    EXPECT_LT((F - expected).norm(), 1e-12);
}

TEST(OperationalLaws, SaturationBoundsSpeedsAndKeepsDirection) {
    const OperationalVector x = pose7(.4, .2, .7, .8, 0, .6, 0);
    const OperationalVector xd = pose7(.9, -.2, -.1, .5, .5, .5, .5);
    const SaturatedGoto s =
        velocitySaturation(Representation::Quaternion, x, Vector6d::Zero(), xd, Gains{}, 0.3, 1.0);
    EXPECT_TRUE(s.linear_saturated);
    EXPECT_TRUE(s.angular_saturated);
    EXPECT_NEAR(s.twist_d.head<3>().norm(), 0.3, 1e-12);
    EXPECT_NEAR(s.twist_d.tail<3>().norm(), 1.0, 1e-12);
    const Eigen::Vector3d dir = (xd.head<3>() - x.head<3>()).normalized();
    EXPECT_LT((s.twist_d.head<3>().normalized() - dir).norm(), 1e-12);  // towards the goal
    EXPECT_LT((s.force + 40 * (Vector6d::Zero() - s.twist_d)).norm(), 1e-12);
    // Close to the goal nothing saturates: ẋ_d = −(kp/kv) E⁺(x − x_d).
    const OperationalVector near = pose7(.9001, -.2, -.1, .5, .5, .5, .5);
    const SaturatedGoto n = velocitySaturation(Representation::Quaternion, near, Vector6d::Zero(),
                                               xd, Gains{}, 0.3, 1.0);
    EXPECT_FALSE(n.linear_saturated);
    EXPECT_NEAR(n.twist_d[0], -10 * 1e-4, 1e-12);
}

TEST(OperationalLaws, SaturatedGotoTracedKinematicallyIsAStraightLine) {
    // Perfect velocity tracking (v = ẋ_d) from A to B: the tip moves on the segment AB at
    // |v| ≤ vmax and arrives.
    const OperationalVector a = pose7(.4, .2, .7, .8, 0, .6, 0);
    const OperationalVector b = pose7(.9, -.2, -.1, .5, .5, .5, .5);
    OperationalVector x = a;
    const double dt = 1e-3;
    double max_dev = 0, max_v = 0;
    const Eigen::Vector3d ab = (b.head<3>() - a.head<3>()).normalized();
    for (int i = 0; i < 20000; ++i) {
        const SaturatedGoto s = velocitySaturation(Representation::Quaternion, x, Vector6d::Zero(),
                                                   b, Gains{}, 0.3, 1.0);
        max_v = std::max(max_v, s.twist_d.head<3>().norm());
        x.head<3>() += dt * s.twist_d.head<3>();
        const Eigen::Matrix3d R = toRotation(Representation::Quaternion, x.tail(4));
        const OrientationParams q = x.tail(4);
        x.tail(4) =
            toParameters(Representation::Quaternion, expRotation(dt * s.twist_d.tail<3>()) * R, &q);
        const Eigen::Vector3d r = x.head<3>() - a.head<3>();
        max_dev = std::max(max_dev, (r - r.dot(ab) * ab).norm());
    }
    EXPECT_LT(max_dev, 1e-12);
    EXPECT_LE(max_v, 0.3 + 1e-12);
    EXPECT_LT((x.head<3>() - b.head<3>()).norm(), 1e-6);
    EXPECT_LT(rotationError(toRotation(Representation::Quaternion, x.tail(4)),
                            toRotation(Representation::Quaternion, b.tail(4)))
                  .norm(),
              1e-6);
}

}  // namespace
}  // namespace osclab
