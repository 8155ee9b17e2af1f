#include "study/Lab4Study.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/Claims.h"
#include "study/Lab4Parts.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

using report::Plotter;
using study::angleBetween;

using namespace lab4;

Exp1Metrics analyzeExperiment1(const GatherFile& g, const MotionLimits& limits, const Vector3d& p_B,
                               const Vector4d& q_B, double window_t0, double window_duration) {
    Exp1Metrics m;
    const std::size_t n = g.size();
    if (n < 2) throw std::runtime_error(g.path() + ": too few rows");
    const double dt = (g[n - 1].t - g[0].t) / static_cast<double>(n - 1);
    const Vector3d a = g[0].p;
    const Vector3d ab = (p_B - a).normalized();
    double se = 0, sb = 0;
    std::size_t in_window = 0;
    m.tracks = std::isfinite(window_t0) && std::isfinite(window_duration);
    if (m.tracks) {
        m.spline_t0 = window_t0;
        m.spline_duration = window_duration;
        m.peak_error = 0;
    }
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
        const double eb = (r.p - p_B).norm();
        sb += eb * eb;
        if (m.tracks && r.t >= window_t0 - 1e-9 && r.t <= window_t0 + window_duration + 1e-9) {
            const double e = (r.p - r.p_d).norm();
            se += e * e;
            ++in_window;
            m.peak_error = std::max(m.peak_error, e);
        }
        for (Eigen::Index j = 0; j < r.tau.size(); ++j) {
            double& peak = m.peak_joint_torque[static_cast<std::size_t>(j)];
            peak = std::max(peak, std::abs(r.tau[j]));
            m.peak_torque = std::max(m.peak_torque, peak);
        }
        const double power = study::power(r);
        (power > 0 ? m.positive_work : m.negative_work) += power * dt;
        m.energy_residual = std::max(m.energy_residual, std::abs(r.ebal));
        const bool within =
            (r.p - p_B).norm() < kReachMm * 1e-3 && angleBetween(r.quat, q_B) < kReachRad;
        if (!within) {
            reached = n;
        } else if (reached == n) {
            reached = i;
        }
    }
    m.mode = g[n - 1].mode;
    m.over_v /= static_cast<double>(n);
    m.over_a /= static_cast<double>(n);
    m.over_w /= static_cast<double>(n);
    if (m.tracks && in_window > 0) m.rms_error = std::sqrt(se / static_cast<double>(in_window));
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
    for (std::size_t i = 0; i < n; ++i) {
        const double w = study::omega(g[i]).norm();
        m.peak_w = std::max(m.peak_w, w);
        m.angle_travelled += w * dt;
    }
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

double maxDesiredDistance(const GatherFile& a, const GatherFile& b) {
    const std::size_t n = std::min(a.size(), b.size());
    double d = 0;
    for (std::size_t i = 0; i < n; ++i) d = std::max(d, angleBetween(a[i].quat_d, b[i].quat_d));
    return d;
}

double decoupledLoopRms(const OperationalSpline& spline, double kp, double kv,
                        const std::vector<double>& times) {
    using V = Eigen::Matrix<double, 6, 1>;  // [e; ė]
    auto f = [&](double t, const V& y) {
        V d;
        d.head<3>() = y.tail<3>();
        d.tail<3>() = -kp * y.head<3>() - kv * y.tail<3>() - spline.evaluate(t).accel;
        return d;
    };
    V y = V::Zero();
    double t = spline.startTime(), se = 0;
    const double h = 1e-4;
    std::size_t n = 0;
    for (const double sample : times) {
        while (t < sample - 1e-12) {
            const double step = std::min(h, sample - t);
            const V k1 = f(t, y), k2 = f(t + step / 2, y + step / 2 * k1),
                    k3 = f(t + step / 2, y + step / 2 * k2), k4 = f(t + step, y + step * k3);
            y += step / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            t += step;
        }
        se += y.head<3>().squaredNorm();
        ++n;
    }
    return n > 0 ? std::sqrt(se / static_cast<double>(n)) : kNotReached;
}

