#include "study/RedundancyStudy.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>
#include <tuple>

#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "session/Session.h"
#include "study/Claims.h"
#include "study/Motion.h"
#include "study/RedundancyParts.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::VectorXd;
using report::fmt;

namespace redundancy {

// The log plots' floor: a difference of 0 (the gather files print 9 significant digits, so
// about 1e-9 m or rad is their resolution) is drawn here.
constexpr double kFloor = 1e-11;

// The null-space variants of each controller. The servo is continuous (the controller evaluated
// at every force evaluation) so that two runs differ only by what the null-space torque does
// and the integrator's error; the *_1khz pair shows what a real servo's zero-order hold adds.
const std::vector<Variant>& variants() {
    using N = NullSpacePolicy;
    static const std::vector<Variant> v = {
        {"posture", "posture task (dynamic N)", "none", 0, N::Dynamic, true, {}},
        {"damping", "damping only (dynamic N)", "none", 0, N::Dynamic, false, {}},
        {"none", "no null-space torque", "posture", 0, N::None, true, {}},
        {"kinematic", "posture task (kinematic N)", "none", 0, N::Kinematic, true, {}},
        {"posture_1khz", "posture task, 1 kHz servo", "none_1khz", 1000, N::Dynamic, true, {}},
        {"none_1khz", "no null-space torque, 1 kHz servo", "posture_1khz", 1000, N::None, true, {}},
    };
    return v;
}

// The hierarchy runs (track): position > orientation > posture, with a posture the pose leaves
// one dimension for, and the same without the lowest levels.
const std::vector<Variant>& hierarchies() {
    using N = NullSpacePolicy;
    static const std::vector<Variant> v = {
        {"h3",
         "position > orientation > posture",
         "h2",
         0,
         N::Dynamic,
         true,
         {"position", "orientation", "posture"}},
        {"h2", "position > orientation", "h1", 0, N::Dynamic, true, {"position", "orientation"}},
        {"h1", "position alone", "h3", 0, N::Dynamic, true, {"position"}},
        {"h3_kinematic",
         "position > orientation > posture, kinematic N",
         "h2_kinematic",
         0,
         N::Kinematic,
         true,
         {"position", "orientation", "posture"}},
        {"h2_kinematic",
         "position > orientation, kinematic N",
         "h1",
         0,
         N::Kinematic,
         true,
         {"position", "orientation"}},
    };
    return v;
}

const Variant& variantNamed(const std::string& name) {
    for (const auto* list : {&variants(), &hierarchies()})
        for (const Variant& v : *list)
            if (v.name == name) return v;
    throw std::logic_error("no variant " + name);
}

const std::vector<Arm>& arms() {
    static const std::vector<Arm> a = {
        {"fr3", "Franka FR3", "fr3.yaml", "33.4 -12.1 -6.6 -116.0 -4.0 87.3 72.5"},
        {"iiwa", "KUKA iiwa 14", "iiwa14.yaml", "45.6 12.5 -21.3 -93.1 -1.0 89.5 24.3"},
    };
    return a;
}

double angleOf(const GatherRow& r) { return study::angleBetween(r.quat, r.quat_d); }

}  // namespace redundancy

using namespace redundancy;

const std::vector<std::string>& redundancyArms() {
    static const std::vector<std::string> a = {"fr3", "iiwa"};
    return a;
}

const std::vector<std::string>& redundancyVariants() {
    static const std::vector<std::string> v = [] {
        std::vector<std::string> names;
        for (const Variant& x : variants()) names.push_back(x.name);
        return names;
    }();
    return v;
}

const std::vector<std::string>& hierarchyVariants() {
    static const std::vector<std::string> v = [] {
        std::vector<std::string> names;
        for (const Variant& x : hierarchies()) names.push_back(x.name);
        return names;
    }();
    return v;
}

