#include "contact/ForceSensor.h"

#include <cmath>
#include <sstream>

namespace osclab {

std::string SensorModel::text() const {
    if (ideal()) return "ideal";
    std::ostringstream out;
    out.precision(17);
    const char* sep = "";
    if (noise_force != 0 || noise_moment != 0) {
        out << "noise " << noise_force << " " << noise_moment;
        sep = " ";
    }
    if (!bias.isZero()) {
        out << sep << "bias " << bias.x() << " " << bias.y() << " " << bias.z();
        sep = " ";
    }
    if (cutoff != 0) {
        out << sep << "lowpass " << cutoff;
        sep = " ";
    }
    out << sep << "seed " << seed;
    return out.str();
}

void ForceSensor::reset(const Wrench& w) {
    rng_.seed(model_.seed);
    normal_.reset();
    y_ = w;
    y_.head<3>() += model_.bias;
}

const ForceSensor::Wrench& ForceSensor::sample(const Wrench& w, double T) {
    Wrench raw = w;
    raw.head<3>() += model_.bias;
    if (model_.noise_force != 0 || model_.noise_moment != 0) {
        for (int i = 0; i < 6; ++i)
            raw[i] += (i < 3 ? model_.noise_force : model_.noise_moment) * normal_(rng_);
    }
    if (model_.cutoff > 0) {
        const double alpha = 1.0 - std::exp(-2.0 * M_PI * model_.cutoff * T);
        y_ += alpha * (raw - y_);
    } else {
        y_ = raw;
    }
    return y_;
}

}  // namespace osclab
