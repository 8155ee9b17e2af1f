// osclab against Orocos KDL and MuJoCo on the same PUMA, the Franka FR3 (MuJoCo loading the same
// URDF file, mj_loadXML) and generated chains of 12, 24 and 48 joints: {pose, J}, M, the full
// operational-space set, and one OpDynamics law Γ = Jᵀ(ΛF + μ + p). Before timing anything it
// checks, on seeded random states, that the three compute the same set to a relative 1e-8, and
// refuses to run otherwise.
//
// Timing: bench/run runs each benchmark in repetitions shuffled among all of them
// (--benchmark_enable_random_interleaving) and the summary gives each ratio with its spread over
// the repetitions (docs/performance.md, "Ratios that mean something").
//
// osclab's full set is timed three ways: "FullSet" takes (q, q̇) and its own kinematics (DH rows or
// joint frames), no Simbody (the like of the peers' calls, which include their own kinematics);
// "SimbodyRealize" sets a Simbody state and realizes it first (what a Simbody user pays);
// "InTheLoop" starts after the dynamics stage of osclab's own simulator (dopri5) at the tick's
// state (links placed, J and M), as the controller sees it at a servo tick, and "InSimbodyLoop"
// from a state Simbody has realized (Simbody's integrators). MuJoCo "InTheLoop" likewise starts
// after the position stage (kinematics, M factored), as after mj_forward. {pose, J}, M and the
// OpDynamics law for osclab use the (q, q̇) path, as the peers' calls start from (q, q̇) too.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include "control/OperationalLaws.h"
#include "model/ModelFile.h"
#include "peers/GeneratedChain.h"
#include "peers/KdlArm.h"
#include "peers/MujocoArm.h"
#include "peers/OsclabArm.h"

namespace {

using namespace osclab;
using namespace osclab::peers;

struct Arms {
    /// MuJoCo from the MJCF generated from `model`, or, given `urdf`, its own import of that
    /// file (the file's inertia tensors restored: MujocoArm.h).
    explicit Arms(const RobotModel& model, const std::string& urdf = "")
        : n(model.dof()),
          os(model),
          kdl(model),
          mj(urdf.empty() ? MujocoArm(model) : MujocoArm(urdf, model, /*exact_inertia=*/true)),
          set(n) {
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int k = 0; k < kStates; ++k) {
            Eigen::VectorXd q(n), dq(n);
            for (int i = 0; i < n; ++i) {
                const Joint& j = model.joints[static_cast<std::size_t>(i)];
                const bool limited = std::isfinite(j.q_min) && std::isfinite(j.q_max);
                // within 90 % of a URDF arm's ranges; the PUMA and the generated chains as before
                q[i] = limited && !urdf.empty()
                           ? 0.5 * (j.q_min + j.q_max) + 0.45 * (j.q_max - j.q_min) * u(rng)
                           : 1.5 * u(rng);
                dq[i] = u(rng);
            }
            if (n == 6) q[4] = 0.6 + 0.5 * u(rng);  // clear of the PUMA's wrist singularity
            qs.push_back(q);
            dqs.push_back(dq);
        }
    }
    static constexpr int kStates = 64;
    int n;
    OsclabArm os;
    KdlArm kdl;
    MujocoArm mj;
    OpSpaceSet set;
    std::vector<Eigen::VectorXd> qs, dqs;
};

std::map<int, std::unique_ptr<Arms>>& arms() {
    static std::map<int, std::unique_ptr<Arms>> a;
    return a;
}

Arms& arm(int n) { return *arms().at(n); }

// The PD force of a hold at a pose 2 cm and 0.05 rad away (the same F for every library).
Vector6d holdForce(const OpSpaceSet& s, const Eigen::VectorXd& dq) {
    Vector6d e;
    e << 0.02, -0.01, 0.015, 0.05, -0.03, 0.02;
    const Vector6d v = s.J * dq;
    const Gains g;
    return -g.kp * e - g.kv * v;
}

