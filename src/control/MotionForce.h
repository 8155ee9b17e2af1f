#pragma once
// Motion and force together (docs/control.md): Khatib's unified motion/force control (1987) and
// Hogan's impedance control in operational space, with the transitions of a contact task.
//
// A force task presses the tool along a direction d (unit, base frame: into the surface) with
// the force F_d, while the lab's motion law (hold, goto or track, wrapped here) moves it in the
// other directions. With the selection of the force direction Ω̃ = [d dᵀ 0; 0 0] (6×6) and of
// the motion directions Ω = 1 − Ω̃, and f_s = −d·f_sensed the force the tool presses with
// (f_sensed: the wrist sensor's contact force on the tool):
//
//   unified, dynamic        Γ = Jᵀ(Λ Ω F*_m + Ω̃ F*_f + μ + p)
//   unified, non-dynamic    Γ = Jᵀ(Ω S F*_m + Ω̃ F*_f) + G
//   force law               F*_f = d sat(F_d + k_fp (F_d − f_s) + k_fi ∫(F_d − f_s) dt − k_vf d·v)
//   impedance, natural      Γ = Jᵀ([−K e − D ė; 0] + Λ [0; F*_m,ω] + μ + p)
//   impedance, shaped       Γ = Jᵀ(Λ [M_d⁻¹(−K e − D ė + f_sensed); F*_m,ω] − [f_sensed; 0] + μ +
//   p)
// with F*_m the wrapped motion law's F (S its stiffness scale, Controllers.h), sat() the force
// command's saturation at ±F_max, e = p − p_r the tip's position error from the reference p_r:
// the motion law's desired position with, in contact, its d component at the contact point
// pushed F_d/K further along d (so that the spring presses with F_d when the surface does not
// yield). On a redundant arm the motion law's null-space torque stays as it was.
//
// The phases (ControllerMemory), switched at servo ticks:
//   approach   along d at the approach speed: F*_f replaced by the velocity law −k_v (d·v − v_a)
//              through Λ (the lab's motion law along d otherwise);
//   contact    from the first tick whose f_s exceeds the detection threshold: the force law;
//   release    (Simulation::releaseContact) back along −d to the lift height above the contact
//              point at the approach speed, then held there: velocity saturation along d.
// The dynamic laws revert to their non-dynamic form at a tick the OpDynamics policy falls back.

#include <memory>

#include "control/Controllers.h"
#include "control/ForceTask.h"

namespace osclab {

/// The force task over the operational controller `motion` (hold, goto or track; its dynamic or
/// non-dynamic law decides the unified law's form). Throws std::invalid_argument for a
/// joint-space `motion`, a task that is not the pose (TaskSpace::Pose), a non-unit direction,
/// or a shaped impedance under a non-dynamic law.
std::unique_ptr<Controller> makeMotionForce(std::unique_ptr<Controller> motion,
                                            const ForceTask& task, const ControlParameters& params);

/// The pressing force f_s = −d·f of a sensed wrench (zero without one), N.
double pressingForce(const ControlInput& in, const Eigen::Vector3d& d);

}  // namespace osclab
