#pragma once
// The force task's laws (the shell's `fcontrol on`; docs/control.md), written on the public
// controller interface (control/UserController.h) alone: Khatib's unified motion/force control
// (1987) and Hogan's impedance control in operational space over one of the lab's motion laws
// (control/PoseLaws.h), with the contact phases in the controller's memory. The built-in force
// modes run ForceTaskLaw (control/MotionForce.h). No Simbody.
//
// A force task presses the tool along a direction d (unit, base frame: into the surface) with the
// force F_d, while the motion law (hold, goto or track) moves it in the other directions. With
// the selection of the force direction Ω̃ = [d dᵀ 0; 0 0] (6×6) and of the motion directions
// Ω = 1 − Ω̃, f_s = −d·f_sensed the force the tool presses with (f_sensed: the wrist sensor's
// contact force on the tool) and e_f = F_d − f_s:
//
//   unified (Khatib 1987)   Γ = Jᵀ(Λ Ω F*_m + Ω̃ F_d + Λ Ω̃ F*_f + μ + p)
//                           F*_f = d sat(k_fp e_f + k_fi ∫e_f dt − k_vf d·v)   (an acceleration)
//   direct (an option)      Γ = Jᵀ(Λ Ω F*_m + Ω̃ F*_f + μ + p)
//   direct-projected        Γ = Jᵀ(Ω Λ Ω F*_m + Ω̃ F*_f + μ + p)
//                           F*_f = d sat(F_d + k_fp e_f + k_fi ∫e_f dt − k_vf d·v)   (a force)
//   impedance, natural      Γ = Jᵀ([−K e − D ė; 0] + Λ [0; F*_m,ω] + μ + p)
//   impedance, shaped       Γ = Jᵀ(Λ [M_d⁻¹(−K e − D ė + f_sensed); F*_m,ω] − [f_sensed; 0] + μ
//                           + p)
// with F*_m the motion law's F. Under Khatib's law the loop along d is decoupled by Λ: in contact
// ẍ = Ω F*_m + Ω̃ F*_f + Λ⁻¹(Ω̃ F_d + F_ext), so its gains are acceleration gains (k_fp 1/kg, k_fi
// 1/(kg·s), k_vf 1/s); the direct laws' are a force's (−, 1/s, N·s/m), and their force command
// drives Λ⁻¹ d, off d too. The saturation sat() holds the force along d within ±F_max (Khatib's:
// F_d + dᵀΛd F*_f). The non-dynamic forms (the n… modes) are the same laws with Λ → S, the motion
// law's stiffness scale (the identity as the lab's non-dynamic laws, or Λ at the start under
// nstiffness lambda), plus G in place of μ + p. e = p − p_r is the tip's position error from the
// reference p_r: the motion law's desired position with, in contact, its d component at the
// contact point pushed F_d/K further along d (so that the spring presses with F_d when the
// surface does not yield). Each is the motion law's torques plus Jᵀ ΔF (ForceTaskLaw::correction).
//
// The phases (ControllerMemory), switched at servo ticks:
//   approach   along d at the approach speed: F*_f replaced by the velocity law −k_v (d·v − v_a)
//              through Λ (S: non-dynamic), every law;
//   contact    from the first tick whose f_s exceeds the detection threshold: the force law;
//   release    (the session's `release`) back along −d to the lift height above the contact point
//              at the approach speed, then held there: velocity saturation along d.
// The dynamic laws revert to their non-dynamic form at a tick the OpDynamics policy falls back.

#include <memory>

#include "control/ForceTask.h"
#include "control/PoseLaws.h"

namespace osclab {

/// The pressing force f_s = −d·f of the sensed wrench (zero in free space), N.
double pressingForce(const ControllerInput& in, const Eigen::Vector3d& d);

/// The rotation of the task's force frame (ForceAxes) at the tool's rotation R_WT: its columns
/// the frame's axes in the base frame.
Eigen::Matrix3d forceFrameRotation(const ForceTask& task, const Eigen::Matrix3d& R_WT);
/// Ω̃ (6×6): d dᵀ for the one pressing direction, or, with several axes, blockdiag(R S_f Rᵀ,
/// R S_m Rᵀ) of the frame's selected force and moment axes.
Matrix6d forceSelection(const ForceTask& task, const Eigen::Matrix3d& R_WT);
/// The desired wrench W_d in contact (N, N·m, base frame): F_d along d, the other selected force
/// axes' force_other, zero moments.
Vector6d desiredWrench(const ForceTask& task, double F_d, const Eigen::Matrix3d& R_WT);

/// The force task's part of a motion/force law: its memory (the phases, the force integral) and
/// what it changes in the motion law's operational force.
class ForceTaskLaw {
  public:
    /// `motion_gains`: the motion law's kp, kv (the approach's and the release's velocity laws).
    ForceTaskLaw(const ForceTask& task, const Gains& motion_gains);
    const ForceTask& task() const { return task_; }
    /// The task's settings from the next tick on (the law too: the caller checks it with
    /// checkForceTask); its direction stays (Ω̃, the memory).
    void retune(const ForceTask& task);

