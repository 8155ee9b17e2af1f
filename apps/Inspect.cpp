// osclab inspect: every model quantity at one state (q, q̇, q̈), as text or one JSON object.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "model/Inspection.h"
#include "model/ModelFile.h"
#include "model/Plant.h"
#include "model/Singularity.h"
#include "trajectory/Orientation.h"

namespace {

using namespace osclab;
using cli::takeNumbers;
using cli::UsageError;

struct Options {
    cli::ModelChoice model;
    std::vector<double> q, dq, ddq;
    bool q_given = false;
    bool deg = false;
    bool json = false;
    double sbound = kDefaultSbound;
    bool orientation_given = false;
    Representation orientation = Representation::Quaternion;
};

const char* kUsage =
    "usage: osclab inspect --q Q1..Qn [--dq ..] [--ddq ..] [--model FILE] [--base LINK]\n"
    "                      [--tip LINK] [--deg] [--json] [--sbound S] [--orientation NAME]\n"
    "  Kinematics, joint-space dynamics and the operational-space model at one state: tip pose,\n"
    "  J, Jdot*qdot, M, G, b, tau = M ddq + b + G, friction, Lambda, mu, p, singularity measures.\n"
    "  --deg: q, dq, ddq in degrees (default rad); --orientation: theta, E and E+ of the tip's\n"
    "  orientation in that representation (quaternion, euler-zyz, euler-zxz, rpy, rotvec, dcm).\n";

Options parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (cli::isHelp(a)) throw cli::HelpRequested{std::string(kUsage) + cli::kModelFlags};
        if (o.model.take(argc, argv, i)) continue;
        if (a == "--q") {
            o.q = takeNumbers(argc, argv, i, a);
            o.q_given = true;
        } else if (a == "--dq") {
            o.dq = takeNumbers(argc, argv, i, a);
        } else if (a == "--ddq") {
            o.ddq = takeNumbers(argc, argv, i, a);
        } else if (a == "--sbound") {
            const std::vector<double> v = takeNumbers(argc, argv, i, a);
            if (v.size() != 1 || v[0] < 0) throw UsageError("--sbound: expected one number >= 0");
            o.sbound = v[0];
        } else if (a == "--orientation") {
            o.orientation = cli::takeRepresentation(argc, argv, i, a);
            if (o.orientation == Representation::AxisAngle) {
                throw UsageError(
                    "--orientation: axis-angle is an input form only (it has no E); use rotvec "
                    "or quaternion");
            }
            o.orientation_given = true;
        } else if (a == "--deg") {
            o.deg = true;
        } else if (a == "--json") {
            o.json = true;
        } else {
            throw UsageError("unknown argument '" + a + "'");
        }
    }
    if (!o.q_given) throw UsageError("--q is required");
    return o;
}

Eigen::VectorXd toJointVector(const std::vector<double>& v, int n, const char* flag, double scale,
                              bool required) {
    if (v.empty() && !required) return Eigen::VectorXd::Zero(n);
    if (static_cast<int>(v.size()) != n) {
        throw UsageError(std::string(flag) + ": expected " + std::to_string(n) +
                         " numbers (one per joint), got " + std::to_string(v.size()));
    }
    Eigen::VectorXd out(n);
    for (int i = 0; i < n; ++i) out[i] = v[i] * scale;
    return out;
}

// ---- output ---------------------------------------------------------------------------------

std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

template <typename Derived>
std::string jsonVector(const Eigen::MatrixBase<Derived>& v) {
    std::string s = "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
    return s + "]";
}

template <typename Derived>
std::string jsonMatrix(const Eigen::MatrixBase<Derived>& m) {
    std::string s = "[";
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        s += (r ? ", " : "") + jsonVector(m.row(r).transpose());
    }
    return s + "]";
}

// Text output for people: rounding noise below 1e-12 of the matrix's scale prints as 0 (the JSON
// keeps every digit).
template <typename Derived>
void printMatrix(std::ostream& out, const std::string& title, const Eigen::MatrixBase<Derived>& m) {
    out << title << "\n";
    const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        out << " ";
        for (Eigen::Index c = 0; c < m.cols(); ++c) {
            const double v = std::abs(m(r, c)) < 1e-12 * scale ? 0.0 : m(r, c);
            char buf[32];
            std::snprintf(buf, sizeof buf, " %12.6g", v);
            out << buf;
        }
        out << "\n";
    }
}

template <typename Derived>
void printVector(std::ostream& out, const std::string& title, const Eigen::MatrixBase<Derived>& v) {
    printMatrix(out, title, v.transpose());
}

// With --orientation: θ of R_WT in that representation, E_o (θ̇ = E_o ω, k×3; none at a
// singularity of the representation) and E⁺_o (ω = E⁺_o θ̇, 3×k): the lab's g_E, g_Einverse.
// q, dq, ddq echoed as typed (no degree round trip); zero where not given.
Eigen::VectorXd typed(const std::vector<double>& v, int n) {
    return v.empty() ? Eigen::VectorXd::Zero(n)
                     : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), n));
}

// ["wrist", "elbow"]
std::string jsonNames(const std::vector<std::string>& names) {
    std::string s = "[";
    for (const std::string& n : names) s += (s.size() > 1 ? ", \"" : "\"") + n + "\"";
    return s + "]";
}

