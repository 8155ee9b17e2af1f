#include "simulation/Stepper.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

#include "simulation/CvodeStepper.h"
#include "simulation/Dopri5Stepper.h"
#include "simulation/Rk4Stepper.h"
#include "simulation/SimbodyStepper.h"

namespace osclab {

using namespace SimTK;

const std::vector<std::string>& integratorNames() {
    static const std::vector<std::string> names = {
        "rkm",        "rk3",          "rk2",       "euler",       "semi-euler2", "verlet",
        "cpodes-bdf", "cpodes-adams", "cvode-bdf", "cvode-adams", "rk4",         "dopri5"};
    return names;
}

double cvodeTolerance(double accuracy, int ny) {
    return accuracy / std::sqrt(static_cast<double>(std::max(ny, 1)));
}

namespace {

std::unique_ptr<Integrator> makeSimbodyIntegrator(const System& system, const std::string& name) {
    if (name == "rkm") return std::make_unique<RungeKuttaMersonIntegrator>(system);
    if (name == "rk3") return std::make_unique<RungeKutta3Integrator>(system);
    if (name == "rk2") return std::make_unique<RungeKutta2Integrator>(system);
    if (name == "euler") return std::make_unique<ExplicitEulerIntegrator>(system);
    if (name == "semi-euler2") return std::make_unique<SemiExplicitEuler2Integrator>(system);
    if (name == "verlet") return std::make_unique<VerletIntegrator>(system);
    if (name == "cpodes-bdf")
        return std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
    if (name == "cpodes-adams")
        return std::make_unique<CPodesIntegrator>(system, CPodes::Adams, CPodes::Functional);
    return nullptr;
}

}  // namespace

void requireIntegratorName(const std::string& name) {
    const auto& names = integratorNames();
    if (std::find(names.begin(), names.end(), name) != names.end()) return;
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown integrator '" + name + "' (expected one of: " + list +
                                ")");
}

std::unique_ptr<Stepper> makeStepper(const Plant& plant, const std::string& name, double accuracy,
                                     int ny, const SampledModel* sampled) {
    requireIntegratorName(name);
    // Simbody's integrators assert 0 < accuracy < 1; below 1e-16 no double can deliver it, and
    // the first- and second-order ones would need steps of nanoseconds below 1e-10.
    const bool low_order =
        name == "euler" || name == "semi-euler2" || name == "verlet" || name == "rk2";
    const double lowest = low_order ? 1e-10 : 1e-16;
    if (!(accuracy >= lowest && accuracy < 1)) {
        std::ostringstream msg;
        msg << "integrator " << name << "'s accuracy must be in [" << lowest << ", 1), got "
            << accuracy;
        throw std::invalid_argument(msg.str());
    }
    if (name == "rk4") return std::make_unique<Rk4Stepper>(plant, sampled);
    if (name == "dopri5") return std::make_unique<Dopri5Stepper>(plant, accuracy, sampled);
    if (name == "cvode-bdf" || name == "cvode-adams") {
        const double tol = cvodeTolerance(accuracy, ny);
        return std::make_unique<CvodeStepper>(plant.system(), name == "cvode-bdf", tol, tol);
    }
    std::unique_ptr<Integrator> integ = makeSimbodyIntegrator(plant.system(), name);
    assert(integ);  // every other name in integratorNames() is one of Simbody's
    integ->setAccuracy(accuracy);
    return std::make_unique<SimbodyStepper>(std::move(integ));
}

}  // namespace osclab