RedundancyMetrics analyzeRedundancyRun(const GatherFile& g) {
    RedundancyMetrics m;
    const std::size_t n = g.size();
    if (n < 3) throw std::runtime_error(g.path() + ": too few rows");
    double sp = 0, so = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const GatherRow& r = g[i];
        const double dt = i + 1 < n ? g[i + 1].t - r.t : 0.0;
        const double ep = (r.p - r.p_d).norm(), eo = angleOf(r);
        sp += ep * ep;
        so += eo * eo;
        m.peak_position_error = std::max(m.peak_position_error, ep);
        m.peak_orientation_error = std::max(m.peak_orientation_error, eo);
        m.peak_self_motion = std::max(m.peak_self_motion, r.self_motion);
        m.peak_null_torque = std::max(m.peak_null_torque, r.null_tau);
        m.peak_torque = std::max(m.peak_torque, r.tau.norm());
        // The rows are the servo's samples: the power held over the interval to the next row.
        m.null_energy_in += std::max(0.0, r.null_power) * dt;
        m.null_energy_out += std::min(0.0, r.null_power) * dt;
        m.joint_path_length += r.dq.norm() * dt;
    }
    m.rms_position_error = std::sqrt(sp / static_cast<double>(n));
    m.rms_orientation_error = std::sqrt(so / static_cast<double>(n));
    m.null_energy_net = m.null_energy_in + m.null_energy_out;
    const GatherRow &first = g[0], &last = g[n - 1];
    m.final_position_error = (last.p - last.p_d).norm();
    m.start_posture_error = first.posture_err;
    m.final_posture_error = last.posture_err;
    m.final_self_motion = last.self_motion;
    m.actuator_work = last.work - first.work;
    m.final_joint_travel = (last.q - first.q).norm();
    m.ok = true;
    return m;
}

RunDifference compareRuns(const GatherFile& a, const GatherFile& b,
                          const std::vector<Vector3d>& elbow_a,
                          const std::vector<Vector3d>& elbow_b) {
    if (a.size() != b.size() || a.size() == 0 || elbow_a.size() != a.size() ||
        elbow_b.size() != b.size())
        throw std::runtime_error(a.path() + " and " + b.path() + " have different rows");
    RunDifference d;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (std::abs(a[k].t - b[k].t) > 1e-9)
            throw std::runtime_error(a.path() + " and " + b.path() + " differ in time at row " +
                                     std::to_string(k + 2));
        d.position = std::max(d.position, (a[k].p - b[k].p).norm());
        d.orientation = std::max(d.orientation, study::angleBetween(a[k].quat, b[k].quat));
        d.elbow = std::max(d.elbow, (elbow_a[k] - elbow_b[k]).norm());
    }
    d.final_elbow = (elbow_a.back() - elbow_b.back()).norm();
    return d;
}

namespace redundancy {

// ---- run --------------------------------------------------------------------------------------

RedundancySetup setUp(const RedundancyStudyOptions& o) {
    RedundancySetup s{study::Dirs(o.out_dir), {}, o.integrator.empty() ? "rkm" : o.integrator, ""};
    for (const Arm& a : arms())
        s.models.emplace(a.name, loadModelFile(dataDirectory() + "/models/" + a.model_file));
    char acc[32];
    std::snprintf(acc, sizeof acc, "%.0e", o.accuracy > 0 ? o.accuracy : o.quick ? 1e-8 : 1e-10);
    s.accuracy = acc;
    return s;
}

std::string runName(const std::string& arm, const std::string& controller,
                    const std::string& variant) {
    return arm + "_" + controller + "_" + variant;
}

fs::path gatherPath(const RedundancySetup& s, const std::string& arm, const std::string& controller,
                    const std::string& variant) {
    return s.dirs.runs / variant / (arm + "_" + controller + ".csv");
}

// The elbow (link 4's origin) at every row, from the model's kinematics.
std::vector<Vector3d> elbowPath(const RobotModel& model, const GatherFile& g) {
    std::vector<Vector3d> e;
    e.reserve(g.size());
    for (const GatherRow& r : g.rows())
        e.push_back(computeChainPoses(model, r.q).link[3].translation());
    return e;
}

// Series for the plots: t, position and orientation error, ‖N q̇‖, ‖NᵀΓ₀‖, its power and
// energy, the distance from the start configuration and from the hierarchy's posture.
void writeDerived(const GatherFile& g, const VectorXd& hierarchy_posture, const fs::path& path) {
    std::ostringstream f;
    f << "t,position_error,orientation_error,self_motion,null_torque,null_power,null_energy,"
         "joint_travel,posture_distance\n";
    double energy = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        f << r.t << "," << std::max(1e-12, (r.p - r.p_d).norm()) << ","
          << std::max(1e-12, angleOf(r)) << "," << r.self_motion << "," << r.null_tau << ","
          << r.null_power << "," << energy << "," << (r.q - g[0].q).norm() << ","
          << (r.q - hierarchy_posture).norm() << "\n";
        if (i + 1 < g.size()) energy += r.null_power * (g[i + 1].t - r.t);
    }
    report::writeFile(path, f.str());
}

