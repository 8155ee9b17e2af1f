#include "simulation/JointAcceleration.h"

#include <stdexcept>
#include <string>

#include "model/Triangular.h"

namespace osclab {

void HeldJointState::load(const Plant& plant, const SimTK::State& state) {
    plant.q(state, q);
    plant.dq(state, dq);
    plant.appliedTorque(state, tau);  // the held torque, clamped when the limits are on
    W = plant.actuatorWork(state);
}

void storeJointState(const Plant& plant, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                     double W, double t, SimTK::State& state) {
    plant.setJointState(state, q, dq);
    plant.setEnergyFlow(state, W, plant.frictionWork(state));
    state.setTime(t);
}

std::string refusedByJointSpaceDynamics(const char* name, const StepperConditions& c,
                                        const std::string& sampled_reason,
                                        const std::string& friction_reason) {
    const std::string n = std::string("integrator ") + name;
    if (!c.sampled) {
        return n + " " + sampled_reason +
               ": it needs a sampled servo (servo HZ), not continuous control";
    }
    if (c.joint_limits)
        return n + " does not model the joint-limit stops: turn jlimit off or use rkm";
    if (c.friction)
        return n + " does not model friction" + friction_reason + ": turn friction off or use rkm";
    if (c.contact) {
        return n +
               " does not model contact (a scene is loaded): use rkm or cvode-bdf, or scene "
               "none";
    }
    return {};
}

JointAcceleration::JointAcceleration(const Plant& plant)
    : plant_(plant), data_(plant), q_data_(plant.dof()), llt_(plant.dof()), rhs_(plant.dof()) {}

void JointAcceleration::operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                   const Eigen::VectorXd& tau, Eigen::VectorXd& a,
                                   const char* who) {
    has_data_ = false;  // until it is whole
    factored_ = false;
    computeJointSpaceDynamics(plant_, q, dq, data_);
    q_data_ = q;
    has_data_ = true;
    ++evaluations_;
    solve(data_, tau, a, who);
}

void JointAcceleration::solve(const OpSpaceData& m, const Eigen::VectorXd& tau, Eigen::VectorXd& a,
                              const char* who) {
    rhs_ = tau - m.b - m.G;
    const bool own = &m == &data_;
    bool positive = false;
    if (rhs_.size() == 6) {
        positive = solveFixed<6>(m.M, own, L6_, a);
    } else if (rhs_.size() == 7) {
        positive = solveFixed<7>(m.M, own, L7_, a);
    } else {
        if (!(own && factored_)) {
            llt_.compute(m.M);
            factored_ = own && llt_.info() == Eigen::Success;
        }
        positive = llt_.info() == Eigen::Success;
        if (positive) a = llt_.solve(rhs_);
    }
    if (!positive) {
        throw std::runtime_error(std::string(who) +
                                 ": the joint-space inertia is not positive definite");
    }
}

template <int N>
bool JointAcceleration::solveFixed(const Eigen::MatrixXd& M, bool own,
                                   Eigen::Matrix<double, N, N>& L, Eigen::VectorXd& a) {
    if (!(own && factored_)) {
        L = M;
        positive_ = triangular::choleskyFactor(L);
        factored_ = own && positive_;
    }
    if (!positive_) return false;
    Eigen::Matrix<double, N, 1> x = rhs_;
    triangular::choleskySolve(L, x);
    a = x;
    return true;
}

OpSpaceData* JointAcceleration::modelAt(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    if (!has_data_ || q != q_data_ || dq != data_.dq) return nullptr;
    return &data_;
}

}  // namespace osclab
