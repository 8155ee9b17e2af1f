#include "study/IntegratorStudy.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "model/Kinematics.h"
#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "study/Claims.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::VectorXd;
using report::fmt;

namespace {

struct Scenario {
    std::string name;
    std::string title;
    std::string script;     // its setup (the lines before any startgather) makes the run
    double hold_after = 0;  // s simulated after the desired motion ends
    double duration = 0;    // s simulated when there is no desired motion
    double sample = 0;      // s between energy samples (the integrator stops there)
    const char* energy_label;
    std::string check_integrator;  // confirms the reference (rkm at kReferenceAccuracy)
    double check_accuracy = 0;
};

constexpr double kReferenceAccuracy = 1e-13;

// Standard error captured while a run lasts: Simbody's CPodes integrators print their own
// messages there, which belong in the run's record rather than in the user's terminal.
class StderrCapture {
  public:
    StderrCapture() {
        std::fflush(stderr);
        file_ = std::tmpfile();
        saved_ = dup(2);
        if (file_ && saved_ >= 0) dup2(fileno(file_), 2);
    }
    ~StderrCapture() { restore(); }
    // What was written, restoring stderr.
    std::string take() {
        restore();
        std::string text;
        if (file_) {
            std::rewind(file_);
            char buf[4096];
            for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file_)) > 0;)
                text.append(buf, n);
            std::fclose(file_);
            file_ = nullptr;
        }
        return text;
    }

  private:
    void restore() {
        if (saved_ >= 0) {
            std::fflush(stderr);
            dup2(saved_, 2);
            close(saved_);
            saved_ = -1;
        }
    }
    std::FILE* file_ = nullptr;
    int saved_ = -1;
};

std::vector<Scenario> scenarios() {
    const fs::path experiments = fs::path(dataDirectory()) / "experiments";
    std::vector<Scenario> s(2);
    s[0].name = "float";
    s[0].title = "(a) float: falling from a non-equilibrium pose, friction off, 5 s";
    s[0].script = (experiments / "integrators" / "float.osc").string();
    s[0].duration = 5.0;
    s[0].sample = 0.05;
    s[0].energy_label = "peak energy drift |E - E0| (J)";
    s[0].check_integrator = "cvode-adams";  // a multistep method against a Runge-Kutta one
    s[0].check_accuracy = kReferenceAccuracy;
    s[1].name = "track";
    s[1].title = "(b) track: Lab 4 experiment 1 (A to B), 1 kHz zero-order-hold servo";
    s[1].script = (experiments / "exp1_track.osc").string();
    // Ends when the spline does: afterwards the hold's feedback damps every integration error
    // away, and the final state would say nothing about the integrator.
    s[1].hold_after = 0.0;
    s[1].sample = 0.01;
    s[1].energy_label = "peak energy-balance residual |E - E0 - W - Wf| (J)";
    s[1].check_integrator = "cvode-bdf";
    s[1].check_accuracy = 1e-12;
    return s;
}

VectorXd finalState(const Simulation& sim) {
    VectorXd x(2 * sim.plant().dof());
    x << sim.plant().q(sim.state()), sim.plant().dq(sim.state());
    return x;
}

std::string accuracyText(double a) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0e", a);
    return buf;
}

std::string sci(double v) { return fmt(v, "%.2e"); }

// The states (q, q̇) at every energy sample and their times, the last one final.
struct Trajectory {
    std::vector<double> t;
    std::vector<VectorXd> x;
};

// ---- run --------------------------------------------------------------------------------------

