#include "model/Kinematics.h"

#include <stdexcept>
#include <string>

namespace osclab {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d dhTransform(DhConvention convention, const DhRow& row, double q) {
    const double theta = q + row.theta_offset;
    Isometry3d T = Isometry3d::Identity();
    if (convention == DhConvention::Modified) {
        // RotX(α) TransX(a) RotZ(θ) TransZ(d)
        T.rotate(AngleAxisd(row.alpha, Vector3d::UnitX()));
        T.translate(Vector3d(row.a, 0, 0));
        T.rotate(AngleAxisd(theta, Vector3d::UnitZ()));
        T.translate(Vector3d(0, 0, row.d));
    } else {
        // RotZ(θ) TransZ(d) TransX(a) RotX(α)
        T.rotate(AngleAxisd(theta, Vector3d::UnitZ()));
        T.translate(Vector3d(row.a, 0, row.d));
        T.rotate(AngleAxisd(row.alpha, Vector3d::UnitX()));
    }
    return T;
}

Vector3d jointAxisInLink(DhConvention convention, const DhRow& row) {
    if (convention == DhConvention::Modified) return Vector3d::UnitZ();
    // Link i rotates about z(i−1); in frame i that axis is RotX(α)ᵀ z (translations don't matter).
    return AngleAxisd(row.alpha, Vector3d::UnitX()).inverse() * Vector3d::UnitZ();
}

ChainPoses computeChainPoses(const RobotModel& model, const Eigen::VectorXd& q) {
    const int n = model.dof();
    if (q.size() != n) {
        throw std::invalid_argument("computeChainPoses: q has " + std::to_string(q.size()) +
                                    " entries, the model has " + std::to_string(n) + " joints");
    }
    ChainPoses out;
    out.link.reserve(n);
    out.axis.reserve(n);
    out.axis_origin.reserve(n);
    Isometry3d T = Isometry3d::Identity();
    for (int i = 0; i < n; ++i) {
        const Isometry3d T_parent = T;
        T = T * dhTransform(model.convention, model.joints[i].dh, q[i]);
        if (model.convention == DhConvention::Modified) {
            out.axis.push_back(T.linear().col(2));
            out.axis_origin.push_back(T.translation());
        } else {
            out.axis.push_back(T_parent.linear().col(2));
            out.axis_origin.push_back(T_parent.translation());
        }
        out.link.push_back(T);
    }
    out.tool = T * Isometry3d(model.tool.T_last_tool);
    out.p_op = out.tool * model.tool.p_tool_op;
    return out;
}

}  // namespace osclab
