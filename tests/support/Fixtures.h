#pragma once
// Shared test helpers: the shipped models, seeded random states, realized Simbody states.

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "support/CaseName.h"

namespace osclab::testing {

inline std::string kitModelPath() { return dataDirectory() + "/models/puma560.yaml"; }
inline std::string corkeModelPath() { return dataDirectory() + "/models/puma560_corke.yaml"; }
inline std::string fr3ModelPath() { return dataDirectory() + "/models/fr3.yaml"; }
inline std::string iiwaModelPath() { return dataDirectory() + "/models/iiwa14.yaml"; }
/// The kit PUMA as `osclab export-urdf` writes it: puma560.urdf and its overlay.
inline std::string kitUrdfModelPath() { return dataDirectory() + "/models/puma560_urdf.yaml"; }

/// The whole of a text file ("" when it cannot be read).
inline std::string readAll(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline double deg(double d) { return d * M_PI / 180.0; }

/// Uniform random vector in [lo, hi]^n from a seeded generator.
inline Eigen::VectorXd randomVector(std::mt19937& rng, int n, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
}

/// A configuration away from the PUMA's singularities (|sin q5| and the elbow measure large).
inline Eigen::VectorXd randomRegularQ(std::mt19937& rng) {
    Eigen::VectorXd q = randomVector(rng, 6, -1.2, 1.2);
    q[2] = std::uniform_real_distribution<double>(-0.6, 0.9)(rng);
    q[4] = std::uniform_real_distribution<double>(0.4, 1.3)(rng) *
           (std::bernoulli_distribution(0.5)(rng) ? 1 : -1);
    return q;
}

/// The state at (q, q̇) realized to `stage`.
inline SimTK::State realizedState(const Plant& plant, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& dq,
                                  SimTK::Stage stage = SimTK::Stage::Velocity) {
    SimTK::State s = plant.makeState();
    plant.setJointState(s, q, dq);
    plant.system().realize(s, stage);
    return s;
}

/// Joint accelerations from Simbody's forward dynamics with commanded torque Γ.
inline Eigen::VectorXd forwardDynamics(const Plant& plant, SimTK::State s,
                                       const Eigen::VectorXd& tau) {
    plant.setCommandedTorque(s, tau);
    plant.system().realize(s, SimTK::Stage::Acceleration);
    Eigen::VectorXd ddq(plant.dof());
    for (int i = 0; i < plant.dof(); ++i) {
        ddq[i] = plant.jointBody(i).getOneUDot(s, SimTK::MobilizerUIndex(0));
    }
    return ddq;
}

/// Calls check(d, q) for `count` seeded states within 90 % of the joint ranges (seed 23), |q̇_i| < 1
/// rad/s, with the model computed at each.
template <typename Check>
void onSeededStates(const std::string& model_path, int count, Check check) {
    const Plant plant(loadModelFile(model_path));
    OpSpaceData d(plant);
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = plant.dof();
    for (int k = 0; k < count; ++k) {
        Eigen::VectorXd q(n), dq(n);
        for (int i = 0; i < n; ++i) {
            const Joint& j = plant.model().joints[i];
            q[i] = 0.5 * (j.q_min + j.q_max) + 0.45 * (j.q_max - j.q_min) * u(rng);
            dq[i] = u(rng);
        }
        computeOperationalSpace(plant, q, dq, d);
        check(d, q);
    }
}

/// A figure for RecordProperty: three significant digits.
inline std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

/// Relative difference ‖a − b‖ / max(‖b‖, floor).
template <typename A, typename B>
double relErr(const A& a, const B& b, double floor = 1.0) {
    return (a - b).norm() / std::max(b.norm(), floor);
}

}  // namespace osclab::testing