    /// The memory at the task's start: the previous task's contact carried over when it pressed
    /// along the same direction; else the approach (or contact, when f_s already exceeds the
    /// detection threshold).
    ControllerMemory initialMemory(const ControllerInput& now,
                                   const ControllerMemory& previous) const;
    /// One servo tick: the contact detected; in contact the integral of F_d − f_s, held where
    /// k_fi·∫ alone would reach the saturation (anti-windup).
    void updateMemory(const ControllerInput& in, double period, ControllerMemory& memory) const;
    /// F_d d in contact, else zero.
    Eigen::Vector3d desiredForce(const ControllerMemory& memory) const;

    /// Whether correction() reads the motion law's desired motion at this memory (the impedance
    /// laws in contact).
    bool needsDesired(const ControllerMemory& memory) const;
    /// ΔF (Γ += Jᵀ ΔF on the motion law's torques) at the input's memory: F_m the motion law's
    /// F, `dynamic` whether the motion law applied it through Λ at this tick (its dynamic law, the
    /// policy not falling back), S its stiffness scale (the identity: the lab's non-dynamic law),
    /// `desired` the motion law's desired motion when needsDesired (else null).
    Vector6d correction(const ControllerInput& in, const Vector6d& F_m, bool dynamic,
                        const Matrix6d& S, const DesiredMotion* desired) const;

  private:
    void enterContact(const ControllerInput& in, ControllerMemory& m) const;
    /// Khatib's law over several axes (ForceAxes): ΔF = A (F*_f − Ω̃ F*_m) + Ω̃ W_d.
    Vector6d severalAxes(const ControllerInput& in, const Matrix6d& A, const Vector6d& Fm) const;
    Vector6d impedance(const ControllerInput& in, bool dynamic, const Matrix6d& A,
                       const Vector6d& F_m, const DesiredMotion& desired) const;
    ForceTask task_;
    Gains gains_;
};

/// A motion law with a force task: the controller `fcontrol on` runs over hold, goto or track.
/// Throws std::invalid_argument for a non-unit direction or a shaped impedance over a
/// non-dynamic law.
class MotionForceLaw : public UserController {
  public:
    MotionForceLaw(std::shared_ptr<const OperationalLaw> motion, const ForceTask& task);
    void torques(const ControllerInput& in, ControllerOutput& out) const override;
    bool desired(double t, DesiredMotion& d) const override { return motion_->desired(t, d); }
    bool operationalForce(const ControllerInput& in, Vector6d& F) const override {
        return motion_->operationalForce(in, F);
    }
    bool hasMemory() const override { return true; }
    ControllerMemory initialMemory(const ControllerInput& now,
                                   const ControllerMemory& previous) const override {
        return force_.initialMemory(now, previous);
    }
    void updateMemory(const ControllerInput& in, double period,
                      ControllerMemory& memory) const override {
        force_.updateMemory(in, period, memory);
    }
    Eigen::Vector3d desiredForce(const ControllerMemory& memory) const override {
        return force_.desiredForce(memory);
    }
    const ForceTask* forceTask() const override { return &force_.task(); }
    bool retuneForceTask(const ForceTask& task) override {
        force_.retune(task);
        return true;
    }

  private:
    std::shared_ptr<const OperationalLaw> motion_;
    ForceTaskLaw force_;
};

/// The task's parameters checked as a force law takes them: a unit direction (1e-9), the shaped
/// impedance only over a dynamic law, several axes only under Khatib's law with d among their
/// force axes. Throws std::invalid_argument.
void checkForceTask(const ForceTask& task, bool dynamic, const std::string& motion_name);

}  // namespace osclab
