#pragma once
// The contact laws of Simbody's CompliantContactSubsystem (its HertzCircular generator), written
// out in closed form with no Simbody: what the tests check the plant's contact against, and the
// linearization the force study's stability analysis uses. Pure math.
//
// Two materials i = 1, 2 (stiffness k_i, dissipation c_i, friction μ_s,i, μ_d,i, μ_v,i) meet with
// effective radius R = 1/(1/R₁ + 1/R₂) (a flat surface has R_i = ∞) at depth x > 0:
//   share of the deformation   s₁ = k₂^⅔ / (k₁^⅔ + k₂^⅔),  s₂ = 1 − s₁
//   effective modulus          E = (k₁^⅔ s₁)^{3/2}
//   Hertz                      f_H = (4/3) E √R x^{3/2}
//   Hunt–Crossley              f_n = f_H (1 + (3/2) c ẋ),  c = c₁ s₁ + c₂ s₂,  f_n ≥ 0
//   potential energy           U = (2/5) f_H x = (8/15) E √R x^{5/2}
//   friction                   f_t = f_n (μ_dry(v/v_t) + μ_v v), opposing the slip velocity of
//                              magnitude v, with Simbody's Stribeck curve of r = v/v_t
//                                μ_dry = μ_s S(r) (r < 1), μ_s − (μ_s − μ_d) S((r − 1)/2) (1 ≤ r <
//                                3),
//                                        μ_d (r ≥ 3),   S(x) = 10x³ − 15x⁴ + 6x⁵,
//                              and the pair's
//                              μ = 2 μ₁ μ₂ / (μ₁ + μ₂) for each of μ_s, μ_d, μ_v (0 when both are)
// (ẋ > 0 while the depth grows.)

#include <algorithm>
#include <cmath>

#include "contact/Scene.h"

namespace osclab::contact {

/// The pair's combined parameters.
struct PairLaw {
    double E = 0;  ///< effective modulus, Pa
    double c = 0;  ///< dissipation, s/m
    double mu_static = 0, mu_dynamic = 0, mu_viscous = 0;
};

inline double combineFriction(double a, double b) { return a + b == 0 ? 0.0 : 2 * a * b / (a + b); }

inline PairLaw pairLaw(const ContactMaterial& m1, const ContactMaterial& m2) {
    const double k1 = std::pow(m1.stiffness, 2.0 / 3.0), k2 = std::pow(m2.stiffness, 2.0 / 3.0);
    const double s1 = k2 / (k1 + k2), s2 = 1 - s1;
    PairLaw p;
    p.E = std::pow(k1 * s1, 1.5);
    p.c = m1.dissipation * s1 + m2.dissipation * s2;
    p.mu_static = combineFriction(m1.mu_static, m2.mu_static);
    p.mu_dynamic = combineFriction(m1.mu_dynamic, m2.mu_dynamic);
    p.mu_viscous = combineFriction(m1.mu_viscous, m2.mu_viscous);
    return p;
}

/// Hertz's elastic normal force at depth x (m) for radius R (m), N (0 for x ≤ 0).
inline double hertzForce(const PairLaw& p, double R, double x) {
    return x > 0 ? 4.0 / 3.0 * p.E * std::sqrt(R) * std::pow(x, 1.5) : 0.0;
}

/// The normal force with Hunt–Crossley dissipation at depth rate xdot (m/s), N, never pulling.
inline double normalForce(const PairLaw& p, double R, double x, double xdot) {
    return std::max(0.0, hertzForce(p, R, x) * (1 + 1.5 * p.c * xdot));
}

/// The elastic energy stored at depth x, J.
inline double contactPotential(const PairLaw& p, double R, double x) {
    return 0.4 * hertzForce(p, R, x) * x;
}

/// The depth at which the elastic force is f (N), m: x = (3 f / (4 E √R))^{2/3}.
inline double depthAtForce(const PairLaw& p, double R, double f) {
    return f > 0 ? std::pow(3 * f / (4 * p.E * std::sqrt(R)), 2.0 / 3.0) : 0.0;
}

/// The contact's stiffness df/dx at the depth that holds force f, N/m: (3/2) f / x.
inline double linearStiffness(const PairLaw& p, double R, double f) {
    const double x = depthAtForce(p, R, f);
    return x > 0 ? 1.5 * f / x : 0.0;
}

/// The magnitude of the friction force at normal force f_n (N) and slip speed v (m/s), N.
inline double frictionForce(const PairLaw& p, double transition_velocity, double f_n, double v) {
    const auto step = [](double x) { return x * x * x * (10 - 15 * x + 6 * x * x); };
    const double r = v / transition_velocity;
    const double dry = r >= 3   ? p.mu_dynamic
                       : r >= 1 ? p.mu_static - (p.mu_static - p.mu_dynamic) * step((r - 1) / 2)
                                : p.mu_static * step(r);
    return f_n * (dry + p.mu_viscous * v);
}

}  // namespace osclab::contact
