#include "study/SingularityStudy.h"

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "model/ModelFile.h"
#include "session/Session.h"
#include "study/Claims.h"
#include "study/Motion.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using report::fmt;

namespace {

constexpr double kNearSigma = 0.05;  // "near the singularity": σ_min(J) below this

const char* const kBuiltIn[] = {"goto", "track"};

const char* policyTitle(const std::string& p) {
    if (p == "none") return "no fallback";
    if (p == "lab") return "lab fallback";
    return "damped Lambda";
}

const char* motionTitle(const std::string& m) {
    if (m == "wrist_cross") return "through the wrist singularity";
    if (m == "wrist_near") return "near the wrist singularity";
    return "towards the elbow singularity";
}

// Series for the plots: t, σ_min, cond Λ, ‖Γ‖, max|q̇|, power, W, tracking error, fallback.
void writeDerived(const GatherFile& g, const fs::path& path) {
    std::ostringstream f;
    f << "t,sigma_min,cond_lambda,torque_norm,max_joint_speed,power,work,error,fallback\n";
    const double w0 = g[0].work;
    for (const GatherRow& r : g.rows()) {
        const double dq = r.dq.cwiseAbs().maxCoeff();
        const double cond = r.cond_lambda;
        f << r.t << "," << r.sigma_min << "," << (std::isfinite(cond) ? cond : 1e300) << ","
          << r.tau.norm() << "," << dq << "," << study::power(r) << "," << r.work - w0 << ","
          << std::max(1e-12, (r.p - r.p_d).norm()) << "," << (r.fallback ? 1 : 0) << "\n";
    }
    report::writeFile(path, f.str());
}

}  // namespace

const std::vector<std::string>& singularityMotions() {
    static const std::vector<std::string> m = {"wrist_cross", "wrist_near", "elbow"};
    return m;
}

const std::vector<std::string>& singularityPolicies() {
    static const std::vector<std::string> p = {"none", "lab", "damped"};
    return p;
}

SingularityMetrics analyzeSingularityRun(const GatherFile& g,
                                         const std::vector<double>& torque_limits) {
    SingularityMetrics m;
    const std::size_t n = g.size();
    if (n < 3) throw std::runtime_error(g.path() + ": too few rows");
    const Vector3d a = g[0].p;
    const Vector3d goal = g[n - 1].p_d;
    const Vector3d ab = (goal - a).normalized();
    m.min_sigma = std::numeric_limits<double>::infinity();
    double se = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const GatherRow& r = g[i];
        const double dt = i + 1 < n ? g[i + 1].t - r.t : 0.0;
        const double tau = r.tau.norm();
        m.min_sigma = std::min(m.min_sigma, r.sigma_min);
        m.peak_cond = std::max(m.peak_cond, r.cond_lambda);
        m.peak_torque = std::max(m.peak_torque, tau);
        if (r.sigma_min < kNearSigma) m.peak_torque_near = std::max(m.peak_torque_near, tau);
        if (i + 1 < n)
            m.peak_torque_jump = std::max(m.peak_torque_jump, (g[i + 1].tau - r.tau).norm());
        m.peak_joint_speed = std::max(m.peak_joint_speed, r.dq.cwiseAbs().maxCoeff());
        m.energy_injected += std::max(0.0, study::power(r)) * dt;
        const double e = (r.p - r.p_d).norm();
        se += e * e;
        m.peak_tracking_error = std::max(m.peak_tracking_error, e);
        const Vector3d d = r.p - a;
        m.peak_line_distance = std::max(m.peak_line_distance, (d - d.dot(ab) * ab).norm());
        if (r.fallback) m.time_in_fallback += dt;
        bool over = false;
        for (std::size_t j = 0;
             j < torque_limits.size() && j < static_cast<std::size_t>(r.tau.size()); ++j) {
            const double ratio = std::abs(r.tau[static_cast<Eigen::Index>(j)]) / torque_limits[j];
            m.peak_limit_ratio = std::max(m.peak_limit_ratio, ratio);
            over = over || ratio > 1.0;
        }
        if (over) m.time_over_limits += dt;
    }
    m.net_work = g[n - 1].work - g[0].work;
    m.rms_tracking_error = std::sqrt(se / static_cast<double>(n));
    m.final_error = (g[n - 1].p - goal).norm();
    m.ok = true;
    return m;
}

