// The integrator study's tables, narrative and 3-D views: every number from the runs and a
// claim (claims.json, checked by the study's test). The runs and figures are in
// IntegratorStudy.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "model/Kinematics.h"
#include "study/Claims.h"
#include "study/IntegratorParts.h"
#include "study/Report.h"

namespace osclab::integrators {

namespace fs = std::filesystem;
using Eigen::VectorXd;
using report::fmt;

// ---- tabulate ---------------------------------------------------------------------------------

IntegratorTables tabulate(const IntegratorStudyResult& result) {
    // An error below the reference's resolution is known only to be below it.
    auto errorText = [&](const IntegratorRun& r, double e) {
        const double res = resolutionOf(result, r.scenario);
        return e <= res ? "<= " + sci(res) + " (reference)" : sci(e);
    };
    report::Table runs{
        {"scenario", "integrator", "accuracy", "final-state error", "peak state error",
         "peak energy residual (J)", "steps", "evaluations", "error-test failures", "wall time (s)",
         "real-time factor", "messages printed", "status"},
        {}};
    for (const IntegratorRun& r : result.runs) {
        runs.rows.push_back({r.scenario, r.integrator, accuracyText(r.accuracy),
                             r.ok ? errorText(r, r.final_error) : "",
                             r.ok ? errorText(r, r.peak_error) : "",
                             r.ok ? sci(r.energy_residual) : "", std::to_string(r.steps),
                             std::to_string(r.evaluations), std::to_string(r.error_test_failures),
                             fmt(r.wall, "%.3g"), r.wall > 0 ? fmt(r.reached / r.wall, "%.3g") : "",
                             std::to_string(r.printed_errors),
                             r.ok ? "ok"
                             : r.error.rfind("not run", 0) == 0
                                 ? r.error
                                 : "stopped at t = " + fmt(r.reached, "%.3g") + " s: " + r.error});
    }
    report::Table refs{{"scenario", "reference", "confirmed by", "disagreement along the run",
                        "confirmed (<= 1e-8)"},
                       {}};
    for (const IntegratorReference& r : result.references) {
        refs.rows.push_back({r.scenario, r.integrator + " at " + accuracyText(r.accuracy),
                             r.check_integrator + " at " + accuracyText(r.check_accuracy),
                             sci(r.disagreement), r.confirmed ? "yes" : "no"});
    }
    report::Table best{{"scenario", "final-state error <=", "cheapest integrator", "at accuracy",
                        "wall time (s)", "evaluations"},
                       {}};
    for (const auto& b : result.best) {
        best.rows.push_back({b.scenario, accuracyText(b.level), b.integrator,
                             b.integrator == "rk4" ? "(fixed step)" : accuracyText(b.accuracy),
                             fmt(b.wall, "%.3g"), std::to_string(b.evaluations)});
    }
    return {runs, refs, best};
}

// ---- narrate (every number from the runs, and a claim: claims.json) --------------------------

// How the servo bounds the steps in the track scenario: the loosest setting's steps per
// integrator and where the accuracy starts to add steps.
std::string servoFindings(const IntegratorStudyResult& result, const Scenario& sc,
                          const std::vector<std::string>& names, report::Claims& c) {
    std::ostringstream f;
    std::string bound;
    for (const std::string& n : names) {
        const IntegratorRun* loosest = nullptr;
        double first = 0;
        for (const IntegratorRun& r : result.runs) {
            if (r.scenario != sc.name || r.integrator != n || !r.ok) continue;
            if (!loosest) {
                loosest = &r;
            } else if (first == 0 &&
                       static_cast<double>(r.steps) > 1.05 * static_cast<double>(loosest->steps)) {
                first = r.accuracy;
            }
        }
        if (!loosest) continue;
        const std::string id = "int." + sc.name + "." + n;
        bound += (bound.empty() ? "" : "; ") + n + " " +
                 c.count(id + ".loosest_steps", loosest->steps) + " steps, " +
                 (first == 0 ? "at every accuracy"
                             : "more from " + c.say(id + ".more_steps_from", first, "%.0e"));
    }
    double reached = 0;
    for (const IntegratorRun& r : result.runs)
        if (r.scenario == sc.name && r.ok) {
            reached = r.reached;
            break;
        }
    f << " The servo stops every integrator at each of its "
      << c.say("int." + sc.name + ".ticks", std::round(reached * 1000.0), "%.0f")
      << " ticks, and the loose settings take about one step per tick whatever the "
         "accuracy (loosest setting: "
      << bound
      << "). Until the accuracy forces more steps, the error is that of one step of the "
         "method's order per tick, and the multistep methods (CVODE, CPodes) restart at "
         "first order at every tick.";
    return f.str();
}

// The paragraph of one scenario: cheapest runs, stopped runs, energy, and for track the servo.
std::string scenarioFindings(const IntegratorStudyResult& result, const Scenario& sc,
                             const std::vector<std::string>& names,
                             const std::vector<double>& accuracies, report::Claims& c) {
    std::ostringstream f;
    int n_best = 0;
    for (const auto& b : result.best) {
        if (b.scenario != sc.name) continue;
        const std::string id = "int." + sc.name + ".best." + accuracyText(b.level) + "." +
                               b.integrator + "." + accuracyText(b.accuracy);
        f << (n_best++ ? " " : "") << "For a final-state error of at most "
          << c.say("int." + sc.name + ".level." + accuracyText(b.level), b.level, "%.0e")
          << ", the cheapest is " << b.integrator << " at "
          << (b.integrator == "rk4" ? std::string("its fixed step, one servo period")
                                    : c.say(id + ".accuracy", b.accuracy, "%.0e"))
          << " (" << c.say(id + ".wall", b.wall, "%.3g") << " s, "
          << c.count(id + ".evaluations", b.evaluations) << " evaluations).";
    }
    if (n_best == 0) f << "No run reached an error level the reference resolves.";
    int stopped = 0;
    std::string which;
    for (const IntegratorRun& r : result.runs) {
        if (r.scenario == sc.name && !r.ok && r.error.rfind("not run", 0) != 0) {
            ++stopped;
            if (which.find(r.integrator) == std::string::npos)
                which += (which.empty() ? "" : ", ") + r.integrator;
        }
    }
    if (stopped)
        f << " " << c.count("int." + sc.name + ".stopped", stopped) << " runs stopped early ("
          << which << "); see the table.";
    double worst_energy = 0, best_energy = 1e300;
    std::string worst_name, best_name;
    for (const IntegratorRun& r : result.runs) {
        if (r.scenario != sc.name || !r.ok || r.accuracy != accuracies.back()) continue;
        if (r.energy_residual > worst_energy) {
            worst_energy = r.energy_residual;
            worst_name = r.integrator;
        }
        if (r.energy_residual < best_energy) {
            best_energy = r.energy_residual;
            best_name = r.integrator;
        }
    }
    if (!best_name.empty()) {
        f << " At " << c.say("int.tightest", accuracies.back(), "%.0e") << " the "
          << sc.energy_label << " ranges from "
          << c.say("int." + sc.name + ".energy_min", best_energy, "%.2e") << " (" << best_name
          << ") to " << c.say("int." + sc.name + ".energy_max", worst_energy, "%.2e") << " ("
          << worst_name << ").";
    }
    if (sc.name == "track") f << servoFindings(result, sc, names, c);
    return f.str();
}

// ---- view: the motion, and the run that strays furthest from it ------------------------------

// A trajectory's samples as rows a view draws (no desired pose: the study compares integrators).
std::vector<GatherRow> rowsOf(const RobotModel& model, const Trajectory& tr,
                              const std::string& mode) {
    std::vector<GatherRow> rows;
    for (std::size_t k = 0; k < tr.x.size(); ++k) {
        GatherRow r;
        r.t = tr.t[k];
        r.q = tr.x[k].head(model.dof());
        r.p = computeChainPoses(model, r.q).p_op;
        r.mode = mode;
        rows.push_back(std::move(r));
    }
    return rows;
}

// Per scenario, the reference overlaid with the completed run of largest final error (run
// again for its samples).
std::vector<view::View> integratorViews(const IntegratorSetup& s,
                                        const std::map<std::string, Trajectory>& reference,
                                        const IntegratorStudyResult& result) {
    std::vector<view::View> views;
    for (const Scenario& sc : s.scenarios) {
        const IntegratorRun* worst = nullptr;
        for (const IntegratorRun& r : result.runs)
            if (r.scenario == sc.name && r.ok && (!worst || r.final_error > worst->final_error))
                worst = &r;
        view::View v;
        v.id = "integrators_" + sc.name;
        v.layout = view::Layout::Overlay;
        const Trajectory& ref = reference.at(sc.name);
        v.runs.push_back(view::viewRun(s.model, rowsOf(s.model, ref, sc.name), sc.name,
                                       "reference (rkm " + accuracyText(kReferenceAccuracy) + ")"));
        v.title = sc.name + " in 3-D: the reference motion";
        Trajectory got;
        if (worst &&
            runOne(s.model, sc, worst->integrator, worst->accuracy, s.cap, nullptr, &got).ok &&
            !got.x.empty()) {
            const std::string label = worst->integrator + " " + accuracyText(worst->accuracy);
            v.runs.push_back(view::viewRun(s.model, rowsOf(s.model, got, sc.name), sc.name, label));
            v.title += " overlaid with the run of largest final error (" + label + ", " +
                       sci(worst->final_error) + ")";
        }
        views.push_back(std::move(v));
    }
    return views;
}

void narrate(const IntegratorSetup& s, const IntegratorTables& t,
             const std::vector<view::View>& views, IntegratorStudyResult& result) {
    report::Report rep("Integrators on the PUMA 560: accuracy, energy and cost");
    report::Claims c;
    rep.paragraph(
        "The kit model with its motor inertia, every integrator at the accuracies below (CVODE: "
        "rtol = atol = accuracy divided by the square root of the states' count, the same "
        "meaning as Simbody's max-norm accuracy; rk4 steps once per servo period whatever the "
        "setting; dopri5, Dormand and Prince's error-controlled pair, is like rk4 osclab's own "
        "option on its joint-space dynamics, without a Simbody realization). The error is the "
        "largest difference in any joint angle (rad) or rate (rad/s) "
        "at the end, against a reference (Runge-Kutta-Merson at a tight accuracy) that a second "
        "integrator of another family confirms; errors below the reference's disagreement are "
        "drawn at it. A run that takes more than the wall-time cap is stopped. W and W_f are "
        "integrated as states. The scenarios' scripts are `data/experiments/integrators/"
        "float.osc` and `data/experiments/exp1_track.osc` (their settings in the scripts).");
    report::Table params{{"parameter", "value"}, {}};
    std::string accs;
    for (const double a : s.accuracies) accs += (accs.empty() ? "" : ", ") + accuracyText(a);
    params.rows.push_back({"accuracies studied", accs});
    params.rows.push_back({"reference", "rkm at " + accuracyText(kReferenceAccuracy)});
    params.rows.push_back({"wall-time cap per run (s)", fmt(s.cap)});
    for (const Scenario& sc : s.scenarios)
        params.rows.push_back({"energy sampled (" + sc.name + ", ms)", fmt(sc.sample * 1000)});
    rep.table(params);
    rep.table(t.refs);
    for (std::size_t k = 0; k < s.scenarios.size(); ++k) {
        const Scenario& sc = s.scenarios[k];
        rep.heading(sc.title);
        rep.paragraph(scenarioFindings(result, sc, s.names, s.accuracies, c));
        rep.view(views[k]);
        rep.figures(s.dirs.plots, "plots",
                    {sc.name + "_error_vs_evaluations", sc.name + "_error_vs_wall",
                     sc.name + "_error_vs_accuracy", sc.name + "_energy"});
    }
    rep.heading("Cheapest integrator per error level");
    rep.table(t.best);
    rep.heading("All runs");
    rep.table(t.runs);
    rep.write(s.dirs.out);
    report::writeFile(s.dirs.out / "claims.json", c.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace osclab::integrators
