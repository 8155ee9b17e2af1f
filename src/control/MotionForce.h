#pragma once
// Motion and force together (docs/control.md): the built-in force modes (`fcontrol on`), a force
// task over the built-in motion controller (hold, goto or track). The laws, their phases and
// their memory are the public interface's (control/ForceLaws.h: ForceTaskLaw); this wraps the
// motion controller's command (the lab's law, or osclab's composition on a redundant arm, whose
// null-space torque stays as it was) and adds Γ += Jᵀ ΔF.

#include <memory>

#include "control/Controllers.h"
#include "control/ForceTask.h"

namespace osclab {

/// The force task over the operational controller `motion` (hold, goto or track; its dynamic or
/// non-dynamic law decides the unified law's form). Throws std::invalid_argument for a
/// joint-space `motion`, a task that is not the pose (TaskSpace::Pose), a non-unit direction,
/// or a shaped impedance under a non-dynamic law.
/// `params`: the task's (ControlParameters::stiffness_scale is the non-dynamic law's S).
std::unique_ptr<Controller> makeMotionForce(std::unique_ptr<Controller> motion,
                                            const ForceTask& task, const ControlParameters& params);

/// The force task of the running controller (one makeMotionForce made, or a controller of one's
/// own that takes one: UserController::retuneForceTask), changed from its next tick on (fdes,
/// fgains, flaw, fmax, ... during a task: the session's live settings; a law checked by
/// checkForceTask first). Its direction stays as the task began (its Ω̃ and its memory). False,
/// and nothing changed, for any other controller.
bool retuneForceTask(Controller& controller, const ForceTask& task);
/// The force task `controller` runs (Controller::forceTask), or null.
const ForceTask* runningForceTask(const Controller& controller);

}  // namespace osclab