Eigen::VectorXd opDynamics(const OpSpaceSet& s, const Vector6d& F) {
    return s.J.transpose() * (s.Lambda * F + s.mu + s.p);
}

// ---- osclab ------------------------------------------------------------------------------------

void osclab_PoseJacobian(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        computeKinematics(a.os.plant(), a.qs[k], a.os.data());
        benchmark::DoNotOptimize(a.os.data().J.data());
    }
}

void osclab_MassMatrix(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        computeMassMatrix(a.os.plant(), a.qs[k], a.os.data());
        benchmark::DoNotOptimize(a.os.data().M.data());
    }
}

void osclab_FullSet_SimbodyRealize(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.os.setState(a.qs[k], a.dqs[k]);
        computeOperationalSpace(a.os.plant(), a.os.state(), a.os.data());
        benchmark::DoNotOptimize(a.os.data().Lambda.data());
    }
}

// osclab without Simbody: link frames from the model's own kinematics (OperationalSpace.h).
void osclab_FullSet(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        computeOperationalSpace(a.os.plant(), a.qs[k], a.dqs[k], a.os.data());
        benchmark::DoNotOptimize(a.os.data().Lambda.data());
    }
}

// In the loop of osclab's own simulator (dopri5, whose last stage is the tick's state): the
// dynamics stage has placed the links and computed J and M. Timed here is what is left of the
// set, velocity stage included: the velocity products, b, G, J̇q̇, Λ, μ and p. MuJoCo's row
// likewise starts after its position stage (kinematics, M factored) and computes the rest.
void osclab_FullSet_InTheLoop(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    OpSpaceData& d = a.os.data();
    const Eigen::Vector3d gravity = a.os.plant().model().gravity;
    computeJointSpaceDynamics(a.os.plant(), a.qs[0], a.dqs[0], d);  // the simulator's stage
    for (auto _ : st) {
        d.chain.computeVelocityProducts(d.dq);
        d.chain.computeBias(d.b);
        d.chain.computeGravity(gravity, d.G);
        completeOperationalSpace(d);
        benchmark::DoNotOptimize(d.Lambda.data());
    }
}

// In the loop of Simbody's integrators: from a state Simbody has realized (no peer row).
void osclab_FullSet_InSimbodyLoop(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    a.os.setState(a.qs[0], a.dqs[0]);
    for (auto _ : st) {
        computeOperationalSpace(a.os.plant(), a.os.state(), a.os.data());
        benchmark::DoNotOptimize(a.os.data().Lambda.data());
    }
}

void osclab_OpDynamicsLaw(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    Eigen::VectorXd tau(a.n);
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        OpSpaceData& d = a.os.data();
        computeOperationalSpace(a.os.plant(), a.qs[k], a.dqs[k], d);
        Vector6d e;
        e << 0.02, -0.01, 0.015, 0.05, -0.03, 0.02;
        const Gains g;
        const Vector6d F = -g.kp * e - g.kv * (d.J * d.dq);
        tau.noalias() = d.J.transpose() * (d.Lambda * F + d.mu + d.p);
        benchmark::DoNotOptimize(tau.data());
    }
}

// ---- KDL ---------------------------------------------------------------------------------------

void kdl_PoseJacobian(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.kdl.poseAndJacobian(a.qs[k], a.set);
        benchmark::DoNotOptimize(a.set.J.data());
    }
}

void kdl_MassMatrix(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.kdl.massMatrix(a.qs[k], a.set);
        benchmark::DoNotOptimize(a.set.M.data());
    }
}

void kdl_FullSet(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.kdl.compute(a.qs[k], a.dqs[k], a.set);
        benchmark::DoNotOptimize(a.set.Lambda.data());
    }
}

void kdl_OpDynamicsLaw(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    Eigen::VectorXd tau(a.n);
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.kdl.compute(a.qs[k], a.dqs[k], a.set);
        tau.noalias() = opDynamics(a.set, holdForce(a.set, a.dqs[k]));
        benchmark::DoNotOptimize(tau.data());
    }
}

