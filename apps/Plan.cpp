// osclab plan: the cubic-spline trajectory between two typed poses, as CSV on stdout.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "trajectory/CubicSpline.h"
#include "trajectory/PoseInput.h"

namespace {

using namespace osclab;
using cli::takeNumbers;
using cli::UsageError;

struct Options {
    std::vector<double> from, to;
    bool from_given = false, to_given = false;
    Representation rep = Representation::Quaternion;
    MotionLimits limits;
    double rate = 100.0;
};

double takeOne(int argc, char** argv, int& i, const std::string& flag) {
    const std::vector<double> v = takeNumbers(argc, argv, i, flag);
    if (v.size() != 1) throw UsageError(flag + ": expected one number");
    if (!(v[0] > 0)) throw UsageError(flag + ": must be positive, got " + std::to_string(v[0]));
    return v[0];
}

const char* kUsage =
    "usage: osclab plan --from X.. --to X.. [--orientation NAME] [--vmax V] [--amax A] [--wmax W]\n"
    "                   [--rate HZ] [--spline exact|lab]\n"
    "  The cubic-spline trajectory between two poses (x y z, then the orientation in NAME, angles\n"
    "  in degrees) as CSV on stdout, sampled at HZ (default 100); a summary line on stderr.\n"
    "  --spline: the duration rule for wmax, the path's peak |w| (exact, default) or the\n"
    "  assignment's 1.5|E+ dtheta|/wmax (lab).\n";

Options parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (cli::isHelp(a)) throw cli::HelpRequested{kUsage};
        if (a == "--from") {
            o.from = takeNumbers(argc, argv, i, a);
            o.from_given = true;
        } else if (a == "--to") {
            o.to = takeNumbers(argc, argv, i, a);
            o.to_given = true;
        } else if (a == "--orientation") {
            o.rep = cli::takeRepresentation(argc, argv, i, a);
        } else if (a == "--vmax") {
            o.limits.vmax = takeOne(argc, argv, i, a);
        } else if (a == "--amax") {
            o.limits.amax = takeOne(argc, argv, i, a);
        } else if (a == "--wmax") {
            o.limits.wmax = takeOne(argc, argv, i, a);
        } else if (a == "--rate") {
            o.rate = takeOne(argc, argv, i, a);
        } else if (a == "--spline") {
            if (i + 1 >= argc) throw UsageError("--spline: missing rule (exact or lab)");
            try {
                o.limits.rule = parseDurationRule(argv[++i]);
            } catch (const std::invalid_argument& e) {
                throw UsageError(std::string("--spline: ") + e.what());
            }
        } else {
            throw UsageError("unknown argument '" + a + "'");
        }
    }
    if (!o.from_given) throw UsageError("--from is required");
    if (!o.to_given) throw UsageError("--to is required");
    return o;
}

TypedPose pose(const Options& o, const std::vector<double>& v, const char* flag) {
    try {
        TypedPose p = parseTypedPose(o.rep, v, true);
        for (const std::string& w : p.warnings)
            std::cerr << "warning: " << flag << ": " << w << "\n";
        return p;
    } catch (const PoseInputError& e) {
        throw UsageError(std::string(flag) + ": " + e.what());
    }
}

int plan(const Options& o) {
    const TypedPose from = pose(o, o.from, "--from");
    const TypedPose to = pose(o, o.to, "--to");
    const OperationalSpline spline(from.representation, from.x, to.x, o.limits);

    std::printf("t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az\n");
    const int steps = static_cast<int>(std::ceil(spline.duration() * o.rate - 1e-9));
    Eigen::Vector4d q_prev(1, 0, 0, 0);
    double peak_v = 0, peak_a = 0, peak_w = 0;
    for (int i = 0; i <= steps; ++i) {
        const double t = std::min(i / o.rate, spline.duration());
        const OperationalSample s = spline.evaluate(t);
        Eigen::Quaterniond q(s.R);
        Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z());
        if ((i == 0 && qv[0] < 0) || (i > 0 && qv.dot(q_prev) < 0)) qv = -qv;  // continuous sign
        q_prev = qv;
        peak_v = std::max(peak_v, s.twist.head<3>().norm());
        peak_a = std::max(peak_a, s.accel.norm());
        peak_w = std::max(peak_w, s.twist.tail<3>().norm());
        const double row[17] = {t,           s.p.x(),    s.p.y(),    s.p.z(),    qv[0],
                                qv[1],       qv[2],      qv[3],      s.twist[0], s.twist[1],
                                s.twist[2],  s.twist[3], s.twist[4], s.twist[5], s.accel.x(),
                                s.accel.y(), s.accel.z()};
        for (int c = 0; c < 17; ++c) {
            const double v = row[c] == 0.0 ? 0.0 : row[c];  // no "-0"
            std::printf(c == 0 ? "%.6f" : ",%.9g", v);
        }
        std::printf("\n");
    }
    std::fprintf(stderr,
                 "plan: %s, duration %.4f s set by %s (%s rule); turns through %.3f deg (geodesic "
                 "%.3f deg); sampled peaks |v| %.4f m/s, |a| %.4f m/s^2, |w| %.4f rad/s (limits "
                 "%.4g, %.4g, %.4g)\n",
                 representationName(spline.representation()).c_str(), spline.duration(),
                 bindingLimitName(spline.binding()).c_str(),
                 durationRuleName(o.limits.rule).c_str(), spline.pathAngle() * 180 / M_PI,
                 spline.rotationAngle() * 180 / M_PI, peak_v, peak_a, peak_w, o.limits.vmax,
                 o.limits.amax, o.limits.wmax);
    return 0;
}

}  // namespace

int runPlan(int argc, char** argv) {
    try {
        return plan(parseOptions(argc, argv));
    } catch (const cli::HelpRequested& h) {
        std::cout << h.usage;
        return 0;
    } catch (const UsageError& e) {
        std::cerr << "osclab plan: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "osclab plan: internal error: " << e.what() << "\n";
        return 1;
    }
}
