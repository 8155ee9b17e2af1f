// osclab plan: the cubic-spline trajectory between two typed poses, as CSV on stdout.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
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
    "usage: osclab plan --from X.. --to X.. [--orientation NAME] [--vmax M/S] [--amax M/S^2]\n"
    "                   [--wmax DEG/S] [--rate HZ] [--spline lab|exact] [--tie handout|typed]\n"
    "                   [--alias typed|nearest]\n"
    "  The cubic-spline trajectory between two poses (x y z, then the orientation in NAME, angles\n"
    "  in degrees) as CSV on stdout (SI: m, m/s, rad/s, m/s^2), sampled at HZ (default 100); a\n"
    "  summary line on stderr. Limits: vmax in m/s (0.3), amax in m/s^2 (1), wmax in deg/s (60),\n"
    "  as the shell takes them. The rules are the shell's, the assignment's by default:\n"
    "  --spline the duration for wmax, the assignment's 1.5|E+ dtheta|/wmax (lab) or the path's\n"
    "  peak |w| (exact); --tie the slerp's goal sign, negated when q_f.q_i < 0 (handout) or\n"
    "  < -1e-9 (typed); --alias a 3-parameter goal as typed or its equivalent nearest the start.\n";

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
            o.limits.wmax = takeOne(argc, argv, i, a) * M_PI / 180;  // deg/s, as the shell
        } else if (a == "--rate") {
            o.rate = takeOne(argc, argv, i, a);
        } else if (a == "--spline" || a == "--tie" || a == "--alias") {
            if (i + 1 >= argc) throw UsageError(a + ": missing rule");
            try {
                const std::string rule = argv[++i];
                if (a == "--spline") o.limits.rule = parseDurationRule(rule);
                if (a == "--tie") o.limits.tie = parseTieRule(rule);
                if (a == "--alias") o.limits.alias = parseAliasRule(rule);
            } catch (const std::invalid_argument& e) {
                throw UsageError(a + ": " + e.what());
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
                 "%.3f deg); sampled peaks |v| %.4f m/s, |a| %.4f m/s^2, |w| %.4f deg/s (limits "
                 "%.4g m/s, %.4g m/s^2, %.4g deg/s)\n",
                 representationName(spline.representation()).c_str(), spline.duration(),
                 bindingLimitName(spline.binding()).c_str(),
                 durationRuleName(o.limits.rule).c_str(), spline.pathAngle() * 180 / M_PI,
                 spline.rotationAngle() * 180 / M_PI, peak_v, peak_a, peak_w * 180 / M_PI,
                 o.limits.vmax, o.limits.amax, o.limits.wmax * 180 / M_PI);
    if (spline.goalChanged()) {
        std::fprintf(stderr, "plan: note: the goal's %s by the %s rule\n",
                     spline.representation() == Representation::Quaternion
                         ? "quaternion was negated (q_f.q_i < 0)"
                         : "angles were moved to their equivalent nearest the start",
                     spline.representation() == Representation::Quaternion
                         ? ("tie " + tieRuleName(o.limits.tie)).c_str()
                         : "alias nearest");
    }
    return 0;
}

}  // namespace

int runPlan(int argc, char** argv) {
    return cli::runProgram("osclab plan", [&] { return plan(parseOptions(argc, argv)); });
}
