// Simulation speed next to accuracy: the Lab 4 experiment-1 track motion (A to B,
// data/experiments/exp1_track.osc) at a 1 kHz zero-order-hold servo, for every osclab integrator
// at accuracies 1e-3 and 1e-6 (and the continuous-control mode), and for MuJoCo on the same model
// with the same control law (osclab's controller on MuJoCo's model quantities) computed every
// 1 ms step, with its RK4 and Euler integrators. Each row: real-time factor (simulated seconds per
// wall second, best of a few runs) and the final-state error against a tight reference
// (Runge-Kutta-Merson at 1e-13, the same servo mode), max over |Δq| (rad) and |Δq̇| (rad/s).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "control/Controllers.h"
#include "model/ModelFile.h"
#include "model/Singularity.h"
#include "peers/MujocoArm.h"
#include "peers/OsclabArm.h"
#include "shell/RunScript.h"

namespace {

using namespace osclab;
using Clock = std::chrono::steady_clock;

// The experiment-1 track script's setup (before its startgather) on a new shell, after
// `settings`; throws std::runtime_error when a line fails.
RunOutcome trackSetup(const RobotModel& model, std::vector<std::string> settings = {}) {
    RunOptions opt;
    opt.settings = std::move(settings);
    opt.setup_only = true;
    RunOutcome r = runScript(model, dataDirectory() + "/experiments/exp1_track.osc", opt);
    if (!r.ok()) throw std::runtime_error(r.describe());
    return r;
}

struct Row {
    std::string library, integrator, mode;
    double accuracy = 0;  // 0: fixed step
    double rtf = 0, error = 0;
    std::string note;
};

Eigen::VectorXd stateOf(const Simulation& s) {
    Eigen::VectorXd x(12);
    x << s.plant().q(s.state()), s.plant().dq(s.state());
    return x;
}

// osclab: the script's setup, then `duration` of the motion; best wall time of `repeats`.
Row runOsclab(const RobotModel& model, const std::string& integrator, double accuracy, bool sampled,
              double duration, const Eigen::VectorXd* reference, int repeats,
              Eigen::VectorXd* final_state = nullptr) {
    Row r{"osclab", integrator, sampled ? "1 kHz ZOH" : "continuous", accuracy, 0, 0, ""};
    double best = 1e300;
    for (int k = 0; k < repeats; ++k) {
        char acc[32];
        std::snprintf(acc, sizeof acc, "%.0e", accuracy);
        RunOutcome setup = trackSetup(model, {"integrator " + integrator + " " + acc});
        Shell& shell = *setup.shell;
        if (!sampled) shell.execute("servo continuous");
        Simulation& sim = shell.simulation();
        const auto start = Clock::now();
        try {
            sim.advance(duration);
        } catch (const SimulationError& e) {
            r.note = e.what();
            return r;
        }
        best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
        if (k == 0) {
            if (final_state) *final_state = stateOf(sim);
            if (reference) r.error = (stateOf(sim) - *reference).cwiseAbs().maxCoeff();
        }
    }
    r.rtf = duration / best;
    return r;
}

// The experiment's start and controller, exactly as the script makes them: the configuration the
// shell's setx found at A, and the track spline from there to B with the lab's policy.
struct LabTrack {
    Eigen::VectorXd q0;
    double t0 = 0;
    ControlParameters params;
    std::unique_ptr<Controller> controller;
};

LabTrack labTrack(const RobotModel& model) {
    const RunOutcome setup = trackSetup(model);
    const Simulation& sim = setup.shell->simulation();
    LabTrack t;
    t.q0 = sim.plant().q(sim.state());
    t.t0 = sim.time();
    t.params = sim.parameters();
    OperationalVector goal(7);
    goal << 0.9, -0.2, -0.1, 0.5, 0.5, 0.5, 0.5;
    const OrientationParams ref = goal.tail(4);
    const OperationalSpline spline(t.params.representation,
                                   currentPose(t.params.representation, sim.model(), &ref), goal,
                                   t.params.limits, t.t0);
    t.controller =
        makeOperationalTrack(spline, true, t.params, std::make_shared<LabFallbackPolicy>());
    return t;
}

// MuJoCo: the same start (the IK solution the shell's setx found), the same spline and
// controller, evaluated on MuJoCo's quantities each 1 ms step and applied as qfrc_applied.
Row runMujoco(const RobotModel& model, int integrator, const char* name, double duration,
              const Eigen::VectorXd& reference, int repeats) {
    Row r{"MuJoCo", name, "1 kHz ZOH", 0.0, 0, 0, ""};
    const LabTrack lab = labTrack(model);
    const Eigen::VectorXd& q0 = lab.q0;
    const double t0 = lab.t0;
    const ControlParameters& params = lab.params;
    const Controller& controller = *lab.controller;
    peers::MujocoArm arm(model);
    mjModel* m = arm.model();
    mjData* d = arm.data();
    m->opt.integrator = integrator;
    m->opt.timestep = 0.001;
    peers::OsclabArm buffers(model);  // an OpSpaceData of the right sizes
    OpSpaceData& od = buffers.data();
    peers::OpSpaceSet set(6);
    AxisLines axes;
    axes.origin.resize(6);
    axes.direction.resize(6);
    Eigen::VectorXd q(6);
    Command cmd{Eigen::VectorXd::Zero(6), false};
    ControllerWorkspace workspace;
    const int steps = static_cast<int>(std::lround(duration / 0.001));
    double best = 1e300;
    for (int k = 0; k < repeats; ++k) {
        mj_resetData(m, d);
        for (int i = 0; i < 6; ++i) d->qpos[i] = q0[i], d->qvel[i] = 0;
        const auto start = Clock::now();
        for (int s = 0; s < steps; ++s) {
            arm.computeAtCurrentState(set);
            peers::copy(set, od);
            for (int i = 0; i < 6; ++i) od.dq[i] = d->qvel[i], q[i] = d->qpos[i];
            for (int j = 0; j < 6; ++j) {
                axes.origin[j] = Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j);
                axes.direction[j] = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * j);
            }
            // What the law reads, as osclab's servo computes it (the flags alone for the lab's
            // fallback policy).
            const SingularityReport sr = controller.readsSigmaMin()
                                             ? classifySingularities(axes, od.J, params.sbound)
                                             : classifySingularityFlags(axes, od.J, params.sbound);
            const ControlInput in{t0 + d->time, od, q, sr};
            controller.command(in, workspace, cmd);
            for (int i = 0; i < 6; ++i) d->qfrc_applied[i] = cmd.tau[i];
            mj_step(m, d);
        }
        best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
        if (k == 0) {
            Eigen::VectorXd x(12);
            for (int i = 0; i < 6; ++i) x[i] = d->qpos[i], x[6 + i] = d->qvel[i];
            r.error = (x - reference).cwiseAbs().maxCoeff();
        }
    }
    r.rtf = duration / best;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
    const int repeats = quick ? 1 : 3;
    const RobotModel model = loadModelFile(defaultModelPath());
    // To the last whole servo tick of the spline (5.123 s): every run ends at the same instant.
    double duration = 0;
    {
        const RunOutcome setup = trackSetup(model);
        const Simulation& s = setup.shell->simulation();
        duration = std::floor((s.controller().desired(s.time()).end_time - s.time()) * 1000) / 1000;
    }
    std::cerr << "references (rkm at 1e-13, sampled and continuous) over " << duration << " s\n";
    Eigen::VectorXd ref_sampled, ref_continuous;
    runOsclab(model, "rkm", 1e-13, true, duration, nullptr, 1, &ref_sampled);
    runOsclab(model, "rkm", 1e-13, false, duration, nullptr, 1, &ref_continuous);
    std::vector<Row> rows;
    for (const std::string& n : integratorNames()) {
        for (const double acc : {1e-3, 1e-6}) {
            std::cerr << "osclab " << n << " " << acc << "\n";
            rows.push_back(runOsclab(model, n, acc, true, duration, &ref_sampled, repeats));
        }
    }
    for (const std::string n : {"rkm", "rk3", "cvode-adams"}) {
        for (const double acc : {1e-3, 1e-6}) {
            std::cerr << "osclab continuous " << n << " " << acc << "\n";
            rows.push_back(runOsclab(model, n, acc, false, duration, &ref_continuous, repeats));
        }
    }
    std::cerr << "MuJoCo RK4 and Euler\n";
    rows.push_back(runMujoco(model, mjINT_RK4, "RK4 (1 ms)", duration, ref_sampled, repeats));
    rows.push_back(runMujoco(model, mjINT_EULER, "Euler (1 ms)", duration, ref_sampled, repeats));

    std::printf("\nexperiment-1 track, %.3f s simulated, 1 kHz servo; error vs rkm 1e-13\n",
                duration);
    std::printf("%-8s %-16s %-11s %-9s %12s %14s\n", "library", "integrator", "servo", "accuracy",
                "real-time x", "final error");
    for (const Row& r : rows) {
        char acc[16] = "fixed";
        if (r.accuracy > 0) std::snprintf(acc, sizeof acc, "%.0e", r.accuracy);
        if (r.rtf == 0 && !r.note.empty()) {
            std::printf("%-8s %-16s %-11s %-9s %s\n", r.library.c_str(), r.integrator.c_str(),
                        r.mode.c_str(), acc, r.note.c_str());
        } else {
            std::printf("%-8s %-16s %-11s %-9s %12.1f %14.2e  %s\n", r.library.c_str(),
                        r.integrator.c_str(), r.mode.c_str(), acc, r.rtf, r.error, r.note.c_str());
        }
    }
    return 0;
}