namespace {

Eigen::Quaterniond toQuaternion(const Vector4d& q) {
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

}  // namespace

HalfTurn analyzeHalfTurn(const GatherFile& quaternion, const GatherFile& euler,
                         const std::string& derived) {
    HalfTurn h;
    const std::size_t n = std::min(quaternion.size(), euler.size());
    if (n < 2) throw std::runtime_error(quaternion.path() + ": too few rows");
    const Eigen::Quaterniond q0 = toQuaternion(quaternion[0].quat_d);
    std::ostringstream f;
    f << "t,to_taken,to_other\n";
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
        f << euler[i].t << "," << a * 180 / M_PI << "," << b * 180 / M_PI << "\n";
    }
    if (!derived.empty()) report::writeFile(derived, f.str());
    return h;
}

namespace lab4 {

// ---- run --------------------------------------------------------------------------------------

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
        o.scripts_dir.empty() ? fs::path(dataDirectory()) / "experiments" : fs::path(o.scripts_dir),
        {},
        o.controllers,
        o.replace};
    for (const Joint& j : s.model.joints) s.torque_limits.push_back(j.torque_limit);
    return s;
}

// Runs `spec` (its gather file into runs/ or, for `variant`, runs/VARIANT/); its error ("" when
// it ran). The scripts say every setting; the study sets only the integrator.
std::string runOne(const Lab4Setup& s, const RunSpec& spec, const std::string& variant,
                   std::size_t k, std::size_t total, std::ostream& progress) {
    RunOptions opt;
    const fs::path where =
        variant.empty() ? s.dirs.runs / fs::path(spec.gather).parent_path() : s.dirs.runs / variant;
    fs::create_directories(where);
    opt.out_dir = where.string();
    opt.settings = {"integrator " + s.integrator + " " + s.accuracy};
    opt.controllers = s.controllers;
    opt.replace = s.replace;
    const fs::path script =
        variant.empty() ? s.scripts / spec.script : s.scripts / variant / spec.script;
    const RunOutcome r = runScript(s.model, script.string(), opt);
    study::progress(progress, k, total,
                    (variant.empty() ? "" : variant + "/") + fs::path(spec.script).stem().string(),
                    r.ok() ? "done" : "FAILED: " + r.describe(), r.wall);
    return r.describe();
}

fs::path gatherOf(const Lab4Setup& s, const RunSpec& spec, const std::string& variant) {
    return variant.empty() ? s.dirs.runs / spec.gather
                           : s.dirs.runs / variant / fs::path(spec.gather).filename();
}

// Experiment 1's metrics from a run's gather file and its sidecar's planned spline.
Exp1Metrics exp1Metrics(const Lab4Setup& s, const RunSpec& spec, const fs::path& file,
                        const std::string& error) {
    Exp1Metrics m;
    try {
        if (!error.empty()) throw std::runtime_error(error);
        const GatherFile g(file.string());
        const study::PlannedSpline p = study::plannedSpline(file);
        if (p.found) {
            m = analyzeExperiment1(g, s.limits, kPointB, kQuatB, p.t0, p.duration);
        } else if (!s.controllers.empty() &&
                   (spec.command == "track" || spec.command == "ntrack") && g.size() > 1) {
            // A spline law of one's own records no plan: its window is the time its own desired
            // path moves, from the first row (the command's start) to the last change of p_d.
            const double t0 = g[0].t;
            double t_end = t0;
            for (std::size_t i = 1; i < g.size(); ++i)
                if ((g[i].p_d - g[i - 1].p_d).norm() > 1e-12) t_end = g[i].t;
            m = analyzeExperiment1(g, s.limits, kPointB, kQuatB, t0, t_end - t0);
        } else {
            m = analyzeExperiment1(g, s.limits, kPointB, kQuatB);
        }
    } catch (const std::exception& e) {
        m.error = e.what();
    }
    m.controller = spec.label;
    m.command = spec.command;
    m.feedforward = spec.feedforward;
    return m;
}