// Advances the set-up simulation to the scenario's end in energy samples, under the wall-time
// cap: the samples into `got`, the peak energy residual, wall time and work into `r`.
void integrate(Simulation& sim, const Scenario& sc, double cap, IntegratorRun& r, Trajectory& got) {
    const double t0 = sim.time();
    const double end_motion = sim.controller().desired(t0).end_time;
    const double t_end = sc.duration > 0 ? t0 + sc.duration : end_motion + sc.hold_after;
    const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
    const double W0 = sim.actuatorWork(), Wf0 = sim.frictionWork();
    const IntegratorStatistics before = sim.integratorStatistics();
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    StderrCapture capture;
    try {
        while (sim.time() < t_end - 1e-12) {
            if (elapsed() > cap) {
                throw SimulationError("over the wall-time cap of " + fmt(cap) + " s");
            }
            sim.advance(std::min(sc.sample, t_end - sim.time()));
            const double residual = (sim.kineticEnergy() + sim.potentialEnergy() - E0) -
                                    (sim.actuatorWork() - W0) - (sim.frictionWork() - Wf0);
            r.energy_residual = std::max(r.energy_residual, std::abs(residual));
            got.t.push_back(sim.time());
            got.x.push_back(finalState(sim));
        }
        r.ok = true;
    } catch (const SimulationError& e) {
        r.error = e.what();
    }
    r.wall = elapsed();
    const std::string printed = capture.take();
    for (std::size_t at = printed.find("ERROR"); at != std::string::npos;
         at = printed.find("ERROR", at + 1))
        ++r.printed_errors;
    r.reached = sim.time() - t0;
    const IntegratorStatistics after = sim.integratorStatistics();
    r.steps = after.steps - before.steps;
    r.evaluations = after.evaluations - before.evaluations;
    r.error_test_failures = after.error_test_failures - before.error_test_failures;
}

// One run; its samples into `samples` when given. Against `reference` (same sample times), the
// final and the peak state error.
IntegratorRun runOne(const RobotModel& model, const Scenario& sc, const std::string& integrator,
                     double accuracy, double cap, const Trajectory* reference,
                     Trajectory* samples) {
    IntegratorRun r;
    r.scenario = sc.name;
    r.integrator = integrator;
    r.accuracy = accuracy;
    RunOptions opt;
    opt.settings = {"integrator " + integrator + " " + accuracyText(accuracy)};
    opt.setup_only = true;
    const RunOutcome setup = runScript(model, sc.script, opt);
    if (!setup.ok()) {  // the integrator refuses the scenario (rk4: continuous)
        r.error = "not run: " + setup.error;
        return r;
    }
    Trajectory got;
    integrate(setup.shell->simulation(), sc, cap, r, got);
    if (r.ok) {
        if (got.x.empty() || !got.x.back().allFinite()) {
            r.ok = false;
            r.error = "non-finite state";
        } else if (reference) {
            if (reference->x.size() != got.x.size())
                throw std::logic_error("sample count mismatch");
            for (std::size_t i = 0; i < got.x.size(); ++i)
                r.peak_error =
                    std::max(r.peak_error, (got.x[i] - reference->x[i]).cwiseAbs().maxCoeff());
            r.final_error = (got.x.back() - reference->x.back()).cwiseAbs().maxCoeff();
        }
    }
    if (samples) *samples = std::move(got);
    return r;
}

struct IntegratorSetup {
    study::Dirs dirs;
    RobotModel model;
    std::vector<Scenario> scenarios;
    std::vector<std::string> names;  // the integrators studied
    std::vector<double> accuracies;
    double cap = 0;
};

IntegratorSetup setUp(const IntegratorStudyOptions& options) {
    std::vector<std::string> names = options.integrators;
    if (names.empty()) names = integratorNames();
    for (const std::string& n : names) requireIntegratorName(n);
    return {study::Dirs(options.out_dir, false),
            loadModelFile(defaultModelPath()),
            scenarios(),
            names,
            studiedAccuracies(options.quick),
            options.quick ? std::min(options.cap_seconds, 2.0) : options.cap_seconds};
}

