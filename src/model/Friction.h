#pragma once
// The joint friction law (pure function; the plant applies it as a Simbody force element).

#include <cmath>

#include "model/RobotModel.h"

namespace osclab {

/// Link-side friction torque resisting the joint velocity dq (rad/s), N·m, same sign as dq:
///   τ_f = b·dq + [Tc + (Ts − Tc)·exp(−(dq/v_s)²)]·tanh(dq/v_ε),
/// Tc = coulomb_pos or coulomb_neg by the sign of dq; Ts = static_level (ignored when ≤ Tc).
/// The equation of motion is M q̈ + b + G + τ_f = Γ.
inline double frictionTorque(const Friction& f, const FrictionSmoothing& s, double dq) {
    const double tc = dq >= 0 ? f.coulomb_pos : f.coulomb_neg;
    const double ts = f.static_level > tc ? f.static_level : tc;
    const double ratio = dq / s.stribeck_velocity;
    const double level = tc + (ts - tc) * std::exp(-ratio * ratio);
    return f.viscous * dq + level * std::tanh(dq / s.coulomb_velocity);
}

}  // namespace osclab
