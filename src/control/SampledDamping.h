#pragma once
// Whether a law's damping survives the servo's zero-order hold. A damping torque −D q̇ held over
// a servo period T changes q̇ by −T M⁻¹ D q̇ per tick: the loop is stable along every direction
// only when T λ_max(M⁻¹ D) < 2. The non-dynamic laws apply D = kv 1 (joint modes) or kv JᵀJ
// (operational modes) whatever the inertia, so a light joint (an arm without rotor inertias,
// such as the Franka's published model) can make the lab's kv = 40 unstable at 1 kHz; the dynamic
// laws apply D = kv M (joint) or about kv JᵀΛJ (operational), stable while kv T < 2. Pure Eigen.

#include <Eigen/Core>

namespace osclab {

struct SampledDamping {
    double ratio = 0;   ///< T λ_max(M⁻¹ D) / 2: above 1 the held damping diverges
    int joint = 0;      ///< the joint that moves most along that direction (0-based)
    double kv_max = 0;  ///< the largest kv (1/s) with ratio < 1 at this state
};

/// For the damping D = kv·D1 (D1 symmetric positive semi-definite, n×n) at inertia M and servo
/// period T (s).
SampledDamping sampledDamping(const Eigen::MatrixXd& M, const Eigen::MatrixXd& D1, double kv,
                              double period);

}  // namespace osclab
