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
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::Vector4d;
using report::Claims;
using report::fmt;
using report::pct;
using report::Plotter;
using report::Report;
using report::Table;
using report::writeFile;
using study::angleBetween;

namespace {

const Vector3d kPointB(.9, -.2, -.1);
constexpr double kReachMm = 1, kReachRad = 0.01;  // "reached B": within these for good
const Vector4d kQuatB(.5, .5, .5, .5);

// One run of the study: its script (relative to the scripts folder), where its gather file lands
// (relative to runs/), its label and the command typed.
struct RunSpec {
    std::string script, gather, label, command;
    bool feedforward = false;
};

// Experiment 1: the assignment's five, then osclab's feed-forward pair. Their order is their
// colour in every figure and 3-D view.
const std::vector<RunSpec>& exp1Runs() {
    static const std::vector<RunSpec> r = {
        {"exp1_ngoto.osc", "exp1_ngoto.csv", "ngoto", "ngoto"},
        {"exp1_goto.osc", "exp1_goto.csv", "goto", "goto"},
        {"exp1_ntrack.osc", "exp1_ntrack.csv", "ntrack", "ntrack"},
        {"exp1_track.osc", "exp1_track.csv", "track", "track"},
        {"exp1_xtrack.osc", "exp1_xtrack.csv", "xtrack", "xtrack"},
        {"feedforward/exp1_ntrack.osc", "feedforward/exp1_ntrack.csv", "ntrack + feed-forward",
         "ntrack", true},
        {"feedforward/exp1_track.osc", "feedforward/exp1_track.csv", "track + feed-forward",
         "track", true},
    };
    return r;
}
constexpr std::size_t kAssignmentControllers = 5;  // the first five of exp1Runs()

// Experiment 2 and the half-turn's variants.
const RunSpec kQuaternion{"exp2_quaternion.osc", "exp2_quaternion.csv", "quaternion", "track"};
const RunSpec kEuler{"exp2_euler.osc", "exp2_euler.csv", "euler", "track"};
const RunSpec kOtherSign{"half_turn/other_sign.osc", "half_turn/exp2_other_sign.csv",
                         "quaternion, the other sign typed", "track"};
const RunSpec kTieTyped{"half_turn/tie_typed.osc", "half_turn/exp2_quaternion.csv",
                        "quaternion, tie typed", "track"};

// A run's label with the mode it ran under when that is not the command typed (xtrack: jtrack).
std::string shownLabel(const Exp1Metrics& m) {
    return m.mode.empty() || m.mode == m.command ? m.controller
                                                 : m.controller + " (ran as " + m.mode + ")";
}

}  // namespace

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

namespace {

// ---- run --------------------------------------------------------------------------------------

struct Lab4Setup {
    study::Dirs dirs;
    RobotModel model;
    MotionLimits limits;  // the scripts' (lab4/settings.osc: the shell's defaults)
    std::string integrator, accuracy;
    fs::path scripts;                   // where the experiment scripts are
    std::vector<double> torque_limits;  // N m, per joint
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
        o.scripts_dir.empty() ? fs::path(dataDirectory()) / "experiments" : fs::path(o.scripts_dir),
        {}};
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
    const fs::path script =
        variant.empty() ? s.scripts / spec.script : s.scripts / variant / spec.script;
    const RunOutcome r = runScript(s.model, script.string(), opt);
    study::progress(progress, k, total,
                    (variant.empty() ? "" : variant + "/") + fs::path(spec.script).stem().string(),
                    r.ok() ? "done" : "FAILED: " + r.describe(), r.wall);
    return r.describe();
}

