// No memory is allocated per servo tick after start-up: neither by the control law nor by the
// simulation loop. Counted by replacing the global operator new in this test program.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <vector>

#include "control/MotionForce.h"
#include "model/ModelPerturbation.h"
#include "simulation/Simulation.h"
#include "support/Fixtures.h"

// Every heap allocation goes through glibc's malloc family (operator new, Eigen's aligned
// allocations, Simbody's containers): this program interposes them and counts.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
    ++g_allocations;
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
    ++g_allocations;
    return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
    ++g_allocations;
    return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
    ++g_allocations;
    return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
    ++g_allocations;
    return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
    ++g_allocations;
    *out = __libc_memalign(alignment, n);
    return *out ? 0 : 12;  // ENOMEM
}
}

namespace osclab::testing {
namespace {

// A track through the lab's experiment-1 region, sampled at 1 kHz.
std::unique_ptr<Simulation> trackingSimulation(const std::string& integrator, bool sampled) {
    SimulationOptions o;
    o.integrator = integrator;
    o.sampled = sampled;
    auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), o);
    Eigen::VectorXd q(6);
    q << deg(10.8), deg(-32.2), deg(23.5), deg(-10.5), deg(82.3), deg(-1.6);
    sim->setConfiguration(q);
    const OperationalVector x0 = currentPose(sim->parameters().representation, sim->model());
    OperationalVector goal = x0;
    goal.head<3>() += Eigen::Vector3d(0.1, -0.1, -0.1);
    const OperationalSpline spline(sim->parameters().representation, x0, goal,
                                   sim->parameters().limits, sim->time());
    sim->setController(makeOperationalTrack(spline, true, sim->parameters(), sim->policy()));
    return sim;
}

