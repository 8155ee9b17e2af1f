#include "view/ArmView.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/Kinematics.h"

namespace osclab::view {

using Eigen::Vector3d;

namespace {

// Appends p unless it repeats the polyline's last point.
void addPoint(std::vector<Vector3d>& line, const Vector3d& p) {
    if (line.empty() || (line.back() - p).norm() > 1e-9) line.push_back(p);
}

// Whether frames k and j of `run` draw alike: every point within kStill m, every orientation
// within kStill rad, the same mode and fallback.
bool drawAlike(const ViewRun& run, std::size_t k, std::size_t j) {
    const ArmPose &a = run.arm[k], &b = run.arm[j];
    if (run.mode[k] != run.mode[j] || run.fallback[k] != run.fallback[j]) return false;
    if (a.links.size() != b.links.size()) return false;
    // A contact force that changed by more than 0.1 N is drawn again (a still arm may press).
    if (!run.force.empty() && (run.force[k] - run.force[j]).norm() > 0.1) return false;
    for (std::size_t i = 0; i < a.links.size(); ++i)
        if ((a.links[i] - b.links[i]).norm() > kStill) return false;
    return (run.p_WD[k] - run.p_WD[j]).norm() <= kStill &&
           run.R_WD[k].angularDistance(run.R_WD[j]) <= kStill &&
           run.R_WT[k].angularDistance(run.R_WT[j]) <= kStill;
}

// Appends frame k of `from` to `to`.
void copyFrame(const ViewRun& from, std::size_t k, ViewRun& to) {
    to.t.push_back(from.t[k]);
    to.arm.push_back(from.arm[k]);
    to.p_WD.push_back(from.p_WD[k]);
    to.R_WD.push_back(from.R_WD[k]);
    to.R_WT.push_back(from.R_WT[k]);
    to.mode.push_back(from.mode[k]);
    to.fallback.push_back(from.fallback[k]);
    if (!from.force.empty()) {
        to.force.push_back(from.force[k]);
        to.force_at.push_back(from.force_at[k]);
    }
}

}  // namespace

ArmPose armPose(const RobotModel& model, const Eigen::VectorXd& q) {
    const ChainPoses c = computeChainPoses(model, q);  // throws on a size mismatch
    ArmPose a;
    a.joint_origin = c.axis_origin;
    a.joint_axis = c.axis;
    a.X_WT = c.tool;
    a.p_WO = c.p_op;
    // From the base origin to each joint: first across to the next axis (the common normal's
    // foot), then along it to the joint's point.
    Vector3d from = Vector3d::Zero();
    a.links.push_back(from);
    for (int i = 0; i < model.dof(); ++i) {
        const Vector3d& o = c.axis_origin[i];
        const Vector3d& u = c.axis[i];
        addPoint(a.links, o - (o - from).dot(u) * u);
        addPoint(a.links, o);
        from = o;
    }
    // The last link to the tool frame, then the tool to the operational point.
    addPoint(a.links, c.link.empty() ? Vector3d::Zero() : Vector3d(c.link.back().translation()));
    addPoint(a.links, c.tool.translation());
    addPoint(a.links, c.p_op);
    return a;
}

std::vector<std::size_t> frameRows(const std::vector<GatherRow>& gather, double fps) {
    if (!(fps > 0)) throw std::invalid_argument("frameRows: fps must be > 0");
    std::vector<std::size_t> rows;
    if (gather.size() == 0) return rows;
    rows.push_back(0);
    for (std::size_t i = 1; i < gather.size(); ++i) {
        if (gather[i].t >= gather[rows.back()].t + 1.0 / fps - 1e-9) rows.push_back(i);
    }
    if (rows.back() != gather.size() - 1) rows.push_back(gather.size() - 1);
    return rows;
}

ViewRun viewRun(const RobotModel& model, const GatherFile& gather, const std::string& label,
                double fps) {
    if (gather.joints() != model.dof()) {
        throw std::invalid_argument(gather.path() + ": the file has " +
                                    std::to_string(gather.joints()) + " joints, the model '" +
                                    model.name + "' has " + std::to_string(model.dof()));
    }
    return viewRun(model, gather.rows(), gather.path(), label, fps);
}

ViewRun viewRun(const RobotModel& model, const std::vector<GatherRow>& gather,
                const std::string& where, const std::string& label, double fps) {
    if (gather.empty()) throw std::invalid_argument(where + ": there are no rows");
    for (std::size_t i = 0; i < gather.size(); ++i) {
        const GatherRow& r = gather[i];
        if (r.q.size() != model.dof())
            throw std::invalid_argument(where + ": a row has " + std::to_string(r.q.size()) +
                                        " joints, the model '" + model.name + "' has " +
                                        std::to_string(model.dof()));
        if (!std::isfinite(r.t) || !r.q.allFinite() || !r.p_d.allFinite() || !r.quat_d.allFinite())
            throw std::invalid_argument(where + ": row " + std::to_string(i + 1) +
                                        " has a value that is not finite (t, q or the desired "
                                        "pose)");
    }
    ViewRun run;
    run.has_desired = false;
    run.label = label;
    for (std::size_t k : frameRows(gather, fps)) {
        const GatherRow& r = gather[k];
        run.t.push_back(r.t);  // the run's own time, as gathered
        run.arm.push_back(armPose(model, r.q));
        run.tip_discrepancy = std::max(run.tip_discrepancy, (run.arm.back().p_WO - r.p).norm());
        run.p_WD.push_back(r.p_d);
        // Gathered quaternions are (w x y z); an all-zero one (no desired pose) draws as none.
        const Eigen::Quaterniond qd(r.quat_d[0], r.quat_d[1], r.quat_d[2], r.quat_d[3]);
        run.has_desired = run.has_desired || qd.norm() > 0.5;
        run.R_WD.push_back(qd.norm() > 0.5 ? qd.normalized() : Eigen::Quaterniond::Identity());
        run.R_WT.emplace_back(run.arm.back().X_WT.linear());
        const auto m = std::find(run.modes.begin(), run.modes.end(), r.mode);
        run.mode.push_back(static_cast<int>(m - run.modes.begin()));
        if (m == run.modes.end()) run.modes.push_back(r.mode);
        run.fallback.push_back(r.fallback);
        if (r.has_contact) {
            run.force.push_back(r.wrench_true.head<3>());
            run.force_at.push_back(r.depth > 0 ? r.contact_point : r.p);
        }
    }
    // Still frames are left out (the view shows the last frame kept, the same on screen).
    ViewRun kept;
    kept.label = run.label;
    kept.modes = run.modes;
    kept.tip_discrepancy = run.tip_discrepancy;
    kept.has_desired = run.has_desired;
    std::size_t last = 0;
    for (std::size_t k = 0; k < run.frames(); ++k) {
        if (k == 0 || k + 1 == run.frames() || !drawAlike(run, k, last)) {
            copyFrame(run, k, kept);
            last = k;
        }
    }
    return kept;
}

double floorHeight(const std::vector<ViewRun>& runs) {
    double lowest = 0;
    for (const ViewRun& r : runs)
        for (const ArmPose& a : r.arm)
            for (const Vector3d& p : a.links) lowest = std::min(lowest, p.z());
    return std::min(0.0, std::floor((lowest - 0.05) * 10.0) / 10.0);
}

}  // namespace osclab::view
