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
#include "shell/RunScript.h"
#include "study/Claims.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::VectorXd;
using report::fmt;

namespace {

const char* kControllers[] = {"track", "goto"};
// The log plots' floor: a difference of 0 (the gather files print 9 significant digits, so
// about 1e-9 m or rad is their resolution) is drawn here.
constexpr double kFloor = 1e-11;

// A variant: its settings (shell lines before the script) and the run it is compared with.
struct Variant {
    std::string name, title, compare_with;
    std::vector<std::string> settings;
};

// The null-space variants of each controller. The servo is continuous (the controller evaluated
// at every force evaluation) so that two runs differ only by what the null-space torque does
// and the integrator's error; the *_1khz pair shows what a real servo's zero-order hold adds.
const std::vector<Variant>& variants() {
    static const std::vector<Variant> v = {
        {"posture", "posture task (dynamic N)", "none", {"servo continuous", "null dynamic"}},
        {"damping",
         "damping only (dynamic N)",
         "none",
         {"servo continuous", "null dynamic", "posture off"}},
        {"none", "no null-space torque", "posture", {"servo continuous", "null none"}},
        {"kinematic", "posture task (kinematic N)", "none", {"servo continuous", "null kinematic"}},
        {"posture_1khz", "posture task, 1 kHz servo", "none_1khz", {"servo 1000", "null dynamic"}},
        {"none_1khz",
         "no null-space torque, 1 kHz servo",
         "posture_1khz",
         {"servo 1000", "null none"}},
    };
    return v;
}

// The hierarchy runs (track): position > orientation > posture, with a posture the pose leaves
// one dimension for, and the same without the lowest levels.
const std::vector<Variant>& hierarchies() {
    static const std::vector<Variant> v = {
        {"h3",
         "position > orientation > posture",
         "h2",
         {"servo continuous", "null dynamic", "task hierarchy position orientation posture"}},
        {"h2",
         "position > orientation",
         "h1",
         {"servo continuous", "null dynamic", "task hierarchy position orientation"}},
        {"h1",
         "position alone",
         "h3",
         {"servo continuous", "null dynamic", "task hierarchy position"}},
        {"h3_kinematic",
         "position > orientation > posture, kinematic N",
         "h2_kinematic",
         {"servo continuous", "null kinematic", "task hierarchy position orientation posture"}},
        {"h2_kinematic",
         "position > orientation, kinematic N",
         "h1",
         {"servo continuous", "null kinematic", "task hierarchy position orientation"}},
    };
    return v;
}

const Variant& variantNamed(const std::string& name) {
    for (const auto* list : {&variants(), &hierarchies()})
        for (const Variant& v : *list)
            if (v.name == name) return v;
    throw std::logic_error("no variant " + name);
}

struct Arm {
    std::string name, title, model_file;
    // The hierarchy's posture (deg): the configuration at A (after the script's setx) moved 40°
    // along its self-motion direction, then 15° on joint 2. The pose leaves the posture level one
    // dimension, so only part of it can be reached.
    std::string hierarchy_posture;
};

const std::vector<Arm>& arms() {
    static const std::vector<Arm> a = {
        {"fr3", "Franka FR3", "fr3.yaml", "33.4 -12.1 -6.6 -116.0 -4.0 87.3 72.5"},
        {"iiwa", "KUKA iiwa 14", "iiwa14.yaml", "45.6 12.5 -21.3 -93.1 -1.0 89.5 24.3"},
    };
    return a;
}

double angleOf(const GatherRow& r) { return study::angleBetween(r.quat, r.quat_d); }

}  // namespace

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