// The motions (data/experiments/redundancy/ARM_CONTROLLER.osc run the same from the shell):
// Lab 4's experiment-1 motion scaled to each arm's workspace, from A (at rest, given as joint
// angles so that every variant starts in the same configuration whatever posture it sets) to B.
study::Motion motion(const std::string& arm, const std::string& controller) {
    if (arm == "fr3") {
        // A = (0.35, 0.15, 0.65) m: the numerical IK of A from q = (0 -45 0 -135 0 90 45) deg,
        // the flange pointing down; B = (0.6, -0.05, 0.25) m, turned as the lab's A -> B is.
        return {
            study::degrees(
                "3.30461952 -30.8550526 13.7787706 -115.608604 7.03791711 85.518874 60.7457163"),
            Pose::with({0.6, -0.05, 0.25}, Orientation::quaternion(0.054119610, -0.378837271,
                                                                   0.914594075, -0.130656297)),
            controller, 200, 4};
    }
    return {study::degrees(
                "16.6632309 -2.63585515 6.22953399 -93.1296328 0.28593297 89.4906862 22.883684"),
            Pose::with({0.6, -0.05, 0.25}, Orientation::quaternion(-0.1, 0.7, 0.7, -0.1)),
            controller, 200, 4};
}

// The variant's settings, then every other setting the runs rely on (redundancy/settings.osc):
// ideal actuators and no singularity switch, since clamping and the switch depend on the
// configuration, which the null-space motion changes.
void settings(Session& s, const RedundancySetup& setup, const Arm& arm, const Variant& v) {
    s.setIntegrator(setup.integrator, std::stod(setup.accuracy));
    if (v.servo_hz > 0) {
        s.setServoRate(v.servo_hz);
    } else {
        s.setContinuous();
    }
    s.setNullSpace(v.null);
    if (!v.posture) s.setPosture(false);
    if (!v.hierarchy.empty()) s.setTask(TaskSpace::Hierarchy, v.hierarchy);
    if (v.name.rfind("h3", 0) == 0) s.setPosture(study::degrees(arm.hierarchy_posture));
    s.setTorqueLimits(false);
    s.setPolicy(Session::Policy::None);
    s.setFriction(false);
    s.setJointLimits(false);
    s.setGains(400, 40);
    s.setGains(25, 10, GainFamily::Posture);
    s.setLimits(0.3, 1, 60 * study::kDeg);
    s.setFeedforward(false);  // the assignment's law
    s.setDurationRule(DurationRule::Lab);
    s.setTieRule(TieRule::Handout);
    s.setLimitAvoidance(false);
}

RedundancyMetrics runOne(const RedundancySetup& s, const Arm& arm, const std::string& controller,
                         const Variant& v) {
    const fs::path gather = gatherPath(s, arm.name, controller, v.name);
    fs::create_directories(gather.parent_path());
    RedundancyMetrics m;
    try {
        const double wall = study::runTimed([&] {
            Session session(s.models.at(arm.name));
            settings(session, s, arm, v);
            const std::string error =
                study::runMotion(session, motion(arm.name, controller), gather);
            if (!error.empty()) throw std::runtime_error(error);
        });
        const GatherFile g(gather.string());
        m = analyzeRedundancyRun(g);
        const VectorXd q_p = study::degrees(arm.hierarchy_posture);
        m.final_hierarchy_posture_distance = (g.rows().back().q - q_p).norm();
        writeDerived(g, q_p,
                     s.dirs.plots / (runName(arm.name, controller, v.name) + ".derived.csv"));
        m.wall = wall;
    } catch (const std::exception& e) {
        m = RedundancyMetrics{};
        m.error = e.what();
    }
    return m;
}

