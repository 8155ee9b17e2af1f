#include "contact/Scene.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/Files.h"
#include "model/YamlReader.h"

namespace osclab {

std::string surfaceKindName(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Table:
            return "table";
        case SurfaceKind::Plane:
            return "plane";
        case SurfaceKind::Box:
            return "box";
    }
    return "?";
}

Eigen::Vector3d Surface::halfSpaceNormal() const {
    return kind == SurfaceKind::Plane ? normal : Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d Surface::halfSpacePoint() const {
    return kind == SurfaceKind::Plane ? point : Eigen::Vector3d(0, 0, height);
}

double Surface::signedDistance(const Eigen::Vector3d& p_W) const {
    if (kind != SurfaceKind::Box) return halfSpaceNormal().dot(p_W - halfSpacePoint());
    const Eigen::Vector3d p_B = rotation.transpose() * (p_W - center);
    const Eigen::Vector3d d = p_B.cwiseAbs() - half;
    return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

Eigen::Vector3d Surface::outwardNormal(const Eigen::Vector3d& p_W) const {
    if (kind != SurfaceKind::Box) return halfSpaceNormal();
    const Eigen::Vector3d p_B = rotation.transpose() * (p_W - center);
    const Eigen::Vector3d d = p_B.cwiseAbs() - half;
    Eigen::Vector3d n_B = Eigen::Vector3d::Zero();
    if (d.maxCoeff() <= 0) {  // inside: the nearest face's
        int face = 0;
        d.maxCoeff(&face);
        n_B[face] = p_B[face] >= 0 ? 1 : -1;
    } else {
        const Eigen::Vector3d q_B = p_B.cwiseMax(-half).cwiseMin(half);
        n_B = (p_B - q_B).normalized();
    }
    return rotation * n_B;
}

const Surface& Scene::surface(const std::string& wanted) const {
    std::string names;
    for (const Surface& s : surfaces) {
        if (s.name == wanted) return s;
        names += (names.empty() ? "" : ", ") + s.name;
    }
    throw std::invalid_argument("no surface '" + wanted + "' in the scene (it has: " +
                                (names.empty() ? std::string("none") : names) + ")");
}

ContactMaterial toolMaterial(const Scene& scene) {
    if (scene.tool.material_given || scene.surfaces.empty()) return scene.tool.material;
    ContactMaterial m = scene.surfaces.front().material;
    m.stiffness = scene.tool.material.stiffness;
    return m;
}

namespace {

using detail::Reader;

// A value of `map[key]` in [lo, hi] (or the fallback when absent).
double ranged(const Reader& r, const YAML::Node& map, const std::string& path, const char* key,
              double fallback, double lo, double hi, bool lo_open, const char* unit) {
    const double v = r.optional(map, path, key, fallback);
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        std::ostringstream what;
        what << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]"
             << (*unit != '\0' ? " " : "") << unit << ", got " << v;
        r.fail(map[key], Reader::join(path, key), what.str());
    }
    return v;
}

ContactMaterial material(const Reader& r, const YAML::Node& node, const std::string& path,
                         const ContactMaterial& fallback) {
    ContactMaterial m;
    m.stiffness = ranged(r, node, path, "stiffness", fallback.stiffness, 1e3, 1e12, true, "Pa");
    m.dissipation =
        ranged(r, node, path, "dissipation", fallback.dissipation, 0, 100, false, "s/m");
    m.mu_static = ranged(r, node, path, "mu_static", fallback.mu_static, 0, 5, false, "");
    m.mu_dynamic = ranged(r, node, path, "mu_dynamic", fallback.mu_dynamic, 0, 5, false, "");
    m.mu_viscous = ranged(r, node, path, "mu_viscous", fallback.mu_viscous, 0, 100, false, "s/m");
    if (m.mu_static < m.mu_dynamic) {
        r.fail(node, path,
               "mu_static (" + std::to_string(m.mu_static) + ") must be >= mu_dynamic (" +
                   std::to_string(m.mu_dynamic) + ")");
    }
    return m;
}

Eigen::Vector3d unit(const Reader& r, const YAML::Node& node, const std::string& path) {
    const Eigen::Vector3d v = r.vec3(node, path, 1e3, "");
    if (!(v.norm() > 1e-9)) r.fail(node, path, "must not be the zero vector");
    return v.normalized();
}

Surface surface(const Reader& r, const YAML::Node& node, const std::string& path) {
    r.checkKeys(node, path,
                {"name", "type", "height", "point", "normal", "center", "half", "rpy", "stiffness",
                 "dissipation", "mu_static", "mu_dynamic", "mu_viscous"});
    Surface s;
    if (!node["name"].IsDefined() || !node["name"].IsScalar()) r.fail(node, path, "missing name");
    s.name = node["name"].Scalar();
    const YAML::Node type = node["type"];
    if (!type.IsDefined() || !type.IsScalar())
        r.fail(node, path, "missing type (table, plane or box)");
    const std::string t = type.Scalar();
    const auto only = [&](std::initializer_list<const char*> keys) {
        for (const char* k : {"height", "point", "normal", "center", "half", "rpy"}) {
            bool allowed = false;
            for (const char* a : keys) allowed = allowed || std::string(a) == k;
            if (!allowed && node[k].IsDefined())
                r.fail(node[k], Reader::join(path, k), "is not a key of a " + t);
        }
    };
    if (t == "table") {
        only({"height"});
        s.kind = SurfaceKind::Table;
        s.height = r.bounded(r.optional(node, path, "height", 0.0), node["height"],
                             Reader::join(path, "height"), bounds::kMaxLength, "m");
    } else if (t == "plane") {
        only({"point", "normal"});
        s.kind = SurfaceKind::Plane;
        if (!node["point"].IsDefined()) r.fail(node, Reader::join(path, "point"), "missing key");
        if (!node["normal"].IsDefined()) r.fail(node, Reader::join(path, "normal"), "missing key");
        s.point = r.vec3(node["point"], Reader::join(path, "point"), bounds::kMaxLength, "m");
        s.normal = unit(r, node["normal"], Reader::join(path, "normal"));
    } else if (t == "box") {
        only({"center", "half", "rpy"});
        s.kind = SurfaceKind::Box;
        if (!node["center"].IsDefined()) r.fail(node, Reader::join(path, "center"), "missing key");
        if (!node["half"].IsDefined()) r.fail(node, Reader::join(path, "half"), "missing key");
        s.center = r.vec3(node["center"], Reader::join(path, "center"), bounds::kMaxLength, "m");
        s.half = r.vec3(node["half"], Reader::join(path, "half"), bounds::kMaxLength, "m");
        for (int i = 0; i < 3; ++i) {
            if (!(s.half[i] >= 1e-4)) {
                r.fail(node["half"], Reader::join(path, "half"),
                       "each half-size must be >= 1e-4 m, got " + std::to_string(s.half[i]));
            }
        }
        if (node["rpy"].IsDefined()) {
            const Eigen::Vector3d rpy =
                r.vec3(node["rpy"], Reader::join(path, "rpy"), bounds::kMaxAngle, "rad");
            s.rotation = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
        }
    } else {
        r.fail(type, Reader::join(path, "type"),
               "unknown surface type '" + t + "' (expected table, plane or box)");
    }
    s.material = material(r, node, path, ContactMaterial{});
    return s;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& origin) {
    const Reader r(origin);
    YAML::Node root;
    try {
        root = detail::loadOneDocument(text, origin, "scene file");
    } catch (const YAML::Exception& e) {
        std::ostringstream msg;
        msg << origin << ":" << e.mark.line + 1 << ": not YAML: " << e.msg;
        throw ModelError(msg.str());
    }
    r.checkKeys(root, "", {"name", "tool", "surfaces", "transition_velocity"});
    Scene scene;
    scene.name = root["name"].IsDefined() && root["name"].IsScalar() ? root["name"].Scalar() : "";
    scene.transition_velocity =
        ranged(r, root, "", "transition_velocity", 1e-3, 1e-6, 1.0, true, "m/s");
    if (const YAML::Node tool = root["tool"]; tool.IsDefined()) {
        r.checkKeys(tool, "tool",
                    {"radius", "offset", "ring", "count", "stiffness", "dissipation", "mu_static",
                     "mu_dynamic", "mu_viscous"});
        scene.tool.radius = ranged(r, tool, "tool", "radius", 0.01, 1e-4, 0.5, true, "m");
        scene.tool.offset = ranged(r, tool, "tool", "offset", 0.0, -0.5, 0.5, false, "m");
        scene.tool.ring = ranged(r, tool, "tool", "ring", 0.0, 0.0, 0.5, false, "m");
        const double count = ranged(r, tool, "tool", "count", 3.0, 3.0, 12.0, false, "spheres");
        if (count != std::floor(count))
            r.fail(tool["count"], "tool.count", "expected a whole number of spheres");
        scene.tool.count = static_cast<int>(count);
        ContactMaterial steel;
        steel.stiffness = 2e11;
        scene.tool.material = material(r, tool, "tool", steel);
        scene.tool.material_given =
            tool["dissipation"].IsDefined() || tool["mu_static"].IsDefined() ||
            tool["mu_dynamic"].IsDefined() || tool["mu_viscous"].IsDefined();
    } else {
        scene.tool.material.stiffness = 2e11;
    }
    const YAML::Node list = root["surfaces"];
    if (!list.IsDefined() || !list.IsSequence() || list.size() == 0)
        r.fail(root, "surfaces", "expected a list of at least one surface");
    if (list.size() > Scene::kMaxSurfaces) {
        r.fail(root, "surfaces",
               std::to_string(list.size()) + " surfaces, over the limit of " +
                   std::to_string(Scene::kMaxSurfaces) +
                   " (the tool is tested against every surface at every step: docs/contact.md)");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "surfaces[" + std::to_string(i) + "]";
        Surface s = surface(r, list[i], path);
        for (const Surface& other : scene.surfaces) {
            if (other.name == s.name)
                r.fail(list[i], path + ".name", "duplicate surface name '" + s.name + "'");
        }
        scene.surfaces.push_back(std::move(s));
    }
    return scene;
}

Scene loadScene(const std::string& path) {
    std::string text;
    try {
        text = io::readInput(path, "scene file");
    } catch (const std::runtime_error& e) {  // InputError, or a failed read
        throw ModelError(e.what());
    }
    Scene scene = parseScene(text, path);
    scene.source_file = path;
    return scene;
}

}  // namespace osclab