// The references: the tightest setting, confirmed by a second integrator along the whole run.
std::map<std::string, Trajectory> runReferences(const IntegratorSetup& s,
                                                IntegratorStudyResult& result,
                                                std::ostream& progress) {
    std::map<std::string, Trajectory> reference;
    for (const Scenario& sc : s.scenarios) {
        IntegratorReference ref;
        ref.scenario = sc.name;
        ref.integrator = "rkm";
        ref.accuracy = kReferenceAccuracy;
        ref.check_integrator = sc.check_integrator;
        ref.check_accuracy = sc.check_accuracy;
        Trajectory a;
        const IntegratorRun ra =
            runOne(s.model, sc, ref.integrator, ref.accuracy, 1e9, nullptr, &a);
        const IntegratorRun rb =
            runOne(s.model, sc, ref.check_integrator, ref.check_accuracy, 1e9, &a, nullptr);
        if (!ra.ok || !rb.ok) {
            throw std::runtime_error("reference for " + sc.name + " failed: " + ra.error + " " +
                                     rb.error);
        }
        ref.disagreement = rb.peak_error;
        ref.confirmed = ref.disagreement <= kReferenceTolerance;
        reference[sc.name] = a;
        result.references.push_back(ref);
        progress << "reference " << sc.name << ": rkm at " << accuracyText(ref.accuracy) << " and "
                 << ref.check_integrator << " at " << accuracyText(ref.check_accuracy)
                 << " agree to " << sci(ref.disagreement) << " along the run"
                 << " (" << fmt(ra.wall + rb.wall, "%.1f") << " s)\n"
                 << std::flush;
    }
    return reference;
}

// Every integrator at every accuracy on every scenario.
void runAll(const IntegratorSetup& s, std::map<std::string, Trajectory>& reference,
            IntegratorStudyResult& result, std::ostream& progress) {
    const std::size_t total = s.scenarios.size() * s.names.size() * s.accuracies.size();
    for (const Scenario& sc : s.scenarios) {
        for (const std::string& n : s.names) {
            for (const double acc : s.accuracies) {
                IntegratorRun r = runOne(s.model, sc, n, acc, s.cap, &reference[sc.name], nullptr);
                study::progress(progress, result.runs.size() + 1, total,
                                sc.name + " " + n + " " + accuracyText(acc),
                                r.ok ? "error " + sci(r.final_error) : "STOPPED: " + r.error,
                                r.wall);
                result.runs.push_back(std::move(r));
            }
        }
    }
}

// ---- analyse: the cheapest run per error level ------------------------------------------------

void findCheapest(IntegratorStudyResult& result) {
    for (const IntegratorReference& ref : result.references) {
        for (const double level : {1e-2, 1e-4, 1e-6, 1e-8}) {
            if (level < 10 * ref.disagreement) continue;  // not resolved by the reference
            const IntegratorRun* best = nullptr;
            for (const IntegratorRun& r : result.runs) {
                if (r.scenario == ref.scenario && r.ok && r.final_error <= level &&
                    (!best || r.wall < best->wall))
                    best = &r;
            }
            if (best) {
                result.best.push_back({ref.scenario, level, best->integrator, best->accuracy,
                                       best->wall, best->evaluations});
            }
        }
    }
}

double resolutionOf(const IntegratorStudyResult& result, const std::string& scenario) {
    for (const auto& ref : result.references)
        if (ref.scenario == scenario) return ref.disagreement;
    return 0.0;
}

// ---- plot -------------------------------------------------------------------------------------

// The points of one scenario and integrator for the plots; false when it has none.
bool writePlotData(const IntegratorStudyResult& result, const Scenario& sc, const std::string& n,
                   const fs::path& data) {
    std::ostringstream f;
    f << "accuracy,final_error,evaluations,wall,energy_residual\n";
    int points = 0;
    for (const IntegratorRun& r : result.runs) {
        if (r.scenario != sc.name || r.integrator != n || !r.ok) continue;
        // errors below the reference's resolution are drawn at it
        const double resolution = std::max(1e-16, resolutionOf(result, sc.name));
        f << r.accuracy << "," << std::max(r.final_error, resolution) << "," << r.evaluations << ","
          << std::max(r.wall, 1e-6) << "," << std::max(r.energy_residual, 1e-16) << "\n";
        ++points;
    }
    report::writeFile(data, f.str());
    return points > 0;
}

