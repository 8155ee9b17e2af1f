#pragma once
// Runs shared by the integrator tests (rk4, dopri5): a short operational goto on the kit PUMA,
// and the state a run reached.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "simulation/Simulation.h"
#include "support/Fixtures.h"

namespace osclab::testing {

/// A 5–6 cm operational goto from a regular pose on the kit PUMA under `integrator`.
inline std::unique_ptr<Simulation> gotoRun(const std::string& integrator, double accuracy,
                                           double servo_rate = 1000.0) {
    SimulationOptions opt;
    opt.integrator = integrator;
    opt.accuracy = accuracy;
    opt.servo_rate = servo_rate;
    auto sim = std::make_unique<Simulation>(loadModelFile(kitModelPath()), opt);
    Eigen::VectorXd q(6);
    q << 0.2, -0.6, 0.4, 0.3, 0.9, -0.2;
    sim->setConfiguration(q);
    OperationalVector goal = currentPose(sim->parameters().representation, sim->model());
    goal.head<3>() += Eigen::Vector3d(0.05, -0.03, 0.04);
    sim->setController(makeOperationalGoto(goal, true, sim->parameters(), sim->policy()));
    return sim;
}

/// The largest |ΔE − ΔW| (J) over `steps` advances of `dt` s (E = kinetic + potential, W the
/// actuators' work since the start), and in `work` the work done.
inline double worstEnergyResidual(Simulation& sim, int steps, double dt, double* work) {
    const double E0 = sim.kineticEnergy() + sim.potentialEnergy();
    const double W0 = sim.actuatorWork();
    double worst = 0;
    for (int k = 0; k < steps; ++k) {
        sim.advance(dt);
        const double r =
            (sim.kineticEnergy() + sim.potentialEnergy() - E0) - (sim.actuatorWork() - W0);
        worst = std::max(worst, std::abs(r));
    }
    *work = sim.actuatorWork() - W0;
    return worst;
}

/// (q, q̇) of the run's state.
inline Eigen::VectorXd stateOf(const Simulation& sim) {
    Eigen::VectorXd x(2 * sim.plant().dof());
    x << sim.plant().q(sim.state()), sim.plant().dq(sim.state());
    return x;
}

}  // namespace osclab::testing