const std::vector<std::string>& exp1Colors() {
    static const std::vector<std::string> c = [] {
        std::vector<std::string> v;
        for (std::size_t i = 0; i < exp1Runs().size(); ++i)
            v.push_back(view::runColors()[i % view::runColors().size()]);
        return v;
    }();
    return c;
}

// Every run, into result: experiment 1 (and its predicted track error), its saturated repeat,
// experiment 2 and the half-turn's variants.
void runAll(const Lab4Setup& s, StudyResult& result, std::ostream& progress) {
    const std::size_t total = exp1Runs().size() + kAssignmentControllers + 4;
    std::size_t k = 0;
    for (const RunSpec& spec : exp1Runs()) {
        const std::string err = runOne(s, spec, "", ++k, total, progress);
        Exp1Metrics m = exp1Metrics(s, spec, gatherOf(s, spec), err);
        if (m.ok) {
            const GatherFile g(gatherOf(s, spec).string());
            study::writeMotionSeries(
                g, s.dirs.plots / (fs::path(spec.gather).stem().string() +
                                   (spec.feedforward ? "_ff" : "") + ".derived.csv"));
        }
        result.exp1.push_back(m);
    }
    for (std::size_t c = 0; c < kAssignmentControllers; ++c) {
        const RunSpec& spec = exp1Runs()[c];
        const std::string err = runOne(s, spec, "torqlim", ++k, total, progress);
        Exp1Metrics m = exp1Metrics(s, spec, gatherOf(s, spec, "torqlim"), err);
        double at_limit = 0;
        if (m.ok)
            at_limit = timeAtTorqueLimit(GatherFile(gatherOf(s, spec, "torqlim").string()),
                                         s.torque_limits);
        result.exp1_saturated.push_back(m);
        result.time_at_limit.push_back(at_limit);
    }
    for (const RunSpec* spec : {&kQuaternion, &kEuler, &kOtherSign, &kTieTyped}) {
        const std::string err = runOne(s, *spec, "", ++k, total, progress);
        if (spec != &kQuaternion && spec != &kEuler) continue;
        Exp2Metrics m;
        try {
            if (!err.empty()) throw std::runtime_error(err);
            const GatherFile g(gatherOf(s, *spec).string());
            study::writeMotionSeries(g, s.dirs.plots / (spec->label + ".derived.csv"));
            m = analyzeExperiment2(g);
            const study::PlannedSpline p = study::plannedSpline(gatherOf(s, *spec));
            m.duration = p.found ? p.duration : kNotReached;  // no plan: a law of one's own
            m.binding = p.found ? p.binding : "its own law";
            m.planned_peak_w = p.found ? p.peak_w : kNotReached;
            m.angle_desired = p.found ? p.path_angle : kNotReached;
            m.geodesic = p.found ? p.geodesic : kNotReached;
        } catch (const std::exception& e) {
            m.ok = false;
            m.error = e.what();
        }
        m.notation = spec->label;
        result.exp2.push_back(m);
    }
}

