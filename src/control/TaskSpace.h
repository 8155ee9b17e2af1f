#pragma once
// What the operational modes control and how their null space is projected: the choices a
// Session (session/Session.h) and the shell's `task` and `null` commands name. Pure: no Eigen,
// no Simbody.

#include <string>

namespace osclab {

/// Which of the tip's coordinates the operational modes control: all six, its position alone
/// (the orientation then left to the null space, where the posture task holds it), or a task
/// hierarchy (TaskHierarchy.h: by default position, then orientation, then posture).
enum class TaskSpace { Pose, Position, Hierarchy };
std::string taskSpaceName(TaskSpace task);  ///< "pose", "position", "hierarchy"
/// The task named `name`; throws std::invalid_argument otherwise.
TaskSpace parseTaskSpace(const std::string& name);

/// Which projector carries the secondary torque Γ₀ into the task's null space.
enum class NullSpacePolicy {
    Dynamic,    ///< Nᵀ = 1 − Jᵀ J̄ᵀ (dynamically consistent)
    Kinematic,  ///< Nᵀ = 1 − Jᵀ J⁺ᵀ (not consistent: shown for the difference)
    None,       ///< no null-space torque at all (the self-motion is left to drift)
};
std::string nullSpacePolicyName(NullSpacePolicy policy);  ///< "dynamic", "kinematic", "none"
/// The policy named `name`; throws std::invalid_argument listing the names otherwise.
NullSpacePolicy parseNullSpacePolicy(const std::string& name);

}  // namespace osclab