TEST(Allocations, ControlLawAllocatesNothingPerTick) {
    const Plant plant(loadModelFile(kitModelPath()));
    OpSpaceData d(plant);
    Eigen::VectorXd q(6), tau(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    const SimTK::State s = realizedState(plant, q, Eigen::VectorXd::Constant(6, 0.3));
    ControlParameters params;
    computeOperationalSpace(plant, s, d);
    const OperationalVector x0 = currentPose(params.representation, d);
    OperationalVector goal = x0;
    goal.head<3>() += Eigen::Vector3d(0.1, 0.0, -0.05);
    const OperationalSpline spline(params.representation, x0, goal, params.limits, 0.0);
    const Eigen::VectorXd q_goal = q + Eigen::VectorXd::Constant(6, 0.2);
    const JointSpline joint_spline(q, q_goal, Eigen::VectorXd::Constant(6, params.dqmax),
                                   Eigen::VectorXd::Constant(6, params.ddqmax), 0.0);
    const auto policy = std::make_shared<LabFallbackPolicy>();
    std::vector<std::unique_ptr<Controller>> controllers;
    controllers.push_back(makeFloat(6));
    for (const bool dynamic : {false, true}) {
        controllers.push_back(makeJointHold(q_goal, dynamic, params));
        controllers.push_back(makeJointGoto(q_goal, dynamic, params));
        controllers.push_back(makeJointTrack(joint_spline, dynamic, params));
        controllers.push_back(makeOperationalHold(goal, dynamic, params, policy));
        controllers.push_back(makeOperationalGoto(goal, dynamic, params, policy));
        controllers.push_back(makeOperationalTrack(spline, dynamic, params, policy));
    }
    for (const auto& policy_k : std::initializer_list<std::shared_ptr<const OpDynamicsPolicy>>{
             std::make_shared<NoFallbackPolicy>(), std::make_shared<DampedLambdaPolicy>(1.0)}) {
        controllers.push_back(makeOperationalTrack(spline, true, params, policy_k));
    }
    const SingularityReport sr = computeSingularities(d, params.sbound);
    const ControlInput in{0.5, d, q, sr};

    long before = g_allocations.load();
    for (int k = 0; k < 100; ++k) computeOperationalSpace(plant, s, d);
    EXPECT_EQ(g_allocations.load() - before, 0) << "computeOperationalSpace, 100 calls";
    before = g_allocations.load();
    for (int k = 0; k < 100; ++k) computeSingularities(d, params.sbound);
    EXPECT_EQ(g_allocations.load() - before, 0) << "computeSingularities, 100 calls";
    Command out{tau, false};
    for (const auto& c : controllers) {
        ControllerWorkspace ws;
        c->command(in, ws, out);  // warm-up: sizes the workspace
        before = g_allocations.load();
        for (int k = 0; k < 100; ++k) c->command(in, ws, out);
        EXPECT_EQ(g_allocations.load() - before, 0)
            << modeName(c->mode()) << " Controller::command, 100 calls";
        EXPECT_TRUE(out.tau.allFinite()) << modeName(c->mode());
    }
}

// A redundant arm: the operational modes add the posture task in the null space under every
// projector, for pose and position tasks and the task hierarchy (position, orientation, posture);
// nothing is allocated per tick after the first.
TEST(Allocations, NullSpaceTorqueAllocatesNothingPerTick) {
    const Plant plant(loadModelFile(fr3ModelPath()));
    OpSpaceData d(plant);
    Eigen::VectorXd q(7), tau(7);
    q << 0.1, -0.6, 0.1, -2.2, 0.1, 1.6, 0.7;
    const SimTK::State s = realizedState(plant, q, Eigen::VectorXd::Constant(7, 0.3));
    computeOperationalSpace(plant, s, d);
    ControlParameters params;
    params.posture.q_posture = q + Eigen::VectorXd::Constant(7, 0.1);
    const OperationalVector goal = currentPose(params.representation, d);
    const auto policy = std::make_shared<LabFallbackPolicy>();
    std::vector<std::unique_ptr<Controller>> controllers;
    for (const NullSpacePolicy ns :
         {NullSpacePolicy::Dynamic, NullSpacePolicy::Kinematic, NullSpacePolicy::None}) {
        params.null_space = ns;
        for (const TaskSpace task : {TaskSpace::Pose, TaskSpace::Position, TaskSpace::Hierarchy}) {
            params.task = task;
            for (const bool dynamic : {false, true})
                controllers.push_back(makeOperationalHold(goal, dynamic, params, policy));
        }
    }
    const SingularityReport sr = computeSingularities(d, params.sbound);
    const ControlInput in{0.5, d, q, sr};
    Command out{tau, false};
    for (const auto& c : controllers) {
        ControllerWorkspace ws;
        c->command(in, ws, out);  // warm-up: sizes the workspace (the null-space scratch)
        const long before = g_allocations.load();
        for (int k = 0; k < 100; ++k) c->command(in, ws, out);
        EXPECT_EQ(g_allocations.load() - before, 0) << modeName(c->mode()) << ", 100 calls";
        EXPECT_TRUE(out.tau.allFinite());
    }
}

// The force task over each motion law, in each of its phases (approach, contact, release), under
// the unified law and both impedances, dynamic and not: its memory update and its command
// allocate nothing per tick.
TEST(Allocations, ForceTaskAllocatesNothingPerTick) {
    const Plant plant(loadModelFile(kitModelPath()));
    OpSpaceData d(plant);
    Eigen::VectorXd q(6), tau(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    computeOperationalSpace(plant, q, Eigen::VectorXd::Constant(6, 0.1), d);
    ControlParameters params;
    const OperationalVector x0 = currentPose(params.representation, d);
    OperationalVector goal = x0;
    goal.head<3>() += Eigen::Vector3d(0.1, 0.0, 0.0);
    const OperationalSpline spline(params.representation, x0, goal, params.limits, 0.0);
    const auto policy = std::make_shared<LabFallbackPolicy>();
    const SingularityReport sr = computeSingularities(d, params.sbound);
    Vector6d wrench = Vector6d::Zero();
    wrench[2] = 8.0;  // the table pushing up on the tool
    int checked = 0;
    // each law, and Khatib's over several force and moment axes (faxes)
    std::vector<std::pair<ForceLaw, bool>> laws;
    for (const ForceLaw law : allForceLaws()) laws.emplace_back(law, false);
    laws.emplace_back(ForceLaw::Unified, true);
    for (const auto& [law, axes] : laws) {
        for (const bool dynamic : {false, true}) {
            if (law == ForceLaw::ImpedanceShaped && !dynamic) continue;  // refused
            for (const bool track : {false, true}) {
                ForceTask task;
                task.law = law;
                task.axes.on = axes;
                task.axes.force = {true, false, true};
                task.axes.moment = {true, true, false};
                task.axes.force_other = Eigen::Vector3d(5, 0, 0);
                std::unique_ptr<Controller> motion =
                    track ? makeOperationalTrack(spline, dynamic, params, policy)
                          : makeOperationalHold(x0, dynamic, params, policy);
                const auto c = makeMotionForce(std::move(motion), task, params);
                for (const ContactPhase phase :
                     {ContactPhase::Approach, ContactPhase::Contact, ContactPhase::Release}) {
                    ControllerMemory memory;
                    memory.phase = phase;
                    memory.direction = task.direction;
                    memory.p_contact = d.p_WT;
                    const ControlInput in{0.5, d, q, sr, &wrench, &memory};
                    ControllerWorkspace ws;
                    Command out{tau, false};
                    c->command(in, ws, out);  // warm-up
                    ControllerMemory next = memory;
                    const long before = g_allocations.load();
                    for (int k = 0; k < 100; ++k) {
                        c->updateMemory(in, 1e-3, next);
                        c->command(in, ws, out);
                    }
                    EXPECT_EQ(g_allocations.load() - before, 0)
                        << "force law " << static_cast<int>(law) << (axes ? " faxes" : "")
                        << (dynamic ? " dynamic" : "") << (track ? " track" : " hold") << " phase "
                        << static_cast<int>(phase);
                    EXPECT_TRUE(out.tau.allFinite());
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 66);
}

// Simbody's own calls allocate: every realization to Acceleration (inside its tree forward
// dynamics), and every step of its Runge-Kutta integrators. What one realization costs:
long allocationsPerRealization(const Plant& plant, SimTK::Stage stage) {
    Eigen::VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    SimTK::State s = realizedState(plant, q, Eigen::VectorXd::Constant(6, 0.3), stage);
    const long before = g_allocations.load();
    for (int k = 0; k < 10; ++k) {
        s.updU()[0] += 1e-3;  // invalidates Velocity and above
        plant.system().realize(s, stage);
    }
    return (g_allocations.load() - before) / 10;
}

// The CVODE loop is osclab's own (servo sample, restart, right-hand side): every allocation in it
// must be one of Simbody's realizations, none of osclab's.
TEST(Allocations, SimulationLoopAllocatesOnlyInsideSimbody) {
    const auto sim = trackingSimulation("cvode-adams", true);
    const long per_acceleration =
        allocationsPerRealization(sim->plant(), SimTK::Stage::Acceleration);
    const long per_velocity = allocationsPerRealization(sim->plant(), SimTK::Stage::Velocity);
    RecordProperty("allocations_per_realize_acceleration", std::to_string(per_acceleration));
    RecordProperty("allocations_per_realize_velocity", std::to_string(per_velocity));
    EXPECT_EQ(per_velocity, 0);
    sim->advance(0.05);  // start-up
    const long evals_before = sim->integratorStatistics().evaluations;
    const long before = g_allocations.load();
    sim->advance(0.1);  // 100 servo ticks
    const long n = g_allocations.load() - before;
    const long evaluations = sim->integratorStatistics().evaluations - evals_before;
    RecordProperty("cvode_allocations_in_100_ticks", std::to_string(n));
    EXPECT_EQ(n, per_acceleration * evaluations)
        << n << " allocations, " << evaluations << " evaluations at " << per_acceleration;

    // rk4 steps the State itself: nothing at all is allocated per tick.
    const auto rk4 = trackingSimulation("rk4", true);
    rk4->advance(0.05);
    const long rk4_before = g_allocations.load();
    rk4->advance(0.1);
    EXPECT_EQ(g_allocations.load() - rk4_before, 0) << "rk4, 100 ticks";
    // nor with a computation delay: the commands in flight are copied into a ring
    rk4->setServoDelay(3);
    rk4->advance(0.05);
    const long delayed_before = g_allocations.load();
    rk4->advance(0.1);
    EXPECT_EQ(g_allocations.load() - delayed_before, 0) << "rk4, servo delay 3, 100 ticks";

    // dopri5 neither, with the controller computing from a model of its own (the robustness
    // study's cases: a perturbed model beside the plant).
    const auto dopri5 = trackingSimulation("dopri5", true);
    const RobotModel perturbed =
        withPerturbedLink(loadModelFile(kitModelPath()), 2, LinkProperty::Mass, 1.1);
    dopri5->setControllerModel(&perturbed);
    dopri5->advance(0.05);
    const long dopri5_before = g_allocations.load();
    dopri5->advance(0.1);
    EXPECT_EQ(g_allocations.load() - dopri5_before, 0) << "dopri5, 100 ticks";
    EXPECT_GE(dopri5->integratorStatistics().steps, 150);

    // Simbody's Runge-Kutta-Merson and its TimeStepper allocate at every step besides.
    const auto rkm = trackingSimulation("rkm", true);
    rkm->advance(0.05);
    const long rkm_before = g_allocations.load();
    rkm->advance(0.1);
    RecordProperty("rkm_allocations_in_100_ticks",
                   std::to_string(g_allocations.load() - rkm_before));
}

}  // namespace
}  // namespace osclab::testing