// track's error predicted by the decoupled loop, from its sidecar's spline and gains.
double predictTrack(const Lab4Setup& s) {
    const fs::path file = gatherOf(s, exp1Runs()[3]);
    const study::PlannedSpline p = study::plannedSpline(file);
    // a law of one's own (--replace) records no plan: nothing to predict from
    if (!p.found || p.start.size() != 7 || p.goal.size() != 7) return kNotReached;
    const nlohmann::json side = nlohmann::json::parse(study::sidecarText(file));
    OperationalVector x0(7), xf(7);
    for (int i = 0; i < 7; ++i) {
        x0[i] = p.start.at(static_cast<std::size_t>(i));
        xf[i] = p.goal.at(static_cast<std::size_t>(i));
    }
    MotionLimits limits;
    limits.vmax = side["vmax"].get<double>();
    limits.amax = side["amax"].get<double>();
    limits.wmax = side["wmax"].get<double>();
    limits.rule = parseDurationRule(side["spline"].get<std::string>());
    const OperationalSpline spline(Representation::Quaternion, x0, xf, limits, p.t0);
    std::vector<double> times;
    const GatherFile g(file.string());
    for (const GatherRow& r : g.rows())
        if (r.t >= p.t0 - 1e-9 && r.t <= p.t0 + p.duration + 1e-9) times.push_back(r.t);
    return decoupledLoopRms(spline, side["op_kp"].get<double>(), side["op_kv"].get<double>(),
                            times);
}

void analyseHalfTurn(const Lab4Setup& s, StudyResult& result) {
    if (!(result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)) return;
    const GatherFile q(gatherOf(s, kQuaternion).string());
    const GatherFile e(gatherOf(s, kEuler).string());
    result.exp2_max_distance = maxAngularDistance(q, e);
    result.half_turn = analyzeHalfTurn(q, e, (s.dirs.plots / "half_turn.derived.csv").string());
    HalfTurn& h = result.half_turn;
    const study::PlannedSpline p = study::plannedSpline(gatherOf(s, kQuaternion));
    h.planned = p.found && p.start.size() == 7 && p.goal.size() == 7;
    h.q_dot = p.q_dot;
    h.negated = p.goal_changed;
    h.axis = p.slerp_axis;
    try {
        const GatherFile other(gatherOf(s, kOtherSign).string());
        h.rows = static_cast<long>(std::min(q.size(), other.size()));
        h.other_sign_rows = 0;
        for (std::size_t i = 0; i < static_cast<std::size_t>(h.rows); ++i)
            h.other_sign_rows += q[i].quat_d != other[i].quat_d;
        h.tie_typed = maxDesiredDistance(q, GatherFile(gatherOf(s, kTieTyped).string()));
    } catch (const std::exception&) {  // those runs failed: reported as not run
    }
    // osclab's exact rule on the same slerp: 1.5 φ / wmax.
    if (!h.planned) return;
    OperationalVector x0(7), xf(7);
    for (int i = 0; i < 7; ++i) {
        x0[i] = p.start.at(static_cast<std::size_t>(i));
        xf[i] = p.goal.at(static_cast<std::size_t>(i));
    }
    MotionLimits exact = s.limits;
    exact.rule = DurationRule::Exact;
    h.exact_duration = OperationalSpline(Representation::Quaternion, x0, xf, exact).duration();
}

// ---- plot -------------------------------------------------------------------------------------

// The stems of the derived series of experiment 1's runs that completed, their titles and
// colours (a run's colour is its place in exp1Runs(), as in the 3-D view).
struct Curves {
    std::vector<std::string> stems, titles, colors;
};
Curves exp1Curves(const StudyResult& result, bool splines_only) {
    Curves c;
    for (std::size_t i = 0; i < result.exp1.size(); ++i) {
        const Exp1Metrics& m = result.exp1[i];
        if (!m.ok || (splines_only && !m.tracks)) continue;
        c.stems.push_back(fs::path(exp1Runs()[i].gather).stem().string() +
                          (m.feedforward ? "_ff" : ""));
        c.titles.push_back(shownLabel(m));
        c.colors.push_back(exp1Colors()[i]);
    }
    return c;
}

// The time axis of experiment 1's figures: until every controller has reached B, and a second.
double timeAxis(const std::vector<Exp1Metrics>& runs) {
    double t = 0;
    for (const Exp1Metrics& m : runs)
        if (m.ok && !std::isnan(m.time_to_reach)) t = std::max(t, m.time_to_reach);
    return t > 0 ? std::ceil(t) + 1 : 20;
}

