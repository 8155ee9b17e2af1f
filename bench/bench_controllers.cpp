// The cost per servo tick of a controller of one's own against the built-in law it implements
// (docs/performance.md, "Controllers of one's own"): the lab's track, built in and as a plugin
// library (tests/control/plugin, loaded with dlopen as `--controllers` loads it), on the kit
// PUMA at states along experiment 1's track. Two measures:
//   law:  Controller::command alone, on the tick's model quantities computed once (what differs
//         between the two: the interface's view, the plugin's call);
//   tick: the whole servo computation at a state (Session::commandAt: the model's quantities,
//         the singularity flags and the law), as the servo does it at every tick.
// Release build: build/bench/bench_controllers.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "control/Controllers.h"
#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Singularity.h"
#include "session/Session.h"
#include "simulation/Simulation.h"

namespace {

using namespace osclab;

const Pose kA = Pose::with({0.4, 0.2, 0.7}, Orientation::quaternion(0.8, 0, 0.6, 0));
const Pose kB = Pose::with({0.9, -0.2, -0.1}, Orientation::quaternion(0.5, 0.5, 0.5, 0.5));

// A session tracking A to B under `command` (track, or the plugin's plugtrack), and the states
// it passes through (t, q, dq) every 20 ms of the motion.
struct Run {
    Session session{loadModelFile(defaultModelPath())};
    std::vector<double> t;
    std::vector<Eigen::VectorXd> q, dq;
    explicit Run(bool plugin) {
        session.setTorqueLimits(false);
        session.setX(kA);
        if (plugin) {
            session.loadControllers(OSCLAB_TEST_PLUGIN);
            Session::ControllerCall call;
            call.pose = kB;
            session.startController("plugtrack", call);
        } else {
            session.track(kB);
        }
        for (int k = 0; k < 50; ++k) {
            t.push_back(session.time());
            q.push_back(session.q());
            dq.push_back(session.dq());
            session.run(0.02);
        }
    }
};

Run& run(bool plugin) {
    static Run built_in(false), plugged(true);
    return plugin ? plugged : built_in;
}

void law(benchmark::State& st, bool plugin) {
    Run& r = run(plugin);
    const Simulation& sim = r.session.simulation();
    const Plant& plant = sim.plant();
    const Controller& c = sim.controller();
    // The model quantities of each state, computed once.
    std::vector<OpSpaceData> data;
    std::vector<SingularityReport> flags;
    SimTK::State s = plant.system().getDefaultState();
    for (std::size_t k = 0; k < r.q.size(); ++k) {
        plant.setJointState(s, r.q[k], r.dq[k]);
        plant.system().realize(s, SimTK::Stage::Velocity);
        data.emplace_back(plant);
        computeOperationalSpace(plant, s, data.back());
        flags.push_back(computeSingularityFlags(data.back()));
    }
    ControllerWorkspace ws;
    Command out;
    out.tau = Eigen::VectorXd::Zero(plant.dof());
    std::size_t k = 0;
    for (auto _ : st) {
        const ControlInput in{r.t[k], data[k], r.q[k], flags[k]};
        c.command(in, ws, out);
        benchmark::DoNotOptimize(out.tau.data());
        k = (k + 1) % data.size();
    }
}

void tick(benchmark::State& st, bool plugin) {
    Run& r = run(plugin);
    std::size_t k = 0;
    for (auto _ : st) {
        const Eigen::VectorXd tau = r.session.commandAt(r.t[k], r.q[k], r.dq[k]);
        benchmark::DoNotOptimize(tau.data());
        k = (k + 1) % r.q.size();
    }
}

void BuiltIn_track_law(benchmark::State& st) { law(st, false); }
void Plugin_track_law(benchmark::State& st) { law(st, true); }
void BuiltIn_track_tick(benchmark::State& st) { tick(st, false); }
void Plugin_track_tick(benchmark::State& st) { tick(st, true); }

}  // namespace

// The fastest repetition too: on a shared machine the median moves by 15 % between runs, the
// minimum by a few.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
BENCHMARK(BuiltIn_track_law)->ComputeStatistics("min", fastest);
BENCHMARK(Plugin_track_law)->ComputeStatistics("min", fastest);
BENCHMARK(BuiltIn_track_tick)->ComputeStatistics("min", fastest);
BENCHMARK(Plugin_track_tick)->ComputeStatistics("min", fastest);
BENCHMARK_MAIN();
