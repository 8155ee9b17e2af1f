// The force loop's model (control/ForceStability.h) against the loop itself: the sampled loop
// simulated tick by tick (the motion between ticks integrated with RK4 at 1 µs, each tick's
// command held, and applied N ticks later under a computation delay) grows or decays per tick
// by the model's spectral radius; the continuous poles' abscissa has the sign Routh–Hurwitz
// gives.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "control/ForceStability.h"

namespace osclab::testing {
namespace {

// The per-tick growth of the loop's deviation, measured over ticks 1500 to 3000 of a simulated
// run from a small push (the dominant mode by then).
double measuredGrowth(const ForceLoop& l, double T, int delay) {
    double x = 1e-6, v = 0, I = 0;
    const int sub = 200;
    const double h = T / sub;
    std::deque<double> in_flight(static_cast<std::size_t>(delay), 0.0);
    double n1500 = 0, log_scale = 0;
    for (int tick = 0; tick < 3000; ++tick) {
        const double f = l.k_e * x + l.c_e * v;
        I -= T * f;
        double u = -l.kfp * f + l.kfi * I - l.kvf * v;
        if (delay > 0) {
            in_flight.push_back(u);
            u = in_flight.front();
            in_flight.pop_front();
        }
        for (int s = 0; s < sub; ++s) {
            const auto acc = [&](double xx, double vv) {
                return (u - l.k_e * xx - l.c_e * vv) / l.m;
            };
            const double k1x = v, k1v = acc(x, v);
            const double k2x = v + h / 2 * k1v, k2v = acc(x + h / 2 * k1x, v + h / 2 * k1v);
            const double k3x = v + h / 2 * k2v, k3v = acc(x + h / 2 * k2x, v + h / 2 * k2v);
            const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        }
        // rescaled now and then, so that neither growth nor decay leaves the doubles
        const double size = std::abs(x) * l.k_e + std::abs(I) + 1e-300;
        if (size > 1e100 || size < 1e-100) {
            const double s = 1.0 / size;
            x *= s;
            v *= s;
            I *= s;
            for (double& w : in_flight) w *= s;
            log_scale -= std::log(s);
        }
        if (tick == 1499) n1500 = std::log(std::abs(x) * l.k_e + std::abs(I)) + log_scale;
    }
    const double n3000 = std::log(std::abs(x) * l.k_e + std::abs(I)) + log_scale;
    return std::exp((n3000 - n1500) / 1500.0);
}

TEST(ForceStability, TheSpectralRadiusIsTheSampledLoopsGrowthPerTick) {
    const double T = 1e-3;
    // the study's press on a 1e8 Pa table: Khatib's gains times 7.07 kg, at three force gains
    for (const double kfp : {0.5, 3.5, 35.0}) {
        for (const int delay : {0, 1, 2}) {
            const ForceLoop l{7.07, 1.806e5, 7.5, kfp, 9.9, 601};
            const double rho = sampledSpectralRadius(l, T, delay);
            // the envelope of a decaying or growing oscillation: compared over 1500 ticks
            EXPECT_NEAR(measuredGrowth(l, T, delay), rho, 2e-3 * rho)
                << "k_fp " << kfp << ", delay " << delay;
        }
    }
    // a delay of a tick never helps this loop: the radius grows with it
    const ForceLoop l{7.07, 1.806e5, 7.5, 3.5, 9.9, 601};
    EXPECT_GT(sampledSpectralRadius(l, T, 1), sampledSpectralRadius(l, T, 0));
    EXPECT_GT(sampledSpectralRadius(l, T, 2), sampledSpectralRadius(l, T, 1));
}

TEST(ForceStability, TheContinuousAbscissaHasRouthHurwitzsSign) {
    for (const double kfi : {0.0, 10.0, 1e4, 1e6}) {
        for (const double kvf : {0.0, 60.0, 600.0}) {
            const ForceLoop l{7.0, 1.8e5, 7.5, 0.5, kfi, kvf};
            const double a = kvf + l.c_e * (1 + l.kfp), b = l.k_e * (1 + l.kfp) + kfi * l.c_e,
                         d = kfi * l.k_e;
            const bool routh = a > 0 && b > 0 && (d == 0 || (d > 0 && a * b > l.m * d));
            if (d == 0) continue;  // a pole at 0: neither
            EXPECT_EQ(continuousAbscissa(l) < 0, routh) << "k_fi " << kfi << ", k_vf " << kvf;
        }
    }
}

}  // namespace
}  // namespace osclab::testing
