#include "simulation/JointAcceleration.h"

#include <stdexcept>
#include <string>

namespace osclab {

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
    if (!(own && factored_)) {
        llt_.compute(m.M);
        factored_ = own && llt_.info() == Eigen::Success;
    }
    if (llt_.info() != Eigen::Success) {
        throw std::runtime_error(std::string(who) +
                                 ": the joint-space inertia is not positive definite");
    }
    a = llt_.solve(rhs_);
}

OpSpaceData* JointAcceleration::modelAt(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    if (!has_data_ || q != q_data_ || dq != data_.dq) return nullptr;
    return &data_;
}

}  // namespace osclab
