#include "study/SingularityStudy.h"

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using report::fmt;

namespace {

constexpr double kNearSigma = 0.05;  // "near the singularity": σ_min(J) below this

const char* kControllers[] = {"goto", "track"};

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
    std::ofstream f(path);
    f << "t,sigma_min,cond_lambda,torque_norm,max_joint_speed,power,work,error,fallback\n";
    const double w0 = g[0].work;
    for (const GatherRow& r : g.rows()) {
        const double dq = r.dq.cwiseAbs().maxCoeff();
        const double cond = r.cond_lambda;
        f << r.t - g[0].t << "," << r.sigma_min << "," << (std::isfinite(cond) ? cond : 1e300)
          << "," << r.tau.norm() << "," << dq << "," << study::power(r) << "," << r.work - w0 << ","
          << std::max(1e-12, (r.p - r.p_d).norm()) << "," << (r.fallback ? 1 : 0) << "\n";
    }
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
    std::string accuracy;  // as typed to the shell
};

SingularitySetup setUp(const SingularityStudyOptions& o) {
    SingularitySetup s{study::Dirs(o.out_dir),
                       loadModelFile(defaultModelPath()),
                       {},
                       o.integrator.empty() ? "rkm" : o.integrator,
                       ""};
    for (const auto& j : s.model.joints) s.limits.push_back(j.torque_limit);
    char acc[32];
    std::snprintf(acc, sizeof acc, "%.0e", o.accuracy > 0 ? o.accuracy : o.quick ? 1e-5 : 1e-6);
    s.accuracy = acc;
    return s;
}

// One run: the motion's script under a controller and a policy, analysed from its gather file.
SingularityMetrics runOne(const SingularitySetup& s, const std::string& name,
                          const std::string& policy) {
    const fs::path scripts = fs::path(dataDirectory()) / "experiments" / "singularity";
    RunOptions opt;
    opt.out_dir = (s.dirs.runs / policy).string();
    fs::create_directories(opt.out_dir);
    // Ideal actuators: the study measures what each law commands, against the limits.
    opt.settings = {"integrator " + s.integrator + " " + s.accuracy, "policy " + policy,
                    "torqlim off"};
    SingularityMetrics m;
    try {
        const RunOutcome r = runScript(s.model, (scripts / (name + ".osc")).string(), opt);
        if (!r.ok()) throw std::runtime_error(r.describe());
        const GatherFile g((fs::path(opt.out_dir) / (name + ".csv")).string());
        m = analyzeSingularityRun(g, s.limits);
        writeDerived(g, s.dirs.plots / (name + "_" + policy + ".derived.csv"));
    } catch (const std::exception& e) {
        m = SingularityMetrics{};
        m.error = e.what();
    }
    return m;
}