int inspect(const Options& o) {
    RobotModel model = o.model.load();
    for (const std::string& w : model.warnings) std::cerr << "warning: " << w << "\n";
    const int n = model.dof();
    const double angle = o.deg ? M_PI / 180.0 : 1.0;
    const Eigen::VectorXd q = toJointVector(o.q, n, "--q", angle, true);
    const Eigen::VectorXd dq = toJointVector(o.dq, n, "--dq", angle, false);
    const Eigen::VectorXd ddq = toJointVector(o.ddq, n, "--ddq", angle, false);

    const Plant plant(std::move(model));
    const Inspection d = osclab::inspect(plant, q, dq, ddq, o.sbound);
    const SingularityReport& sing = d.singularity;
    const Eigen::VectorXd& tau = d.tau;
    const Eigen::VectorXd& friction = d.friction;
    const Eigen::Vector4d& quat_wxyz = d.quaternion;
    const Eigen::VectorXd q_typed = typed(o.q, n), dq_typed = typed(o.dq, n),
                          ddq_typed = typed(o.ddq, n);

    const OrientationReport orient = orientationReport(o.orientation, d.rotation);
    const OrientationParams& theta = orient.theta;
    const OrientationE& E = orient.E;
    const OrientationEplus& Eplus = orient.Eplus;
    const std::string& E_singular = orient.E_singular;

    if (o.json) {
        const std::string names = jsonNames(sing.names());
        std::cout << "{\"q\": " << jsonVector(q_typed) << ", \"dq\": " << jsonVector(dq_typed)
                  << ", \"ddq\": " << jsonVector(ddq_typed)
                  << ", \"position\": " << jsonVector(d.position)
                  << ", \"rotation\": " << jsonMatrix(d.rotation)
                  << ", \"quaternion\": " << jsonVector(quat_wxyz) << ", \"J\": " << jsonMatrix(d.J)
                  << ", \"Jdot_qdot\": " << jsonVector(d.Jdot_qdot)
                  << ", \"M\": " << jsonMatrix(d.M) << ", \"G\": " << jsonVector(d.G)
                  << ", \"b\": " << jsonVector(d.b) << ", \"tau\": " << jsonVector(tau)
                  << ", \"friction\": " << jsonVector(friction)
                  << ", \"Lambda\": " << jsonMatrix(d.Lambda) << ", \"mu\": " << jsonVector(d.mu)
                  << ", \"p\": " << jsonVector(d.p) << ", \"sigma_min\": " << num(sing.sigma_min)
                  << ", \"condition\": " << num(sing.condition) << ", \"singularities\": " << names
                  << ", \"singular\": " << (sing.singular() ? "true" : "false");
        if (o.orientation_given) {
            std::cout << ", \"orientation\": \"" << representationName(o.orientation)
                      << "\", \"theta\": " << jsonVector(theta)
                      << ", \"E\": " << (E_singular.empty() ? jsonMatrix(E) : "null")
                      << ", \"Eplus\": " << jsonMatrix(Eplus);
        }
        std::cout << "}\n";
        return 0;
    }

    std::ostream& out = std::cout;
    const std::string au = o.deg ? "deg" : "rad";
    out << "model: " << plant.model().name << " (" << plant.model().source_file << ")\n";
    printVector(out, "q (" + au + ")", q_typed);
    printVector(out, "dq (" + au + "/s)", dq_typed);
    printVector(out, "ddq (" + au + "/s^2)", ddq_typed);
    printVector(out, "tip position p_WT (m, base frame)", d.position);
    printMatrix(out, "tip rotation R_WT", d.rotation);
    printVector(out, "tip quaternion (w, x, y, z)", quat_wxyz);
    printMatrix(out, "J (6 x n; rows vx vy vz [m/s per rad/s], wx wy wz [rad/s per rad/s])", d.J);
    printVector(out, "Jdot*qdot (m/s^2, rad/s^2)", d.Jdot_qdot);
    printMatrix(out, "M (kg m^2, includes reflected motor inertia)", d.M);
    printVector(out, "G (N m, balances gravity)", d.G);
    printVector(out, "b (N m, Coriolis and centrifugal)", d.b);
    printVector(out, "tau = M ddq + b + G (N m)", tau);
    printVector(out, "friction at dq (N m, link side)", friction);
    printMatrix(out, "Lambda (operational-space inertia)", d.Lambda);
    printVector(out, "mu (N, N m)", d.mu);
    printVector(out, "p (N, N m)", d.p);
    if (o.orientation_given) {
        const std::string name = representationName(o.orientation);
        printVector(out, "orientation " + name + ": theta (rad; unitless for quaternion and dcm)",
                    theta);
        if (E_singular.empty()) {
            printMatrix(out, "E_o (" + name + "): dtheta/dt = E_o w", E);
        } else {
            out << "E_o (" << name << "): none here: " << E_singular << "\n";
        }
        printMatrix(out, "E+_o (" + name + "): w = E+_o dtheta/dt", Eplus);
    }
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "sigma_min(J) = %.6g   condition(J) = %.6g\n"
                  "singularity measures (threshold %.3g): wrist %.4g  elbow %.4g  head %.4g\n",
                  sing.sigma_min, sing.condition, sing.sbound, sing.wrist, sing.elbow, sing.head);
    out << buf;
    out << "singular: " << (sing.singular() ? "yes" : "no");
    for (const std::string& s : sing.names()) out << " " << s;
    out << "\n";
    return 0;
}

}  // namespace

int runInspect(int argc, char** argv) {
    return cli::runProgram("osclab inspect", [&] { return inspect(parseOptions(argc, argv)); });
}