void plotScenarios(const IntegratorSetup& s, IntegratorStudyResult& result) {
    const fs::path& plots = s.dirs.plots;
    report::Plotter p(plots);
    for (const Scenario& sc : s.scenarios) {
        std::string vs_evals, vs_wall, energy, vs_accuracy;
        for (const std::string& n : s.names) {
            const fs::path data = plots / (sc.name + "_" + n + ".csv");
            if (!writePlotData(result, sc, n, data)) continue;
            const std::string src = report::gnuplotFile(data) + " every ::1 using ";
            const std::string style = " with linespoints lw 2 pt 7 title '" + n + "'";
            vs_evals += (vs_evals.empty() ? "" : ", ") + src + "3:2" + style;
            vs_wall += (vs_wall.empty() ? "" : ", ") + src + "4:2" + style;
            energy += (energy.empty() ? "" : ", ") + src + "1:5" + style;
            vs_accuracy += (vs_accuracy.empty() ? "" : ", ") + src + "1:2" + style;
        }
        if (vs_evals.empty()) continue;
        const std::string logs =
            "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n";
        const std::string error_axis = "set ylabel 'final-state error (rad, rad/s)'\n";
        p.plot(sc.name + "_error_vs_evaluations",
               "set title '" + sc.title + ": work-precision'\n" + logs +
                   "set xlabel 'derivative evaluations'\n" + error_axis + "plot " + vs_evals);
        p.plot(sc.name + "_error_vs_wall", "set title '" + sc.title + ": work-precision'\n" + logs +
                                               "set xlabel 'wall time (s)'\n" + error_axis +
                                               "plot " + vs_wall);
        p.plot(sc.name + "_error_vs_accuracy",
               "set title '" + sc.title + ": convergence'\n" + logs +
                   "set xlabel 'accuracy setting'\n" + error_axis + "plot " + vs_accuracy +
                   ", x with lines dt 2 lc rgb 'black' title 'error = accuracy'");
        p.plot(sc.name + "_energy", "set title '" + sc.title + ": energy'\n" + logs +
                                        "set xlabel 'accuracy setting'\nset ylabel '" +
                                        sc.energy_label + "'\nplot " + energy);
    }
    result.plots = p.written();
}

// ---- tabulate ---------------------------------------------------------------------------------

struct IntegratorTables {
    report::Table runs, refs, best;
};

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
        "setting). The error is the largest difference in any joint angle (rad) or rate (rad/s) "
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

}  // namespace

std::vector<double> studiedAccuracies(bool quick) {
    if (quick) return {1e-3, 1e-6, 1e-9};
    std::vector<double> a;
    for (int e = 2; e <= 10; ++e) a.push_back(std::pow(10.0, -e));
    return a;
}

IntegratorStudyResult runIntegratorStudy(const IntegratorStudyOptions& options,
                                         std::ostream& progress) {
    const IntegratorSetup s = setUp(options);
    IntegratorStudyResult result;
    std::map<std::string, Trajectory> reference = runReferences(s, result, progress);
    runAll(s, reference, result, progress);
    findCheapest(result);
    plotScenarios(s, result);
    const IntegratorTables t = tabulate(result);
    const fs::path& out = s.dirs.out;
    report::writeFile(out / "runs.csv", t.runs.csv());
    report::writeFile(out / "runs.md", t.runs.markdown());
    report::writeFile(out / "references.csv", t.refs.csv());
    report::writeFile(out / "best.csv", t.best.csv());
    report::writeFile(out / "best.md", t.best.markdown());
    narrate(s, t, integratorViews(s, reference, result), result);
    for (const auto& ref : result.references) result.complete = result.complete && ref.confirmed;
    return result;
}

}  // namespace osclab
