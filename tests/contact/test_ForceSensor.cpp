// The wrist sensor's model (contact/ForceSensor.h): ideal passes the wrench through; the noise
// has the stated spread and repeats with its seed; the bias adds; the low-pass follows
// y_k = y_{k−1} + α(x_k − y_{k−1}).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/ForceSensor.h"

namespace osclab::testing {
namespace {

using Wrench = ForceSensor::Wrench;

TEST(ForceSensor, IdealPassesTheWrenchThrough) {
    ForceSensor s;
    const Wrench w = (Wrench() << 1, -2, 3, 0.1, 0.2, -0.3).finished();
    EXPECT_EQ(s.sample(w, 1e-3), w);
    EXPECT_TRUE(s.model().ideal());
    EXPECT_EQ(s.model().text(), "ideal");
}

TEST(ForceSensor, NoiseHasItsSpreadAndRepeatsWithItsSeed) {
    SensorModel m;
    m.noise_force = 0.5;
    m.noise_moment = 0.02;
    m.seed = 42;
    ForceSensor a(m), b(m);
    const int n = 20000;
    double sum = 0, sum2 = 0, msum2 = 0;
    for (int i = 0; i < n; ++i) {
        const Wrench& y = a.sample(Wrench::Zero(), 1e-3);
        EXPECT_EQ(y, b.sample(Wrench::Zero(), 1e-3));
        sum += y[2];
        sum2 += y[2] * y[2];
        msum2 += y[4] * y[4];
    }
    EXPECT_NEAR(sum / n, 0.0, 4 * 0.5 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.02);
    EXPECT_NEAR(std::sqrt(msum2 / n), 0.02, 0.001);
    m.seed = 43;
    ForceSensor c(m);
    ForceSensor d(SensorModel{0.5, 0.02, Eigen::Vector3d::Zero(), 0.0, 42});
    EXPECT_NE(c.sample(Wrench::Zero(), 1e-3), d.sample(Wrench::Zero(), 1e-3));
}

TEST(ForceSensor, TheBiasAddsAndTheLowPassIsFirstOrder) {
    SensorModel m;
    m.bias = {0.0, 0.0, 0.7};
    m.cutoff = 50.0;
    ForceSensor s(m);
    s.reset(Wrench::Zero());
    const double T = 1e-3, alpha = 1 - std::exp(-2 * M_PI * 50.0 * T);
    Wrench step = Wrench::Zero();
    step[2] = 10.0;
    double y = 0.7;  // starts at the bias
    for (int k = 1; k <= 50; ++k) {
        y += alpha * (10.7 - y);
        EXPECT_NEAR(s.sample(step, T)[2], y, 1e-12) << k;
    }
    // After many time constants: the step plus the bias.
    for (int k = 0; k < 1000; ++k) s.sample(step, T);
    EXPECT_NEAR(s.reading()[2], 10.7, 1e-9);
    EXPECT_EQ(m.text(), "bias 0 0 0.69999999999999996 lowpass 50 seed 1");
}

}  // namespace
}  // namespace osclab::testing
