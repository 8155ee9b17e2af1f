#pragma once
// The wrist force/torque sensor: what the controller reads of the contact (docs/contact.md).
// Ideal by default (the true contact wrench in the sensor's frame). Its model, each part
// optional, applied at every servo tick k (period T) and held until the next (sample and hold):
//   raw_k   = w_k + b + n_k,    n_k ~ N(0, σ²) per axis (σ_f for forces, σ_m for moments), seeded
//   y_k     = y_{k−1} + α (raw_k − y_{k−1}),   α = 1 − exp(−2π f_c T)   (first-order low-pass)
// with w_k the true wrench [force; moment] in the sensor frame and b a constant force bias.
// Pure: no Simbody.

#include <Eigen/Core>
#include <random>
#include <string>

namespace osclab {

struct SensorModel {
    double noise_force = 0.0;                        ///< σ_f, N: [0, 100]
    double noise_moment = 0.0;                       ///< σ_m, N·m: [0, 10]
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< b, N, sensor frame: each in [−100, 100]
    double cutoff = 0.0;                             ///< f_c, Hz (0: no low-pass): [0, 1e5]
    unsigned seed = 1;                               ///< the noise's seed
    bool ideal() const {
        return noise_force == 0 && noise_moment == 0 && bias.isZero() && cutoff == 0;
    }
    /// The shell's words: "ideal", or "noise 0.1 0.01 bias 0 0 0.5 lowpass 200 seed 7".
    std::string text() const;
};

class ForceSensor {
  public:
    using Wrench = Eigen::Matrix<double, 6, 1>;
    explicit ForceSensor(SensorModel model = {}) : model_(model), rng_(model.seed) {}
    const SensorModel& model() const { return model_; }
    /// Starts over: the filter at `w` (the wrench now) and the noise from its seed.
    void reset(const Wrench& w);
    /// One tick of period T (s) with the true wrench `w`: the reading held until the next.
    const Wrench& sample(const Wrench& w, double T);
    const Wrench& reading() const { return y_; }

  private:
    SensorModel model_;
    std::mt19937 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    Wrench y_ = Wrench::Zero();
};

}  // namespace osclab
