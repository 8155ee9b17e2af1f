#pragma once
// A UserController (control/UserController.h, public) as one of the servo's controllers: the
// input's view over the servo's ControlInput, computed on demand, and the output's way back.
// Internal to the library.

#include <memory>
#include <optional>
#include <string>

#include "control/Controllers.h"
#include "control/UserController.h"
#include "model/Singularity.h"

namespace osclab {

/// The public parameters of the internal ones (the task's, as a mode starting now takes them).
ControllerParameters publicParameters(const ControlParameters& p);

/// The servo's input seen through the public interface; what it computes on demand is computed
/// once per view (one view per tick).
class ControllerInputView : public ControllerInput {
  public:
    /// What of the singularity report the driver computed into in.singularity (the controller's
    /// readsSingularity and readsSigmaMin): the view reads that, and computes the rest itself.
    enum class Given { None, Flags, Full };
    ControllerInputView(const ControlInput& in, const ControllerParameters& parameters,
                        const OpDynamicsPolicy* policy, Given given = Given::None);
    double t() const override { return in_.t; }
    int dof() const override { return static_cast<int>(in_.q.size()); }
    const Eigen::VectorXd& q() const override { return in_.q; }
    const Eigen::VectorXd& dq() const override { return in_.model.dq; }
    const ControllerParameters& parameters() const override { return parameters_; }
    const Eigen::Vector3d& position() const override { return in_.model.p_WT; }
    const Eigen::Matrix3d& rotation() const override { return in_.model.R_WT; }
    OperationalVector pose(const OrientationParams* reference) const override;
    const Vector6d& twist() const override;
    const Matrix6Xd& J() const override { return in_.model.J; }
    const Vector6d& JdotQdot() const override { return in_.model.Jdot_qdot; }
    const Eigen::MatrixXd& M() const override { return in_.model.M; }
    const Eigen::VectorXd& b() const override { return in_.model.b; }
    const Eigen::VectorXd& G() const override { return in_.model.G; }
    const Matrix6d& Lambda() const override { return in_.model.Lambda; }
    const Vector6d& mu() const override { return in_.model.mu; }
    const Vector6d& p() const override { return in_.model.p; }
    const Eigen::MatrixXd& Jbar() const override { return in_.model.Jbar; }
    const Eigen::MatrixXd& N() const override;
    double sigmaMin() const override;
    const SingularityFlags& singular() const override;
    bool opDynamics(const Vector6d& F, Eigen::VectorXd& tau) const override;
    const Vector6d& sensedWrench() const override;
    const ControllerMemory& memory() const override;

    const ControlInput& input() const { return in_; }

  private:
    const SingularityReport& report(bool sigma) const;
    const ControlInput& in_;
    const ControllerParameters& parameters_;
    const OpDynamicsPolicy* policy_;
    Given given_;
    // What is computed on demand, in the view itself: no allocation per tick.
    struct Cache {
        std::optional<Vector6d> twist;
        std::optional<Eigen::MatrixXd> N;
        std::optional<SingularityReport> flags, full;  // the flags alone; with σ_min (the SVD)
        std::optional<SingularityFlags> singular;
    };
    mutable Cache cache_;
};

/// `controller` (made by the declaration `name`, from `origin`) as a servo controller.
/// `parameters` are those it started with; `policy` the session's OpDynamics policy.
std::unique_ptr<Controller> makeUserController(std::string name, std::string origin,
                                               std::unique_ptr<UserController> controller,
                                               const ControllerParameters& parameters,
                                               std::shared_ptr<const OpDynamicsPolicy> policy);

/// A built-in law written on the public interface (control/JointLaws.h) as the servo's
/// controller of `mode`: named as the mode, its origin "built-in", its torques passed on as they
/// are (as the other built-ins': a NaN meets the plant's divergence guard, not a ControllerError).
std::unique_ptr<Controller> makeBuiltInController(ControlMode mode,
                                                  std::unique_ptr<UserController> law,
                                                  const ControllerParameters& parameters,
                                                  std::shared_ptr<const OpDynamicsPolicy> policy);

/// The servo's form of a controller's desired motion.
DesiredState desiredState(const DesiredMotion& m);

/// The name and origin of a user controller (empty for the built-ins).
std::string userControllerOrigin(const Controller& c);

}  // namespace osclab
