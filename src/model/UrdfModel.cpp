#include "model/UrdfModel.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/Files.h"
#include "model/Bounds.h"
#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "model/UrdfScan.h"

namespace osclab {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// urdfdom reports its errors through console_bridge, on stderr, several lines each: kept here
// instead, so that the one line we throw can say what the parser said.
class ParserMessages : public console_bridge::OutputHandler {
  public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
            first_error = text;
    }
    std::string first_error;
};

// Installs a ParserMessages for the lifetime of one parse.
class CapturedMessages {
  public:
    CapturedMessages() { console_bridge::useOutputHandler(&messages_); }
    ~CapturedMessages() { console_bridge::restorePreviousOutputHandler(); }
    const std::string& firstError() const { return messages_.first_error; }

  private:
    ParserMessages messages_;
};

// One file's messages: "FILE: <element name='X'>: what".
class Problems {
  public:
    explicit Problems(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& element, const std::string& what) const {
        throw ModelError(file_ + ": " + element + ": " + what);
    }
    const std::string& file() const { return file_; }

  private:
    std::string file_;
};

std::string linkTag(const std::string& name) { return "<link name='" + name + "'>"; }
std::string jointTag(const std::string& name) { return "<joint name='" + name + "'>"; }

Isometry3d toIsometry(const urdf::Pose& p) {
    Isometry3d X = Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
    X.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
    return X;
}

bool finite(const urdf::Pose& p) {
    return std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
           std::isfinite(p.position.z) && std::isfinite(p.rotation.x) &&
           std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
           std::isfinite(p.rotation.w);
}

// A link's own mass properties in its frame (zero without <inertial>), checked.
MassProperties linkMass(const Problems& pr, const urdf::Link& link) {
    MassProperties m;
    if (!link.inertial) return m;
    const urdf::Inertial& in = *link.inertial;
    const std::string where = linkTag(link.name) + " <inertial>";
    for (double v : {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
        if (!std::isfinite(v)) pr.fail(where, "a value is not finite");
    if (!finite(in.origin)) pr.fail(where + " <origin>", "a value is not finite");
    if (in.mass < 0) pr.fail(where + " <mass>", "is " + std::to_string(in.mass) + ", must be >= 0");
    Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const double scale = std::max(1e-300, I.cwiseAbs().maxCoeff());
    const double lowest = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues()(0);
    if (lowest < -1e-12 * scale)
        pr.fail(where + " <inertia>", "is not positive semi-definite (smallest principal moment " +
                                          std::to_string(lowest) + ")");
    const Isometry3d X = toIsometry(in.origin);
    m.mass = in.mass;
    m.com = X.translation();
    m.inertia_com = X.linear() * I * X.linear().transpose();
    return m;
}

// Two bodies' mass properties as one, in the frame of `a` (b's given in a frame X_AB): exact.
MassProperties combine(const MassProperties& a, const MassProperties& b, const Isometry3d& X_AB) {
    const double m = a.mass + b.mass;
    if (m == 0.0) {
        MassProperties z;
        z.inertia_com = a.inertia_com + X_AB.linear() * b.inertia_com * X_AB.linear().transpose();
        return z;
    }
    const Vector3d cb = X_AB * b.com;
    MassProperties out;
    out.mass = m;
    out.com = (a.mass * a.com + b.mass * cb) / m;
    auto shift = [&](double mass, const Vector3d& c) -> Matrix3d {  // parallel axis to the COM
        const Vector3d d = c - out.com;
        return mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    };
    out.inertia_com = a.inertia_com + shift(a.mass, a.com) +
                      X_AB.linear() * b.inertia_com * X_AB.linear().transpose() + shift(b.mass, cb);
    return out;
}

// Where a joint not on the chain stands: q = 0, clamped into its limits.
double frozenPosition(const urdf::Joint& j) {
    if (!j.limits || j.type == urdf::Joint::CONTINUOUS) return 0.0;
    return std::clamp(0.0, j.limits->lower, std::max(j.limits->lower, j.limits->upper));
}

// A joint's motion(q) (identity for a fixed joint), as the model computes it.
Isometry3d motionOf(const urdf::Joint& j, double q) {
    if (j.type == urdf::Joint::FIXED) return Isometry3d::Identity();
    JointFrame f;
    f.axis = Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
    f.type = j.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    return jointMotion(f, q);
}

void checkJoint(const Problems& pr, const urdf::Joint& j) {
    const std::string where = jointTag(j.name);
    if (j.mimic) pr.fail(where + " <mimic>", "mimic joints are not supported");
    if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR)
        pr.fail(where, "a floating or planar joint is not a serial arm's (osclab's base is fixed)");
    if (j.type == urdf::Joint::UNKNOWN) pr.fail(where, "unknown joint type");
    if (!finite(j.parent_to_joint_origin_transform))
        pr.fail(where + " <origin>", "a value is not finite");
    if (j.type == urdf::Joint::FIXED) return;
    const Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite()) pr.fail(where + " <axis>", "a value is not finite");
    if (axis.norm() < 1e-9) pr.fail(where + " <axis>", "is zero");
    if (j.limits) {
        for (double v : {j.limits->lower, j.limits->upper, j.limits->effort, j.limits->velocity})
            if (!std::isfinite(v)) pr.fail(where + " <limit>", "a value is not finite");
        if (j.limits->effort < 0 || j.limits->velocity < 0)
            pr.fail(where + " <limit>", "effort and velocity must be >= 0");
        if (j.type != urdf::Joint::CONTINUOUS && !(j.limits->lower < j.limits->upper))
            pr.fail(where + " <limit>", "lower must be below upper");
    }
    if (j.dynamics &&
        (!std::isfinite(j.dynamics->damping) || !std::isfinite(j.dynamics->friction) ||
         j.dynamics->damping < 0 || j.dynamics->friction < 0))
        pr.fail(where + " <dynamics>", "damping and friction must be finite and >= 0");
}

