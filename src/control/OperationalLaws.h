#pragma once
// The lab's operational-space PD laws as pure functions of x, the twist and the goal (no Simbody).
// F is the operational force per unit mass: the commanded acceleration a* of the tip,
// [linear; angular]. Dynamic control applies Γ = Jᵀ(Λ F + μ + p), non-dynamic Γ = Jᵀ F + G.

#include "trajectory/CubicSpline.h"
#include "trajectory/Orientation.h"

namespace osclab {

struct Gains {
    double kp = 400.0;  ///< 1/s²
    double kv = 40.0;   ///< 1/s (critically damped with kp = 400)
};

/// E⁺(x − x_d): [p − p_d; the lab's orientation error E⁺_o(θ)(θ − θ_d)], θ_d aliased to θ.
Vector6d poseError(Representation rep, const OperationalVector& x, const OperationalVector& x_d);

/// The unsaturated PD law F = −kp E⁺(x − x_d) − kv (v − v_d) + a_ff, with v the tip twist [v; ω],
/// v_d = E⁺ẋ_d the desired twist and a_ff the desired acceleration (zero for a hold).
Vector6d pdForce(Representation rep, const OperationalVector& x, const Vector6d& twist,
                 const OperationalVector& x_d, const Vector6d& twist_d, const Vector6d& accel_ff,
                 const Gains& gains);

/// Velocity saturation (goto): ẋ_d = −(kp/kv) E⁺(x − x_d); its linear part scaled down to vmax
/// and its angular part to wmax when they exceed them; F = −kv (v − ẋ_d).
struct SaturatedGoto {
    Vector6d twist_d;  ///< the (saturated) desired twist
    Vector6d force;    ///< F
    bool linear_saturated = false;
    bool angular_saturated = false;
};
SaturatedGoto velocitySaturation(Representation rep, const OperationalVector& x,
                                 const Vector6d& twist, const OperationalVector& x_d,
                                 const Gains& gains, double vmax, double wmax);

}  // namespace osclab
