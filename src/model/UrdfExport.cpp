#include "model/UrdfExport.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "model/Kinematics.h"

namespace osclab {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d rpyOf(const Matrix3d& R) {
    const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
    if (std::hypot(R(0, 0), R(1, 0)) < 1e-12) return {std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0};
    return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

namespace {

// The shortest text that reads back as the same double (std::to_chars), -0 written 0.
std::string num(double v) {
    if (v == 0.0) return "0";
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string triple(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string list(const Vector3d& v) {
    return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

// XML attribute text (names come from model files: escape what XML reserves).
std::string xml(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '&')
            out += "&amp;";
        else if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '"')
            out += "&quot;";
        else
            out += c;
    }
    return out;
}

std::string origin(const Isometry3d& X) {
    return "<origin xyz=\"" + triple(X.translation()) + "\" rpy=\"" + triple(rpyOf(X.linear())) +
           "\"/>";
}

bool isIdentity(const Isometry3d& X) { return X.matrix().isIdentity(0.0); }

void writeLink(std::ostream& u, const std::string& name, const MassProperties* mp) {
    if (!mp || (mp->mass == 0.0 && mp->inertia_com.isZero(0.0) && mp->com.isZero(0.0))) {
        u << "  <link name=\"" << name << "\"/>\n";
        return;
    }
    const Matrix3d& I = mp->inertia_com;
    u << "  <link name=\"" << name << "\">\n    <inertial>\n      <origin xyz=\"" << triple(mp->com)
      << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << num(mp->mass)
      << "\"/>\n      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\""
      << num(I(0, 2)) << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\""
      << num(I(2, 2)) << "\"/>\n    </inertial>\n  </link>\n";
}

void writeFixed(std::ostream& u, const std::string& name, const std::string& parent,
                const std::string& child, const Isometry3d& X) {
    u << "  <joint name=\"" << name << "\" type=\"fixed\">\n    <parent link=\"" << parent
      << "\"/>\n    <child link=\"" << child << "\"/>\n    " << origin(X) << "\n  </joint>\n";
}

// A limit URDF requires but the model leaves open is written 0 (the loader reads it as none).
std::string limitValue(double v) { return std::isfinite(v) ? num(v) : "0"; }

void writeMoving(std::ostream& u, const Joint& j, const JointFrame& f, const std::string& parent,
                 const std::string& child) {
    const bool bounded = std::isfinite(j.q_min) && std::isfinite(j.q_max);
    if (f.type == JointType::Prismatic && !bounded)
        throw ExportError("joint '" + j.name +
                          "' is prismatic without position limits, which URDF requires");
    const char* type = f.type == JointType::Prismatic ? "prismatic"
                       : bounded                      ? "revolute"
                                                      : "continuous";
    u << "  <joint name=\"" << xml(j.name) << "\" type=\"" << type << "\">\n    <parent link=\""
      << parent << "\"/>\n    <child link=\"" << child << "\"/>\n    " << origin(f.X_PJ)
      << "\n    <axis xyz=\"" << triple(f.axis) << "\"/>\n    <limit ";
    if (bounded) u << "lower=\"" << num(j.q_min) << "\" upper=\"" << num(j.q_max) << "\" ";
    const Friction& fr = j.friction;
    u << "effort=\"" << limitValue(j.torque_limit) << "\" velocity=\""
      << limitValue(j.velocity_limit) << "\"/>\n    <dynamics damping=\"" << num(fr.viscous)
      << "\" friction=\"" << num(0.5 * (fr.coulomb_pos + fr.coulomb_neg)) << "\"/>\n  </joint>\n";
}

std::string commented(const std::string& header, const std::string& mark) {
    std::istringstream in(header);
    std::string out;
    for (std::string line; std::getline(in, line);)
        out += (line.empty() ? mark.substr(0, mark.find_last_not_of(' ') + 1) : mark + line) + "\n";
    return out;
}

std::string urdfText(const RobotModel& model, const std::string& header) {
    std::ostringstream u;
    u << "<?xml version=\"1.0\"?>\n";
    if (!header.empty()) {
        std::string safe = header;  // "--" may not appear inside an XML comment
        for (std::size_t k; (k = safe.find("--")) != std::string::npos;) safe.replace(k, 2, "- -");
        u << "<!--\n" << commented(safe, "  ") << "-->\n";
    }
    u << "<robot name=\"" << xml(model.name) << "\">\n";
    bool open_limit = false;
    for (const Joint& j : model.joints)
        open_limit =
            open_limit || !std::isfinite(j.torque_limit) || !std::isfinite(j.velocity_limit);
    if (open_limit)
        u << "  <!-- effort=\"0\" or velocity=\"0\": no limit given (URDF requires both) -->\n";
    writeLink(u, "base", nullptr);
    std::string parent = "base";
    for (int i = 0; i < model.dof(); ++i) {
        const Joint& j = model.joints[static_cast<std::size_t>(i)];
        const JointFrame f = jointFrame(model, i);
        const std::string link = "link" + std::to_string(i + 1);
        if (isIdentity(f.X_ML)) {
            writeMoving(u, j, f, parent, link);
        } else {
            // Standard DH: the motion's frame, then the table's link frame.
            writeMoving(u, j, f, parent, link + "_moved");
            writeLink(u, link + "_moved", nullptr);
            writeFixed(u, xml(j.name) + "_dh", link + "_moved", link, f.X_ML);
        }
        writeLink(u, link, &j.link);
        parent = link;
    }
    writeFixed(u, "tool_mount", parent, "tool", Isometry3d(model.tool.T_last_tool));
    writeLink(u, "tool", model.tool.has_body ? &model.tool.body : nullptr);
    u << "</robot>\n";
    return u.str();
}

std::string overlayText(const RobotModel& model, const std::string& urdf_file_name,
                        const std::string& header) {
    std::ostringstream y;
    y << commented(header, "# ") << "# Format: docs/model-format.md, \"URDF\".\n"
      << "name: " << quoted(model.name) << "\nurdf: " << quoted(urdf_file_name)
      << "\nbase: base\ntip: tool\ngravity: " << list(model.gravity) << "\nmotors:\n";
    for (const Joint& j : model.joints)
        y << "  " << quoted(j.name) << ": {reflected_inertia: " << num(j.motor_inertia) << "}\n";
    y << "friction:\n";
    for (const Joint& j : model.joints) {
        const Friction& f = j.friction;
        y << "  " << quoted(j.name) << ": {viscous: " << num(f.viscous)
          << ", coulomb_pos: " << num(f.coulomb_pos) << ", coulomb_neg: " << num(-f.coulomb_neg)
          << ", static: " << num(f.static_level) << "}\n";
    }
    y << "end_effector:\n  operational_point: " << list(model.tool.p_tool_op) << "\n"
      << "friction_model: {coulomb_velocity: " << num(model.friction_smoothing.coulomb_velocity)
      << ", stribeck_velocity: " << num(model.friction_smoothing.stribeck_velocity) << "}\n"
      << "joint_stops: {stiffness: " << num(model.joint_stops.stiffness)
      << ", dissipation: " << num(model.joint_stops.dissipation) << "}\n";
    return y.str();
}

}  // namespace

UrdfExport exportUrdf(const RobotModel& model, const std::string& urdf_file_name,
                      const std::string& header) {
    for (int i = 0; i < model.dof(); ++i)
        for (int k = 0; k < i; ++k)
            if (model.joints[i].name == model.joints[k].name)
                throw ExportError("joints " + std::to_string(k + 1) + " and " +
                                  std::to_string(i + 1) + " are both named '" +
                                  model.joints[i].name + "', and URDF names must differ");
    return {urdfText(model, header), overlayText(model, urdf_file_name, header)};
}

}  // namespace osclab