RedundancyMetrics* findRun(std::vector<RedundancyMetrics>& runs, const std::string& arm,
                           const std::string& controller, const std::string& variant) {
    for (RedundancyMetrics& m : runs)
        if (m.arm == arm && m.controller == controller && m.variant == variant) return &m;
    return nullptr;
}

// Each run against the one its variant is compared with, from the two gather files.
void compareAll(const RedundancySetup& s, std::vector<RedundancyMetrics>& runs) {
    for (RedundancyMetrics& m : runs) {
        if (!m.ok) continue;
        const RedundancyMetrics* ref =
            findRun(runs, m.arm, m.controller, variantNamed(m.variant).compare_with);
        if (!ref || !ref->ok) continue;
        const RobotModel& model = s.models.at(m.arm);
        const GatherFile a(gatherPath(s, m.arm, m.controller, m.variant).string());
        const GatherFile b(gatherPath(s, m.arm, m.controller, ref->variant).string());
        const RunDifference d = compareRuns(a, b, elbowPath(model, a), elbowPath(model, b));
        m.task_difference = d.position;
        m.orientation_difference = d.orientation;
        m.elbow_difference = d.elbow;
        m.final_elbow_difference = d.final_elbow;
        std::ostringstream f;
        f << "t,position,orientation\n";
        for (std::size_t k = 0; k < a.size(); ++k)
            f << a[k].t << "," << std::max(kFloor, (a[k].p - b[k].p).norm()) << ","
              << std::max(kFloor, study::angleBetween(a[k].quat, b[k].quat)) << "\n";
        report::writeFile(s.dirs.plots / (runName(m.arm, m.controller, m.variant) + ".diff.csv"),
                          f.str());
    }
}

std::vector<RedundancyMetrics> runAll(const RedundancySetup& s, std::ostream& progress) {
    std::vector<std::tuple<const Arm*, std::string, const Variant*>> plan;
    for (const Arm& arm : arms()) {
        for (const char* c : kControllers)
            for (const Variant& v : variants()) plan.emplace_back(&arm, c, &v);
        for (const Variant& v : hierarchies()) plan.emplace_back(&arm, "track", &v);
    }
    std::vector<RedundancyMetrics> runs;
    for (const auto& [arm, controller, v] : plan) {
        RedundancyMetrics m;
        const double secs = study::runTimed([&] { m = runOne(s, *arm, controller, *v); });
        m.arm = arm->name;
        m.controller = controller;
        m.variant = v->name;
        study::progress(progress, runs.size() + 1, plan.size(),
                        arm->name + " " + controller + " " + v->name,
                        m.ok ? "peak null-space torque " + fmt(m.peak_null_torque, "%.3g") + " N m"
                             : "FAILED: " + m.error,
                        secs);
        runs.push_back(m);
    }
    compareAll(s, runs);
    return runs;
}

// ---- plot ---------------------------------------------------------------------------------------

// One panel: column `col` of each run's FILE_SUFFIX.csv (runs that exist), titled by variant.
std::string panel(const fs::path& plots, const std::string& prefix,
                  const std::vector<std::string>& variants_, const std::string& suffix,
                  const std::string& title, const std::string& ylabel, int col, bool logy) {
    std::string s = "set title '" + title + "'\nset ylabel '" + ylabel + "'\n" +
                    (logy ? "set logscale y\nset format y '10^{%L}'\n"
                          : "unset logscale y\nset format y '%g'\n");
    std::string curves;
    int dash = 1;
    for (const std::string& v : variants_) {
        const fs::path f = plots / (prefix + v + suffix);
        if (!fs::exists(f)) continue;
        curves += (curves.empty() ? "" : ", ") + report::gnuplotFile(f) +
                  " every ::1 using 1:" + std::to_string(col) + " with lines lw 2 dt " +
                  std::to_string(dash++) + " title '" + variantNamed(v).title + "'";
    }
    return curves.empty() ? "" : s + "plot " + curves + "\n";
}