std::vector<SingularityMetrics> runAll(const SingularitySetup& s, std::ostream& progress) {
    std::vector<SingularityMetrics> runs;
    const std::size_t total = singularityMotions().size() * 2 * singularityPolicies().size();
    for (const std::string& motion : singularityMotions()) {
        for (const char* controller : kControllers) {
            const std::string name = motion + "_" + controller;
            for (const std::string& policy : singularityPolicies()) {
                const auto start = std::chrono::steady_clock::now();
                SingularityMetrics m = runOne(s, name, policy);
                m.motion = motion;
                m.controller = controller;
                m.policy = policy;
                const double secs =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                study::progress(progress, runs.size() + 1, total, name + " policy " + policy,
                                m.ok ? "peak torque " + fmt(m.peak_torque, "%.1f") + " N m"
                                     : "FAILED: " + m.error,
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
        const std::string f = (plots / (name + "_" + ok[i] + ".derived.csv")).string();
        s += (i ? ", " : "") + std::string("'") + f + "' every ::1 using 1:(" +
             (offset != 0 ? "$" + std::to_string(col) + "+" + fmt(offset * static_cast<double>(i))
                          : "$" + std::to_string(col)) +
             ") with lines lw 2 title '" + policyTitle(ok[i]) + "'";
    }
    return s + "\n";
}

void plotRuns(const fs::path& plots, SingularityStudyResult& result) {
    report::Plotter p(plots);
    for (const std::string& motion : singularityMotions()) {
        for (const char* controller : kControllers) {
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

report::Table tableFor(const SingularityStudyResult& result, const std::string& policy) {
    report::Table t{{"motion", "controller", "min sigma_min(J)", "peak cond(Lambda)",
                     "peak torque (N m)", "peak torque near singularity (N m)",
                     "largest torque jump per tick (N m)", "peak joint speed (rad/s)",
                     "energy injected (J)", "net work (J)", "RMS tracking error (m)",
                     "peak tracking error (m)", "max distance from line (m)", "final error (m)",
                     "time in fallback (s)", "peak torque / limit", "time over torque limits (s)"},
                    {}};
    for (const SingularityMetrics& m : result.runs) {
        if (m.policy != policy) continue;
        if (!m.ok) {
            t.rows.push_back({m.motion, m.controller, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        t.rows.push_back({m.motion, m.controller, fmt(m.min_sigma, "%.3g"),
                          fmt(m.peak_cond, "%.3g"), fmt(m.peak_torque, "%.4g"),
                          fmt(m.peak_torque_near, "%.4g"), fmt(m.peak_torque_jump, "%.3g"),
                          fmt(m.peak_joint_speed, "%.3g"), fmt(m.energy_injected, "%.4g"),
                          fmt(m.net_work, "%.4g"), fmt(m.rms_tracking_error, "%.3g"),
                          fmt(m.peak_tracking_error, "%.3g"), fmt(m.peak_line_distance, "%.3g"),
                          fmt(m.final_error, "%.3g"), fmt(m.time_in_fallback, "%.3g"),
                          fmt(m.peak_limit_ratio, "%.3g"), fmt(m.time_over_limits, "%.3g")});
    }
    return t;
}

// ---- narrate ----------------------------------------------------------------------------------

const SingularityMetrics* find(const SingularityStudyResult& result, const std::string& motion,
                               const std::string& controller, const std::string& policy) {
    for (const SingularityMetrics& m : result.runs)
        if (m.motion == motion && m.controller == controller && m.policy == policy && m.ok)
            return &m;
    return nullptr;
}

// The paragraph for one motion and controller under the three policies.
std::string pairFindings(const char* controller, const SingularityMetrics* none,
                         const SingularityMetrics* lab, const SingularityMetrics* damped) {
    std::ostringstream f;
    f << "**" << controller << ".** ";
    if (!(none && lab && damped)) {
        f << "Not every policy's run completed; see the tables.";
        return f.str();
    }
    f << "σ_min(J) falls to " << fmt(none->min_sigma, "%.3g") << " (no fallback), "
      << fmt(lab->min_sigma, "%.3g") << " (lab) and " << fmt(damped->min_sigma, "%.3g")
      << " (damped). Near the singularity the "
      << "torque norm peaks at " << fmt(none->peak_torque_near, "%.4g") << " N m without fallback, "
      << fmt(lab->peak_torque_near, "%.4g") << " N m with the lab's switch and "
      << fmt(damped->peak_torque_near, "%.4g")
      << " N m damped; the largest change between two ticks is "
      << fmt(none->peak_torque_jump, "%.3g") << ", " << fmt(lab->peak_torque_jump, "%.3g")
      << " and " << fmt(damped->peak_torque_jump, "%.3g") << " N m. The fastest joint turns at "
      << fmt(none->peak_joint_speed, "%.3g") << ", " << fmt(lab->peak_joint_speed, "%.3g")
      << " and " << fmt(damped->peak_joint_speed, "%.3g")
      << " rad/s. Energy injected: " << fmt(none->energy_injected, "%.4g") << ", "
      << fmt(lab->energy_injected, "%.4g") << " and " << fmt(damped->energy_injected, "%.4g")
      << " J. "
      << (std::string(controller) == "track"
              ? "Peak tracking error: " + fmt(none->peak_tracking_error, "%.3g") + ", " +
                    fmt(lab->peak_tracking_error, "%.3g") + " and " +
                    fmt(damped->peak_tracking_error, "%.3g") + " m. "
              : "Largest distance from the straight line: " +
                    fmt(none->peak_line_distance, "%.3g") + ", " +
                    fmt(lab->peak_line_distance, "%.3g") + " and " +
                    fmt(damped->peak_line_distance, "%.3g") + " m. ")
      << "Time in fallback: lab " << fmt(lab->time_in_fallback, "%.3g") << " s, damping active "
      << fmt(damped->time_in_fallback, "%.3g")
      << " s. Final distance from the goal: " << fmt(none->final_error, "%.2g") << ", "
      << fmt(lab->final_error, "%.2g") << " and " << fmt(damped->final_error, "%.2g") << " m.";
    return f.str();
}

// "Which policy": the comparison over every run.
std::string policyFindings(const SingularityStudyResult& result, int compared,
                           int damped_lower_peak, int damped_smaller_jump) {
    double over[3] = {0, 0, 0}, err[3] = {0, 0, 0}, final_err[3] = {0, 0, 0}, ratio[3] = {0, 0, 0};
    for (const SingularityMetrics& m : result.runs) {
        if (!m.ok) continue;
        const std::size_t i = m.policy == "none" ? 0 : m.policy == "lab" ? 1 : 2;
        over[i] += m.time_over_limits;
        ratio[i] = std::max(ratio[i], m.peak_limit_ratio);
        err[i] = std::max(err[i], m.controller == std::string("track") ? m.peak_tracking_error
                                                                       : m.peak_line_distance);
        final_err[i] = std::max(final_err[i], m.final_error);
    }
    std::ostringstream f;
    f << "Over the " << compared << " motion-controller pairs, the damped policy has the "
      << "lowest peak torque near the singularity in " << damped_lower_peak << " and a "
      << "largest tick-to-tick torque change no larger than the lab's switch in "
      << damped_smaller_jump << ". The commanded torque reaches " << fmt(ratio[0], "%.3g")
      << " times a joint's actuator limit (limits not enforced here) without fallback, "
      << fmt(ratio[1], "%.3g") << " times with the lab's switch and " << fmt(ratio[2], "%.3g")
      << " times damped; summed over all runs it is over a limit for " << fmt(over[0], "%.3g")
      << " s without fallback, " << fmt(over[1], "%.3g") << " s with the lab's switch and "
      << fmt(over[2], "%.3g") << " s damped. The price is accuracy where the damping acts: "
      << "the largest tracking error (track) or distance from the line (goto) is "
      << fmt(err[0], "%.3g") << " m without fallback, " << fmt(err[1], "%.3g")
      << " m with the switch and " << fmt(err[2], "%.3g") << " m damped, and the slowest run ends "
      << fmt(final_err[0], "%.2g") << ", " << fmt(final_err[1], "%.2g") << " and "
      << fmt(final_err[2], "%.2g") << " m from its goal. "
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

void narrate(const SingularitySetup& s, const std::vector<report::Table>& tables,
             SingularityStudyResult& result) {
    report::Report rep("Singularities and the OpDynamics policy on the PUMA 560");
    rep.paragraph(
        "Kit model with motor inertia, controllers sampled at 1 kHz, " + s.integrator + " at " +
        s.accuracy +
        ", gathered every servo tick. Scripts: `data/experiments/singularity/*.osc`; gather "
        "files in `runs/POLICY/`. Policies: *no fallback* applies Γ = Jᵀ(ΛF + μ + p) "
        "everywhere (Λ a pseudo-inverse at a singular J); the *lab fallback* switches to "
        "Γ = JᵀF + G while a singularity measure is below sbound = 0.05; *damped Lambda* uses "
        "Λ_d = (JM⁻¹Jᵀ + ε²1)⁻¹ with ε² rising smoothly from 0 to 0.01 as σ_min(J) falls below "
        "0.05. \"Near the singularity\" means σ_min(J) < 0.05. \"Time in fallback\" counts the "
        "lab's switch or the damping being active.");
    int damped_lower_peak = 0, damped_smaller_jump = 0, compared = 0;
    for (const std::string& motion : singularityMotions()) {
        rep.heading(std::string("Motion ") + motionTitle(motion) + " (`" + motion + "`)");
        for (const char* controller : kControllers) {
            const SingularityMetrics *none = find(result, motion, controller, "none"),
                                     *lab = find(result, motion, controller, "lab"),
                                     *damped = find(result, motion, controller, "damped");
            if (none && lab && damped) {
                ++compared;
                damped_lower_peak += damped->peak_torque_near <= lab->peak_torque_near &&
                                     damped->peak_torque_near <= none->peak_torque_near;
                damped_smaller_jump += damped->peak_torque_jump <= lab->peak_torque_jump;
            }
            rep.paragraph(pairFindings(controller, none, lab, damped));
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
    rep.paragraph(policyFindings(result, compared, damped_lower_peak, damped_smaller_jump));
    for (std::size_t i = 0; i < tables.size(); ++i) {
        rep.heading(std::string("Policy: ") + policyTitle(singularityPolicies()[i]));
        rep.table(tables[i]);
    }
    rep.write(s.dirs.out);
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace

SingularityStudyResult runSingularityStudy(const SingularityStudyOptions& options,
                                           std::ostream& progress) {
    const SingularitySetup s = setUp(options);
    SingularityStudyResult result;
    result.runs = runAll(s, progress);
    plotRuns(s.dirs.plots, result);
    std::vector<report::Table> tables;
    for (const std::string& policy : singularityPolicies()) {
        tables.push_back(tableFor(result, policy));
        report::writeFile(s.dirs.out / ("table_" + policy + ".csv"), tables.back().csv());
        report::writeFile(s.dirs.out / ("table_" + policy + ".md"), tables.back().markdown());
    }
    narrate(s, tables, result);
    return result;
}

}  // namespace osclab