// ---- MuJoCo ------------------------------------------------------------------------------------

void mujoco_PoseJacobian(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.mj.poseAndJacobian(a.qs[k], a.set);
        benchmark::DoNotOptimize(a.set.J.data());
    }
}

void mujoco_MassMatrix(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.mj.massMatrix(a.qs[k], a.set);
        benchmark::DoNotOptimize(a.set.M.data());
    }
}

void mujoco_FullSet(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.mj.compute(a.qs[k], a.dqs[k], a.set);
        benchmark::DoNotOptimize(a.set.Lambda.data());
    }
}

void mujoco_FullSet_InTheLoop(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    a.mj.compute(a.qs[0], a.dqs[0], a.set);  // leaves kinematics and M factored in mjData
    for (auto _ : st) {
        a.mj.computeAfterPositionStage(a.set);
        benchmark::DoNotOptimize(a.set.Lambda.data());
    }
}

void mujoco_OpDynamicsLaw(benchmark::State& st) {
    Arms& a = arm(static_cast<int>(st.range(0)));
    int k = 0;
    Eigen::VectorXd tau(a.n);
    for (auto _ : st) {
        k = (k + 1) % Arms::kStates;
        a.mj.compute(a.qs[k], a.dqs[k], a.set);
        tau.noalias() = opDynamics(a.set, holdForce(a.set, a.dqs[k]));
        benchmark::DoNotOptimize(tau.data());
    }
}

// The three agree on every seeded state, or nothing is timed.
bool agree(Arms& a, std::ostream& out) {
    OpSpaceSet x(a.n), y(a.n), z(a.n);
    double worst_kdl = 0, worst_mj = 0;
    std::string w_kdl, w_mj, w;
    for (int k = 0; k < Arms::kStates; ++k) {
        a.os.compute(a.qs[k], a.dqs[k], x);
        a.kdl.compute(a.qs[k], a.dqs[k], y);
        a.mj.compute(a.qs[k], a.dqs[k], z);
        double d = relativeDifference(x, y, &w);
        if (d > worst_kdl) worst_kdl = d, w_kdl = w;
        d = relativeDifference(x, z, &w);
        if (d > worst_mj) worst_mj = d, w_mj = w;
    }
    out << "agreement, " << a.n << " joints, " << Arms::kStates << " seeded states: KDL "
        << worst_kdl << " (" << w_kdl << "), MuJoCo " << worst_mj << " (" << w_mj << ")\n";
    return worst_kdl <= 1e-8 && worst_mj <= 1e-8;
}

// Collects every repetition's time (µs per call) for the summary table. With
// --benchmark_enable_random_interleaving (bench/run) the repetitions of every library and
// quantity are run in a shuffled order, so a slow phase of a noisy machine falls on all of them
// alike; the console shows the aggregates only.
class SummaryReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run>& runs) override {
        std::vector<Run> shown;
        for (const Run& r : runs) {
            if (r.run_type == Run::RT_Aggregate) {
                shown.push_back(r);
                continue;
            }
            const std::string name = r.benchmark_name();
            const auto slash = name.find('/');
            const std::string fn = name.substr(0, slash);
            const int n = std::stoi(name.substr(slash + 1));
            const auto under = fn.find('_');
            times[{fn.substr(under + 1), n}][fn.substr(0, under)].push_back(
                r.GetAdjustedRealTime());
        }
        if (!shown.empty()) ConsoleReporter::ReportRuns(shown);
    }
    // (quantity, joints) -> library -> µs per repetition, in the order run
    std::map<std::pair<std::string, int>, std::map<std::string, std::vector<double>>> times;
};