namespace {

// ---- run --------------------------------------------------------------------------------------

struct RedundancySetup {
    study::Dirs dirs;
    std::map<std::string, RobotModel> models;  // by arm
    std::string integrator;
    std::string accuracy;  // as typed to the shell
};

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

VectorXd degrees(const std::string& text) {
    std::istringstream in(text);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x * M_PI / 180.0);
    return Eigen::Map<VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

RedundancyMetrics runOne(const RedundancySetup& s, const Arm& arm, const std::string& controller,
                         const Variant& v) {
    const fs::path scripts = fs::path(dataDirectory()) / "experiments" / "redundancy";
    RunOptions opt;
    opt.out_dir = (s.dirs.runs / v.name).string();
    fs::create_directories(opt.out_dir);
    // The variant's settings; every other setting is in the scripts (redundancy/settings.osc:
    // ideal actuators and no singularity switch, since clamping and the switch depend on the
    // configuration, which the null-space motion changes).
    opt.settings = {"integrator " + s.integrator + " " + s.accuracy};
    opt.settings.insert(opt.settings.end(), v.settings.begin(), v.settings.end());
    if (v.name.rfind("h3", 0) == 0) opt.settings.push_back("posture " + arm.hierarchy_posture);
    RedundancyMetrics m;
    try {
        const RunOutcome r =
            runScript(s.models.at(arm.name),
                      (scripts / (arm.name + "_" + controller + ".osc")).string(), opt);
        if (!r.ok()) throw std::runtime_error(r.describe());
        const GatherFile g(gatherPath(s, arm.name, controller, v.name).string());
        m = analyzeRedundancyRun(g);
        const VectorXd q_p = degrees(arm.hierarchy_posture);
        m.final_hierarchy_posture_distance = (g.rows().back().q - q_p).norm();
        writeDerived(g, q_p,
                     s.dirs.plots / (runName(arm.name, controller, v.name) + ".derived.csv"));
        m.wall = r.wall;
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

// ---- tabulate -----------------------------------------------------------------------------------

// One arm's runs by theme: the row's controller, variant and what it is compared with, then
// the theme's cells.
report::Table themeTable(
    const RedundancyStudyResult& result, const std::string& arm, std::vector<std::string> header,
    const std::function<std::vector<std::string>(const RedundancyMetrics&)>& cells) {
    report::Table t{{"controller", "variant"}, {}};
    t.header.insert(t.header.end(), header.begin(), header.end());
    for (const RedundancyMetrics& m : result.runs) {
        if (m.arm != arm) continue;
        const std::string title = variantNamed(m.variant).title;
        if (!m.ok) {
            t.rows.push_back({m.controller, title, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        std::vector<std::string> row{m.controller, title};
        for (const std::string& c : cells(m)) row.push_back(c);
        t.rows.push_back(row);
    }
    return t;
}

std::vector<std::pair<std::string, report::Table>> tables(const RedundancyStudyResult& r,
                                                          const std::string& arm) {
    return {
        {"the task",
         themeTable(r, arm,
                    {"compared with", "max tip difference (m)", "max orientation difference (rad)",
                     "max elbow difference (m)", "RMS |p - p_d| over the run (m)",
                     "RMS angle from R_d over the run (rad)", "final |p - p_d| (m)"},
                    [](const RedundancyMetrics& m) {
                        return std::vector<std::string>{
                            variantNamed(variantNamed(m.variant).compare_with).title,
                            fmt(m.task_difference, "%.3g"),
                            fmt(m.orientation_difference, "%.3g"),
                            fmt(m.elbow_difference, "%.3g"),
                            fmt(m.rms_position_error, "%.3g"),
                            fmt(m.rms_orientation_error, "%.3g"),
                            fmt(m.final_position_error, "%.3g")};
                    })},
        {"the joints",
         themeTable(
             r, arm,
             {"|q_end - q_0| (rad)", "joint path, integral of |dq/dt| (rad)",
              "final posture error (rad)", "peak self-motion (rad/s)", "final self-motion (rad/s)"},
             [](const RedundancyMetrics& m) {
                 return std::vector<std::string>{
                     fmt(m.final_joint_travel, "%.3g"), fmt(m.joint_path_length, "%.3g"),
                     fmt(m.final_posture_error, "%.3g"), fmt(m.peak_self_motion, "%.3g"),
                     fmt(m.final_self_motion, "%.3g")};
             })},
        {"torque and energy",
         themeTable(r, arm,
                    {"peak null-space torque (N m)", "null-space energy in (J)",
                     "null-space energy out (J)", "actuator work (J)", "peak torque (N m)"},
                    [](const RedundancyMetrics& m) {
                        return std::vector<std::string>{
                            fmt(m.peak_null_torque, "%.3g"), fmt(m.null_energy_in, "%.3g"),
                            fmt(m.null_energy_out, "%.3g"), fmt(m.actuator_work, "%.4g"),
                            fmt(m.peak_torque, "%.4g")};
                    })},
    };
}

// ---- narrate ------------------------------------------------------------------------------------

const RedundancyMetrics* get(const RedundancyStudyResult& r, const std::string& arm,
                             const std::string& controller, const std::string& variant) {
    for (const RedundancyMetrics& m : r.runs)
        if (m.arm == arm && m.controller == controller && m.variant == variant && m.ok) return &m;
    return nullptr;
}

// A difference between two runs for a sentence: 0 means equal in every printed digit.
std::string difference(report::Claims& c, const std::string& id, double v, const char* unit) {
    if (v == 0) {
        c.say(id, v, "%.2g");
        return std::string("nothing (") + unit + ": equal in every printed digit)";
    }
    return c.say(id, v, "%.2g") + " " + unit;
}

// The claim id of a run's metric: "red.ARM.CONTROLLER.VARIANT.METRIC".
std::string rid(const Arm& arm, const char* controller, const char* variant, const char* what) {
    return std::string("red.") + arm.name + "." + controller + "." + variant + "." + what;
}

std::string consistencyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Dynamic consistency.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *k = get(r, arm.name, ctl, "kinematic"),
                   *p1 = get(r, arm.name, ctl, "posture_1khz"),
                   *d = get(r, arm.name, ctl, "damping");
        if (!(p && k && p1 && d)) {
            f << ctl << ": not every run completed; see the table. ";
            continue;
        }
        auto say = [&](const RedundancyMetrics* m, const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            (void)m;
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << " the posture task's null-space torque peaks at "
          << say(p, "posture", "peak_null_torque", p->peak_null_torque)
          << " N m and moves the elbow up to "
          << say(p, "posture", "elbow_difference", p->elbow_difference)
          << " m from where it goes without null-space torque (damping alone moves it "
          << say(d, "damping", "elbow_difference", d->elbow_difference)
          << " m: the task's motion itself drives the self-motion, and either stops it), yet the "
             "tip's path differs from the run without null-space torque by at most "
          << difference(c, rid(arm, ctl, "posture", "task_difference"), p->task_difference, "m")
          << " and "
          << difference(c, rid(arm, ctl, "posture", "orientation_difference"),
                        p->orientation_difference, "rad")
          << " (damping alone: "
          << difference(c, rid(arm, ctl, "damping", "task_difference"), d->task_difference, "m")
          << "). Through the kinematic projector I − J⁺J the same posture task moves the tip by up "
             "to "
          << say(k, "kinematic", "task_difference", k->task_difference) << " m and "
          << say(k, "kinematic", "orientation_difference", k->orientation_difference)
          << " rad: N_kᵀ carries part of Γ₀ (with the null space's share of gravity) into the "
             "task, where the task's law does not expect it; its joints' path is "
          << say(k, "kinematic", "joint_path_length", k->joint_path_length)
          << " rad long (∫‖q̇‖dt, against "
          << say(p, "posture", "joint_path_length", p->joint_path_length) << " rad), and they end "
          << say(k, "kinematic", "final_joint_travel", k->final_joint_travel)
          << " rad from where they started (‖q_end − q_0‖, against "
          << say(p, "posture", "final_joint_travel", p->final_joint_travel) << " rad)";
        if (std::string(ctl) == "track")
            f << "; the RMS angle from R_d is "
              << say(k, "kinematic", "rms_orientation_error", k->rms_orientation_error)
              << " rad (against "
              << say(p, "posture", "rms_orientation_error", p->rms_orientation_error, "%.2g")
              << ")";
        f << ". At the servo's zero-order hold the consistent torque, held between ticks, moves "
             "the tip by "
          << say(p1, "posture_1khz", "task_difference", p1->task_difference, "%.2g") << " m. ";
    }
    return f.str();
}

std::string selfMotionFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Self-motion, and what the posture task adds to damping.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *n = get(r, arm.name, ctl, "none"),
                   *d = get(r, arm.name, ctl, "damping");
        if (!(p && n && d)) continue;
        auto say = [&](const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << ", with no null-space torque the self-motion reaches "
          << say("none", "peak_self_motion", n->peak_self_motion) << " rad/s and is still "
          << say("none", "final_self_motion", n->final_self_motion)
          << " rad/s at the end; its elbow ends "
          << say("none", "final_elbow_difference", n->final_elbow_difference)
          << " m from where the posture task holds it. Damping alone stops the self-motion too ("
          << say("damping", "final_self_motion", d->final_self_motion, "%.2g")
          << " rad/s at the end; the posture task's "
          << say("posture", "final_self_motion", p->final_self_motion, "%.2g")
          << "), but wherever the motion left the arm: its joints end "
          << say("damping", "final_joint_travel", d->final_joint_travel)
          << " rad from the start configuration, the posture task's "
          << say("posture", "final_joint_travel", p->final_joint_travel)
          << " rad (its posture is that configuration; no posture without null-space torque: "
          << say("none", "final_joint_travel", n->final_joint_travel)
          << " rad), and the two elbows end "
          << say("damping", "final_elbow_difference", d->final_elbow_difference)
          << " m apart. What the posture task adds is where the arm settles, not that it settles. ";
    }
    return f.str();
}

std::string energyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Energy.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *d = get(r, arm.name, ctl, "damping"),
                   *k = get(r, arm.name, ctl, "kinematic");
        if (!(p && d && k)) continue;
        auto say = [&](const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << " the posture task's null-space torque puts in "
          << say("posture", "null_energy_in", p->null_energy_in) << " J and takes out "
          << say("posture", "null_energy_out_magnitude", -p->null_energy_out) << " J (net "
          << say("posture", "null_energy_net", p->null_energy_net) << " J, against "
          << say("posture", "actuator_work", p->actuator_work)
          << " J of actuator work in all); damping alone "
          << say("damping", "null_energy_in", d->null_energy_in) << " J in and "
          << say("damping", "null_energy_out_magnitude", -d->null_energy_out)
          << " J out (its Γ₀ also holds the null space's share of gravity and of b, which does "
             "work as the arm moves); the kinematic projector's "
          << say("kinematic", "null_energy_in", k->null_energy_in) << " J in and "
          << say("kinematic", "null_energy_out_magnitude", -k->null_energy_out) << " J out. ";
    }
    return f.str();
}

std::string hierarchyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    const auto *h3 = get(r, arm.name, "track", "h3"), *h2 = get(r, arm.name, "track", "h2"),
               *h1 = get(r, arm.name, "track", "h1"),
               *h3k = get(r, arm.name, "track", "h3_kinematic"),
               *h2k = get(r, arm.name, "track", "h2_kinematic");
    if (!(h3 && h2 && h1 && h3k && h2k)) return "Not every hierarchy run completed; see the table.";
    auto say = [&](const char* variant, const char* what, double v, const char* format = "%.3g") {
        return c.say(rid(arm, "track", variant, what), v, format);
    };
    std::ostringstream f;
    f << "**Hierarchy.** The lowest level, the posture (`posture " << arm.hierarchy_posture
      << "`), has one dimension of seven left by the pose: the joints start "
      << say("h3", "start_posture_error", h3->start_posture_error) << " rad from it and end "
      << say("h3", "final_hierarchy_posture_distance", h3->final_hierarchy_posture_distance)
      << " rad from it, against "
      << say("h2", "final_hierarchy_posture_distance", h2->final_hierarchy_posture_distance)
      << " rad without the posture level: it is only partly achieved. It leaves the levels above "
         "alone: the tip's path differs from the hierarchy without it by "
      << difference(c, rid(arm, "track", "h3", "task_difference"), h3->task_difference, "m")
      << " and "
      << difference(c, rid(arm, "track", "h3", "orientation_difference"),
                    h3->orientation_difference, "rad")
      << ", while the elbow moves up to " << say("h3", "elbow_difference", h3->elbow_difference)
      << " m. The orientation level leaves the position level alone too: with the orientation "
         "controlled the tip's position differs from the position-only run by "
      << difference(c, rid(arm, "track", "h2", "task_difference"), h2->task_difference, "m")
      << ". Under the kinematic projectors the posture level moves the tip by "
      << say("h3_kinematic", "task_difference", h3k->task_difference) << " m and "
      << say("h3_kinematic", "orientation_difference", h3k->orientation_difference)
      << " rad, and the orientation level moves the position by "
      << say("h2_kinematic", "task_difference", h2k->task_difference) << " m.";
    return f.str();
}

// Every run's gather file.
std::vector<fs::path> runFiles(const RedundancySetup& s) {
    std::vector<fs::path> files;
    for (const Arm& arm : arms()) {
        for (const char* c : kControllers)
            for (const Variant& v : variants()) files.push_back(gatherPath(s, arm.name, c, v.name));
        for (const Variant& v : hierarchies())
            files.push_back(gatherPath(s, arm.name, "track", v.name));
    }
    return files;
}

void narrate(const RedundancySetup& s, RedundancyStudyResult& result) {
    report::Report rep("Redundancy: the null space of the Franka FR3 and the KUKA iiwa 14");
    report::Claims c;
    rep.paragraph(
        "Lab 4's experiment-1 motion, its translation halved and its rotation kept, on two "
        "7-joint arms (`data/experiments/redundancy/*.osc`, every setting but the variants' in "
        "`settings.osc`), under `track` and `goto`: ideal actuators and no singularity switch, so "
        "that two runs differ only by their null-space torque; the servo is continuous (the "
        "controller evaluated at every step of the integrator) except in the two runs at the "
        "servo's rate. The posture task is Γ₀′ = −kp(q − q_p) − kv q̇ with q_p the configuration "
        "at the start; the arm's Γ = Jᵀ(ΛF + μ + p) + Nᵀ(MΓ₀′ + b + G) with the dynamically "
        "consistent N = I − J̄J, J̄ = M⁻¹JᵀΛ, or I − J⁺J (kinematic). Differences are at equal "
        "times, at every row of the gather files, and \"the elbow\" is the origin of the fourth "
        "link. The gather files print nine significant digits, so differences under about "
        "one nm (or one nrad) are below their resolution; the figures draw a difference of "
        "zero at the bottom of their axis. Gather files in `runs/VARIANT/`, each to be run "
        "again with `osclab rerun`. The parameters, read from the runs' sidecars:");
    rep.table(study::parametersTable(
        runFiles(s), {{"posture task kp, kv", "25 1/s^2, 10 1/s", "osclab's default"}}));
    for (const Arm& arm : arms()) {
        rep.heading(arm.title);
        rep.paragraph(consistencyFindings(result, arm, c));
        rep.paragraph(selfMotionFindings(result, arm, c));
        rep.paragraph(energyFindings(result, arm, c));
        rep.figures(s.dirs.plots, "plots", {arm.name + "_track", arm.name + "_goto"});
        rep.view(study::gatherView(
            arm.name + "_track_null",
            arm.title + ", track, in 3-D: posture task, damping only and no null-space torque",
            s.models.at(arm.name),
            {gatherPath(s, arm.name, "track", "posture"),
             gatherPath(s, arm.name, "track", "damping"), gatherPath(s, arm.name, "track", "none")},
            {"posture task", "damping only", "no null-space torque"}, view::Layout::SideBySide));
        rep.heading(arm.title + ": a three-level hierarchy");
        rep.paragraph(hierarchyFindings(result, arm, c));
        rep.figures(s.dirs.plots, "plots", {arm.name + "_hierarchy"});
        rep.view(study::gatherView(
            arm.name + "_hierarchy",
            arm.title + ", track, in 3-D: with and without the posture level",
            s.models.at(arm.name),
            {gatherPath(s, arm.name, "track", "h3"), gatherPath(s, arm.name, "track", "h2")},
            {"position > orientation > posture", "position > orientation"},
            view::Layout::SideBySide));
        for (const auto& [theme, table] : tables(result, arm.name)) {
            rep.heading(arm.title + ": every run, " + theme);
            rep.table(table);
        }
    }
    rep.write(s.dirs.out);
    report::writeFile(s.dirs.out / "claims.json", c.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace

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