// The mass of `link` and of everything hanging from it off the chain (fixed links, frozen
// branches), in `link`'s frame. `on_chain` names the links of the chain after it (not merged).
MassProperties subtreeMass(const Problems& pr, const urdf::Link& link,
                           const std::map<std::string, bool>& on_chain, RobotModel& model,
                           const std::string& chain_link) {
    MassProperties m = linkMass(pr, link);
    for (const urdf::JointSharedPtr& j : link.child_joints) {
        if (on_chain.count(j->child_link_name)) continue;
        checkJoint(pr, *j);
        const auto child_it = std::find_if(
            link.child_links.begin(), link.child_links.end(),
            [&](const urdf::LinkSharedPtr& l) { return l->name == j->child_link_name; });
        if (child_it == link.child_links.end())
            pr.fail(jointTag(j->name), "its child is not a link");
        const urdf::Link& child = **child_it;
        if (j->type != urdf::Joint::FIXED) {
            model.warnings.push_back(
                pr.file() + ": " + jointTag(j->name) +
                " is off the chain: frozen at q = " + std::to_string(frozenPosition(*j)) +
                " and merged into " + linkTag(chain_link) + " (name a tip to take another chain)");
        }
        const Isometry3d X =
            toIsometry(j->parent_to_joint_origin_transform) * motionOf(*j, frozenPosition(*j));
        m = combine(m, subtreeMass(pr, child, on_chain, model, chain_link), X);
    }
    return m;
}

// A serial arm's description is a tree: no link is the child of two joints (a closed loop,
// which urdfdom accepts, keeping the last), and no joint's child is the root.
void requireTree(const Problems& pr, const urdf::ModelInterface& u) {
    std::map<std::string, std::string> parent_joint;
    for (const auto& [name, joint] : u.joints_) {
        const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, name);
        if (!fresh)
            pr.fail(linkTag(joint->child_link_name),
                    "is the child of two joints (" + it->second + " and " + name +
                        "): a closed loop, which a serial chain cannot have");
    }
    if (parent_joint.count(u.getRoot()->name))
        pr.fail(linkTag(u.getRoot()->name), "the root is a joint's child: a closed loop");
}

// The links from base to tip, base first.
std::vector<urdf::LinkConstSharedPtr> chainLinks(const Problems& pr, const urdf::ModelInterface& u,
                                                 const UrdfChain& c) {
    const std::string base = c.base.empty() ? u.getRoot()->name : c.base;
    if (!u.getLink(base)) pr.fail("base '" + base + "'", "is not a link of the file");
    std::string tip = c.tip;
    if (tip.empty()) {
        std::vector<std::string> leaves;
        std::vector<urdf::LinkConstSharedPtr> todo{u.getLink(base)};
        while (!todo.empty()) {
            const urdf::LinkConstSharedPtr l = todo.back();
            todo.pop_back();
            if (l->child_links.empty()) leaves.push_back(l->name);
            for (const auto& ch : l->child_links) todo.push_back(ch);
        }
        std::sort(leaves.begin(), leaves.end());
        if (leaves.size() != 1) {
            std::string names;
            for (const std::string& n : leaves) names += (names.empty() ? "" : ", ") + n;
            pr.fail("the chain", "the base '" + base + "' has " + std::to_string(leaves.size()) +
                                     " leaves (" + names +
                                     "): name the tip link (--tip LINK, or tip: LINK in a model "
                                     "file that names the URDF)");
        }
        tip = leaves[0];
    }
    if (!u.getLink(tip)) pr.fail("tip '" + tip + "'", "is not a link of the file");
    std::vector<urdf::LinkConstSharedPtr> path{u.getLink(tip)};
    while (path.back()->name != base) {
        const urdf::LinkConstSharedPtr parent = path.back()->getParent();
        if (!parent) pr.fail("tip '" + tip + "'", "is not below the base '" + base + "'");
        path.push_back(parent);
    }
    std::reverse(path.begin(), path.end());
    return path;
}

