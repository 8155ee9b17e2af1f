#pragma once
// The plant's forward dynamics in joint space, outside Simbody, for the steppers that integrate
// (q, q̇) themselves (rk4, dopri5):
//   q̈ = M(q)⁻¹ (Γ − b(q, q̇) − G(q)),
// with M (including M_add), b and G from osclab's SerialChainDynamics (OperationalSpace.h, from
// (q, q̇) alone; they agree with Simbody's forward dynamics of the plant to 1e-12, tested). Its
// scratch is sized once: no allocation per evaluation.

#include <Eigen/Cholesky>
#include <string>

#include "model/OperationalSpace.h"
#include "simulation/Stepper.h"

namespace osclab {

/// What a stepper on these dynamics takes from Simbody's State at the start of an advance: q, q̇,
/// the held (clamped) torque Γ and the actuator work W.
struct HeldJointState {
    Eigen::VectorXd q, dq, tau;
    double W = 0;
    explicit HeldJointState(int n) : q(n), dq(n), tau(n) {}
    /// Reads them from `state` (sized once: no allocation).
    void load(const Plant& plant, const SimTK::State& state);
};

/// Writes q, q̇ and W back into `state` at time t (W_f stays as it was).
void storeJointState(const Plant& plant, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                     double W, double t, SimTK::State& state);

/// Why a stepper on these dynamics (`name`: rk4, dopri5) cannot run under `c`, in one line;
/// empty when it can. `sampled_reason` and `friction_reason` say why it needs a sampled servo and
/// why it leaves friction out.
std::string refusedByJointSpaceDynamics(const char* name, const StepperConditions& c,
                                        const std::string& sampled_reason,
                                        const std::string& friction_reason);

class JointAcceleration {
  public:
    explicit JointAcceleration(const Plant& plant);

    /// q̈ at (q, q̇) under the torque Γ, into a. Throws std::runtime_error (naming `who`, the
    /// integrator) when M is not positive definite.
    void operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& tau,
                    Eigen::VectorXd& a, const char* who);
    /// q̈ from M, b and G already computed (the servo's model of this state), into a; M's factor
    /// is reused when `m` is this object's own last model.
    void solve(const OpSpaceData& m, const Eigen::VectorXd& tau, Eigen::VectorXd& a,
               const char* who);
    long evaluations() const { return evaluations_; }

    /// The model of the last evaluation (geometry, J, M, b, G and the velocity products) when it
    /// was at exactly (q, q̇); null otherwise. A caller may complete it (completeOperationalSpace)
    /// but not change M, b or G.
    OpSpaceData* modelAt(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

  private:
    // q̈ into a through the fixed-size factor L (6 or 7 joints); false when M is not positive
    // definite.
    template <int N>
    bool solveFixed(const Eigen::MatrixXd& M, bool own, Eigen::Matrix<double, N, N>& L,
                    Eigen::VectorXd& a);

    const Plant& plant_;
    OpSpaceData data_;
    Eigen::VectorXd q_data_;  // the q data_ was computed at (its q̇ is data_.dq)
    bool has_data_ = false;
    bool factored_ = false;  // the factor below holds that of data_.M
    bool positive_ = false;  // the last fixed-size factor is whole (M positive definite)
    // M = L Lᵀ: for 6 and 7 joints in fixed-size storage, written out (Triangular.h: the doubles
    // of llt_'s factor and solve; tested), for other sizes by llt_.
    Eigen::LLT<Eigen::MatrixXd> llt_;
    Eigen::Matrix<double, 6, 6> L6_;
    Eigen::Matrix<double, 7, 7> L7_;
    Eigen::VectorXd rhs_;
    long evaluations_ = 0;  // dynamics computed from (q, q̇), not the reused ones
};

}  // namespace osclab
