#pragma once
// The null space of the operational task (Khatib 1987). With the dynamically consistent
// generalized inverse J̄ = M⁻¹ Jᵀ Λ, the projector N = 1 − J̄ J maps joint velocities onto the
// self-motions that leave the task still, and torques Nᵀ Γ₀ cause no task acceleration:
// J M⁻¹ Nᵀ = 0. The kinematic projector 1 − J⁺J (J⁺ the Moore–Penrose pseudo-inverse) is the
// same only when M is a multiple of 1: its torques disturb the task, which is what the
// redundancy study measures. Pure Eigen, no Simbody.

#include <Eigen/Core>
#include <string>

#include "control/OperationalLaws.h"
#include "control/TaskSpace.h"
#include "model/OperationalSpace.h"

namespace osclab {

/// How Γ₀ is formed from Γ₀′, by what the operational part of the command already holds:
enum class NullSpaceForm {
    /// the dynamic law Jᵀ(ΛF + μ + p), which compensates only the task's share of b and G:
    /// Γ₀ = M Γ₀′ + b + G, so that the arm's whole b and G are compensated (jhold's law);
    Dynamic,
    /// a law that compensates b and G in joint space itself (the damped policy's damping, the
    /// lab's fallback): Γ₀ = M Γ₀′;
    Scaled,
    /// the non-dynamic modes, Γ = JᵀF + G: Γ₀ = Γ₀′ (the same units as njhold's).
    Plain,
};

/// The null-space joint-limit task: a joint within `margin` of a limit is pushed back by Khatib's
/// FIRAS potential (1986), a_i = k ρ₀³ (1/ρ − 1/ρ₀)/ρ² at the distance ρ < ρ₀ from the limit
/// (ρ₀ = margin; ρ taken no smaller than ρ₀/4, so the push stays finite past the limit): 4k at
/// half the margin, 48k at a quarter of it and beyond, zero (and smooth) at the margin's edge. It
/// acts in the task's null space, so it never disturbs the task: it uses the redundancy to stay
/// off the limits, and where the task itself needs a joint at its limit the plant's stops
/// (`jlimit`) still hold it.
struct JointLimitAvoidance {
    bool on = false;
    double margin = 0.17453292519943295;  ///< ρ₀, rad (10°)
    double gain = 10.0;                   ///< k, 1/s²
    Eigen::VectorXd q_min, q_max;         ///< the joints' limits; empty: none known (no push)
};
/// Adds the push of `limits` at q to a (size n): a_i += k ρ₀³ (1/ρ − 1/ρ₀)/ρ², away from the
/// nearer limit.
void addJointLimitPush(const JointLimitAvoidance& limits, const Eigen::VectorXd& q,
                       Eigen::VectorXd& a);

/// The secondary task below the operational one: a joint-space PD toward the posture q_p,
/// Γ₀′ = −kp (q − q_p) − kv q̇, or, without a posture (`posture off`), the damping −kv q̇ alone;
/// plus the joint-limit push when that is on.
struct PostureTask {
    bool posture = true;        ///< false: damping only
    Gains gains{25.0, 10.0};    ///< 1/s², 1/s (critically damped)
    Eigen::VectorXd q_posture;  ///< q_p; empty: the configuration when the task starts
    JointLimitAvoidance limits;
    /// Whether the PD toward q_p acts at q (a posture set, of q's size).
    bool hasPosture(const Eigen::VectorXd& q) const {
        return posture && q_posture.size() == q.size();
    }
};
/// Γ₀′ of `task` at q, q̇ into a (size n).
void postureAcceleration(const PostureTask& task, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& dq, Eigen::VectorXd& a);

/// Nᵀ (n×n) for `policy` of a task with Jacobian J (m×n, m ≤ 6) and J̄ = M⁻¹JᵀΛ (n×m); zero
/// for None.
void nullSpaceProjectorTranspose(NullSpacePolicy policy, const Eigen::Ref<const Eigen::MatrixXd>& J,
                                 const Eigen::Ref<const Eigen::MatrixXd>& Jbar,
                                 Eigen::MatrixXd& NT);
/// The same for the full pose task at `d` (d.J, d.Jbar).
void nullSpaceProjectorTranspose(NullSpacePolicy policy, const OpSpaceData& d, Eigen::MatrixXd& NT);

/// What the null-space part of a command did, for the gather file.
struct NullSpaceTerms {
    double torque_norm = 0.0;    ///< ‖Nᵀ Γ₀‖, N·m
    double posture_error = 0.0;  ///< ‖q − q_p‖, rad (0 without a posture)
    double self_motion = 0.0;    ///< ‖N q̇‖ with the dynamically consistent N, rad/s
    double power = 0.0;          ///< (Nᵀ Γ₀)·q̇, W: what the null-space torque puts in
};

/// Work space of addNullSpaceTorque, sized once for n joints (no allocation per tick).
struct NullSpaceScratch {
    explicit NullSpaceScratch(int n = 0) : NT(n, n), a(n), gamma0(n) {}
    Eigen::MatrixXd NT;
    Eigen::VectorXd a, gamma0;
};

/// Adds Nᵀ Γ₀ to tau (size n) for the posture task at q, q̇ = d.dq (M, b, G from d), in the null
/// space of the task (J, J̄), Γ₀ of the given form (the posture used only when q_posture has n
/// entries). Returns the terms.
NullSpaceTerms addNullSpaceTorque(NullSpacePolicy policy, const PostureTask& task,
                                  NullSpaceForm form, const Eigen::Ref<const Eigen::MatrixXd>& J,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Jbar,
                                  const OpSpaceData& d, const Eigen::VectorXd& q,
                                  NullSpaceScratch& s, Eigen::VectorXd& tau);

}  // namespace osclab
