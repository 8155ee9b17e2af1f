#include "control/NullSpace.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

namespace osclab {

namespace {
// A task has at most 6 rows: fixed-capacity storage, no allocation.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
}  // namespace

std::string nullSpacePolicyName(NullSpacePolicy policy) {
    switch (policy) {
        case NullSpacePolicy::Dynamic:
            return "dynamic";
        case NullSpacePolicy::Kinematic:
            return "kinematic";
        case NullSpacePolicy::None:
            return "none";
    }
    return "?";
}

NullSpacePolicy parseNullSpacePolicy(const std::string& name) {
    if (name == "dynamic") return NullSpacePolicy::Dynamic;
    if (name == "kinematic") return NullSpacePolicy::Kinematic;
    if (name == "none") return NullSpacePolicy::None;
    throw std::invalid_argument("'" + name +
                                "' is not a null-space policy (dynamic, kinematic, none)");
}

void nullSpaceProjectorTranspose(NullSpacePolicy policy, const Eigen::Ref<const Eigen::MatrixXd>& J,
                                 const Eigen::Ref<const Eigen::MatrixXd>& Jbar,
                                 Eigen::MatrixXd& NT) {
    const Eigen::Index n = J.cols();
    NT.setIdentity(n, n);
    switch (policy) {
        case NullSpacePolicy::Dynamic:
            NT.noalias() -= J.transpose() * Jbar.transpose();
            return;
        case NullSpacePolicy::Kinematic: {
            // J⁺ = Jᵀ (J Jᵀ)⁻¹ for a full-rank J: Nᵀ = 1 − Jᵀ (J Jᵀ)⁻¹ J, symmetric.
            const Small JJt = J * J.transpose();
            const Small W = Eigen::LDLT<Small>(JJt).solve(Small::Identity(J.rows(), J.rows()));
            for (Eigen::Index c = 0; c < n; ++c) {  // column by column: no n-sized temporary
                const SmallVector w = W * J.col(c);
                NT.col(c).noalias() -= J.transpose() * w;
            }
            return;
        }
        case NullSpacePolicy::None:
            NT.setZero(n, n);
            return;
    }
}

void nullSpaceProjectorTranspose(NullSpacePolicy policy, const OpSpaceData& d,
                                 Eigen::MatrixXd& NT) {
    nullSpaceProjectorTranspose(policy, d.J, d.Jbar, NT);
}

void addJointLimitPush(const JointLimitAvoidance& limits, const Eigen::VectorXd& q,
                       Eigen::VectorXd& a) {
    if (!limits.on || limits.q_min.size() != q.size() || limits.q_max.size() != q.size()) return;
    const double r0 = limits.margin;
    const double k = limits.gain * r0 * r0 * r0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
        const double below = q[i] - limits.q_min[i], above = limits.q_max[i] - q[i];
        const double rho = std::max(std::min(below, above), 0.25 * r0);
        if (!(std::min(below, above) < r0)) continue;  // outside the margin (or no finite limit)
        const double push = k * (1.0 / rho - 1.0 / r0) / (rho * rho);
        a[i] += below < above ? push : -push;
    }
}

void postureAcceleration(const PostureTask& task, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& dq, Eigen::VectorXd& a) {
    a = -task.gains.kv * dq;
    if (task.hasPosture(q)) a.noalias() -= task.gains.kp * (q - task.q_posture);
    addJointLimitPush(task.limits, q, a);
}

NullSpaceTerms addNullSpaceTorque(NullSpacePolicy policy, const PostureTask& task,
                                  NullSpaceForm form, const Eigen::Ref<const Eigen::MatrixXd>& J,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Jbar,
                                  const OpSpaceData& d, const Eigen::VectorXd& q,
                                  NullSpaceScratch& s, Eigen::VectorXd& tau) {
    NullSpaceTerms terms;
    // The self-motion ‖(1 − J̄J) q̇‖, whatever the policy: the motion the task does not see.
    const SmallVector task_velocity = J * d.dq;
    s.a.noalias() = Jbar * task_velocity;
    terms.self_motion = (d.dq - s.a).norm();
    if (task.hasPosture(q)) terms.posture_error = (q - task.q_posture).norm();
    if (policy == NullSpacePolicy::None) return terms;
    postureAcceleration(task, q, d.dq, s.a);
    if (form == NullSpaceForm::Plain) {
        s.gamma0 = s.a;
    } else {
        s.gamma0.noalias() = d.M * s.a;
        if (form == NullSpaceForm::Dynamic) {
            s.gamma0 += d.b;
            s.gamma0 += d.G;
        }
    }
    nullSpaceProjectorTranspose(policy, J, Jbar, s.NT);
    s.a.noalias() = s.NT * s.gamma0;
    terms.torque_norm = s.a.norm();
    terms.power = s.a.dot(d.dq);
    tau += s.a;
    return terms;
}

}  // namespace osclab
