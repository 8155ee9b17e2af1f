// Cost of the model computations a controller makes every servo tick, and of one forward-dynamics
// evaluation of the plant. Release build only; results in docs/performance.md.
//
// "FromScratch": set a new (q, q̇) and realize the state, then compute (what a caller outside the
// integrator pays). "Realized": the state is already realized to Velocity, as inside a controller
// called by the integrator. States are seeded random, cycled so no two consecutive are equal.
#include <benchmark/benchmark.h>

#include <random>

#include "model/Inspection.h"
#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Plant.h"

namespace {

using namespace osclab;

struct Setup {
    Setup() : plant(loadModelFile(defaultModelPath())), data(plant) {
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int k = 0; k < kStates; ++k) {
            Eigen::VectorXd q(6), dq(6);
            for (int i = 0; i < 6; ++i) q[i] = 1.5 * u(rng), dq[i] = u(rng);
            q[4] = 0.6 + 0.5 * u(rng);  // keep clear of the wrist singularity
            qs.push_back(q);
            dqs.push_back(dq);
        }
        state = plant.makeState();
        plant.setJointState(state, qs[0], dqs[0]);
        plant.system().realize(state, SimTK::Stage::Velocity);
    }
    void next(int& k) {
        k = (k + 1) % kStates;
        plant.setJointState(state, qs[k], dqs[k]);
    }
    static constexpr int kStates = 64;
    Plant plant;
    OpSpaceData data;
    SimTK::State state;
    std::vector<Eigen::VectorXd> qs, dqs;
};

Setup& setup() {
    static Setup s;
    return s;
}

// ---- from scratch ------------------------------------------------------------------------------

void BM_PoseJacobian_FromScratch(benchmark::State& st) {
    Setup& s = setup();
    int k = 0;
    for (auto _ : st) {
        s.next(k);
        s.plant.system().realize(s.state, SimTK::Stage::Position);
        computeKinematics(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.J.data());
    }
}
BENCHMARK(BM_PoseJacobian_FromScratch);

void BM_MassMatrix_FromScratch(benchmark::State& st) {
    Setup& s = setup();
    int k = 0;
    for (auto _ : st) {
        s.next(k);
        s.plant.system().realize(s.state, SimTK::Stage::Position);
        computeMassMatrix(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.M.data());
    }
}
BENCHMARK(BM_MassMatrix_FromScratch);

void BM_FullSet_FromScratch(benchmark::State& st) {
    Setup& s = setup();
    int k = 0;
    for (auto _ : st) {
        s.next(k);
        s.plant.system().realize(s.state, SimTK::Stage::Velocity);
        computeOperationalSpace(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.Lambda.data());
    }
}
BENCHMARK(BM_FullSet_FromScratch);

// ---- on a realized state -----------------------------------------------------------------------

void BM_PoseJacobian_Realized(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeKinematics(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.J.data());
    }
}
BENCHMARK(BM_PoseJacobian_Realized);

void BM_MassMatrix_Realized(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeMassMatrix(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.M.data());
    }
}
BENCHMARK(BM_MassMatrix_Realized);

void BM_FullSet_Realized(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeOperationalSpace(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.Lambda.data());
    }
}
BENCHMARK(BM_FullSet_Realized);

// What osclab.quantities (Python) and `osclab inspect` compute per call: a new state, realized,
// the full set, the singularity measures, τ and the friction (docs/python.md's overhead table).
void BM_Inspection(benchmark::State& st) {
    Setup& s = setup();
    const Eigen::VectorXd ddq = Eigen::VectorXd::Zero(6);
    int k = 0;
    for (auto _ : st) {
        const Inspection d = inspect(s.plant, s.qs[k], s.dqs[k], ddq, kDefaultSbound);
        benchmark::DoNotOptimize(d.Lambda.data());
        k = (k + 1) % Setup::kStates;
    }
}
BENCHMARK(BM_Inspection);

// ---- the same with Simbody's operators (calcFrameJacobian, calcM, calcResidual..., J^T F) -------

void BM_PoseJacobian_Realized_SimbodyOperators(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeKinematicsWithOperators(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.J.data());
    }
}
BENCHMARK(BM_PoseJacobian_Realized_SimbodyOperators);

void BM_JointSpaceDynamics_Realized_SimbodyOperators(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeJointSpaceDynamicsWithOperators(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.M.data());
    }
}
BENCHMARK(BM_JointSpaceDynamics_Realized_SimbodyOperators);

void BM_FullSet_Realized_SimbodyOperators(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeOperationalSpaceWithOperators(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.Lambda.data());
    }
}
BENCHMARK(BM_FullSet_Realized_SimbodyOperators);

// ---- where the full set's time goes (realized state)
// ---------------------------------------------

void BM_Part_RealizePositionVelocity(benchmark::State& st) {
    Setup& s = setup();
    int k = 0;
    for (auto _ : st) {
        s.next(k);
        s.plant.system().realize(s.state, SimTK::Stage::Velocity);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_Part_RealizePositionVelocity);

void BM_Part_JdotQdot(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeJdotQdot(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.Jdot_qdot.data());
    }
}
BENCHMARK(BM_Part_JdotQdot);

void BM_Part_JointSpaceDynamics(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    for (auto _ : st) {
        computeJointSpaceDynamics(s.plant, s.state, s.data);
        benchmark::DoNotOptimize(s.data.G.data());
    }
}
BENCHMARK(BM_Part_JointSpaceDynamics);

void BM_Part_OperationalSpaceTermsEigen(benchmark::State& st) {
    Setup& s = setup();
    s.plant.system().realize(s.state, SimTK::Stage::Velocity);
    computeOperationalSpace(s.plant, s.state, s.data);
    for (auto _ : st) {
        computeOperationalSpaceTerms(s.data);
        benchmark::DoNotOptimize(s.data.mu.data());
    }
}
BENCHMARK(BM_Part_OperationalSpaceTermsEigen);

// ---- forward dynamics of the plant
// ---------------------------------------------------------------

// The same arm with M_add = 0: motor inertias removed and the links as built (realizable), so no
// joint-space-inertia subsystem: Simbody's rigid tree alone.
RobotModel rigidTreeModel() {
    RobotModel m = loadModelFile(defaultModelPath());
    const RealizedInertias r = m.realized;
    for (int i = 0; i < m.dof(); ++i) {
        m.joints[i].motor_inertia = 0.0;
        m.joints[i].link = r.link[i];
    }
    m.realized = {};  // the mass properties changed: the plant realizes them anew
    return m;
}

void forwardDynamics(benchmark::State& st, const Plant& plant) {
    SimTK::State state = plant.makeState();
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 64; ++k)
        qs.push_back(Eigen::VectorXd::NullaryExpr(6, [&] { return u(rng); }));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % 64;
        plant.setJointState(state, qs[k], qs[(k + 7) % 64]);
        plant.system().realize(state, SimTK::Stage::Acceleration);
        benchmark::DoNotOptimize(state.getUDot()[0]);
    }
}

void BM_ForwardDynamics_RigidTree(benchmark::State& st) {
    static const Plant plant(rigidTreeModel());
    forwardDynamics(st, plant);
}
BENCHMARK(BM_ForwardDynamics_RigidTree);

void BM_ForwardDynamics_WithMotorInertia(benchmark::State& st) {
    forwardDynamics(st, setup().plant);
}
BENCHMARK(BM_ForwardDynamics_WithMotorInertia);

}  // namespace

BENCHMARK_MAIN();
