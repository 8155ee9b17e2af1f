// Orientation representations with E and E⁺, and the operational cubic spline (what `osclab plan`
// samples) under the assignment's v, a and ω limits and rules.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "Bindings.h"
#include "trajectory/CubicSpline.h"
#include "trajectory/Orientation.h"

namespace py = pybind11;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace osclab::python {

namespace {

OrientationParams params(Representation rep, const VectorXd& theta, const char* who) {
    if (theta.size() != parameterCount(rep)) {
        raiseError(std::string(who) + ": " + representationName(rep) + " has " +
                   std::to_string(parameterCount(rep)) + " parameters, got " +
                   std::to_string(theta.size()));
    }
    return theta;
}

OperationalVector operational(Representation rep, const VectorXd& x, const char* who) {
    const Eigen::Index k = 3 + parameterCount(rep);
    if (x.size() != k) {
        raiseError(std::string(who) + ": [p; theta] in " + representationName(rep) + " has " +
                   std::to_string(k) + " values, got " + std::to_string(x.size()));
    }
    for (Eigen::Index i = 0; i < k; ++i)
        if (!std::isfinite(x[i])) raiseError(std::string(who) + ": a value is not finite");
    return x;
}

py::dict sampleDict(const OperationalSample& s) {
    py::dict r;
    r["x"] = VectorXd(s.x);
    r["xdot"] = VectorXd(s.xdot);
    r["twist"] = Vector6d(s.twist);
    r["accel"] = s.accel;
    r["alpha"] = s.alpha;
    r["p"] = s.p;
    r["R"] = s.R;
    return r;
}

void bindOrientations(py::module_& m) {
    m.def(
        "representations",
        [] {
            std::vector<std::string> names;
            for (Representation r :
                 {Representation::Quaternion, Representation::EulerZYZ, Representation::EulerZXZ,
                  Representation::RollPitchYaw, Representation::RotationVector,
                  Representation::DirectionCosines, Representation::AxisAngle})
                names.push_back(representationName(r));
            return names;
        },
        "The orientation representations' names (what every `orientation` argument takes).");
    m.def(
        "to_parameters",
        [](const std::string& rep, const Eigen::Matrix3d& R) {
            return VectorXd(toParameters(parseRepresentation(rep), R));
        },
        py::arg("representation"), py::arg("R"),
        "theta of the rotation matrix R in `representation` (angles in rad; the principal "
        "values).");
    m.def(
        "to_rotation",
        [](const std::string& rep, const VectorXd& theta) {
            const Representation r = parseRepresentation(rep);
            return Eigen::Matrix3d(toRotation(r, params(r, theta, "to_rotation")));
        },
        py::arg("representation"), py::arg("theta"), "The rotation matrix of theta (rad).");
    m.def(
        "E",
        [](const std::string& rep, const VectorXd& theta) {
            const Representation r = parseRepresentation(rep);
            return MatrixXd(orientationE(r, params(r, theta, "E")));
        },
        py::arg("representation"), py::arg("theta"),
        "E_o(theta), k x 3: dtheta/dt = E_o w (the lab's g_E). Raises osclab.Error at the "
        "representation's singularity.");
    m.def(
        "Eplus",
        [](const std::string& rep, const VectorXd& theta) {
            const Representation r = parseRepresentation(rep);
            return MatrixXd(orientationEplus(r, params(r, theta, "Eplus")));
        },
        py::arg("representation"), py::arg("theta"),
        "E+_o(theta), 3 x k: w = E+_o dtheta/dt (the lab's g_Einverse).");
}

void bindSpline(py::module_& m) {
    py::class_<OperationalSpline>(
        m, "Spline",
        "The operational cubic spline from x0 to xf = [p (m); theta] in one representation "
        "(slerp for quaternions), its duration the smallest under vmax (m/s), amax (m/s^2) and "
        "wmax (rad/s) by the assignment's rules (rule 'lab' | 'exact', tie 'handout' | 'typed', "
        "alias 'typed' | 'nearest').")
        .def(py::init([](const std::string& rep, const VectorXd& x0, const VectorXd& xf,
                         double vmax, double amax, double wmax, const std::string& rule,
                         const std::string& tie, const std::string& alias, double t0) {
                 const Representation r = parseRepresentation(rep);
                 MotionLimits limits;
                 limits.vmax = vmax;
                 limits.amax = amax;
                 limits.wmax = wmax;
                 limits.rule = parseDurationRule(rule);
                 limits.tie = parseTieRule(tie);
                 limits.alias = parseAliasRule(alias);
                 return OperationalSpline(r, operational(r, x0, "Spline: x0"),
                                          operational(r, xf, "Spline: xf"), limits, t0);
             }),
             py::arg("representation"), py::arg("x0"), py::arg("xf"), py::arg("vmax") = 0.3,
             py::arg("amax") = 1.0, py::arg("wmax") = M_PI / 3, py::arg("rule") = "lab",
             py::arg("tie") = "handout", py::arg("alias") = "typed", py::arg("t0") = 0.0)
        .def_property_readonly("duration", &OperationalSpline::duration, "T (s).")
        .def_property_readonly(
            "binding", [](const OperationalSpline& s) { return bindingLimitName(s.binding()); },
            "The limit that set T: 'vmax', 'amax', 'wmax' or 'none'.")
        .def_property_readonly(
            "goal", [](const OperationalSpline& s) { return VectorXd(s.goal()); },
            "The goal the path ends at (after the tie or alias rule).")
        .def_property_readonly("rotation_angle", &OperationalSpline::rotationAngle,
                               "The geodesic angle from start to goal (rad).")
        .def(
            "evaluate",
            [](const OperationalSpline& s, double t) { return sampleDict(s.evaluate(t)); },
            py::arg("t"),
            "The desired motion at t (s): x, xdot, twist [v; w], accel (m/s^2), alpha "
            "(rad/s^2), p (m), R.")
        .def(
            "sample",
            [](const OperationalSpline& s, double rate) {
                if (!(rate > 0) || !std::isfinite(rate))
                    raiseError("sample: rate must be a finite number > 0 (Hz)");
                const int steps = static_cast<int>(std::ceil(s.duration() * rate - 1e-9));
                MatrixXd t(steps + 1, 1), p(steps + 1, 3), v(steps + 1, 3), w(steps + 1, 3),
                    a(steps + 1, 3);
                for (int i = 0; i <= steps; ++i) {
                    const double ti = std::min(s.startTime() + i / rate, s.endTime());
                    const OperationalSample x = s.evaluate(ti);
                    t(i, 0) = ti;
                    p.row(i) = x.p.transpose();
                    v.row(i) = x.twist.head<3>().transpose();
                    w.row(i) = x.twist.tail<3>().transpose();
                    a.row(i) = x.accel.transpose();
                }
                py::dict r;
                r["t"] = VectorXd(t.col(0));
                r["p"] = p;
                r["v"] = v;
                r["w"] = w;
                r["a"] = a;
                return r;
            },
            py::arg("rate") = 100.0,
            "The path sampled at `rate` Hz from start to end (what `osclab plan` prints): t (s), "
            "p, v (m/s), w (rad/s), a (m/s^2) as arrays, one row per sample.");
}

}  // namespace

void bindTrajectory(py::module_& m) {
    bindOrientations(m);
    bindSpline(m);
}

}  // namespace osclab::python
