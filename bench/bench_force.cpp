// The cost per servo tick of the force task's laws (control/MotionForce.h; docs/performance.md,
// "The force task"): Controller::command of the lab's hold alone and with the force task in
// contact under each force law, on the kit PUMA pressing 10 N on the table (the force study's
// press, reached by a run), the tick's model quantities computed once. Release build:
// build/bench/bench_force.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "control/Controllers.h"
#include "control/MotionForce.h"
#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Singularity.h"
#include "session/Session.h"
#include "simulation/Simulation.h"

namespace {

using namespace osclab;

// The arm pressing the table, at rest in contact: its state, its model quantities, the sensed
// wrench and the force task's memory there.
struct Press {
    Session session{loadModelFile(defaultModelPath())};
    Eigen::VectorXd q, dq;
    std::unique_ptr<OpSpaceData> data;
    SingularityReport flags;
    Vector6d wrench;
    ControllerMemory memory;
    OperationalVector goal;
    Press() {
        session.setTorqueLimits(false);
        session.setElbow(2);
        session.setX(Pose::with({0.6, 0.1, 0.15}, Orientation::quaternion(0, 1, 0, 0)));
        session.setScene(dataDirectory() + "/scenes/table.yaml");
        session.setForceControl(true);
        session.hold();
        session.run(2.0);
        q = session.q();
        dq = session.dq();
        const Simulation& sim = session.simulation();
        data = std::make_unique<OpSpaceData>(sim.model());
        flags = computeSingularityFlags(*data);
        wrench = session.sensedWrench();
        memory = sim.controllerMemory();
        goal = currentPose(session.parameters().representation, *data);
        if (memory.phase != ContactPhase::Contact) throw std::logic_error("not in contact");
    }
};

Press& press() {
    static Press p;
    return p;
}

void command(benchmark::State& st, bool force, ForceLaw law, bool axes = false) {
    Press& p = press();
    const ControlParameters& params = p.session.parameters();
    const auto policy = std::make_shared<LabFallbackPolicy>();
    std::unique_ptr<Controller> c = makeOperationalHold(p.goal, true, params, policy);
    ForceTask task;
    task.law = law;
    if (axes) {  // faxes surface 1 0 1 1 1 0 5 0 0: two force and two moment axes
        task.axes.on = true;
        task.axes.force = {true, false, true};
        task.axes.moment = {true, true, false};
        task.axes.force_other = Eigen::Vector3d(5, 0, 0);
    }
    if (force) c = makeMotionForce(std::move(c), task, params);
    ControllerWorkspace ws;
    Command out;
    out.tau = Eigen::VectorXd::Zero(p.q.size());
    const ControlInput in{2.0, *p.data, p.q, p.flags, &p.wrench, &p.memory};
    for (auto _ : st) {
        c->command(in, ws, out);
        benchmark::DoNotOptimize(out.tau.data());
    }
}

void Hold_alone(benchmark::State& st) { command(st, false, ForceLaw::Unified); }
void Hold_unified(benchmark::State& st) { command(st, true, ForceLaw::Unified); }
void Hold_unified_axes(benchmark::State& st) { command(st, true, ForceLaw::Unified, true); }
void Hold_direct(benchmark::State& st) { command(st, true, ForceLaw::Direct); }
void Hold_direct_projected(benchmark::State& st) { command(st, true, ForceLaw::DirectProjected); }
void Hold_impedance(benchmark::State& st) { command(st, true, ForceLaw::ImpedanceNatural); }

}  // namespace

// The fastest repetition too: on a shared machine the median moves between runs.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(Hold_alone)->ComputeStatistics("min", fastest);
BENCHMARK(Hold_unified)->ComputeStatistics("min", fastest);
BENCHMARK(Hold_unified_axes)->ComputeStatistics("min", fastest);
BENCHMARK(Hold_direct)->ComputeStatistics("min", fastest);
BENCHMARK(Hold_direct_projected)->ComputeStatistics("min", fastest);
BENCHMARK(Hold_impedance)->ComputeStatistics("min", fastest);

BENCHMARK_MAIN();