fs::path gatherOf(const Lab4Setup& s, const RunSpec& spec, const std::string& variant = "") {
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
        m = p.found ? analyzeExperiment1(g, s.limits, kPointB, kQuatB, p.t0, p.duration)
                    : analyzeExperiment1(g, s.limits, kPointB, kQuatB);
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
            m.duration = p.duration;
            m.binding = p.binding;
            m.planned_peak_w = p.peak_w;
            m.angle_desired = p.path_angle;
            m.geodesic = p.geodesic;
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

// ---- tabulate ---------------------------------------------------------------------------------

// A value the gather file (9 significant digits) cannot resolve from 0 is shown as such.
std::string small(double v) { return v == 0 ? "< 1e-9" : fmt(v); }

// One row per run: its label (with the mode it ran under) and cells, or FAILED.
template <typename Cells>
Table exp1Table(const std::vector<Exp1Metrics>& runs, std::vector<std::string> header,
                Cells cells) {
    Table t{std::move(header), {}};
    for (const Exp1Metrics& m : runs) {
        if (!m.ok) {
            t.rows.push_back({m.controller, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        std::vector<std::string> row{shownLabel(m)};
        for (const std::string& c : cells(m)) row.push_back(c);
        t.rows.push_back(row);
    }
    return t;
}

Table motionTable(const StudyResult& result) {
    return exp1Table(result.exp1,
                     {"run", "time to reach B (s)", "peak speed (m/s)", "peak accel. (m/s^2)",
                      "peak ang. speed (rad/s)", "time over vmax", "time over amax",
                      "time over wmax", "max distance from line A-B (m)"},
                     [](const Exp1Metrics& m) {
                         return std::vector<std::string>{
                             fmt(m.time_to_reach), fmt(m.peak_v),           fmt(m.peak_a),
                             fmt(m.peak_w),        pct(m.over_v),           pct(m.over_a),
                             pct(m.over_w),        fmt(m.max_line_distance)};
                     });
}

Table trackingTable(const StudyResult& result) {
    return exp1Table(result.exp1,
                     {"run", "spline duration, planned (s)", "RMS |p - p_d| over the spline (m)",
                      "peak |p - p_d| over the spline (m)", "RMS |p - p_B| over the run (m)",
                      "final error (m)", "final error (rad)"},
                     [](const Exp1Metrics& m) {
                         const std::string none = "(no spline)";
                         return std::vector<std::string>{m.tracks ? fmt(m.spline_duration) : none,
                                                         m.tracks ? fmt(m.rms_error) : none,
                                                         m.tracks ? fmt(m.peak_error) : none,
                                                         fmt(m.rms_distance_to_B),
                                                         small(m.final_position_error),
                                                         small(m.final_orientation_error)};
                     });
}

Table energyTable(const StudyResult& result) {
    return exp1Table(
        result.exp1,
        {"run", "net actuator work (J)", "positive work (J)", "negative work (J)",
         "friction work (J)", "peak energy-balance residual (J)", "peak torque (N m)"},
        [](const Exp1Metrics& m) {
            return std::vector<std::string>{
                fmt(m.net_work),      fmt(m.positive_work),           fmt(m.negative_work),
                fmt(m.friction_work), fmt(m.energy_residual, "%.2g"), fmt(m.peak_torque)};
        });
}

// Peak |Γ_i| against each joint's actuator limit, per run (limits not enforced here).
Table torqueTable(const StudyResult& result, const std::vector<double>& limits) {
    Table t{{"run"}, {}};
    for (std::size_t j = 0; j < limits.size(); ++j) {
        t.header.push_back("joint " + std::to_string(j + 1) + " peak / limit (N m)");
    }
    t.header.push_back("largest peak / limit");
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        std::vector<std::string> row{shownLabel(m)};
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
    Table t{{"notation", "duration, planned (s)", "set by", "planned peak ang. speed (rad/s)",
             "tip's peak ang. speed (rad/s)", "angle turned, planned (deg)",
             "angle turned by the tip (deg)", "geodesic angle (deg)",
             "max distance between the runs (deg)"},
            {}};
    for (const Exp2Metrics& m : result.exp2) {
        if (!m.ok) {
            t.rows.push_back({m.notation, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        t.rows.push_back({m.notation, fmt(m.duration), m.binding, fmt(m.planned_peak_w),
                          fmt(m.peak_w), fmt(m.angle_desired * 180 / M_PI),
                          fmt(m.angle_travelled * 180 / M_PI), fmt(m.geodesic * 180 / M_PI),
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
    t.rows.push_back({std::string("the slerp taken (the assignment's rule: q_f ") +
                          (h.negated ? "negated" : "as typed") + ")",
                      "180", fmt(h.to_taken * 180 / M_PI)});
    t.rows.push_back({"about the opposite axis", "180", fmt(h.to_other * 180 / M_PI)});
    return t;
}

// Experiment 1 with ideal and with saturating actuators, side by side.
Table saturationTable(const StudyResult& result) {
    Table t{
        {"run", "time at a torque limit (s)", "time to reach B (s): ideal / saturating",
         "peak speed (m/s): ideal / saturating", "max distance from line (m): ideal / saturating",
         "RMS |p - p_B| (m): ideal / saturating"},
        {}};
    for (std::size_t k = 0; k < result.exp1_saturated.size() && k < result.exp1.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok) {
            t.rows.push_back({a.controller, "FAILED: " + (a.ok ? b.error : a.error)});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        auto pair = [](double x, double y) { return fmt(x) + " / " + fmt(y); };
        t.rows.push_back({shownLabel(a), fmt(result.time_at_limit[k], "%.3g"),
                          pair(a.time_to_reach, b.time_to_reach), pair(a.peak_v, b.peak_v),
                          pair(a.max_line_distance, b.max_line_distance),
                          pair(a.rms_distance_to_B, b.rms_distance_to_B)});
    }
    return t;
}

// ---- narrate (every number from the runs, and recorded as a claim) ----------------------------

const Exp1Metrics* findExp1(const StudyResult& result, const std::string& label) {
    for (const Exp1Metrics& m : result.exp1)
        if (m.controller == label && m.ok) return &m;
    return nullptr;
}

std::string limitFindings(const StudyResult& result, const MotionLimits& limits, Claims& c) {
    const Exp1Metrics *ng = findExp1(result, "ngoto"), *go = findExp1(result, "goto"),
                      *xt = findExp1(result, "xtrack"), *tr = findExp1(result, "track");
    if (!(ng && go && xt && tr))
        return "Not every run of experiment 1 completed; see the tables for the failures.";
    std::ostringstream f;
    f << "**Limits.** The dynamic controllers keep to them: goto peaks at "
      << c.say("exp1.goto.peak_v", go->peak_v) << " m/s and track at "
      << c.say("exp1.track.peak_v", tr->peak_v)
      << " m/s for vmax = " << c.say("param.vmax", limits.vmax) << " m/s, and goto stays within "
      << c.say("exp1.goto.line_mm", go->max_line_distance * 1000, "%.3g")
      << " mm of the straight line A-B. The non-dynamic ngoto ignores the arm's inertia: its "
         "speed reaches "
      << c.say("exp1.ngoto.peak_v", ng->peak_v) << " m/s ("
      << c.percent("exp1.ngoto.over_vmax", ng->peak_v / limits.vmax - 1)
      << " over vmax) and it strays up to "
      << c.say("exp1.ngoto.line_mm", ng->max_line_distance * 1000, "%.3g")
      << " mm from the line. xtrack moves in joint space (it runs jtrack's law on the IK of B): "
         "its tip leaves the line by up to "
      << c.say("exp1.xtrack.line_mm", xt->max_line_distance * 1000, "%.3g")
      << " mm, at a peak speed of " << c.say("exp1.xtrack.peak_v", xt->peak_v) << " m/s.";
    return f.str();
}

std::string trackingFindings(const StudyResult& result, Claims& c) {
    const Exp1Metrics *nt = findExp1(result, "ntrack"), *tr = findExp1(result, "track"),
                      *ntf = findExp1(result, "ntrack + feed-forward"),
                      *trf = findExp1(result, "track + feed-forward");
    if (!(nt && tr && ntf && trf))
        return "Not every spline run of experiment 1 completed; see the tables.";
    const double decoupling = nt->rms_error / tr->rms_error;
    const double feedforward = tr->rms_error / trf->rms_error;
    const double both = nt->rms_error / trf->rms_error;
    std::ostringstream f;
    f << "**Tracking, and what makes the difference.** Both spline controllers run the "
         "assignment's law, F = −kp E⁺(x − x_d) − kv(v − E⁺ẋ_d), without the desired "
         "acceleration. Over the spline, track's RMS error is "
      << c.say("exp1.track.rms_mm", tr->rms_error * 1000, "%.3g") << " mm and ntrack's "
      << c.say("exp1.ntrack.rms_mm", nt->rms_error * 1000, "%.3g") << " mm, "
      << c.say("exp1.ratio.decoupling", decoupling, "%.3g")
      << " times larger: that is what Λ, μ and p (the inertia decoupling) buy at equal gains. "
         "track's own error is the decoupled loop's lag behind the spline's acceleration: "
         "ë + kv ė + kp e = −a_d predicts "
      << c.say("exp1.track.predicted_rms_mm", result.track_predicted_rms * 1000, "%.3g")
      << " mm. With osclab's feed-forward (`feedforward on`, F + a_d) track's error falls to "
      << c.say("exp1.track_ff.rms_mm", trf->rms_error * 1000, "%.3g") << " mm ("
      << c.say("exp1.ratio.feedforward", feedforward, "%.3g") << " times less) and ntrack's to "
      << c.say("exp1.ntrack_ff.rms_mm", ntf->rms_error * 1000, "%.3g")
      << " mm. Between ntrack without feed-forward and track with it the errors differ "
      << c.say("exp1.ratio.both", both, "%.3g")
      << " times, the product of the two: in orders of magnitude, the decoupling is "
      << c.percent("exp1.share.decoupling", std::log(decoupling) / std::log(both))
      << " of that gap and the feed-forward "
      << c.percent("exp1.share.feedforward", std::log(feedforward) / std::log(both)) << ".";
    return f.str();
}

std::string timeAndEnergyFindings(const StudyResult& result, Claims& c) {
    std::vector<const Exp1Metrics*> five;
    for (std::size_t k = 0; k < kAssignmentControllers; ++k) {
        const Exp1Metrics* m = findExp1(result, exp1Runs()[k].label);
        if (!m) return "";
        five.push_back(m);
    }
    std::ostringstream f;
    f << "**Times and energy.** Times to reach B for good (within "
      << c.say("def.reach_mm", kReachMm) << " mm and " << c.say("def.reach_rad", kReachRad)
      << " rad):";
    for (const Exp1Metrics* m : five)
        f << " " << m->controller << " "
          << c.say("exp1." + m->controller + ".time_to_reach", m->time_to_reach) << " s"
          << (m == five.back() ? "." : ",");
    f << " The arm descends from A to B, so the actuators absorb energy: their net work is";
    double residual = 0;
    for (const Exp1Metrics* m : five) {
        f << " " << c.say("exp1." + m->controller + ".net_work", m->net_work) << " J ("
          << m->controller << ")" << (m == five.back() ? "" : ",");
        residual = std::max(residual, m->energy_residual);
    }
    const Exp1Metrics* go = five[1];
    f << "; goto's is " << c.say("exp1.goto.positive_work", go->positive_work) << " J positive and "
      << c.say("exp1.goto.negative_work", go->negative_work)
      << " J negative. Friction is off (friction work "
      << c.say("exp1.goto.friction_work", go->friction_work)
      << " J), and the energy balance closes to " << c.say("exp1.max_residual", residual, "%.2g")
      << " J in every run.";
    return f.str();
}

// Which controllers' torques exceed the actuators' limits, and by how much.
std::string torqueFindings(const StudyResult& result, const std::vector<double>& limits,
                           Claims& c) {
    std::ostringstream f;
    f << "Against the kit's actuator torque limits (";
    for (std::size_t j = 0; j < limits.size(); ++j)
        f << (j ? ", " : "") << c.say("param.torque_limit." + std::to_string(j + 1), limits[j]);
    f << " N m; not enforced in these runs, `torqlim on` clamps them):";
    int over = 0, runs = 0;
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        ++runs;
        double worst = 0;
        std::size_t joint = 0;
        for (std::size_t j = 0; j < limits.size() && j < m.peak_joint_torque.size(); ++j) {
            if (m.peak_joint_torque[j] / limits[j] > worst) {
                worst = m.peak_joint_torque[j] / limits[j];
                joint = j;
            }
        }
        over += worst > 1;
        const std::string id = "exp1." + m.controller + ".worst_torque";
        f << " " << m.controller << " peaks at " << c.percent(id + "_percent", worst)
          << " of joint " << c.count(id + "_joint", static_cast<long>(joint + 1)) << "'s limit ("
          << c.say(id + "_Nm", m.peak_joint_torque[joint], "%.3g") << " N m);";
    }
    f << " " << c.count("exp1.torque.over", over) << " of " << c.count("exp1.torque.runs", runs)
      << " runs command more than an actuator can deliver.";
    return f.str();
}

// What saturation does: which runs reach a limit, for how long, and what changes.
std::string saturationFindings(const StudyResult& result, Claims& c) {
    std::ostringstream f;
    f << "The same runs with the actuators saturating (`torqlim on`, the shell's default, as the "
         "real arm's amplifiers do; the runs above have ideal actuators):";
    int limited = 0;
    for (std::size_t k = 0; k < result.exp1_saturated.size() && k < result.exp1.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok || result.time_at_limit[k] <= 0) continue;
        ++limited;
        const std::string id = "sat." + a.controller;
        f << " " << a.controller << " is at a limit for "
          << c.say(id + ".time_at_limit", result.time_at_limit[k], "%.3g") << " s; it reaches B in "
          << c.say(id + ".time_to_reach", b.time_to_reach) << " s (ideal "
          << c.say("exp1." + a.controller + ".time_to_reach", a.time_to_reach) << " s), peaks at "
          << c.say(id + ".peak_v", b.peak_v) << " m/s (ideal "
          << c.say("exp1." + a.controller + ".peak_v", a.peak_v) << ") and strays "
          << c.say(id + ".line_mm", b.max_line_distance * 1000, "%.3g")
          << " mm from the line (ideal "
          << c.say("exp1." + a.controller + ".line_mm", a.max_line_distance * 1000, "%.3g")
          << " mm).";
    }
    if (limited == 0) f << " no run reaches a torque limit.";
    f << " The others never command more than their actuators deliver, so saturation does not "
         "change them.";
    return f.str();
}

std::string findings2(const StudyResult& result, const MotionLimits& limits, Claims& c) {
    if (!(result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)) {
        return "Not every run of experiment 2 completed; see the table for the failures.";
    }
    const Exp2Metrics &q = result.exp2[0], &e = result.exp2[1];
    const HalfTurn& h = result.half_turn;
    const double deg = 180 / M_PI;
    std::ostringstream f;
    f << "**What decides the half-turn.** Both runs go from the same start to the same goal, "
      << c.say("exp2.geodesic_deg", q.geodesic * deg)
      << " deg apart: a half-turn. For the values typed (`setx .58 .1501 .43 .71 0 .71 0`, "
         "`track .41 -.02 .43 .5 .5 -.5 .5`) the product q_f·q_i is exactly zero; the run's "
         "start quaternion, computed from the arm's rotation at `setq 0 0 0 0 90 0`, gives "
         "q_f·q_i = "
      << c.say("exp2.q_dot", h.q_dot, "%.2g")
      << ", a rounding residue. The assignment's step 2 negates q_f when q_f·q_i < 0: here it "
      << (h.negated ? "does" : "does not") << ", so the slerp turns about u = ("
      << c.say("exp2.axis.x", h.axis.x(), "%.3f") << ", "
      << c.say("exp2.axis.y", h.axis.y(), "%.3f") << ", "
      << c.say("exp2.axis.z", h.axis.z(), "%.3f") << ") in the base frame, the axis of "
      << (h.negated ? "−q_f" : "q_f") << " as typed. ";
    if (h.other_sign_rows >= 0) {
        f << "The residue's sign, not the sign typed, decides: typing −q_f instead "
             "(`track .41 -.02 .43 -.5 -.5 .5 -.5`) gives a desired orientation that differs "
             "from this run's in "
          << c.count("exp2.other_sign_rows", h.other_sign_rows) << " of "
          << c.count("exp2.rows", h.rows)
          << " rows of the gather files, since the rule negates whichever goal has the negative "
             "product. ";
    }
    if (std::isfinite(h.tie_typed)) {
        f << "Under osclab's `tie typed`, which keeps the typed sign within "
          << c.say("def.tie_threshold", -tieThreshold(TieRule::Typed), "%.0e")
          << " of a half-turn, the same typed goal "
          << (h.tie_typed > 1 ? "takes the other geodesic, about −u" : "takes this geodesic too")
          << " (the two desired paths are up to "
          << c.say("exp2.tie_typed_deg", h.tie_typed * deg, "%.4g") << " deg apart). ";
    }
    f << "The Euler run interpolates (φ, θ, ψ) linearly from the start's angles to the goal's as "
         "typed (`track .41 -.02 .43 -90 90 -180`: ψ goes to −180°, not to +180°): its rotation "
         "axis wanders, and the tip turns through "
      << c.say("exp2.euler.angle_deg", e.angle_travelled * deg) << " deg in all, "
      << c.say("exp2.euler.angle_ratio", e.angle_travelled / q.angle_travelled, "%.3g")
      << " times the quaternion run's "
      << c.say("exp2.quaternion.angle_deg", q.angle_travelled * deg)
      << " deg. At equal times the Euler tip is up to "
      << c.say("exp2.to_taken_deg", h.to_taken * deg) << " deg from the geodesic the slerp takes "
      << "and up to " << c.say("exp2.to_other_deg", h.to_other * deg)
      << " deg from the other (figure exp2_geodesics). Durations, planned by the assignment's "
         "rule `t_f >= 1.5 |E+(theta_0)(theta_f - theta_0)| / wmax`: "
      << c.say("exp2.quaternion.duration", q.duration) << " s for the slerp, whose chord "
      << "E⁺(q_0)(q_f − q_0) is shorter than its arc, so its planned |ω| peaks at "
      << c.say("exp2.quaternion.planned_peak_w", q.planned_peak_w) << " rad/s, "
      << c.say("exp2.quaternion.over_wmax", q.planned_peak_w / limits.wmax, "%.3g")
      << " times ω_max; " << c.say("exp2.euler.duration", e.duration)
      << " s for the Euler run (planned peak "
      << c.say("exp2.euler.planned_peak_w", e.planned_peak_w)
      << " rad/s). osclab's exact rule (`spline exact`) would plan the slerp in "
      << c.say("exp2.exact_duration", h.exact_duration)
      << " s, bounding |ω| by ω_max along the whole path. The start's y, `.1501` m, is the kit "
         "model's at that configuration (`osclab inspect --deg --q 0 0 0 0 90 0`; the "
         "assignment's `0.135` is another arm's, and its text says to match the model).";
    return f.str();
}

void narrate(const Lab4Setup& s, StudyResult& result, const std::vector<Table>& exp1_tables,
             const Table& torques, const Table& saturation, const Table& t2) {
    Report report("Lab 4: operational-space control of the PUMA 560");
    Claims claims;
    std::vector<fs::path> runs;
    for (const RunSpec& r : exp1Runs()) runs.push_back(gatherOf(s, r));
    for (std::size_t k = 0; k < kAssignmentControllers; ++k)
        runs.push_back(gatherOf(s, exp1Runs()[k], "torqlim"));
    for (const RunSpec* r : {&kQuaternion, &kEuler, &kOtherSign, &kTieTyped})
        runs.push_back(gatherOf(s, *r));
    report.paragraph(
        "The assignment's two experiments on the kit model with its motor inertia, run through "
        "the scripts in `data/experiments/` (every setting they rely on is in "
        "`lab4/settings.osc`; gather files and their sidecars in `runs/`; any of them can be "
        "run again with `osclab rerun FILE.csv.json`). The laws and rules are the assignment's: "
        "osclab's options appear only where a run is named for them. The parameters, read from "
        "the runs' sidecars:");
    report.table(study::parametersTable(
        runs, {{"runs with osclab's feed-forward", "ntrack + feed-forward, track + feed-forward",
                "osclab's option, to attribute the gap (experiment 1)"},
               {"runs with saturating actuators", "runs/torqlim/ (torqlim on)",
                "the saturation table (experiment 1)"},
               {"runs under osclab's tie rule", "runs/half_turn/exp2_quaternion.csv (tie typed)",
                "to show what decides the half-turn (experiment 2)"}}));
    report.heading(
        "Experiment 1: A = (.4, .2, .7, .8, 0, .6, 0) to B = (.9, -.2, -.1, .5, .5, "
        ".5, .5)");
    report.paragraph(limitFindings(result, s.limits, claims));
    report.paragraph(trackingFindings(result, claims));
    report.paragraph(timeAndEnergyFindings(result, claims));
    std::vector<fs::path> exp1_files;
    std::vector<std::string> exp1_labels;
    for (std::size_t k = 0; k < exp1Runs().size(); ++k) {
        exp1_files.push_back(gatherOf(s, exp1Runs()[k]));
        exp1_labels.push_back(k < result.exp1.size() ? shownLabel(result.exp1[k])
                                                     : exp1Runs()[k].label);
    }
    report.view(study::gatherView(
        "exp1", "Experiment 1 in 3-D: the five controllers and the feed-forward pair, A to B",
        s.model, exp1_files, exp1_labels, view::Layout::SideBySide, false, exp1Colors()));
    report.figures(
        s.dirs.plots, "plots",
        {"exp1_path_xz", "exp1_speed", "exp1_accel", "exp1_omega", "exp1_tracking_error"});
    report.paragraph("**Motion.**");
    report.table(exp1_tables[0]);
    report.paragraph(
        "**Tracking.** The RMS tracking error is taken over the planned spline "
        "(from its start to its planned end), the distance to B over the whole run.");
    report.table(exp1_tables[1]);
    report.paragraph("**Energy.**");
    report.table(exp1_tables[2]);
    report.paragraph(torqueFindings(result, s.torque_limits, claims));
    report.table(torques);
    report.paragraph(saturationFindings(result, claims));
    report.table(saturation);
    report.heading("Experiment 2: the same motion in two notations");
    report.paragraph(findings2(result, s.limits, claims));
    report.view(study::gatherView(
        "exp2", "Experiment 2 in 3-D: quaternion (slerp) against Euler angles, overlaid", s.model,
        {gatherOf(s, kQuaternion), gatherOf(s, kEuler)}, {"quaternion", "Euler Z-Y-Z"},
        view::Layout::Overlay, /*tool_axes=*/true));
    report.figures(s.dirs.plots, "plots",
                   {"exp2_omega", "exp2_angle", "exp2_geodesics", "exp2_approach", "exp2_path"});
    report.table(t2);
    if (result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)
        report.table(geodesicTable(result));
    report.write(s.dirs.out);
    writeFile(s.dirs.out / "claims.json", claims.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
    result.claims_json = (s.dirs.out / "claims.json").string();
}

}  // namespace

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
