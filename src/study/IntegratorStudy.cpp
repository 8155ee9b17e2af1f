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
#include "session/Session.h"
#include "shell/RunScript.h"
#include "study/Claims.h"
#include "study/IntegratorParts.h"
#include "study/Motion.h"
#include "study/Report.h"
#include "study/Study.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::VectorXd;
using report::fmt;

namespace integrators {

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
    // The arm falls from a non-equilibrium pose, friction off, the (zero) control evaluated
    // continuously so that no servo tick bounds the integrator's steps (the shell's lines:
    // data/experiments/integrators/float.osc).
    s[0].setup = [](Session& session) {
        session.setFriction(false);
        session.setJointLimits(false);
        session.setTorqueLimits(false);
        session.setQ(study::degrees("10 -35 25 20 50 -15"));
        session.setContinuous();
        session.floatArm();
    };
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
    Trajectory got;
    if (sc.setup) {
        Session session(model);
        try {
            session.setIntegrator(integrator, std::stod(accuracyText(accuracy)));
            sc.setup(session);
        } catch (const SessionError& e) {  // the integrator refuses the scenario (rk4: continuous)
            r.error = std::string("not run: ") + e.what();
            return r;
        }
        integrate(session.simulation(), sc, cap, r, got);
    } else {
        RunOptions opt;
        opt.settings = {"integrator " + integrator + " " + accuracyText(accuracy)};
        opt.setup_only = true;
        const RunOutcome setup = runScript(model, sc.script, opt);
        if (!setup.ok()) {
            r.error = "not run: " + setup.error;
            return r;
        }
        integrate(setup.shell->simulation(), sc, cap, r, got);
    }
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

}  // namespace integrators

using namespace integrators;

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
