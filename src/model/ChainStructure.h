#pragma once
// What the operational-space quantities need of a serial arm besides q and q̇, from its model
// alone: each moving body (the links, then a welded tool) with the joint that moves it and its
// realizable mass properties (RealizedInertia.h), each joint's axis and origin in its own body
// and whether it slides, and the constant joint-space inertia M_add. The structure of the arm,
// as Pinocchio's Model is: no state, and no Simbody system built. The Plant builds its Simbody
// system from the same model and places its bodies through this structure, so that the realized
// path and the (q, q̇) path (OperationalSpace.h) read the same numbers. Pure: Eigen only.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "model/Kinematics.h"
#include "model/RobotModel.h"
#include "model/SerialChainDynamics.h"

namespace osclab {

class ChainStructure {
  public:
    /// Throws std::invalid_argument for a model without joints or whose inertias cannot be
    /// realized (RealizedInertia.h: "joint N (name): reason"). Builds nothing of Simbody's.
    explicit ChainStructure(RobotModel model);

    const RobotModel& model() const { return model_; }
    int dof() const { return model_.dof(); }

    /// A moving body: the joint that moves it (0-based) and its mass properties (body frame).
    struct Body {
        int joint;
        MassProperties mass_properties;
    };
    /// The links in joint order, then the welded tool when the model has one.
    const std::vector<Body>& bodies() const { return bodies_; }
    /// Whether joint i slides (prismatic) rather than turns.
    bool isPrismatic(int i) const { return prismatic_[static_cast<std::size_t>(i)]; }
    /// Joint i's axis (unit) and a point on it, in its body's frame: the Simbody mobilizer's M
    /// frame (its z axis for a pin, its x axis for a slider, and its origin).
    const Eigen::Vector3d& axisInBody(int i) const { return axis_[static_cast<std::size_t>(i)]; }
    const Eigen::Vector3d& originInBody(int i) const {
        return origin_[static_cast<std::size_t>(i)];
    }
    /// Joint i's DH constants (cos α, sin α: Kinematics.h), for the servo's link transforms.
    const DhConstants& dhConstantsOf(int i) const { return dh_[static_cast<std::size_t>(i)]; }
    /// The constant joint-space inertia added to the rigid bodies' M (n×n).
    const Eigen::MatrixXd& M_add() const { return realized_.M_add; }
    const RealizedInertias& realized() const { return realized_; }

    /// Body k placed at rotation R_WB and origin p_WB (base frame): its mass properties into
    /// chain.body[k] and, for a joint body (k < dof), the joint's axis and origin.
    void placeBody(std::size_t k, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB,
                   SerialChainDynamics& chain) const;

  private:
    RobotModel model_;
    RealizedInertias realized_;
    std::vector<Body> bodies_;
    std::vector<bool> prismatic_;
    std::vector<Eigen::Vector3d> axis_, origin_;
    std::vector<DhConstants> dh_;
};

}  // namespace osclab