void plotArm(report::Plotter& p, const Arm& arm) {
    const fs::path& plots = p.dir();
    for (const char* c : kControllers) {
        const std::string prefix = arm.name + "_" + c + "_";
        const std::vector<std::string> compared = {"posture", "damping", "kinematic",
                                                   "posture_1khz"};
        const std::vector<std::string> drift = {"posture", "damping", "none", "kinematic"};
        auto pane = [&](const std::vector<std::string>& v, const std::string& suffix,
                        const std::string& title, const std::string& ylabel, int col, bool logy) {
            return panel(plots, prefix, v, suffix, title, ylabel, col, logy);
        };
        const std::string body =
            "set multiplot layout 3,2 title '" + arm.title + ", " + c +
            ": the null space'\nset key inside right top font ',8'\nset xlabel 't (s)'\n" +
            pane(compared, ".diff.csv", "tip position: difference from the run it is compared with",
                 "||p - p_{ref}|| (m)", 2, true) +
            pane(compared, ".diff.csv", "tip orientation: difference", "angle (rad)", 3, true) +
            pane(drift, ".derived.csv", "self-motion speed", "||N dq/dt|| (rad/s)", 4, false) +
            pane(drift, ".derived.csv", "joints from the start configuration", "||q - q_0|| (rad)",
                 8, false) +
            pane(drift, ".derived.csv", "null-space torque", "||N^T {/Symbol G}_0|| (N m)", 5,
                 false) +
            pane(drift, ".derived.csv", "energy put in by the null-space torque", "(J)", 7, false) +
            "unset multiplot";
        p.plot(arm.name + "_" + c, body, 1100, 1200);
    }
    const std::string prefix = arm.name + "_track_";
    const std::vector<std::string> position = {"h3", "h2", "h3_kinematic", "h2_kinematic"};
    const std::vector<std::string> orientation = {"h3", "h3_kinematic"};
    const std::vector<std::string> all = {"h3", "h2", "h1", "h3_kinematic"};
    const std::string body =
        "set multiplot layout 2,2 title '" + arm.title +
        ", track: a three-level hierarchy'\nset key inside right top font ',8'\nset xlabel 't "
        "(s)'\n" +
        panel(plots, prefix, position, ".diff.csv",
              "tip position: difference from the hierarchy without the lowest level",
              "||p - p_{ref}|| (m)", 2, true) +
        panel(plots, prefix, orientation, ".diff.csv",
              "tip orientation: difference, posture level on and off", "angle (rad)", 3, true) +
        panel(plots, prefix, all, ".derived.csv", "distance from the posture, level 3 goal",
              "||q - q_p|| (rad)", 9, false) +
        panel(plots, prefix, all, ".derived.csv", "tracking error", "||p - p_d|| (m)", 2, true) +
        "unset multiplot";
    p.plot(arm.name + "_hierarchy", body, 1100, 900);
}

}  // namespace redundancy

RedundancyStudyResult runRedundancyStudy(const RedundancyStudyOptions& options,
                                         std::ostream& progress) {
    const RedundancySetup s = setUp(options);
    RedundancyStudyResult result;
    result.runs = runAll(s, progress);
    report::Plotter p(s.dirs.plots);
    for (const Arm& arm : arms()) plotArm(p, arm);
    result.plots = p.written();
    for (const Arm& arm : arms()) {
        const char* names[] = {"task", "joints", "energy"};
        int k = 0;
        for (const auto& [theme, t] : tables(result, arm.name)) {
            const std::string stem = "table_" + arm.name + "_" + names[k++];
            report::writeFile(s.dirs.out / (stem + ".csv"), t.csv());
            report::writeFile(s.dirs.out / (stem + ".md"), t.markdown());
        }
    }
    narrate(s, result);
    for (const auto& m : result.runs) result.complete = result.complete && m.ok;
    return result;
}

}  // namespace osclab
