#pragma once
// Turning a model's mass properties into physically realizable bodies plus one constant
// joint-space inertia, with the joint-space dynamics M(q), b(q, q̇), G(q) unchanged.
//
// Why: published tables (the PUMA course kit's among them) hold link inertias that break the
// triangle inequality (Ixx + Iyy ≥ Izz for the principal moments), which no body can have and
// which Simbody rejects. Such a tensor is split as
//     I_c = I_real + k·a·aᵀ,   a = the link's own joint axis (unit, link frame), k ≥ 0,
// with I_real realizable. The kinetic energy of the k·a·aᵀ part is ½k(ω_i·a)², and when
//     ω_i·a = Σ_{j≤i} c_j q̇_j   with constant c_j = axis_j·axis_i
// (true for the PUMA: every earlier axis is parallel or perpendicular to it for all q) that part
// is the constant joint-space inertia k·c·cᵀ. A constant inertia adds nothing to b (no Ṁ) or G.
// The reflected motor inertias, diag(I_motor), join the same matrix. See docs/plant.md.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/RobotModel.h"

namespace osclab {

/// Why a model's inertias cannot be realized: the joint (0-based) whose link is at fault, and
/// what is wrong with it.
struct InertiaProblem {
    int joint = -1;
    std::string reason;
};

/// The outcome of realizeInertias: the realized inertias, or the problem.
struct InertiaRealization {
    RealizedInertias realized;  ///< valid when ok()
    std::optional<InertiaProblem> problem;
    bool ok() const { return !problem.has_value(); }
};

/// λ_min of the second-moment matrix S = ½·tr(I)·1 − I. A symmetric I is the inertia of some body
/// (about its centre of mass) iff S ⪰ 0, i.e. iff this is ≥ 0 (principal moments ≥ 0 and the
/// triangle inequality).
double minSecondMoment(const Eigen::Matrix3d& inertia);

/// True when `inertia` is symmetric and realizable within a relative tolerance.
bool isRealizableInertia(const Eigen::Matrix3d& inertia);

/// Splits every non-realizable link inertia as described above and collects M_add =
/// diag(motor_inertia) + Σ k c cᵀ. The problem names the first joint whose tensor has a negative
/// principal moment, or cannot be made realizable by removing inertia about its joint axis, or
/// whose joint axis is not at a constant angle to every earlier axis.
InertiaRealization realizeInertias(const RobotModel& model);

/// model.realized when the loader filled it, else realizeInertias(model). Throws
/// std::invalid_argument with the problem ("joint N (name): reason") when there is one.
RealizedInertias realizedInertiasOf(const RobotModel& model);

}  // namespace osclab