void plotExperiment1(Plotter& p, const fs::path& plots, const StudyResult& result,
                     const MotionLimits& limits) {
    const Curves all = exp1Curves(result, false), splines = exp1Curves(result, true);
    if (all.stems.empty()) return;
    auto series = [&](const Curves& c, const std::string& using_) {
        return study::series(plots, c.stems, using_, "lines lw 2", c.colors, c.titles);
    };
    const std::string time =
        "set xlabel 't (s)'\nset xrange [0:" + fmt(timeAxis(result.exp1)) + "]\n";
    const std::string key = "set key outside below center horizontal\n";
    p.plot("exp1_path_xz",
           "set title 'Experiment 1: tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\n" +
               key + "plot " + series(all, "5:7") +
               ", '-' with lines dt 2 lw 2 lc rgb 'black' title 'straight line "
               "A-B'\n0.4,0.7\n0.9,-0.1\ne",
           900, 900);
    p.plot("exp1_speed", "set title 'Experiment 1: linear speed'\n" + time + key +
                             "set ylabel '|v| (m/s)'\nplot " + series(all, "1:2") + ", " +
                             fmt(limits.vmax) + " with lines dt 2 lw 2 lc rgb 'red' title 'vmax'");
    // Two panels: the whole range (the spikes where a controller switches on), and up to 3 amax.
    const std::string accel = series(all, "1:3") + ", " + fmt(limits.amax) +
                              " with lines dt 2 lw 2 lc rgb 'red' title 'amax'\n";
    p.plot("exp1_accel",
           "set multiplot layout 2,1 title 'Experiment 1: linear acceleration'\n" + time +
               "set ylabel '|a| (m/s^2)'\nset title 'all of it'\nset key off\nplot " + accel +
               "set title 'detail up to 3 amax'\nset yrange [0:" + fmt(3 * limits.amax) + "]\n" +
               key + "plot " + accel + "unset multiplot",
           900, 900);
    p.plot("exp1_omega", "set title 'Experiment 1: angular speed'\n" + time + key +
                             "set ylabel '|ω| (rad/s)'\nplot " + series(all, "1:4") + ", " +
                             fmt(limits.wmax) + " with lines dt 2 lw 2 lc rgb 'red' title 'wmax'");
    if (!splines.stems.empty()) {
        p.plot("exp1_tracking_error",
               "set title 'Experiment 1: tracking error |p - p_d| along the spline runs'\n" + time +
                   key + "set ylabel '|p - p_d| (m)'\nset logscale y\nplot " +
                   series(splines, "1:($18 > 0 ? $18 : NaN)"));
    }
}

