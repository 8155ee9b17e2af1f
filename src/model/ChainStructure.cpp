#include "model/ChainStructure.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "model/Flatten.h"
#include "model/Kinematics.h"
#include "model/RealizedInertia.h"

namespace osclab {

namespace {

// a·b summed from the first term on, as Simbody's Mat × Vec sums it: the axes below are the same
// doubles as the mobilizer frames' that Plant builds with Simbody (tested bit for bit).
double dot3(double a0, double a1, double a2, const Eigen::Vector3d& b) {
    return a0 * b[0] + a1 * b[1] + a2 * b[2];
}

// Joint i's axis and origin in its body: the Plant's mobilizer M frame (Plant::mobilizerFrames).
void jointInBody(const RobotModel& m, int i, bool prismatic, Eigen::Vector3d& axis,
                 Eigen::Vector3d& origin) {
    const Joint& j = m.joints[static_cast<std::size_t>(i)];
    if (m.geometry == Geometry::Dh) {
        if (m.convention == DhConvention::Modified) {  // M is the body frame
            axis = Eigen::Vector3d::UnitZ();
            origin = Eigen::Vector3d::Zero();
            return;
        }
        // M = (TransZ(d) TransX(a) RotX(α))⁻¹: its z axis is the third row of R, its origin −Rᵀp.
        DhRow rest = j.dh;
        rest.theta_offset = 0.0;
        const Eigen::Isometry3d T = dhTransform(DhConvention::Standard, rest, 0.0);
        const Eigen::Matrix3d R = T.linear();
        const Eigen::Vector3d p = T.translation();
        axis = R.row(2).transpose();
        for (int r = 0; r < 3; ++r) origin[r] = -dot3(R(0, r), R(1, r), R(2, r), p);
        return;
    }
    // M = X_ML⁻¹ · R_u, R_u taking z (a pin's) or x (a slider's) to the unit axis u: the axis in
    // the body is R_ML⁻¹ u, the origin X_ML⁻¹'s.
    const Eigen::Isometry3d X_LM = j.frame.X_ML.inverse();
    const Eigen::Vector3d& a = j.frame.axis;
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const Eigen::Vector3d u(a[0] / n, a[1] / n, a[2] / n);
    const Eigen::Matrix3d& R = X_LM.linear();
    for (int r = 0; r < 3; ++r) axis[r] = dot3(R(r, 0), R(r, 1), R(r, 2), u);
    origin = X_LM.translation();
    (void)prismatic;  // a slider's x axis and a pin's z axis are both u
}

const RobotModel& withJoints(const RobotModel& m) {
    if (m.dof() == 0) throw std::invalid_argument("ChainStructure: the model has no joints");
    return m;
}

}  // namespace

ChainStructure::ChainStructure(RobotModel model)
    : model_(std::move(model)), realized_(realizedInertiasOf(withJoints(model_))) {
    const int n = model_.dof();
    for (int i = 0; i < n; ++i) {
        const bool slides =
            model_.geometry == Geometry::JointFrames &&
            model_.joints[static_cast<std::size_t>(i)].frame.type == JointType::Prismatic;
        prismatic_.push_back(slides);
        Eigen::Vector3d axis, origin;
        jointInBody(model_, i, slides, axis, origin);
        axis_.push_back(axis);
        origin_.push_back(origin);
        bodies_.push_back({i, realized_.link[static_cast<std::size_t>(i)]});
        dh_.push_back(dhConstants(model_.joints[static_cast<std::size_t>(i)].dh));
    }
    if (model_.tool.has_body) bodies_.push_back({n - 1, model_.tool.body});
}

OSCLAB_FLATTEN void ChainStructure::placeBody(std::size_t k, const Eigen::Matrix3d& R_WB,
                                              const Eigen::Vector3d& p_WB,
                                              SerialChainDynamics& chain) const {
    const Body& b = bodies_[k];
    const MassProperties& mp = b.mass_properties;
    chain.body[k] = osclab::placeBody(b.joint, mp.mass, mp.com, mp.inertia_com, R_WB, p_WB);
    if (k < static_cast<std::size_t>(dof()))
        chain.setJointAxis(static_cast<int>(k), R_WB * axis_[k], R_WB * origin_[k] + p_WB);
}

}  // namespace osclab
