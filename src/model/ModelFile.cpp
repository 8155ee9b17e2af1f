#include "model/ModelFile.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "io/Files.h"
#include "model/Bounds.h"
#include "model/Kinematics.h"
#include "model/RealizedInertia.h"
#include "model/UrdfModel.h"
#include "model/YamlReader.h"

namespace osclab {

namespace {

using namespace bounds;
using detail::Reader;

MassProperties readMassProperties(const Reader& r, const YAML::Node& node, const std::string& path,
                                  bool allow_extra_keys_for_tool) {
    if (allow_extra_keys_for_tool) {
        r.checkKeys(node, path, {"offset", "mass", "com", "inertia", "operational_point"});
    } else {
        r.checkKeys(node, path, {"mass", "com", "inertia"});
    }
    MassProperties mp;
    mp.mass = r.nonNegativeWithin(node, path, "mass", kMaxMass, "kg");
    if (mp.mass > 0 && mp.mass < kMinMass) {
        std::ostringstream what;
        what << "is 0 or at least " << kMinMass << " kg, got " << mp.mass;
        r.fail(node["mass"], Reader::join(path, "mass"), what.str());
    }
    const YAML::Node com = node["com"];
    if (!com.IsDefined()) r.fail(node, Reader::join(path, "com"), "missing key");
    mp.com = r.vec3(com, Reader::join(path, "com"), kMaxLength, "m");
    const YAML::Node in = node["inertia"];
    const std::string ipath = Reader::join(path, "inertia");
    if (!in.IsDefined()) r.fail(node, ipath, "missing key");
    r.checkKeys(in, ipath, {"xx", "yy", "zz", "xy", "xz", "yz"});
    auto moment = [&](const char* key, bool req) {
        const double v = req ? r.required(in, ipath, key) : r.optional(in, ipath, key, 0.0);
        return r.bounded(v, in[key], Reader::join(ipath, key), kMaxInertia, "kg m^2");
    };
    const double xx = moment("xx", true), yy = moment("yy", true), zz = moment("zz", true);
    const double xy = moment("xy", false), xz = moment("xz", false), yz = moment("yz", false);
    mp.inertia_com << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    // Inertia is the integral of r² dm: a tool without mass has none. (A link may: a table that
    // gives only the inertia about the joint axis, as Corke's link 1, is realizable.)
    if (allow_extra_keys_for_tool && mp.mass == 0.0 && !mp.inertia_com.isZero(0.0)) {
        r.fail(in, ipath, "a body of mass 0 has no inertia (give its mass, or an inertia of 0)");
    }
    return mp;
}

DhRow readDh(const Reader& r, const YAML::Node& node, const std::string& path) {
    r.checkKeys(node, path, {"alpha", "a", "d", "theta_offset"});
    DhRow row;
    row.alpha = r.within(node, path, "alpha", kMaxAngle, "rad", true);
    row.a = r.within(node, path, "a", kMaxLength, "m");
    row.d = r.within(node, path, "d", kMaxLength, "m");
    row.theta_offset =
        r.bounded(r.optional(node, path, "theta_offset", 0.0, true), node["theta_offset"],
                  Reader::join(path, "theta_offset"), kMaxAngle, "rad");
    return row;
}

// A joint's motor: the link-side (reflected) inertia and the gear ratio G (0: none given).
struct Motor {
    double reflected_inertia = 0.0;
    double gear_ratio = 0.0;
};

Motor readMotor(const Reader& r, const YAML::Node& m, const std::string& mp) {
    Motor motor;
    if (!m) return motor;
    r.checkKeys(m, mp, {"reflected_inertia", "rotor_inertia", "gear_ratio"});
    const bool reflected = m["reflected_inertia"].IsDefined();
    const bool rotor = m["rotor_inertia"].IsDefined();
    if (m["gear_ratio"].IsDefined()) {
        motor.gear_ratio = r.within(m, mp, "gear_ratio", kMaxGearRatio, "");
        if (motor.gear_ratio == 0.0) r.fail(m["gear_ratio"], mp + ".gear_ratio", "must be nonzero");
    }
    if (reflected && rotor) {
        r.fail(m, mp, "give either reflected_inertia or rotor_inertia with gear_ratio, not both");
    }
    if (reflected) {
        motor.reflected_inertia =
            r.nonNegativeWithin(m, mp, "reflected_inertia", kMaxInertia, "kg m^2");
    } else if (rotor) {
        if (motor.gear_ratio == 0.0) {
            r.fail(m, mp + ".gear_ratio", "missing key (needed by rotor_inertia)");
        }
        motor.reflected_inertia =
            r.nonNegativeWithin(m, mp, "rotor_inertia", kMaxInertia, "kg m^2") * motor.gear_ratio *
            motor.gear_ratio;
    }
    return motor;
}

// A joint's friction (keys side, viscous, coulomb or coulomb_pos/coulomb_neg, static), on the link
// side: motor-side levels are reflected through the gear ratio (0: none given).
Friction readFriction(const Reader& r, const YAML::Node& f, const std::string& fp,
                      double gear_ratio) {
    const bool has_gear = gear_ratio != 0.0;
    r.checkKeys(f, fp, {"side", "viscous", "coulomb", "coulomb_pos", "coulomb_neg", "static"});
    const std::string side = f["side"] ? f["side"].as<std::string>() : "link";
    if (side != "link" && side != "motor") {
        r.fail(f["side"], fp + ".side", "expected 'link' or 'motor', got '" + side + "'");
    }
    if (f["coulomb"] && (f["coulomb_pos"] || f["coulomb_neg"])) {
        r.fail(f, fp, "give either coulomb or coulomb_pos/coulomb_neg, not both");
    }
    Friction fr;
    fr.viscous = r.nonNegative(f, fp, "viscous", 0.0);
    if (f["coulomb"]) {
        fr.coulomb_pos = fr.coulomb_neg = r.nonNegative(f, fp, "coulomb", 0.0);
    } else {
        fr.coulomb_pos = r.nonNegative(f, fp, "coulomb_pos", 0.0);
        const double neg = r.optional(f, fp, "coulomb_neg", 0.0);
        if (neg > 0) {
            r.fail(
                f["coulomb_neg"], fp + ".coulomb_neg",
                "is the level for negative velocity and must be <= 0, got " + std::to_string(neg));
        }
        fr.coulomb_neg = -neg;
    }
    fr.static_level = r.nonNegative(f, fp, "static", 0.0);
    if (side == "motor") {
        if (!has_gear) {
            r.fail(f["side"], fp + ".side", "motor-side friction needs motor.gear_ratio");
        }
        // Link side: viscous·G², Coulomb·|G|.
        const double g = std::abs(gear_ratio);
        fr.viscous *= g * g;
        fr.coulomb_pos *= g;
        fr.coulomb_neg *= g;
        fr.static_level *= g;
    }
    for (const double level : {fr.viscous, fr.coulomb_pos, fr.coulomb_neg, fr.static_level})
        r.bounded(level, f, fp, kMaxFriction, "N m (s/rad) on the link side");
    return fr;
}

Joint readJoint(const Reader& r, const YAML::Node& node, int index) {
    const std::string path = "joints[" + std::to_string(index) + "]";
    r.checkKeys(node, path, {"name", "dh", "link", "motor", "friction", "limits"});
    Joint j;
    j.name = node["name"] ? node["name"].as<std::string>() : "j" + std::to_string(index + 1);
    if (!node["dh"]) r.fail(node, path + ".dh", "missing key");
    j.dh = readDh(r, node["dh"], path + ".dh");
    if (!node["link"]) r.fail(node, path + ".link", "missing key");
    j.link = readMassProperties(r, node["link"], path + ".link", false);

    const Motor motor = readMotor(r, node["motor"], path + ".motor");
    j.motor_inertia = motor.reflected_inertia;
    const double gear_ratio = motor.gear_ratio;

    if (const YAML::Node f = node["friction"])
        j.friction = readFriction(r, f, path + ".friction", gear_ratio);

    if (const YAML::Node l = node["limits"]) {
        const std::string lp = path + ".limits";
        r.checkKeys(l, lp, {"q_min", "q_max", "torque"});
        if (l["q_min"]) j.q_min = r.within(l, lp, "q_min", kMaxAngle, "rad", true);
        if (l["q_max"]) j.q_max = r.within(l, lp, "q_max", kMaxAngle, "rad", true);
        if (l["q_min"] && l["q_max"] && !(j.q_min < j.q_max)) {
            r.fail(l, lp, "q_min must be below q_max");
        }
        if (l["torque"]) {
            j.torque_limit = r.within(l, lp, "torque", kMaxTorque, "N m");
            if (!(j.torque_limit > 0)) r.fail(l["torque"], lp + ".torque", "must be > 0");
        }
    }
    return j;
}

// friction_model and joint_stops, shared by both forms of model file.
void readSimulationDetails(const Reader& r, const YAML::Node& root, RobotModel& model) {
    if (const YAML::Node fm = root["friction_model"]) {
        r.checkKeys(fm, "friction_model", {"coulomb_velocity", "stribeck_velocity"});
        auto positive = [&](const char* key, double fallback) {
            const std::string path = std::string("friction_model.") + key;
            const double v = r.optional(fm, "friction_model", key, fallback);
            if (!(v > 0)) r.fail(fm[key], path, "must be > 0");
            return r.bounded(v, fm[key], path, kMaxSmoothing, "rad/s");
        };
        model.friction_smoothing.coulomb_velocity =
            positive("coulomb_velocity", model.friction_smoothing.coulomb_velocity);
        model.friction_smoothing.stribeck_velocity =
            positive("stribeck_velocity", model.friction_smoothing.stribeck_velocity);
    }
    if (const YAML::Node js = root["joint_stops"]) {
        r.checkKeys(js, "joint_stops", {"stiffness", "dissipation"});
        model.joint_stops.stiffness =
            r.nonNegativeWithin(js, "joint_stops", "stiffness", kMaxStopStiffness, "N m/rad",
                                &model.joint_stops.stiffness);
        model.joint_stops.dissipation =
            r.nonNegativeWithin(js, "joint_stops", "dissipation", kMaxStopDissipation, "s/rad",
                                &model.joint_stops.dissipation);
    }
}

// The realization of a URDF model's mass properties (RealizedInertia.h), its notes as warnings.
// Throws ModelError naming the joint whose link cannot be realized.
void realizeUrdfInertias(RobotModel& model, const std::string& origin) {
    InertiaRealization inertias = realizeInertias(model);
    if (!inertias.ok()) {
        const InertiaProblem& p = *inertias.problem;
        throw ModelError(origin + ": <joint name='" + model.joints[p.joint].name +
                         "'>'s link: " + p.reason);
    }
    for (const std::string& note : inertias.realized.notes)
        model.warnings.push_back(origin + ": " + note);
    model.realized = std::move(inertias.realized);
}

// The overlay's end_effector: where the tool frame sits on the tip link (xyz, rpy: URDF's
// convention), the operational point in it, and the tool's body when it has mass.
void readUrdfTool(const Reader& r, const YAML::Node& ee, RobotModel& model) {
    r.checkKeys(ee, "end_effector", {"xyz", "rpy", "mass", "com", "inertia", "operational_point"});
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (ee["xyz"]) X.translation() = r.vec3(ee["xyz"], "end_effector.xyz", kMaxLength, "m");
    if (ee["rpy"]) {
        const Eigen::Vector3d rpy = r.vec3(ee["rpy"], "end_effector.rpy", kMaxAngle, "rad");
        X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
    }
    model.tool.T_last_tool = (Eigen::Isometry3d(model.tool.T_last_tool) * X).matrix();
    if (ee["operational_point"])
        model.tool.p_tool_op =
            r.vec3(ee["operational_point"], "end_effector.operational_point", kMaxLength, "m");
    if (ee["mass"] || ee["com"] || ee["inertia"]) {
        YAML::Node body;
        for (const char* k : {"mass", "com", "inertia"})
            if (ee[k]) body[k] = ee[k];
        model.tool.has_body = true;
        model.tool.body = readMassProperties(r, body, "end_effector", false);
        if (!isRealizableInertia(model.tool.body.inertia_com))
            r.fail(ee["inertia"], "end_effector.inertia", "not the inertia of a rigid body");
    }
}

// A model file that names a URDF (docs/model-format.md, "URDF"): the chain from the URDF, and
// what URDF does not carry from here (motors, friction laws, the tool, the plant's details).
RobotModel parseUrdfOverlay(const Reader& r, const YAML::Node& root, const UrdfChain& given) {
    r.checkKeys(root, "",
                {"name", "source", "urdf", "base", "tip", "gravity", "motors", "friction",
                 "end_effector", "friction_model", "joint_stops"});
    namespace fs = std::filesystem;
    fs::path urdf = root["urdf"].as<std::string>();
    if (urdf.is_relative()) urdf = fs::path(r.origin()).parent_path() / urdf;
    UrdfChain chain;
    if (root["base"]) chain.base = root["base"].as<std::string>();
    if (root["tip"]) chain.tip = root["tip"].as<std::string>();
    if (!given.base.empty()) chain.base = given.base;
    if (!given.tip.empty()) chain.tip = given.tip;
    // The URDF's own problems name it and its element; here they are also this file's line.
    RobotModel model;
    try {
        model = loadUrdfChain(urdf.lexically_normal().string(), chain);
    } catch (const ModelError& e) {
        r.fail(root["urdf"], "urdf", e.what());
    }
    model.source_file = r.origin();
    if (root["name"]) model.name = root["name"].as<std::string>();
    if (root["gravity"]) model.gravity = r.vec3(root["gravity"], "gravity", kMaxGravity, "m/s^2");
    auto jointNamed = [&](const YAML::Node& key, const std::string& path) -> Joint& {
        const std::string name = key.as<std::string>();
        for (Joint& j : model.joints)
            if (j.name == name) return j;
        r.fail(key, path, "'" + name + "' is not a joint of the chain");
    };
    if (const YAML::Node motors = root["motors"]) {
        r.requireMap(motors, "motors");
        for (const auto& kv : motors) {
            const std::string path = "motors." + kv.first.as<std::string>();
            jointNamed(kv.first, path).motor_inertia =
                readMotor(r, kv.second, path).reflected_inertia;
        }
    }
    if (const YAML::Node friction = root["friction"]) {
        r.requireMap(friction, "friction");
        for (const auto& kv : friction) {
            const std::string path = "friction." + kv.first.as<std::string>();
            // Link side: the overlay names no gear ratio to reflect motor-side levels through.
            jointNamed(kv.first, path).friction = readFriction(r, kv.second, path, 0.0);
        }
    }
    if (const YAML::Node ee = root["end_effector"]) readUrdfTool(r, ee, model);
    readSimulationDetails(r, root, model);
    try {
        realizeUrdfInertias(model, r.origin());
    } catch (const ModelError& e) {
        r.fail(root["urdf"], "urdf", e.what());
    }
    return model;
}

RobotModel parseNode(const Reader& r, const YAML::Node& root, const UrdfChain& chain) {
    if (root["urdf"]) return parseUrdfOverlay(r, root, chain);
    if (!chain.base.empty() || !chain.tip.empty())
        throw ModelError(r.origin() +
                         ": --base and --tip choose the chain of a URDF model; this one is a DH "
                         "table (its joints are the chain)");
    r.checkKeys(root, "",
                {"name", "source", "convention", "gravity", "joints", "end_effector",
                 "friction_model", "joint_stops"});
    RobotModel model;
    model.source_file = r.origin();
    model.name = root["name"] ? root["name"].as<std::string>() : r.origin();

    const YAML::Node conv = root["convention"];
    if (!conv) r.fail(root, "convention", "missing key (modified or standard)");
    const std::string c = conv.IsScalar() ? conv.Scalar() : "";
    if (c == "modified") {
        model.convention = DhConvention::Modified;
    } else if (c == "standard") {
        model.convention = DhConvention::Standard;
    } else {
        r.fail(conv, "convention",
               "unknown convention '" + c + "' (expected modified or standard)");
    }

    if (root["gravity"]) model.gravity = r.vec3(root["gravity"], "gravity", kMaxGravity, "m/s^2");

    const YAML::Node joints = root["joints"];
    if (!joints) r.fail(root, "joints", "missing key");
    if (!joints.IsSequence() || joints.size() == 0) {
        r.fail(joints, "joints", "expected a non-empty list of joints");
    }
    if (joints.size() > kMaxJoints) {
        r.fail(joints, "joints",
               "has " + std::to_string(joints.size()) + " joints, more than osclab's " +
                   std::to_string(kMaxJoints));
    }
    for (std::size_t i = 0; i < joints.size(); ++i) {
        model.joints.push_back(readJoint(r, joints[i], static_cast<int>(i)));
    }

    if (const YAML::Node ee = root["end_effector"]) {
        model.tool.has_body = true;
        model.tool.body = readMassProperties(r, ee, "end_effector", true);
        // The tool is a body of its own: it must be one a rigid body can be (no realization
        // is attempted for it, unlike a link's; RealizedInertia.h).
        if (!isRealizableInertia(model.tool.body.inertia_com)) {
            r.fail(ee["inertia"], "end_effector.inertia",
                   "not the inertia of a rigid body (principal moments must be >= 0 and each "
                   "at most the sum of the other two)");
        }
        if (ee["offset"]) {
            const DhRow row = readDh(r, ee["offset"], "end_effector.offset");
            model.tool.T_last_tool = dhTransform(model.convention, row, 0.0).matrix();
        }
        if (ee["operational_point"]) {
            model.tool.p_tool_op =
                r.vec3(ee["operational_point"], "end_effector.operational_point", kMaxLength, "m");
        }
    }

    readSimulationDetails(r, root, model);

    // Mass properties that no body can have: accepted with a warning when they can be realized
    // exactly (RealizedInertia.h), an error at that joint's inertia otherwise. The plant builds
    // from this realization (RobotModel::realized).
    InertiaRealization inertias = realizeInertias(model);
    if (!inertias.ok()) {
        const InertiaProblem& p = *inertias.problem;
        const auto idx = static_cast<std::size_t>(p.joint);
        r.fail(joints[idx]["link"]["inertia"],
               "joints[" + std::to_string(p.joint) + "].link.inertia",
               "joint " + std::to_string(p.joint + 1) + " (" + model.joints[idx].name +
                   "): " + p.reason);
    }
    for (const std::string& note : inertias.realized.notes) {
        model.warnings.push_back(r.origin() + ": " + note);
    }
    model.realized = std::move(inertias.realized);
    return model;
}

}  // namespace

RobotModel parseModelText(const std::string& yaml_text, const std::string& origin,
                          const UrdfChain& chain) {
    const Reader r(origin);
    YAML::Node root;
    try {
        root = detail::loadOneDocument(yaml_text, origin, "model file");
    } catch (const YAML::Exception& e) {
        std::ostringstream msg;
        msg << origin << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg;
        throw ModelError(msg.str());
    }
    if (!root.IsMap()) throw ModelError(origin + ": expected a YAML mapping at the top level");
    try {
        return parseNode(r, root, chain);
    } catch (const YAML::Exception& e) {
        // Type conversions (a list where a name belongs, ...) that the checks above did not catch.
        std::ostringstream msg;
        msg << origin << ":" << e.mark.line + 1 << ": " << e.msg;
        throw ModelError(msg.str());
    }
}

RobotModel loadModelFile(const std::string& path, const UrdfChain& chain) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw ModelError(path + ": is a folder, not a model file (give a .yaml or .urdf file)");
    }
    try {
        io::requireInputFile(path, "model file");
    } catch (const io::InputError& e) {
        throw ModelError(e.what());
    }
    if (std::filesystem::path(path).extension() == ".urdf") {
        // A plain URDF: its chain, without motors; the tool point at the tip link's origin.
        RobotModel model = loadUrdfChain(path, chain);
        realizeUrdfInertias(model, path);
        return model;
    }
    std::string text;
    try {
        text = io::readInput(path, "model file");
    } catch (const std::runtime_error& e) {
        throw ModelError(e.what());
    }
    return parseModelText(text, path, chain);
}

std::string defaultModelPath() { return dataDirectory() + "/models/puma560.yaml"; }

}  // namespace osclab