// Joint i's limits and friction from the URDF's <limit> and <dynamics>.
void readLimits(const urdf::Joint& uj, Joint& j) {
    if (uj.limits) {
        if (uj.type != urdf::Joint::CONTINUOUS) {
            j.q_min = uj.limits->lower;
            j.q_max = uj.limits->upper;
        }
        if (uj.limits->effort > 0) j.torque_limit = uj.limits->effort;
        if (uj.limits->velocity > 0) j.velocity_limit = uj.limits->velocity;
    }
    if (uj.dynamics) {
        j.friction.viscous = uj.dynamics->damping;
        j.friction.coulomb_pos = j.friction.coulomb_neg = uj.dynamics->friction;
    }
}

}  // namespace

RobotModel loadUrdfChain(const std::string& path, const UrdfChain& chain) {
    const Problems pr(path);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) pr.fail("the file", "cannot be read");
    {
        std::string text;
        try {
            text = io::readInput(path, "URDF file");
        } catch (const std::runtime_error& e) {
            throw ModelError(e.what());
        }
        checkUrdfText(text, path);
    }
    urdf::ModelInterfaceSharedPtr u;
    {
        const CapturedMessages messages;
        u = urdf::parseURDFFile(path);
        if (!u) {
            const std::string said = messages.firstError();
            pr.fail("the XML", said.empty() ? "not a URDF file" : said.substr(0, said.find('\n')));
        }
    }
    requireTree(pr, *u);
    const std::vector<urdf::LinkConstSharedPtr> links = chainLinks(pr, *u, chain);
    std::map<std::string, bool> on_chain;
    for (const auto& l : links) on_chain[l->name] = true;

    RobotModel model;
    model.name = u->getName();
    model.source_file = path;
    model.chain_base = links.front()->name;
    model.chain_tip = links.back()->name;
    model.geometry = Geometry::JointFrames;
    // Walk the path: fixed joints fold into the next joint's X_PJ (or the tool), movable ones
    // start a link whose mass is its own and its off-chain subtree's.
    Isometry3d X_pending = Isometry3d::Identity();  // from the last moving link to here
    for (std::size_t k = 1; k < links.size(); ++k) {
        const urdf::Joint& uj = *links[k]->parent_joint;
        checkJoint(pr, uj);
        if (uj.type == urdf::Joint::FIXED) {
            if (!model.joints.empty()) {
                // A fixed link inside the chain: merged into the moving link before it.
                MassProperties& last = model.joints.back().link;
                MassProperties fixed_part =
                    subtreeMass(pr, *links[k], on_chain, model, links[k]->name);
                last = combine(last, fixed_part,
                               X_pending * toIsometry(uj.parent_to_joint_origin_transform));
            }
            X_pending = X_pending * toIsometry(uj.parent_to_joint_origin_transform);
            continue;
        }
        Joint j;
        j.name = uj.name;
        j.frame.type =
            uj.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
        j.frame.X_PJ = X_pending * toIsometry(uj.parent_to_joint_origin_transform);
        j.frame.axis = Vector3d(uj.axis.x, uj.axis.y, uj.axis.z).normalized();
        readLimits(uj, j);
        j.link = subtreeMass(pr, *links[k], on_chain, model, links[k]->name);
        model.joints.push_back(j);
        X_pending = Isometry3d::Identity();
    }
    if (model.joints.empty())
        pr.fail("the chain", "has no revolute, continuous or prismatic joint");
    if (model.joints.size() > bounds::kMaxJoints)
        pr.fail("the chain", "has " + std::to_string(model.joints.size()) +
                                 " moving joints; osclab takes up to " +
                                 std::to_string(bounds::kMaxJoints));
    model.tool.T_last_tool = X_pending.matrix();
    double moving_mass = 0;
    for (const Joint& j : model.joints) moving_mass += j.link.mass;
    if (!(moving_mass > 0)) pr.fail("the chain", "no link that moves has mass");
    return model;
}

}  // namespace osclab
