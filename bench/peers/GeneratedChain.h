#pragma once
// Generated serial arms of n revolute joints for the scaling benchmark: the PUMA's twist pattern
// (α = 0, −π/2, 0, π/2, −π/2, π/2) repeated, with link lengths, masses and inertias that shrink
// along the chain, reflected motor inertia on every joint and a tool at the end. Realizable
// inertias, modified DH.

#include <cmath>
#include <string>

#include "model/RobotModel.h"

namespace osclab::peers {

inline RobotModel generatedChain(int n) {
    RobotModel m;
    m.name = "generated " + std::to_string(n) + "-joint chain";
    m.source_file = "(generated)";
    m.convention = DhConvention::Modified;
    const double alpha[6] = {0, -M_PI / 2, 0, M_PI / 2, -M_PI / 2, M_PI / 2};
    for (int i = 0; i < n; ++i) {
        Joint j;
        j.name = "j" + std::to_string(i + 1);
        const double s = std::pow(0.97, i);  // shrinking along the chain
        j.dh.alpha = alpha[i % 6];
        j.dh.a = i % 6 == 2 ? 0.3 * s : 0.02 * s;
        j.dh.d = i % 6 == 3 ? 0.25 * s : 0.05 * s;
        j.link.mass = 4.0 * s;
        j.link.com = Eigen::Vector3d(0.03, -0.02, 0.05) * s;
        j.link.inertia_com = Eigen::Vector3d(0.03, 0.04, 0.05).asDiagonal();
        j.link.inertia_com *= s * s;
        j.motor_inertia = 0.2 * s;
        m.joints.push_back(j);
    }
    m.tool.has_body = true;
    m.tool.T_last_tool(2, 3) = 0.06;
    m.tool.body.mass = 0.2;
    m.tool.body.com = Eigen::Vector3d(0, 0, 0.05);
    m.tool.body.inertia_com = Eigen::Vector3d(0.01, 0.01, 0.02).asDiagonal();
    m.tool.p_tool_op = Eigen::Vector3d(0, 0, 0.1);
    return m;
}

}  // namespace osclab::peers