void plotExperiment2(Plotter& p, const fs::path& plots, const StudyResult& result) {
    std::vector<std::string> ok;
    for (const Exp2Metrics& m : result.exp2)
        if (m.ok) ok.push_back(m.notation);
    if (ok.empty()) return;
    const std::vector<std::string> colors = {view::runColors()[0], view::runColors()[1]};
    auto series = [&](const std::string& using_) {
        return study::series(plots, ok, using_, "lines lw 2", colors);
    };
    std::string comps;
    for (std::size_t k = 0; k < ok.size(); ++k) {
        const std::string f = report::gnuplotFile(plots / (ok[k] + ".derived.csv"));
        for (int c = 0; c < 3; ++c) {
            comps += (comps.empty() ? "" : ", ") + f +
                     " every ::1 using 1:" + std::to_string(12 + c) + " with lines lw 2 dt " +
                     std::to_string(k + 1) + " lc " + std::to_string(c + 1) + " title '" + ok[k] +
                     " ω_" + "xyz"[c] + "'";
        }
    }
    const std::string key = "set key outside below center horizontal\n";
    p.plot("exp2_omega",
           "set title 'Experiment 2: angular velocity components'\n"
           "set xlabel 't (s)'\nset ylabel 'ω (rad/s)'\n" +
               key + "plot " + comps);
    p.plot("exp2_angle",
           "set title 'Experiment 2: rotation angle from the start pose'\n"
           "set xlabel 't (s)'\nset ylabel 'angle (deg)'\n" +
               key + "plot " + series("1:8"));
    p.plot("exp2_approach",
           "set title 'Experiment 2: tool approach axis (z) on the unit sphere'\n"
           "set view 60,30\nset view equal xyz\nset xyplane at -1\nset xlabel 'x'\nset ylabel "
           "'y'\nset zlabel 'z'\n" +
               key +
               "set parametric\nset urange [0:2*pi]\nset vrange [-pi/2:pi/2]\nset isosamples "
               "13,13\nsplot cos(u)*cos(v),sin(u)*cos(v),sin(v) with lines lc rgb '#dddddd' "
               "notitle, " +
               series("9:10:11"));
    if (ok.size() == 2) {
        const std::string f = report::gnuplotFile(plots / "half_turn.derived.csv");
        p.plot("exp2_geodesics",
               "set title 'Experiment 2: the Euler run against the two 180-degree geodesics'\n"
               "set xlabel 't (s)'\nset ylabel 'angle from the geodesic (deg)'\n" +
                   key + "plot " + f +
                   " every ::1 using 1:2 with lines lw 2 dt 1 lc rgb '#1f77b4' title 'to the "
                   "slerp taken', " +
                   f +
                   " every ::1 using 1:3 with lines lw 2 dt 2 lc rgb '#d62728' title 'to the "
                   "other geodesic (opposite axis)'");
    }
    p.plot("exp2_path",
           "set title 'Experiment 2: tip position path (x, y)'\nset xlabel 'x (m)'\n"
           "set ylabel 'y (m)'\nset size ratio -1\n" +
               key + "plot " + series("5:6"));
}

}  // namespace lab4

StudyResult runLab4Study(const StudyOptions& options, std::ostream& progress) {
    const Lab4Setup s = setUp(options);
    StudyResult result;
    runAll(s, result, progress);
    if (findExp1(result, "track")) {
        try {
            result.track_predicted_rms = predictTrack(s);
        } catch (const std::exception& e) {
            progress << "the decoupled loop's prediction failed: " << e.what() << "\n";
        }
    }
    analyseHalfTurn(s, result);

    Plotter p(s.dirs.plots);
    plotExperiment1(p, s.dirs.plots, result, s.limits);
    plotExperiment2(p, s.dirs.plots, result);
    result.plots = p.written();

    const std::vector<Table> exp1_tables = {motionTable(result), trackingTable(result),
                                            energyTable(result)};
    const Table torques = torqueTable(result, s.torque_limits),
                saturation = saturationTable(result), t2 = table2(result);
    const char* names[] = {"exp1_motion", "exp1_tracking", "exp1_energy"};
    for (std::size_t k = 0; k < exp1_tables.size(); ++k) {
        writeFile(s.dirs.out / (std::string(names[k]) + ".csv"), exp1_tables[k].csv());
        writeFile(s.dirs.out / (std::string(names[k]) + ".md"), exp1_tables[k].markdown());
    }
    writeFile(s.dirs.out / "exp1_torques.csv", torques.csv());
    writeFile(s.dirs.out / "exp1_torques.md", torques.markdown());
    writeFile(s.dirs.out / "exp1_saturation.csv", saturation.csv());
    writeFile(s.dirs.out / "exp1_saturation.md", saturation.markdown());
    writeFile(s.dirs.out / "exp2_table.csv", t2.csv());
    writeFile(s.dirs.out / "exp2_table.md", t2.markdown());
    writeFile(s.dirs.out / "exp2_geodesics.csv", geodesicTable(result).csv());
    narrate(s, result, exp1_tables, torques, saturation, t2);
    for (const auto& m : result.exp1) result.complete = result.complete && m.ok;
    for (const auto& m : result.exp2) result.complete = result.complete && m.ok;
    return result;
}

}  // namespace osclab
