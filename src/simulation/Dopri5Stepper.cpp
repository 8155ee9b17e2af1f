#include "simulation/Dopri5Stepper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace osclab {

namespace {

// Dormand and Prince's tableau (Hairer, Nørsett and Wanner, Table II.5.2): the stages' a_sj,
// the fifth-order weights b (the last row of a: FSAL) and e = b − b̂, b̂ the fourth-order ones.
constexpr double kA[7][6] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 5, 0, 0, 0, 0, 0},
    {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
    {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
constexpr double kE[7] = {71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
                          -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

constexpr double kSafety = 0.9, kShrink = 0.2, kGrow = 10.0;
constexpr double kMinStep = 1e-12;  // s
constexpr long kMaxSteps = 100000;  // per advance (one servo period)

// The next step over this one for an error norm err (1: at the tolerance; ∞ or NaN: a trial
// state that was not finite): 0.9·err^(−1/5), kept within [0.2, 10].
double stepFactor(double err) {
    if (!std::isfinite(err)) return kShrink;
    if (!(err > 0)) return kGrow;
    return std::clamp(kSafety * std::pow(err, -0.2), kShrink, kGrow);
}

}  // namespace

Dopri5Stepper::Dopri5Stepper(const Plant& plant, double accuracy, const SampledModel* sampled)
    : plant_(plant), accuracy_(accuracy), sampled_(sampled), acceleration_(plant), y_(plant.dof()) {
    const int n = plant.dof();
    for (Eigen::VectorXd* v : {&q1_, &dq1_, &qs_, &vs_, &eq_, &ev_}) v->resize(n);
    for (int k = 0; k < 7; ++k) {
        kq_[k].resize(n);
        kv_[k].resize(n);
    }
}

std::string Dopri5Stepper::unsupported(const StepperConditions& c) const {
    return refusedByJointSpaceDynamics("dopri5", c, "holds the servo's torque over its steps", "");
}

void Dopri5Stepper::initialize(const SimTK::State& state) {
    state_ = state;
    fsal_ = false;
}

IntegratorStatistics Dopri5Stepper::statistics() const {
    IntegratorStatistics st;
    st.steps = steps_;
    st.evaluations = acceleration_.evaluations() + reused_;
    st.error_test_failures = rejected_;
    return st;
}

double Dopri5Stepper::attempt(double h) {
    for (int s = 1; s < 7; ++s) {
        qs_ = y_.q;
        vs_ = y_.dq;
        for (int j = 0; j < s; ++j) {
            if (kA[s][j] == 0) continue;
            qs_ += (h * kA[s][j]) * kq_[j];
            vs_ += (h * kA[s][j]) * kv_[j];
        }
        kq_[s] = vs_;
        acceleration_(qs_, vs_, y_.tau, kv_[s], "dopri5");
    }
    q1_ = qs_;  // the last stage is at the fifth-order solution
    dq1_ = vs_;
    double dW = 0;
    for (int j = 0; j < 6; ++j) dW += kA[6][j] * y_.tau.dot(kq_[j]);
    W1_ = y_.W + h * dW;
    eq_.setZero();
    ev_.setZero();
    for (int j = 0; j < 7; ++j) {
        if (kE[j] == 0) continue;
        eq_ += (h * kE[j]) * kq_[j];
        ev_ += (h * kE[j]) * kv_[j];
    }
    return errorNorm();
}

double Dopri5Stepper::errorNorm() const {
    if (!q1_.allFinite() || !dq1_.allFinite()) return std::numeric_limits<double>::infinity();
    double sum = 0;
    for (Eigen::Index i = 0; i < y_.q.size(); ++i) {
        const double sq = accuracy_ * (1 + std::max(std::abs(y_.q[i]), std::abs(q1_[i])));
        const double sv = accuracy_ * (1 + std::max(std::abs(y_.dq[i]), std::abs(dq1_[i])));
        sum += (eq_[i] / sq) * (eq_[i] / sq) + (ev_[i] / sv) * (ev_[i] / sv);
    }
    return std::sqrt(sum / static_cast<double>(2 * y_.q.size()));
}

void Dopri5Stepper::writeBack(double t) { storeJointState(plant_, y_.q, y_.dq, y_.W, t, state_); }

void Dopri5Stepper::advanceTo(double t, double) {
    double time = state_.getTime();
    if (!(t > time)) {
        std::ostringstream msg;
        msg << "Dopri5Stepper::advanceTo: expected t > " << time << ", got " << t;
        throw std::invalid_argument(msg.str());
    }
    y_.load(plant_, state_);
    if (!y_.tau.allFinite()) throw std::runtime_error("dopri5: the held torque is not finite");
    if (!fsal_) {
        kq_[0] = y_.dq;
        const OpSpaceData* at_start = sampled_ ? sampled_->modelAt(state_) : nullptr;
        if (at_start) {
            acceleration_.solve(*at_start, y_.tau, kv_[0], "dopri5");
            ++reused_;
        } else {
            acceleration_(y_.q, y_.dq, y_.tau, kv_[0], "dopri5");
        }
    }
    if (!(h_ > 0)) h_ = t - time;
    long taken = 0;
    bool rejected = false;
    while (time < t) {
        const bool last = h_ >= (1 - 1e-9) * (t - time);  // no sliver of a step left
        const double h = last ? t - time : h_;
        const double err = attempt(h);
        if (!(err <= 1)) {  // rejected (a NaN error too: the trial state was not finite)
            ++rejected_;
            rejected = true;
            h_ = h * std::min(stepFactor(err), 1.0);
            if (h_ < kMinStep) {
                writeBack(time);
                std::ostringstream msg;
                msg << "dopri5: the step size fell below " << kMinStep << " s at accuracy "
                    << accuracy_ << " (the motion is too fast or stiff for it: loosen the accuracy "
                    << "or raise the servo rate)";
                throw std::runtime_error(msg.str());
            }
            continue;
        }
        y_.q.swap(q1_);
        y_.dq.swap(dq1_);
        y_.W = W1_;
        time = last ? t : time + h;
        kq_[0].swap(kq_[6]);  // first same as last
        kv_[0].swap(kv_[6]);
        ++steps_;
        const double grow = stepFactor(err);
        const double next = h * (rejected ? std::min(grow, 1.0) : grow);  // no growth after one
        // A step cut short by the tick keeps the longer proposal it did not try.
        h_ = std::min(1.0, last && h < h_ ? std::max(h_, next) : next);
        rejected = false;
        if (++taken % kWatchSteps == 0) {
            writeBack(time);
            watch(state_);
        }
        if (taken > kMaxSteps && time < t) {
            writeBack(time);
            std::ostringstream msg;
            msg << "dopri5: more than " << kMaxSteps << " steps to reach t = " << t << " s";
            throw std::runtime_error(msg.str());
        }
    }
    fsal_ = true;
    writeBack(t);
}

}  // namespace osclab
