#include "model/ModelPerturbation.h"

#include <cmath>
#include <cstdlib>

namespace osclab {

std::string linkPropertyName(LinkProperty p) {
    switch (p) {
        case LinkProperty::Mass:
            return "mass";
        case LinkProperty::Com:
            return "com";
        case LinkProperty::Inertia:
            return "inertia";
    }
    return "?";
}

LinkProperty parseLinkProperty(const std::string& name) {
    if (name == "mass") return LinkProperty::Mass;
    if (name == "com") return LinkProperty::Com;
    if (name == "inertia") return LinkProperty::Inertia;
    throw std::invalid_argument("'" + name + "' is not a link property (mass, com, inertia)");
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d S;
    S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return S;
}

// The inertia about `c` of a body of mass m, centre of mass `com` and inertia I about it.
Eigen::Matrix3d inertiaAbout(const MassProperties& b, const Eigen::Vector3d& c) {
    const Eigen::Matrix3d S = skew(b.com - c);
    return b.inertia_com - b.mass * S * S;
}

}  // namespace

RobotModel withPayload(const RobotModel& model, double mass, const Eigen::Vector3d& com) {
    if (!(mass >= 0) || !std::isfinite(mass))
        throw std::invalid_argument("a payload's mass must be a finite number of kg >= 0");
    if (!com.allFinite()) throw std::invalid_argument("a payload's position must be finite");
    RobotModel m = model;
    if (mass == 0) return m;
    MassProperties& body = m.tool.body;
    if (!m.tool.has_body) body = MassProperties{};
    const double total = body.mass + mass;
    const Eigen::Vector3d c = (body.mass * body.com + mass * com) / total;
    MassProperties point{mass, com, Eigen::Matrix3d::Zero()};
    const Eigen::Matrix3d I = inertiaAbout(body, c) + inertiaAbout(point, c);
    body = MassProperties{total, c, 0.5 * (I + I.transpose())};
    m.tool.has_body = true;
    m.realized = {};  // the plant realizes the changed mass properties again
    return m;
}

RobotModel withPerturbedLink(const RobotModel& model, int joint, LinkProperty property,
                             double factor) {
    if (joint < 0 || joint >= model.dof())
        throw std::invalid_argument("no link " + std::to_string(joint + 1) + " (the arm has " +
                                    std::to_string(model.dof()) + ")");
    if (!(factor > 0) || !std::isfinite(factor))
        throw std::invalid_argument("a perturbation's factor must be a finite number > 0");
    RobotModel m = model;
    MassProperties& link = m.joints[static_cast<std::size_t>(joint)].link;
    switch (property) {
        case LinkProperty::Mass:
            link.mass *= factor;
            link.inertia_com *= factor;
            break;
        case LinkProperty::Com:
            link.com *= factor;
            break;
        case LinkProperty::Inertia:
            link.inertia_com *= factor;
            break;
    }
    m.realized = {};
    return m;
}

int jointIndex(const RobotModel& model, const std::string& s) {
    char* end = nullptr;
    const long k = std::strtol(s.c_str(), &end, 10);
    if (!s.empty() && end == s.c_str() + s.size())
        return k >= 1 && k <= model.dof() ? int(k - 1) : -1;
    for (int i = 0; i < model.dof(); ++i)
        if (model.joints[static_cast<std::size_t>(i)].name == s) return i;
    return -1;
}

}  // namespace osclab