namespace {

// ---- run --------------------------------------------------------------------------------------

struct SingularitySetup {
    study::Dirs dirs;
    RobotModel model;
    std::vector<double> limits;  // the joints' torque limits, N·m
    std::string integrator;
    std::string accuracy;                  // as typed to the shell
    std::vector<std::string> controllers;  // goto, track, and the user's (--controller)
    std::string plugin;                    // --controllers LIB.so, loaded into every run
};

SingularitySetup setUp(const SingularityStudyOptions& o) {
    SingularitySetup s{study::Dirs(o.out_dir),
                       loadModelFile(defaultModelPath()),
                       {},
                       o.integrator.empty() ? "rkm" : o.integrator,
                       "",
                       {},
                       ""};
    for (const auto& j : s.model.joints) s.limits.push_back(j.torque_limit);
    s.controllers.assign(std::begin(kBuiltIn), std::end(kBuiltIn));
    if (!o.controller.empty() || !o.controllers.empty()) {
        study::requirePoseController(s.model, o.controllers, o.controller, "as goto and track do");
        s.controllers.push_back(o.controller);
        s.plugin = o.controllers;
    }
    char acc[32];
    std::snprintf(acc, sizeof acc, "%.0e", o.accuracy > 0 ? o.accuracy : o.quick ? 1e-5 : 1e-6);
    s.accuracy = acc;
    return s;
}

// The motions (data/experiments/singularity/*.osc run the same from the shell): the start at
// rest and the goal, the pose of another configuration (deg).
study::Motion motion(const std::string& name, const std::string& controller) {
    struct Spec {
        const char* start;
        Pose goal;
    };
    static const std::map<std::string, Spec> specs = {
        // through the wrist singularity: q5 from +30 to -30 deg in the arm's plane, crossing 0;
        // the goal is the pose of (0 -30 45 0 -30 0) deg
        {"wrist_cross",
         {"0 -45 30 0 30 0", Pose::with({0.425024956, 0.1501, 0.794044634},
                                        Orientation::quaternion(0.991444861, 0, -0.130526192, 0))}},
        // near it: as wrist_cross with q4 = 20 deg, the path passing close to q5 = 0
        {"wrist_near",
         {"0 -45 30 20 30 0", Pose::with({0.429685153, 0.122738389, 0.792795938},
                                         Orientation::quaternion(0.976382586, 0.0664522807,
                                                                 -0.128543206, 0.160429997))}},
        // towards the elbow singularity: the goal is the pose of (0 -60 91 0 30 0) deg, the arm
        // almost stretched (elbow measure 0.029, below sbound 0.05)
        {"elbow",
         {"0 -60 50 0 30 0", Pose::with({0.561501647, 0.1501, 0.833213739},
                                        Orientation::quaternion(0.86162916, 0, 0.507538363, 0))}},
    };
    const Spec& spec = specs.at(name);
    return {study::degrees(spec.start), spec.goal, controller, 0, 4};
}

// Every setting the runs rely on but the policy (singularity/settings.osc): ideal actuators, so
// that the study measures what each policy commands, against the limits.
void settings(Session& s, const SingularitySetup& setup, const std::string& policy) {
    s.setIntegrator(setup.integrator, std::stod(setup.accuracy));
    s.setPolicy(policy == "none"  ? Session::Policy::None
                : policy == "lab" ? Session::Policy::Lab
                                  : Session::Policy::Damped);
    s.setTorqueLimits(false);
    s.setFriction(false);
    s.setJointLimits(false);
    s.setServoRate(1000);
    s.setGains(400, 40);
    s.setLimits(0.3, 1, 60 * study::kDeg);
    s.setFeedforward(false);  // the assignment's law
    s.setDurationRule(DurationRule::Lab);
    s.setTieRule(TieRule::Handout);
    s.setSbound(0.05);
}

// One run: a motion under a controller and a policy, built with the Session API, analysed from
// its gather file.
SingularityMetrics runOne(const SingularitySetup& s, const std::string& motion_name,
                          const std::string& controller, const std::string& policy) {
    const std::string name = motion_name + "_" + controller;
    const fs::path dir = s.dirs.runs / policy;
    fs::create_directories(dir);
    SingularityMetrics m;
    try {
        Session session(s.model);
        if (!s.plugin.empty()) session.loadControllers(s.plugin);
        settings(session, s, policy);
        // A run that diverged is a finding (what the law does there), its gather file complete
        // up to the divergence; any other failure is the run's.
        const std::string error =
            study::runMotion(session, motion(motion_name, controller), dir / (name + ".csv"));
        const bool diverged = !error.empty();
        const GatherFile g((dir / (name + ".csv")).string());
        m = analyzeSingularityRun(g, s.limits);
        m.diverged = diverged;
        if (diverged) {
            m.diverged_at = g.rows().back().t;
            m.error = error;
        }
        writeDerived(g, s.dirs.plots / (name + "_" + policy + ".derived.csv"));
    } catch (const std::exception& e) {
        m = SingularityMetrics{};
        m.error = e.what();
    }
    return m;
}

std::vector<SingularityMetrics> runAll(const SingularitySetup& s, std::ostream& progress) {
    std::vector<SingularityMetrics> runs;
    const std::size_t total =
        singularityMotions().size() * s.controllers.size() * singularityPolicies().size();
    for (const std::string& motion : singularityMotions()) {
        for (const std::string& controller : s.controllers) {
            const std::string name = motion + "_" + controller;
            for (const std::string& policy : singularityPolicies()) {
                SingularityMetrics m;
                const double secs =
                    study::runTimed([&] { m = runOne(s, motion, controller, policy); });
                m.motion = motion;
                m.controller = controller;
                m.policy = policy;
                study::progress(progress, runs.size() + 1, total, name + " policy " + policy,
                                !m.ok        ? "FAILED: " + m.error
                                : m.diverged ? "DIVERGED: " + m.error
                                             : "peak torque " + fmt(m.peak_torque, "%.1f") + " N m",
                                secs);
                runs.push_back(m);
            }
        }
    }
    return runs;
}

// ---- plot: one figure of eight panels per motion and controller -------------------------------

std::string panel(const fs::path& plots, const std::string& name,
                  const std::vector<std::string>& ok, const std::string& title,
                  const std::string& ylabel, int col, bool logy, double offset = 0) {
    std::string s = "set title '" + title + "'\nset ylabel '" + ylabel + "'\n" +
                    (logy ? "set logscale y\nset format y '10^{%L}'\n"
                          : "unset logscale y\nset format y '%g'\n") +
                    "plot ";
    for (std::size_t i = 0; i < ok.size(); ++i) {
        const std::string f = report::gnuplotFile(plots / (name + "_" + ok[i] + ".derived.csv"));
        s += (i ? ", " : "") + f + " every ::1 using 1:(" +
             (offset != 0 ? "$" + std::to_string(col) + "+" + fmt(offset * static_cast<double>(i))
                          : "$" + std::to_string(col)) +
             ") with lines lw 2 title '" + policyTitle(ok[i]) + "'";
    }
    return s + "\n";
}

void plotRuns(const SingularitySetup& s, const fs::path& plots, SingularityStudyResult& result) {
    report::Plotter p(plots);
    for (const std::string& motion : singularityMotions()) {
        for (const std::string& controller : s.controllers) {
            const std::string name = motion + "_" + controller;
            std::vector<std::string> ok;
            for (const SingularityMetrics& m : result.runs)
                if (m.motion == motion && m.controller == controller && m.ok)
                    ok.push_back(m.policy);
            if (ok.empty()) continue;
            auto pane = [&](const std::string& title, const std::string& ylabel, int col, bool logy,
                            double offset = 0) {
                return panel(plots, name, ok, title, ylabel, col, logy, offset);
            };
            const std::string body = "set multiplot layout 4,2 title '" +
                                     std::string(motionTitle(motion)) + ", " + controller +
                                     "'\nset key inside right top font ',8'\nset xlabel 't (s)'\n" +
                                     pane("smallest singular value of J", "σ_{min}(J)", 2, true) +
                                     pane("condition number of Λ", "cond(Λ)", 3, true) +
                                     pane("torque norm", "||Γ|| (N m)", 4, false) +
                                     pane("fastest joint", "max |dq_i/dt| (rad/s)", 5, false) +
                                     pane("actuator power", "Γ.dq/dt (W)", 6, false) +
                                     pane("actuator work", "W (J)", 7, false) +
                                     pane("tracking error", "||p - p_d|| (m)", 8, true) +
                                     pane("fallback or damping active (offset per policy)",
                                          "active (0/1)", 9, false, 1.2) +
                                     "unset multiplot";
            p.plot(name, body, 1100, 1400);
        }
    }
    result.plots = p.written();
}

// ---- tabulate ---------------------------------------------------------------------------------

// The runs' metrics by theme, one row per motion, controller and policy.
report::Table themeTable(
    const SingularityStudyResult& result, std::vector<std::string> header,
    const std::function<std::vector<std::string>(const SingularityMetrics&)>& cells) {
    report::Table t{{"motion", "controller", "policy"}, {}};
    t.header.insert(t.header.end(), header.begin(), header.end());
    for (const SingularityMetrics& m : result.runs) {
        if (!m.ok) {
            t.rows.push_back({m.motion, m.controller, m.policy, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        std::vector<std::string> row{m.motion, m.controller, policyTitle(m.policy)};
        for (const std::string& c : cells(m)) row.push_back(c);
        t.rows.push_back(row);
    }
    return t;
}

std::vector<std::pair<std::string, report::Table>> tables(const SingularityStudyResult& r) {
    return {
        {"torque",
         themeTable(r,
                    {"min sigma_min(J)", "peak cond(Lambda)", "peak torque (N m)",
                     "peak torque near the singularity (N m)", "largest torque jump per tick (N m)",
                     "peak torque / limit", "time over torque limits (s)", "time in fallback (s)"},
                    [](const SingularityMetrics& m) {
                        return std::vector<std::string>{
                            fmt(m.min_sigma, "%.3g"),        fmt(m.peak_cond, "%.3g"),
                            fmt(m.peak_torque, "%.4g"),      fmt(m.peak_torque_near, "%.4g"),
                            fmt(m.peak_torque_jump, "%.3g"), fmt(m.peak_limit_ratio, "%.3g"),
                            fmt(m.time_over_limits, "%.3g"), fmt(m.time_in_fallback, "%.3g")};
                    })},
        {"motion", themeTable(r,
                              {"ended", "peak joint speed (rad/s)",
                               "RMS |p - p_d| over the run (m)", "peak |p - p_d| over the run (m)",
                               "max distance from the line start-goal (m)", "final error (m)"},
                              [](const SingularityMetrics& m) {
                                  return std::vector<std::string>{
                                      m.diverged ? "diverged at t = " + fmt(m.diverged_at) + " s"
                                                 : std::string("completed"),
                                      fmt(m.peak_joint_speed, "%.3g"),
                                      fmt(m.rms_tracking_error, "%.3g"),
                                      fmt(m.peak_tracking_error, "%.3g"),
                                      fmt(m.peak_line_distance, "%.3g"),
                                      fmt(m.final_error, "%.3g")};
                              })},
        {"energy", themeTable(r, {"energy injected (J)", "net work (J)"},
                              [](const SingularityMetrics& m) {
                                  return std::vector<std::string>{fmt(m.energy_injected, "%.4g"),
                                                                  fmt(m.net_work, "%.4g")};
                              })},
    };
}

// ---- narrate ----------------------------------------------------------------------------------

const SingularityMetrics* find(const SingularityStudyResult& result, const std::string& motion,
                               const std::string& controller, const std::string& policy) {
    for (const SingularityMetrics& m : result.runs)
        if (m.motion == motion && m.controller == controller && m.policy == policy && m.ok)
            return &m;
    return nullptr;
}

// The paragraph for one motion and controller under the three policies; every number a claim
// "sing.MOTION.CONTROLLER.POLICY.METRIC".
std::string pairFindings(const std::string& motion, const std::string& controller,
                         const SingularityMetrics* none, const SingularityMetrics* lab,
                         const SingularityMetrics* damped, report::Claims& c) {
    std::ostringstream f;
    f << "**" << controller << ".** ";
    if (!(none && lab && damped)) {
        f << "Not every policy's run completed; see the tables.";
        return f.str();
    }
    const std::string id = "sing." + motion + "." + controller + ".";
    // The three policies' values of one metric: "a (no fallback), b (lab) and c (damped)".
    auto three = [&](const char* metric, double SingularityMetrics::*v, const char* format,
                     const char* sep1 = ", ", const char* sep2 = " and ") {
        return c.say(id + "none." + metric, none->*v, format) + sep1 +
               c.say(id + "lab." + metric, lab->*v, format) + sep2 +
               c.say(id + "damped." + metric, damped->*v, format);
    };
    const bool track = std::string(controller) == "track";
    f << "σ_min(J) falls to "
      << three("min_sigma", &SingularityMetrics::min_sigma, "%.3g", " (no fallback), ",
               " (lab) and ")
      << " (damped). Near the singularity the torque norm peaks at "
      << three("peak_torque_near", &SingularityMetrics::peak_torque_near, "%.4g",
               " N m without fallback, ", " N m with the lab's switch and ")
      << " N m damped; the largest change between two ticks is "
      << three("peak_torque_jump", &SingularityMetrics::peak_torque_jump, "%.3g")
      << " N m. The fastest joint turns at "
      << three("peak_joint_speed", &SingularityMetrics::peak_joint_speed, "%.3g")
      << " rad/s. Energy injected: "
      << three("energy_injected", &SingularityMetrics::energy_injected, "%.4g") << " J. "
      << (track ? "Peak tracking error: " : "Largest distance from the straight line: ")
      << (track ? three("peak_tracking_error", &SingularityMetrics::peak_tracking_error, "%.3g")
                : three("peak_line_distance", &SingularityMetrics::peak_line_distance, "%.3g"))
      << " m. Time in fallback: lab "
      << c.say(id + "lab.time_in_fallback", lab->time_in_fallback, "%.3g") << " s, damping active "
      << c.say(id + "damped.time_in_fallback", damped->time_in_fallback, "%.3g")
      << " s. Final distance from the goal: "
      << three("final_error", &SingularityMetrics::final_error, "%.2g") << " m.";
    for (const SingularityMetrics* m : {none, lab, damped}) {
        if (!m->diverged) continue;
        f << " **Under " << policyTitle(m->policy) << " the motion diverged** at t = "
          << c.say(id + m->policy + ".diverged_at", m->diverged_at)
          << " s: its command left the physical bounds (the run stopped there, its gather file "
             "complete up to it, and its numbers above are up to there).";
    }
    return f.str();
}

// "Which policy": the comparison over every run.
std::string policyFindings(const SingularityStudyResult& result, int compared,
                           int damped_lower_peak, int damped_smaller_jump, report::Claims& c) {
    double over[3] = {0, 0, 0}, err[3] = {0, 0, 0}, final_err[3] = {0, 0, 0}, ratio[3] = {0, 0, 0};
    for (const SingularityMetrics& m : result.runs) {
        if (!m.ok) continue;
        const std::size_t i = m.policy == "none" ? 0 : m.policy == "lab" ? 1 : 2;
        over[i] += m.time_over_limits;
        ratio[i] = std::max(ratio[i], m.peak_limit_ratio);
        err[i] = std::max(err[i], m.controller == std::string("track") ? m.peak_tracking_error
                                                                       : m.peak_line_distance);
        if (!m.diverged) final_err[i] = std::max(final_err[i], m.final_error);
    }
    long diverged = 0;
    std::string which;
    for (const SingularityMetrics& m : result.runs) {
        if (!m.ok || !m.diverged) continue;
        which += std::string(which.empty() ? "" : ", ") + m.controller + " " +
                 motionTitle(m.motion) + " under " + policyTitle(m.policy);
        ++diverged;
    }
    const char* p[] = {"none", "lab", "damped"};
    auto id = [&](const char* what, int i) { return std::string("sing.all.") + what + "." + p[i]; };
    std::ostringstream f;
    f << "Over the " << c.count("sing.all.pairs", compared)
      << " motion-controller pairs, the damped policy has the "
      << "lowest peak torque near the singularity in "
      << c.count("sing.all.damped_lowest_peak", damped_lower_peak) << " and a "
      << "largest tick-to-tick torque change no larger than the lab's switch in "
      << c.count("sing.all.damped_smaller_jump", damped_smaller_jump)
      << ". The commanded torque reaches " << c.say(id("limit_ratio", 0), ratio[0], "%.3g")
      << " times a joint's actuator limit (limits not enforced here) without fallback, "
      << c.say(id("limit_ratio", 1), ratio[1], "%.3g") << " times with the lab's switch and "
      << c.say(id("limit_ratio", 2), ratio[2], "%.3g")
      << " times damped; summed over all runs it is over a limit for "
      << c.say(id("time_over", 0), over[0], "%.3g") << " s without fallback, "
      << c.say(id("time_over", 1), over[1], "%.3g") << " s with the lab's switch and "
      << c.say(id("time_over", 2), over[2], "%.3g")
      << " s damped. The price is accuracy where the damping acts: "
      << "the largest tracking error (track) or distance from the line (goto) is "
      << c.say(id("error", 0), err[0], "%.3g") << " m without fallback, "
      << c.say(id("error", 1), err[1], "%.3g") << " m with the switch and "
      << c.say(id("error", 2), err[2], "%.3g")
      << " m damped, and the slowest of the runs that completed ends "
      << c.say(id("final_error", 0), final_err[0], "%.2g") << ", "
      << c.say(id("final_error", 1), final_err[1], "%.2g") << " and "
      << c.say(id("final_error", 2), final_err[2], "%.2g") << " m from its goal. "
      << (diverged > 0
              ? c.count("sing.all.diverged", diverged) + " run" + (diverged > 1 ? "s" : "") +
                    " diverged (" + which +
                    "): without the feed-forward the assignment's law lags its spline, and "
                    "the undamped Λ amplifies whatever error lies along the singular "
                    "direction. "
              : std::string())
      << "Why: without fallback Λ grows as 1/σ² and the torque with it wherever F has a "
         "component along the singular direction. The lab's switch changes the law "
         "discontinuously as a measure crosses sbound (the torque jumps between two ticks), "
         "and while it is active JᵀF + G ignores Λ, μ and p. The damped inertia bounds Λ (by "
         "1/ε² along the singular direction), changes continuously with the configuration, "
         "leaves the law exact away from singularities and compensates b and G in joint "
         "space, so the arm holds a pose inside the damped region; along the singular "
         "direction its response is slowed by the damping. We recommend it where torques "
         "must stay within the actuators' limits and smooth; the undamped law tracks best "
         "only when the actuators can deliver its torques.";
    return f.str();
}

// Every run's gather file, in the study's order.
std::vector<fs::path> runFiles(const SingularitySetup& s) {
    std::vector<fs::path> files;
    for (const std::string& motion : singularityMotions())
        for (const std::string& controller : s.controllers)
            for (const std::string& policy : singularityPolicies())
                files.push_back(s.dirs.runs / policy / (motion + "_" + controller + ".csv"));
    return files;
}

void narrate(const SingularitySetup& s,
             const std::vector<std::pair<std::string, report::Table>>& themed,
             SingularityStudyResult& result) {
    report::Report rep("Singularities and the OpDynamics policy on the PUMA 560");
    report::Claims c;
    const nlohmann::json damped = nlohmann::json::parse(
        study::sidecarText(s.dirs.runs / "damped" / "wrist_cross_goto.csv"), nullptr, false);
    const double sigma0 = damped.is_object() ? damped.value("policy_sigma0", 0.0) : 0.0;
    const double eps2 = damped.is_object() ? damped.value("policy_eps2max", 0.0) : 0.0;
    rep.paragraph(
        "Three motions of the kit model, each under goto and track, each with three OpDynamics "
        "policies, gathered every servo tick, built with the Session API; the scripts "
        "`data/experiments/singularity/*.osc` run the same lines from the shell (every setting "
        "but the policy in `settings.osc`) and give the same gather files. Gather files in "
        "`runs/POLICY/`, each to be run again with `osclab rerun`. Policies: *no fallback* applies "
        "Γ = Jᵀ(ΛF + μ + p) everywhere (Λ a pseudo-inverse at a singular J); the *lab fallback* "
        "switches to Γ = JᵀF + G while a singularity measure is below sbound = " +
        c.say("param.sbound",
              nlohmann::json::parse(study::sidecarText(runFiles(s)[0]), nullptr, false)
                  .value("sbound", 0.0)) +
        "; *damped Lambda* uses Λ_d = (JM⁻¹Jᵀ + ε²·I)⁻¹ with ε² rising smoothly from zero to " +
        c.say("param.eps2max", eps2) + " as σ_min(J) falls below " + c.say("param.sigma0", sigma0) +
        ". \"Near the singularity\" means σ_min(J) < " + c.say("def.near_sigma", kNearSigma) +
        ". \"Time in fallback\" counts the lab's switch or the damping being active. The "
        "parameters, read from the runs' sidecars:");
    rep.table(study::parametersTable(runFiles(s)));
    int damped_lower_peak = 0, damped_smaller_jump = 0, compared = 0;
    for (const std::string& motion : singularityMotions()) {
        rep.heading(std::string("Motion ") + motionTitle(motion) + " (`" + motion + "`)");
        for (const std::string& controller : s.controllers) {
            const SingularityMetrics *none = find(result, motion, controller, "none"),
                                     *lab = find(result, motion, controller, "lab"),
                                     *dmp = find(result, motion, controller, "damped");
            if (none && lab && dmp) {
                ++compared;
                damped_lower_peak += dmp->peak_torque_near <= lab->peak_torque_near &&
                                     dmp->peak_torque_near <= none->peak_torque_near;
                damped_smaller_jump += dmp->peak_torque_jump <= lab->peak_torque_jump;
            }
            rep.paragraph(pairFindings(motion, controller, none, lab, dmp, c));
            rep.figures(s.dirs.plots, "plots", {motion + "_" + controller});
            std::vector<fs::path> files;
            std::vector<std::string> labels;
            for (const std::string& policy : singularityPolicies()) {
                files.push_back(s.dirs.runs / policy / (motion + "_" + controller + ".csv"));
                labels.emplace_back(policyTitle(policy));
            }
            rep.view(study::gatherView(motion + "_" + controller,
                                       std::string(motionTitle(motion)) + ", " + controller +
                                           ", in 3-D: the three policies",
                                       s.model, files, labels, view::Layout::SideBySide));
        }
    }
    rep.heading("Which policy");
    rep.paragraph(policyFindings(result, compared, damped_lower_peak, damped_smaller_jump, c));
    for (const auto& [theme, table] : themed) {
        rep.heading("Every run: " + theme);
        rep.table(table);
    }
    rep.write(s.dirs.out);
    report::writeFile(s.dirs.out / "claims.json", c.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace

SingularityStudyResult runSingularityStudy(const SingularityStudyOptions& options,
                                           std::ostream& progress) {
    const SingularitySetup s = setUp(options);
    SingularityStudyResult result;
    result.runs = runAll(s, progress);
    plotRuns(s, s.dirs.plots, result);
    const std::vector<std::pair<std::string, report::Table>> themed = tables(result);
    for (const auto& [theme, table] : themed) {
        report::writeFile(s.dirs.out / ("table_" + theme + ".csv"), table.csv());
        report::writeFile(s.dirs.out / ("table_" + theme + ".md"), table.markdown());
    }
    narrate(s, themed, result);
    for (const auto& m : result.runs) result.complete = result.complete && m.ok;
    return result;
}

}  // namespace osclab
