#include "study/Lab4Study.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::Vector4d;
using report::fmt;
using report::pct;
using report::Plotter;
using report::Report;
using report::Table;
using report::writeFile;
using study::angleBetween;

namespace {

const char* kExp1Controllers[] = {"ngoto", "goto", "ntrack", "track", "xtrack"};
const char* kExp2Notations[] = {"quaternion", "euler"};
const Vector3d kPointB(.9, -.2, -.1);
const Vector4d kQuatB(.5, .5, .5, .5);

}  // namespace

Exp1Metrics analyzeExperiment1(const GatherFile& g, const MotionLimits& limits, const Vector3d& p_B,
                               const Vector4d& q_B) {
    Exp1Metrics m;
    const std::size_t n = g.size();
    if (n < 2) throw std::runtime_error(g.path() + ": too few rows");
    const double dt = (g[n - 1].t - g[0].t) / static_cast<double>(n - 1);
    const Vector3d a = g[0].p;
    const Vector3d ab = (p_B - a).normalized();
    double se = 0, sb = 0;
    std::size_t reached = n;  // first row from which it stays within tolerance
    m.peak_joint_torque.assign(static_cast<std::size_t>(g[0].tau.size()), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const GatherRow& r = g[i];
        const double v = study::velocity(r).norm(), acc = r.accel.norm(),
                     w = study::omega(r).norm();
        m.peak_v = std::max(m.peak_v, v);
        m.peak_a = std::max(m.peak_a, acc);
        m.peak_w = std::max(m.peak_w, w);
        m.over_v += v > limits.vmax * 1.001;
        m.over_a += acc > limits.amax * 1.001;
        m.over_w += w > limits.wmax * 1.001;
        const Vector3d d = r.p - a;
        m.max_line_distance = std::max(m.max_line_distance, (d - d.dot(ab) * ab).norm());
        const double e = (r.p - r.p_d).norm(), eb = (r.p - p_B).norm();
        se += e * e;
        sb += eb * eb;
        m.peak_error = std::max(m.peak_error, e);
        m.tracks = m.tracks || study::desiredVelocity(r).norm() > 0;
        for (Eigen::Index j = 0; j < r.tau.size(); ++j) {
            double& peak = m.peak_joint_torque[static_cast<std::size_t>(j)];
            peak = std::max(peak, std::abs(r.tau[j]));
            m.peak_torque = std::max(m.peak_torque, peak);
        }
        const double power = study::power(r);
        (power > 0 ? m.positive_work : m.negative_work) += power * dt;
        m.energy_residual = std::max(m.energy_residual, std::abs(r.ebal));
        const bool within = (r.p - p_B).norm() < 1e-3 && angleBetween(r.quat, q_B) < 0.01;
        if (!within) {
            reached = n;
        } else if (reached == n) {
            reached = i;
        }
    }
    m.over_v /= static_cast<double>(n);
    m.over_a /= static_cast<double>(n);
    m.over_w /= static_cast<double>(n);
    m.rms_error = std::sqrt(se / static_cast<double>(n));
    m.rms_distance_to_B = std::sqrt(sb / static_cast<double>(n));
    m.net_work = g[n - 1].work - g[0].work;
    m.friction_work = g[n - 1].fwork - g[0].fwork;
    m.final_position_error = (g[n - 1].p - p_B).norm();
    m.final_orientation_error = angleBetween(g[n - 1].quat, q_B);
    m.time_to_reach = reached < n ? g[reached].t - g[0].t : kNotReached;
    m.ok = true;
    return m;
}

Exp2Metrics analyzeExperiment2(const GatherFile& g) {
    Exp2Metrics m;
    const std::size_t n = g.size();
    if (n < 2) throw std::runtime_error(g.path() + ": too few rows");
    const double dt = (g[n - 1].t - g[0].t) / static_cast<double>(n - 1);
    double last_moving = g[0].t;
    for (std::size_t i = 0; i < n; ++i) {
        const double w = study::omega(g[i]).norm();
        const double wd = study::desiredOmega(g[i]).norm();
        const double vd = study::desiredVelocity(g[i]).norm();
        m.peak_w = std::max(m.peak_w, w);
        m.angle_travelled += w * dt;
        m.angle_desired += wd * dt;
        if (wd + vd > 1e-9) last_moving = g[i].t;
    }
    m.duration = last_moving - g[0].t;
    m.geodesic = angleBetween(g[0].quat_d, g[n - 1].quat_d);
    m.ok = true;
    return m;
}