// The q-quantile of `v` (linear between order statistics).
double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double at = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(at));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Per quantity and size: osclab's median time, and each peer's median time and ratio to
// osclab's with the ratio's 10–90 % spread. The ratios are those of the k-th repetitions
// (t_peer,k / t_osclab,k), so the spread says how far one run's ratio can be trusted.
void printSummary(const SummaryReporter& r, std::ostream& out) {
    char line[240];
    out << "\n"
        << "quantity                      joints  osclab µs     KDL µs  ratio (10-90 %)        "
           "MuJoCo µs  ratio (10-90 %)\n";
    for (const auto& [key, libs] : r.times) {
        if (!libs.count("osclab")) continue;
        const std::vector<double>& o = libs.at("osclab");
        auto cell = [&](const char* lib) {
            if (!libs.count(lib)) return std::string("         -                         ");
            const std::vector<double>& p = libs.at(lib);
            std::vector<double> ratio;
            for (std::size_t k = 0; k < std::min(o.size(), p.size()); ++k)
                ratio.push_back(p[k] / o[k]);
            char c[96];
            std::snprintf(c, sizeof c, "%9.3f  %5.2f (%5.2f-%5.2f)   ", quantile(p, 0.5),
                          quantile(ratio, 0.5), quantile(ratio, 0.1), quantile(ratio, 0.9));
            return std::string(c);
        };
        std::snprintf(line, sizeof line, "%-29s %6d  %9.3f  ", key.first.c_str(), key.second,
                      quantile(o, 0.5));
        out << line << cell("kdl") << cell("mujoco") << "\n";
    }
    out << "(ratio = peer / osclab, the median over repetitions paired by index, and its 10-90 %\n"
           " spread: above 1 means osclab is faster; 6 joints: the kit PUMA, 7: the Franka FR3\n"
           " with MuJoCo's own import of fr3.urdf; 12, 24, 48: generated chains)\n";
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    std::vector<int> sizes = {6, 7, 12, 24, 48};
    arms()[6] = std::make_unique<Arms>(loadModelFile(defaultModelPath()));
    // 7 joints: the Franka FR3, MuJoCo loading the same URDF file osclab reads.
    arms()[7] = std::make_unique<Arms>(loadModelFile(dataDirectory() + "/models/fr3.yaml"),
                                       dataDirectory() + "/models/fr3.urdf");
    for (int n : {12, 24, 48}) arms()[n] = std::make_unique<Arms>(generatedChain(n));
    for (int n : sizes) {
        if (!agree(arm(n), std::cerr)) {
            std::cerr << "bench_peers: the libraries disagree by more than 1e-8; not timing.\n";
            return 1;
        }
    }
#define OSCLAB_REGISTER(fn) \
    for (int n : sizes) benchmark::RegisterBenchmark(#fn, fn)->Unit(benchmark::kMicrosecond)->Arg(n)
    OSCLAB_REGISTER(osclab_PoseJacobian);
    OSCLAB_REGISTER(kdl_PoseJacobian);
    OSCLAB_REGISTER(mujoco_PoseJacobian);
    OSCLAB_REGISTER(osclab_MassMatrix);
    OSCLAB_REGISTER(kdl_MassMatrix);
    OSCLAB_REGISTER(mujoco_MassMatrix);
    OSCLAB_REGISTER(osclab_FullSet);
    OSCLAB_REGISTER(osclab_FullSet_SimbodyRealize);
    OSCLAB_REGISTER(osclab_FullSet_InTheLoop);
    OSCLAB_REGISTER(osclab_FullSet_InSimbodyLoop);
    OSCLAB_REGISTER(kdl_FullSet);
    OSCLAB_REGISTER(mujoco_FullSet);
    OSCLAB_REGISTER(mujoco_FullSet_InTheLoop);
    OSCLAB_REGISTER(osclab_OpDynamicsLaw);
    OSCLAB_REGISTER(kdl_OpDynamicsLaw);
    OSCLAB_REGISTER(mujoco_OpDynamicsLaw);
#undef OSCLAB_REGISTER
    SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    printSummary(reporter, std::cout);
    benchmark::Shutdown();
    return 0;
}
