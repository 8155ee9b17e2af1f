#include "model/Kinematics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/Flatten.h"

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

DhConstants dhConstants(const DhRow& row) {
    DhConstants k;
    k.ca = std::cos(row.alpha);
    k.sa = std::sin(row.alpha);
    k.r00 = (1.0 - k.ca) + k.ca;  // Eigen's AngleAxis diagonal: (1 − c)·1·1 + c
    return k;
}

OSCLAB_FLATTEN Isometry3d dhTransformFast(DhConvention convention, const DhRow& row,
                                          const DhConstants& k, double q) {
    const double theta = q + row.theta_offset;
    const double c = std::cos(theta), s = std::sin(theta);
    const double rz22 = (1.0 - c) + c;  // RotZ(θ)'s (2, 2), as Eigen's AngleAxis has it
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    if (convention == DhConvention::Modified) {
        // RotX(α) RotZ(θ), and TransX(a) then TransZ(d) through them.
        R << k.r00 * c, -(k.r00 * s), 0.0,       //
            k.ca * s, k.ca * c, -(k.sa * rz22),  //
            k.sa * s, k.sa * c, k.ca * rz22;
        p << k.r00 * row.a, R(1, 2) * row.d, R(2, 2) * row.d;
    } else {
        // RotZ(θ) RotX(α), with TransZ(d) TransX(a) before RotX.
        R << c * k.r00, -(s * k.ca), s * k.sa,  //
            s * k.r00, c * k.ca, -(c * k.sa),   //
            0.0, rz22 * k.sa, rz22 * k.ca;
        p << c * row.a, s * row.a, rz22 * row.d;
    }
    Isometry3d T;
    T.linear() = R;
    T.translation() = p;
    T.makeAffine();  // the last row (0, 0, 0, 1)
    return T;
}

JointFrame jointFrame(const RobotModel& model, int i) {
    const Joint& j = model.joints.at(static_cast<std::size_t>(i));
    if (model.geometry == Geometry::JointFrames) return j.frame;
    JointFrame f;
    if (model.convention == DhConvention::Modified) {
        // RotX(α) TransX(a) RotZ(θ₀ + q) TransZ(d): TransZ commutes with RotZ(q).
        f.X_PJ = dhTransform(DhConvention::Modified, j.dh, 0.0);
    } else {
        // RotZ(θ₀ + q) TransZ(d) TransX(a) RotX(α): the motion first, the offsets after it.
        f.X_PJ = Isometry3d(AngleAxisd(j.dh.theta_offset, Vector3d::UnitZ()));
        DhRow rest = j.dh;
        rest.theta_offset = 0.0;
        f.X_ML = dhTransform(DhConvention::Standard, rest, 0.0);
    }
    return f;
}

Isometry3d jointMotion(const JointFrame& f, double q) {
    Isometry3d m = Isometry3d::Identity();
    if (f.type == JointType::Revolute) {
        m.linear() = AngleAxisd(q, f.axis).toRotationMatrix();
    } else {
        m.translation() = q * f.axis;
    }
    return m;
}

Vector3d jointAxisInLink(const JointFrame& frame) {
    return frame.X_ML.linear().transpose() * frame.axis;
}

double chainReach(const RobotModel& model) {
    double reach =
        model.tool.T_last_tool.topRightCorner<3, 1>().norm() + model.tool.p_tool_op.norm();
    for (int i = 0; i < model.dof(); ++i) {
        const JointFrame f = jointFrame(model, i);
        reach += f.X_PJ.translation().norm() + f.X_ML.translation().norm();
        if (f.type == JointType::Prismatic) {
            const Joint& j = model.joints[i];
            reach += std::max(std::abs(j.q_min), std::abs(j.q_max));
        }
    }
    return reach;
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
    out.prismatic.reserve(n);
    Isometry3d T = Isometry3d::Identity();
    for (int i = 0; i < n; ++i) {
        if (model.geometry == Geometry::Dh) {
            // The DH row's own product, as it always was (bit for bit): the same transform.
            const Isometry3d T_parent = T;
            T = T * dhTransform(model.convention, model.joints[i].dh, q[i]);
            const Isometry3d& T_axis = model.convention == DhConvention::Modified ? T : T_parent;
            out.axis.push_back(T_axis.linear().col(2));
            out.axis_origin.push_back(T_axis.translation());
            out.prismatic.push_back(false);
        } else {
            const JointFrame& f = model.joints[i].frame;
            const Isometry3d T_joint = T * f.X_PJ;
            out.axis.push_back(T_joint.linear() * f.axis);
            out.axis_origin.push_back(T_joint.translation());
            out.prismatic.push_back(f.type == JointType::Prismatic);
            T = T_joint * jointMotion(f, q[i]) * f.X_ML;
        }
        out.link.push_back(T);
    }
    out.tool = T * Isometry3d(model.tool.T_last_tool);
    out.p_op = out.tool * model.tool.p_tool_op;
    return out;
}

}  // namespace osclab