double timeAtTorqueLimit(const GatherFile& g, const std::vector<double>& limits) {
    double t = 0;
    for (std::size_t i = 0; i + 1 < g.size(); ++i) {
        bool at = false;
        for (std::size_t j = 0; j < limits.size() && j < static_cast<std::size_t>(g[i].tau.size());
             ++j)
            at = at || std::abs(g[i].tau[static_cast<Eigen::Index>(j)]) >= limits[j] - 1e-9;
        if (at) t += g[i + 1].t - g[i].t;
    }
    return t;
}

double maxAngularDistance(const GatherFile& a, const GatherFile& b) {
    const std::size_t n = std::min(a.size(), b.size());
    double d = 0;
    for (std::size_t i = 0; i < n; ++i) d = std::max(d, angleBetween(a[i].quat, b[i].quat));
    return d;
}

namespace {

Eigen::Quaterniond toQuaternion(const Vector4d& q) {
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

}  // namespace

HalfTurn analyzeHalfTurn(const GatherFile& quaternion, const GatherFile& euler,
                         const MotionLimits& limits, const std::string& derived) {
    HalfTurn h;
    const std::size_t n = std::min(quaternion.size(), euler.size());
    if (n < 2) throw std::runtime_error(quaternion.path() + ": too few rows");
    const Eigen::Quaterniond q0 = toQuaternion(quaternion[0].quat_d);
    const Eigen::Quaterniond qf = toQuaternion(quaternion.rows().back().quat_d);
    h.q_dot = q0.coeffs().dot(qf.coeffs());
    h.tie = std::abs(h.q_dot) < 1e-9;
    std::ofstream f;
    if (!derived.empty()) {
        f.open(derived);
        f << "t,to_taken,to_other\n";
    }
    for (std::size_t i = 0; i < n; ++i) {
        // The taken slerp at this time, and its mirror: the same angle about the opposite axis.
        const Eigen::Quaterniond taken = toQuaternion(quaternion[i].quat_d);
        const Eigen::AngleAxisd rel(q0.conjugate() * taken);
        const Eigen::Quaterniond other =
            q0 * Eigen::Quaterniond(Eigen::AngleAxisd(-rel.angle(), rel.axis()));
        const Eigen::Quaterniond tip = toQuaternion(euler[i].quat);
        const double a = tip.angularDistance(taken), b = tip.angularDistance(other);
        h.to_taken = std::max(h.to_taken, a);
        h.to_other = std::max(h.to_other, b);
        if (f)
            f << euler[i].t - euler[0].t << "," << a * 180 / M_PI << "," << b * 180 / M_PI << "\n";
    }
    // The assignment's rule on the same poses.
    OperationalVector x0(7), xf(7);
    x0 << quaternion[0].p_d, quaternion[0].quat_d;
    xf << quaternion.rows().back().p_d, quaternion.rows().back().quat_d;
    MotionLimits lab = limits;
    lab.rule = DurationRule::Lab;
    const OperationalSpline s(Representation::Quaternion, x0, xf, lab);
    h.lab_duration = s.duration();
    h.lab_peak_w = s.peakAngularSpeed();
    return h;
}

namespace {

// ---- run --------------------------------------------------------------------------------------

struct Lab4Setup {
    study::Dirs dirs;
    RobotModel model;
    MotionLimits limits;  // the shell's defaults, which the scripts keep
    std::string integrator, accuracy;
    std::vector<std::string> names, labels;  // exp1_ngoto ..., and ngoto ... quaternion euler
    fs::path scripts;                        // where the experiment scripts are
    std::vector<double> torque_limits;       // N m, per joint
};

Lab4Setup setUp(const StudyOptions& o) {
    Lab4Setup s{
        study::Dirs(o.out_dir),
        loadModelFile(defaultModelPath()),
        MotionLimits{},
        o.integrator.empty() ? "rkm" : o.integrator,
        fmt(o.accuracy > 0 ? o.accuracy
            : o.quick      ? 1e-5
                           : 1e-6,
            "%.3g"),
        {},
        {},
        o.scripts_dir.empty() ? fs::path(dataDirectory()) / "experiments" : fs::path(o.scripts_dir),
        {}};
    for (const char* c : kExp1Controllers) s.names.push_back(std::string("exp1_") + c);
    for (const char* c : kExp1Controllers) s.labels.emplace_back(c);
    for (const char* c : kExp2Notations) s.names.push_back(std::string("exp2_") + c);
    for (const char* c : kExp2Notations) s.labels.emplace_back(c);
    for (const Joint& j : s.model.joints) s.torque_limits.push_back(j.torque_limit);
    return s;
}

// Each experiment script in turn; the error of each run ("" when it ran).
std::vector<std::string> runExperiments(const Lab4Setup& s, std::ostream& progress) {
    RunOptions opt;
    opt.out_dir = s.dirs.runs.string();
    opt.settings = {"integrator " + s.integrator + " " + s.accuracy, "torqlim off"};  // ideal
    std::vector<std::string> errors;
    for (std::size_t k = 0; k < s.names.size(); ++k) {
        const RunOutcome r = runScript(s.model, (s.scripts / (s.names[k] + ".osc")).string(), opt);
        errors.push_back(r.describe());
        study::progress(progress, k + 1, s.names.size(), s.names[k],
                        r.ok() ? "done" : "FAILED: " + r.describe(), r.wall);
    }
    return errors;
}

// Experiment 1 again with the actuators saturating, into runs/torqlim: the metrics (a failed run
// keeps its error) and each run's time at a torque limit.
void runSaturated(const Lab4Setup& s, StudyResult& result, std::ostream& progress) {
    RunOptions opt;
    opt.out_dir = (s.dirs.runs / "torqlim").string();
    opt.settings = {"integrator " + s.integrator + " " + s.accuracy, "torqlim on"};
    const std::size_t n = std::size(kExp1Controllers);
    for (std::size_t k = 0; k < n; ++k) {
        const RunOutcome r = runScript(s.model, (s.scripts / (s.names[k] + ".osc")).string(), opt);
        Exp1Metrics m;
        double at_limit = 0;
        try {
            if (!r.ok()) throw std::runtime_error(r.describe());
            const GatherFile g((fs::path(opt.out_dir) / (s.names[k] + ".csv")).string());
            m = analyzeExperiment1(g, s.limits, kPointB, kQuatB);
            at_limit = timeAtTorqueLimit(g, s.torque_limits);
        } catch (const std::exception& e) {
            m.error = e.what();
        }
        m.controller = s.labels[k];
        result.exp1_saturated.push_back(m);
        result.time_at_limit.push_back(at_limit);
        study::progress(progress, k + 1, n, s.names[k] + " with torqlim on",
                        m.ok ? "done" : "FAILED: " + m.error, r.wall);
    }
}

// ---- analyse ----------------------------------------------------------------------------------

// Metrics of every run from its gather file (a failed run keeps its error).
void analyse(const Lab4Setup& s, const std::vector<std::string>& errors, StudyResult& result) {
    const std::size_t n1 = std::size(kExp1Controllers);
    for (std::size_t k = 0; k < s.names.size(); ++k) {
        const bool is1 = k < n1;
        const std::string& label = s.labels[k];
        Exp1Metrics m1;
        Exp2Metrics m2;
        try {
            if (!errors[k].empty()) throw std::runtime_error(errors[k]);
            const GatherFile g((s.dirs.runs / (s.names[k] + ".csv")).string());
            study::writeMotionSeries(g, s.dirs.plots / (label + ".derived.csv"));
            if (is1) m1 = analyzeExperiment1(g, s.limits, kPointB, kQuatB);
            if (!is1) m2 = analyzeExperiment2(g);
        } catch (const std::exception& e) {
            (is1 ? m1.error : m2.error) = e.what();
        }
        m1.controller = label;
        m2.notation = label;
        if (is1) result.exp1.push_back(m1);
        if (!is1) result.exp2.push_back(m2);
    }
    if (result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok) {
        const GatherFile q((s.dirs.runs / "exp2_quaternion.csv").string());
        const GatherFile e((s.dirs.runs / "exp2_euler.csv").string());
        result.exp2_max_distance = maxAngularDistance(q, e);
        result.half_turn =
            analyzeHalfTurn(q, e, s.limits, (s.dirs.plots / "half_turn.derived.csv").string());
    }
}

// ---- plot -------------------------------------------------------------------------------------

const std::string& label(const Exp1Metrics& m) { return m.controller; }
const std::string& label(const Exp2Metrics& m) { return m.notation; }

// The labels of the runs that completed.
template <typename Metrics>
std::vector<std::string> succeeded(const std::vector<Metrics>& runs) {
    std::vector<std::string> ok;
    for (const Metrics& m : runs)
        if (m.ok) ok.push_back(label(m));
    return ok;
}

// The time axis of experiment 1's figures: until every controller has reached B, and a second.
double timeAxis(const std::vector<Exp1Metrics>& runs) {
    double t = 0;
    for (const Exp1Metrics& m : runs)
        if (m.ok && !std::isnan(m.time_to_reach)) t = std::max(t, m.time_to_reach);
    return t > 0 ? std::ceil(t) + 1 : 20;
}

void plotExperiment1(Plotter& p, const fs::path& plots, const std::vector<std::string>& ok,
                     const MotionLimits& limits, double t_max) {
    if (ok.empty()) return;
    const std::string time = "set xlabel 't (s)'\nset xrange [0:" + fmt(t_max) + "]\n";
    p.plot("exp1_path_xz",
           "set title 'Experiment 1: tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nplot " +
               study::series(plots, ok, "5:7") +
               ", '-' with lines dt 2 lw 2 lc rgb 'black' title 'straight line "
               "A-B'\n0.4,0.7\n0.9,-0.1\ne");
    p.plot("exp1_speed", "set title 'Experiment 1: linear speed'\n" + time +
                             "set ylabel '|v| (m/s)'\nplot " + study::series(plots, ok, "1:2") +
                             ", " + fmt(limits.vmax) +
                             " with lines dt 2 lw 2 lc rgb 'red' title 'vmax'");
    // Two panels: the whole range (the spikes where a controller switches on), and up to 3 amax.
    const std::string accel = study::series(plots, ok, "1:3") + ", " + fmt(limits.amax) +
                              " with lines dt 2 lw 2 lc rgb 'red' title 'amax'\n";
    p.plot("exp1_accel",
           "set multiplot layout 2,1 title 'Experiment 1: linear acceleration'\n" + time +
               "set ylabel '|a| (m/s^2)'\nset title 'all of it'\nset key off\nplot " + accel +
               "set title 'detail up to 3 amax'\nset yrange [0:" + fmt(3 * limits.amax) +
               "]\nset key outside below center horizontal\nplot " + accel + "unset multiplot",
           900, 900);
    p.plot("exp1_omega", "set title 'Experiment 1: angular speed'\n" + time +
                             "set ylabel '|ω| (rad/s)'\nplot " + study::series(plots, ok, "1:4") +
                             ", " + fmt(limits.wmax) +
                             " with lines dt 2 lw 2 lc rgb 'red' title 'wmax'");
}

void plotExperiment2(Plotter& p, const fs::path& plots, const std::vector<std::string>& ok) {
    if (ok.empty()) return;
    std::string comps;
    for (const std::string& n : ok) {
        const std::string f = (plots / (n + ".derived.csv")).string();
        const char* dash = n == "quaternion" ? "1" : "2";
        for (int c = 0; c < 3; ++c) {
            comps += (comps.empty() ? "" : ", ") + std::string("'") + f +
                     "' every ::1 using 1:" + std::to_string(12 + c) + " with lines lw 2 dt " +
                     dash + " lc " + std::to_string(c + 1) + " title '" + n + " ω_" + "xyz"[c] +
                     "'";
        }
    }
    p.plot("exp2_omega",
           "set title 'Experiment 2: angular velocity components'\n"
           "set xlabel 't (s)'\nset ylabel 'ω (rad/s)'\nplot " +
               comps);
    p.plot("exp2_angle",
           "set title 'Experiment 2: rotation angle from the start pose'\n"
           "set xlabel 't (s)'\nset ylabel 'angle (deg)'\nplot " +
               study::series(plots, ok, "1:8"));
    p.plot("exp2_approach",
           "set title 'Experiment 2: tool approach axis (z) on the unit sphere'\n"
           "set view 60,30\nset view equal xyz\nset xyplane at -1\nset xlabel 'x'\nset ylabel "
           "'y'\nset zlabel 'z'\n"
           "set parametric\nset urange [0:2*pi]\nset vrange [-pi/2:pi/2]\nset isosamples 13,13\n"
           "splot cos(u)*cos(v),sin(u)*cos(v),sin(v) with lines lc rgb '#dddddd' notitle, " +
               study::series(plots, ok, "9:10:11"));
    if (std::find(ok.begin(), ok.end(), "euler") != ok.end() &&
        std::find(ok.begin(), ok.end(), "quaternion") != ok.end()) {
        const std::string f = (plots / "half_turn.derived.csv").string();
        p.plot("exp2_geodesics",
               "set title 'Experiment 2: the Euler run against the two 180-degree geodesics'\n"
               "set xlabel 't (s)'\nset ylabel 'angle from the geodesic (deg)'\nplot '" +
                   f + "' every ::1 using 1:2 with lines lw 2 title 'to the slerp taken', '" + f +
                   "' every ::1 using 1:3 with lines lw 2 dt 2 title 'to the other geodesic "
                   "(opposite axis)'");
    }
    p.plot("exp2_path",
           "set title 'Experiment 2: tip position path (x, y)'\nset xlabel 'x (m)'\n"
           "set ylabel 'y (m)'\nset size ratio -1\nplot " +
               study::series(plots, ok, "5:6"));
}

// ---- tabulate ---------------------------------------------------------------------------------

// A value the gather file (9 significant digits) cannot resolve from 0 is shown as such.
std::string small(double v) { return v == 0 ? "< 1e-9" : fmt(v); }

Table table1(const StudyResult& result) {
    Table t{{"controller",
             "time to reach B (s)",
             "peak speed (m/s)",
             "peak accel. (m/s^2)",
             "peak ang. speed (rad/s)",
             "time over vmax",
             "time over amax",
             "time over wmax",
             "max distance from line (m)",
             "RMS tracking error (m)",
             "peak tracking error (m)",
             "RMS distance to B (m)",
             "final error (m)",
             "final error (rad)",
             "peak torque (N m)",
             "net actuator work (J)",
             "positive work (J)",
             "negative work (J)",
             "friction work (J)",
             "peak energy-balance residual (J)"},
            {}};
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) {
            t.rows.push_back({m.controller, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        // goto and ngoto have no desired motion to track: their p_d is the goal B.
        t.rows.push_back({m.controller,
                          fmt(m.time_to_reach),
                          fmt(m.peak_v),
                          fmt(m.peak_a),
                          fmt(m.peak_w),
                          pct(m.over_v),
                          pct(m.over_a),
                          pct(m.over_w),
                          fmt(m.max_line_distance),
                          m.tracks ? fmt(m.rms_error) : "(no path)",
                          m.tracks ? fmt(m.peak_error) : "(no path)",
                          fmt(m.rms_distance_to_B),
                          small(m.final_position_error),
                          small(m.final_orientation_error),
                          fmt(m.peak_torque),
                          fmt(m.net_work),
                          fmt(m.positive_work),
                          fmt(m.negative_work),
                          fmt(m.friction_work),
                          fmt(m.energy_residual, "%.2g")});
    }
    return t;
}

// Peak |Γ_i| against each joint's actuator limit, per controller (limits not enforced here).
Table torqueTable(const StudyResult& result, const std::vector<double>& limits) {
    Table t{{"controller"}, {}};
    for (std::size_t j = 0; j < limits.size(); ++j) {
        t.header.push_back("joint " + std::to_string(j + 1) + " peak / limit (N m)");
    }
    t.header.push_back("largest peak / limit");
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        std::vector<std::string> row{m.controller};
        double worst = 0;
        for (std::size_t j = 0; j < limits.size() && j < m.peak_joint_torque.size(); ++j) {
            const double ratio = m.peak_joint_torque[j] / limits[j];
            worst = std::max(worst, ratio);
            row.push_back(fmt(m.peak_joint_torque[j], "%.3g") + " / " + fmt(limits[j], "%.3g") +
                          (ratio > 1 ? " OVER" : ""));
        }
        row.push_back(pct(worst));
        t.rows.push_back(row);
    }
    return t;
}

Table table2(const StudyResult& result) {
    Table t{{"notation", "duration (s)", "peak ang. speed (rad/s)", "angle travelled (deg)",
             "desired angle travelled (deg)", "geodesic angle (deg)",
             "max distance between runs (deg)"},
            {}};
    for (const Exp2Metrics& m : result.exp2) {
        if (!m.ok) {
            t.rows.push_back({m.notation, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        t.rows.push_back({m.notation, fmt(m.duration), fmt(m.peak_w),
                          fmt(m.angle_travelled * 180 / M_PI), fmt(m.angle_desired * 180 / M_PI),
                          fmt(m.geodesic * 180 / M_PI),
                          fmt(result.exp2_max_distance * 180 / M_PI)});
    }
    return t;
}

// Experiment 2's two geodesics against the Euler run.
Table geodesicTable(const StudyResult& result) {
    const HalfTurn& h = result.half_turn;
    Table t{{"geodesic from start to goal", "rotation (deg)",
             "largest angle from the Euler run's tip at equal times (deg)"},
            {}};
    t.rows.push_back(
        {"the slerp taken (sign rule: q_f as typed)", "180", fmt(h.to_taken * 180 / M_PI)});
    t.rows.push_back({std::string("about the opposite axis") + (h.tie ? " (equally short)" : ""),
                      h.tie ? "180" : "(longer)", fmt(h.to_other * 180 / M_PI)});
    return t;
}

// ---- narrate (every number from the runs) -----------------------------------------------------

const Exp1Metrics* findExp1(const StudyResult& result, const std::string& c) {
    for (const Exp1Metrics& m : result.exp1)
        if (m.controller == c && m.ok) return &m;
    return nullptr;
}

std::string findings1(const StudyResult& result, const MotionLimits& limits) {
    const Exp1Metrics *ng = findExp1(result, "ngoto"), *go = findExp1(result, "goto"),
                      *nt = findExp1(result, "ntrack"), *tr = findExp1(result, "track"),
                      *xt = findExp1(result, "xtrack");
    if (!(go && tr && ng && nt && xt)) {
        return "Not every run of experiment 1 completed; see the table for the failures.";
    }
    std::ostringstream f;
    f << "The dynamic controllers keep to the limits: goto peaks at " << fmt(go->peak_v)
      << " m/s and track at " << fmt(tr->peak_v) << " m/s for vmax = " << fmt(limits.vmax)
      << " m/s, and goto stays within " << fmt(go->max_line_distance * 1000, "%.3g")
      << " mm of the straight line A-B. The non-dynamic ones ignore the arm's inertia: "
         "ngoto's "
         "speed reaches "
      << fmt(ng->peak_v) << " m/s (" << pct(ng->peak_v / limits.vmax - 1)
      << " over vmax) and it strays up to " << fmt(ng->max_line_distance * 1000, "%.3g")
      << " mm from the line; ntrack follows its spline with an RMS error of "
      << fmt(nt->rms_error * 1000, "%.3g") << " mm against " << fmt(tr->rms_error * 1000, "%.3g")
      << " mm for track (" << fmt(nt->rms_error / tr->rms_error, "%.0f")
      << " times larger). xtrack moves in joint space: its tip leaves the line by up to "
      << fmt(xt->max_line_distance * 1000, "%.3g") << " mm, at a peak speed of " << fmt(xt->peak_v)
      << " m/s. Times to reach B (1 mm, 0.01 rad): ngoto " << fmt(ng->time_to_reach) << " s, goto "
      << fmt(go->time_to_reach) << " s, ntrack " << fmt(nt->time_to_reach) << " s, track "
      << fmt(tr->time_to_reach) << " s, xtrack " << fmt(xt->time_to_reach)
      << " s. The arm descends from A to B, so the actuators absorb energy: their net work is "
      << fmt(ng->net_work) << " J (ngoto), " << fmt(go->net_work) << " J (goto), "
      << fmt(nt->net_work) << " J (ntrack), " << fmt(tr->net_work) << " J (track) and "
      << fmt(xt->net_work) << " J (xtrack), of which " << fmt(go->positive_work)
      << " J positive and " << fmt(go->negative_work) << " J negative for goto; friction is off "
      << "(friction work " << fmt(go->friction_work) << " J), and the energy balance closes to "
      << fmt(std::max({ng->energy_residual, go->energy_residual, nt->energy_residual,
                       tr->energy_residual, xt->energy_residual}),
             "%.2g")
      << " J in every run.";
    return f.str();
}

std::string findings2(const StudyResult& result) {
    if (!(result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)) {
        return "Not every run of experiment 2 completed; see the table for the failures.";
    }
    const Exp2Metrics &q = result.exp2[0], &e = result.exp2[1];
    const HalfTurn& h = result.half_turn;
    std::ostringstream f;
    f << "Both runs go from the same start pose to the same goal, " << fmt(q.geodesic * 180 / M_PI)
      << " deg apart. ";
    if (h.tie) {
        f << "The goal is exactly a half-turn from the start (q_f·q_0 = " << fmt(h.q_dot, "%.2g")
          << "): two geodesics of 180 deg, about opposite axes, are equally short, and which one "
             "a slerp takes is a tie. osclab's rule keeps the goal quaternion's sign as typed "
             "(docs/orientation.md, Ties); the other sign gives the other geodesic. The Euler "
             "run is up to "
          << fmt(h.to_taken * 180 / M_PI) << " deg from the slerp taken and up to "
          << fmt(h.to_other * 180 / M_PI)
          << " deg from the other geodesic at equal times (figure exp2_geodesics), so any "
             "statement of how far the Euler path is from \"the\" geodesic depends on the tie. ";
    }
    f << "The quaternion run interpolates by slerp: its desired trajectory turns "
         "about one fixed axis and travels "
      << fmt(q.angle_desired * 180 / M_PI) << " deg, the geodesic angle, and the tip follows "
      << "it (" << fmt(q.angle_travelled * 180 / M_PI) << " deg). The Euler-angle run "
      << "interpolates the three Z-Y-Z angles linearly: the rotation axis wanders, the three "
         "components of the angular velocity are not proportional, and the tip turns through "
      << fmt(e.angle_travelled * 180 / M_PI) << " deg in all, "
      << fmt(e.angle_travelled / q.angle_travelled, "%.2f")
      << " times the geodesic. At equal times the two orientations differ by up to "
      << fmt(result.exp2_max_distance * 180 / M_PI) << " deg. Durations: " << fmt(q.duration)
      << " s and " << fmt(e.duration) << " s; peak angular speeds " << fmt(q.peak_w) << " and "
      << fmt(e.peak_w)
      << " rad/s. The assignment's duration rule, t_f ≥ 1.5·|E⁺(θ_0)(θ_f − θ_0)|/ω_max, takes "
         "the quaternion change as a chord: for this half-turn it gives "
      << fmt(h.lab_duration) << " s instead of " << fmt(q.duration) << " s, and its slerp would "
      << "peak at " << fmt(h.lab_peak_w) << " rad/s, " << pct(h.lab_peak_w / q.peak_w - 1)
      << " over ω_max (osclab's default rule bounds the path's peak |ω|; `spline lab` in the "
         "shell chooses the assignment's). y0 = 0.1501 m is the kit model's y at q = (0, 0, 0, "
         "0, 90°, 0) (`osclab inspect --deg --q 0 0 0 0 90 0`).";
    return f.str();
}

// Experiment 1 with ideal and with saturating actuators, side by side.
Table saturationTable(const StudyResult& result) {
    Table t{
        {"controller", "time at a torque limit (s)", "time to reach B (s): ideal / saturating",
         "peak speed (m/s): ideal / saturating", "max distance from line (m): ideal / saturating",
         "RMS distance to B (m): ideal / saturating"},
        {}};
    for (std::size_t k = 0; k < result.exp1.size() && k < result.exp1_saturated.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok) {
            t.rows.push_back({a.controller, "FAILED: " + (a.ok ? b.error : a.error)});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        auto pair = [](double x, double y) { return fmt(x) + " / " + fmt(y); };
        t.rows.push_back({a.controller, fmt(result.time_at_limit[k], "%.3g"),
                          pair(a.time_to_reach, b.time_to_reach), pair(a.peak_v, b.peak_v),
                          pair(a.max_line_distance, b.max_line_distance),
                          pair(a.rms_distance_to_B, b.rms_distance_to_B)});
    }
    return t;
}

// What saturation does: which runs reach a limit, for how long, and what changes.
std::string saturationFindings(const StudyResult& result) {
    std::ostringstream f;
    f << "The same runs with the actuators saturating (`torqlim on`, the shell's default, as the "
         "real arm's amplifiers do; the runs above have ideal actuators):";
    int limited = 0;
    for (std::size_t k = 0; k < result.exp1.size() && k < result.exp1_saturated.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok || result.time_at_limit[k] <= 0) continue;
        ++limited;
        f << " " << a.controller << " is at a limit for " << fmt(result.time_at_limit[k], "%.3g")
          << " s; it reaches B in " << fmt(b.time_to_reach) << " s (ideal " << fmt(a.time_to_reach)
          << " s), peaks at " << fmt(b.peak_v) << " m/s (ideal " << fmt(a.peak_v) << ") and strays "
          << fmt(b.max_line_distance * 1000, "%.3g") << " mm from the line (ideal "
          << fmt(a.max_line_distance * 1000, "%.3g") << " mm).";
    }
    if (limited == 0) f << " no run reaches a torque limit.";
    f << " The others never command more than their actuators deliver, so saturation does not "
         "change them.";
    return f.str();
}

// Which controllers' torques exceed the actuators' limits, and by how much.
std::string torqueFindings(const StudyResult& result, const std::vector<double>& limits) {
    std::ostringstream f;
    f << "Against the kit's actuator torque limits (";
    for (std::size_t j = 0; j < limits.size(); ++j) f << (j ? ", " : "") << fmt(limits[j]);
    f << " N m; not enforced in these runs, `torqlim on` clamps them):";
    int over = 0;
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        double worst = 0;
        std::size_t joint = 0;
        for (std::size_t j = 0; j < limits.size() && j < m.peak_joint_torque.size(); ++j) {
            if (m.peak_joint_torque[j] / limits[j] > worst) {
                worst = m.peak_joint_torque[j] / limits[j];
                joint = j;
            }
        }
        over += worst > 1;
        f << " " << m.controller << " peaks at " << pct(worst) << " of joint " << joint + 1
          << "'s limit (" << fmt(m.peak_joint_torque[joint], "%.3g") << " N m)"
          << ";";
    }
    f << " " << over << " of " << result.exp1.size()
      << " controllers command more than an actuator can deliver.";
    return f.str();
}

void narrate(const Lab4Setup& s, const Table& t1, const Table& t2, const Table& torques,
             const Table& saturation, StudyResult& result) {
    Report report("Lab 4: operational-space control of the PUMA 560");
    report.paragraph(
        "Kit model (`data/models/puma560.yaml`), Simbody plant with motor inertia, "
        "controllers sampled at 1 kHz, integrator " +
        s.integrator + " at " + s.accuracy +
        ". Runs: `data/experiments/*.osc`, gather files in `runs/`. The runs have ideal "
        "actuators (`torqlim off`); experiment 1 is run again with the shell's default, "
        "saturating actuators (`runs/torqlim/`, below).");
    report.heading(
        "Experiment 1: A = (.4, .2, .7, .8, 0, .6, 0) to B = (.9, -.2, -.1, .5, .5, "
        ".5, .5)");
    report.paragraph(findings1(result, s.limits));
    std::vector<fs::path> exp1_files;
    const std::vector<std::string> exp1_labels(std::begin(kExp1Controllers),
                                               std::end(kExp1Controllers));
    for (const std::string& c : exp1_labels)
        exp1_files.push_back(s.dirs.runs / ("exp1_" + c + ".csv"));
    report.view(study::gatherView("exp1", "Experiment 1 in 3-D: the five controllers from A to B",
                                  s.model, exp1_files, exp1_labels, view::Layout::SideBySide));
    report.figures(s.dirs.plots, "plots",
                   {"exp1_path_xz", "exp1_speed", "exp1_accel", "exp1_omega"});
    report.table(t1);
    report.paragraph(torqueFindings(result, s.torque_limits));
    report.table(torques);
    report.paragraph(saturationFindings(result));
    report.table(saturation);
    report.heading("Experiment 2: the same motion in two notations");
    report.paragraph(findings2(result));
    report.view(study::gatherView(
        "exp2", "Experiment 2 in 3-D: quaternion (slerp) against Euler angles, overlaid", s.model,
        {s.dirs.runs / "exp2_quaternion.csv", s.dirs.runs / "exp2_euler.csv"},
        {"quaternion", "Euler Z-Y-Z"}, view::Layout::Overlay, /*tool_axes=*/true));
    report.figures(s.dirs.plots, "plots",
                   {"exp2_omega", "exp2_angle", "exp2_geodesics", "exp2_approach", "exp2_path"});
    report.table(t2);
    if (result.half_turn.tie) report.table(geodesicTable(result));
    report.write(s.dirs.out);
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace

StudyResult runLab4Study(const StudyOptions& options, std::ostream& progress) {
    const Lab4Setup s = setUp(options);
    StudyResult result;
    const std::vector<std::string> errors = runExperiments(s, progress);
    runSaturated(s, result, progress);
    analyse(s, errors, result);

    Plotter p(s.dirs.plots);
    plotExperiment1(p, s.dirs.plots, succeeded(result.exp1), s.limits, timeAxis(result.exp1));
    plotExperiment2(p, s.dirs.plots, succeeded(result.exp2));
    result.plots = p.written();

    const Table t1 = table1(result), t2 = table2(result),
                torques = torqueTable(result, s.torque_limits),
                saturation = saturationTable(result);
    writeFile(s.dirs.out / "exp1_table.csv", t1.csv());
    writeFile(s.dirs.out / "exp1_table.md", t1.markdown());
    writeFile(s.dirs.out / "exp1_torques.csv", torques.csv());
    writeFile(s.dirs.out / "exp1_torques.md", torques.markdown());
    writeFile(s.dirs.out / "exp1_saturation.csv", saturation.csv());
    writeFile(s.dirs.out / "exp1_saturation.md", saturation.markdown());
    writeFile(s.dirs.out / "exp2_table.csv", t2.csv());
    writeFile(s.dirs.out / "exp2_table.md", t2.markdown());
    writeFile(s.dirs.out / "exp2_geodesics.csv", geodesicTable(result).csv());
    narrate(s, t1, t2, torques, saturation, result);
    return result;
}

}  // namespace osclab
