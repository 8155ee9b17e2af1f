// The Lab 4 study, reduced (--quick): every number its report states recomputed from the runs by
// the test's own code (tests/support/Claims.h), every run rerun from its sidecar byte for byte,
// the scripts alone with the study's settings, invariants on its tables, and the plots and views
// drawn.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "model/ModelFile.h"
#include "session/Gather.h"
#include "shell/RunScript.h"
#include "study/Lab4Study.h"
#include "study/Report.h"
#include "support/Browser.h"
#include "support/Claims.h"
#include "support/Reruns.h"

// A namespace of its own: the five study tests are compiled as one unity batch.
namespace osclab::lab4_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::Csv;

// The test's CSV reader, each file read once.
const Csv& csvAt(const fs::path& path) {
    static std::map<std::string, std::unique_ptr<Csv>> cache;
    std::unique_ptr<Csv>& c = cache[path.string()];
    if (!c) c = std::make_unique<Csv>(path);
    return *c;
}
using testing::sidecarOf;
using V4 = Eigen::Vector4d;

const StudyResult& study() {
    static const StudyResult r = [] {
        StudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("lab4_" + std::to_string(getpid()))).string();
        o.quick = true;
        std::ostringstream progress;
        StudyResult res = runLab4Study(o, progress);
        EXPECT_NE(progress.str().find("[16/16] tie_typed: done"), std::string::npos)
            << progress.str();
        return res;
    }();
    return r;
}

fs::path outDir() { return fs::path(study().report_md).parent_path(); }
fs::path runs() { return outDir() / "runs"; }

const Exp1Metrics& exp1(const std::string& c) {
    for (const Exp1Metrics& m : study().exp1)
        if (m.controller == c) return m;
    throw std::runtime_error("no run " + c);
}

// ---- the test's own computations from the gather files ------------------------------------------

V4 quat(const Csv& g, const char* prefix, std::size_t i) {  // (w x y z)
    const std::string p = prefix;
    return V4(g[p + "w"][i], g[p + "x"][i], g[p + "y"][i], g[p + "z"][i]);
}
V4 mul(const V4& a, const V4& b) {  // the Hamilton product, (w x y z)
    return V4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
V4 conj(const V4& a) { return V4(a[0], -a[1], -a[2], -a[3]); }
double angle(const V4& a, const V4& b) {  // between two rotations, rad
    return 2 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

const Eigen::Vector3d kB(.9, -.2, -.1);
const V4 kQB(.5, .5, .5, .5);
const double kReachMm = 1, kReachRad = 0.01;  // the test's own definition of "reached"

// The file of a run by its label (as the study's claims name it).
fs::path fileOf(const std::string& label, bool saturated = false) {
    if (saturated) return runs() / "torqlim" / ("exp1_" + label + ".csv");
    if (label == "track + feed-forward" || label == "track_ff")
        return runs() / "feedforward" / "exp1_track.csv";
    if (label == "ntrack + feed-forward" || label == "ntrack_ff")
        return runs() / "feedforward" / "exp1_ntrack.csv";
    return runs() / ("exp1_" + label + ".csv");
}

double peakSpeed(const Csv& g) {
    double v = 0;
    for (std::size_t i = 0; i < g.rows(); ++i)
        v = std::max(v, std::hypot(g["vx"][i], g["vy"][i], g["vz"][i]));
    return v;
}

double lineDistance(const Csv& g) {
    const Eigen::Vector3d a(g["x"][0], g["y"][0], g["z"][0]), u = (kB - a).normalized();
    double d = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        const Eigen::Vector3d p = Eigen::Vector3d(g["x"][i], g["y"][i], g["z"][i]) - a;
        d = std::max(d, (p - p.dot(u) * u).norm());
    }
    return d;
}

// The spline's window from the sidecar's planned record, and the RMS |p − p_d| inside it.
double splineRms(const fs::path& file) {
    const nlohmann::json side = sidecarOf(file);
    double t0 = 0, T = 0;
    for (const nlohmann::json& c : side["commands"])
        if (c.contains("planned")) t0 = c["planned"]["t0"], T = c["planned"]["duration"];
    EXPECT_GT(T, 0) << file;
    const Csv& g = csvAt(file);
    double se = 0;
    int n = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        if (g["t"][i] < t0 - 1e-9 || g["t"][i] > t0 + T + 1e-9) continue;
        se += std::pow(g["x"][i] - g["xd"][i], 2) + std::pow(g["y"][i] - g["yd"][i], 2) +
              std::pow(g["z"][i] - g["zd"][i], 2);
        ++n;
    }
    return std::sqrt(se / n);
}

// The decoupled loop ë + kv ė + kp e = −a_d, with a_d the central difference of the gathered
// desired velocity (the spline's is quadratic in t, so the difference is exact inside it),
// integrated by RK4 from row to row with a_d linear between them.
double predictedTrackRms() {
    const fs::path file = fileOf("track");
    const nlohmann::json side = sidecarOf(file);
    const double kp = side["op_kp"], kv = side["op_kv"];
    double t0 = 0, T = 0;
    for (const nlohmann::json& c : side["commands"])
        if (c.contains("planned")) t0 = c["planned"]["t0"], T = c["planned"]["duration"];
    const Csv& g = csvAt(file);
    const std::size_t n = g.rows();
    std::vector<Eigen::Vector3d> a(n, Eigen::Vector3d::Zero());
    for (std::size_t i = 1; i + 1 < n; ++i)
        for (int k = 0; k < 3; ++k) {
            const char* col[] = {"vdx", "vdy", "vdz"};
            a[i][k] = (g[col[k]][i + 1] - g[col[k]][i - 1]) / (g["t"][i + 1] - g["t"][i - 1]);
        }
    using S = Eigen::Matrix<double, 6, 1>;
    S y = S::Zero();
    double se = 0;
    int m = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double ti = g["t"][i], h = g["t"][i + 1] - ti;
        if (ti >= t0 - 1e-9 && ti <= t0 + T + 1e-9) {
            se += y.head<3>().squaredNorm();
            ++m;
        }
        if (ti > t0 + T) break;
        auto f = [&](double s, const S& x) {  // s in [0, 1] across the step
            S d;
            d.head<3>() = x.tail<3>();
            d.tail<3>() = -kp * x.head<3>() - kv * x.tail<3>() - ((1 - s) * a[i] + s * a[i + 1]);
            return d;
        };
        if (ti < t0 - 1e-9) continue;
        const S k1 = f(0, y), k2 = f(.5, y + h / 2 * k1), k3 = f(.5, y + h / 2 * k2),
                k4 = f(1, y + h * k3);
        y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return std::sqrt(se / m);
}

double timeToReach(const Csv& g) {
    std::size_t reached = g.rows();
    for (std::size_t i = 0; i < g.rows(); ++i) {
        const bool in =
            (Eigen::Vector3d(g["x"][i], g["y"][i], g["z"][i]) - kB).norm() < kReachMm * 1e-3 &&
            angle(quat(g, "q", i), kQB) < kReachRad;
        if (!in) reached = g.rows();
        if (in && reached == g.rows()) reached = i;
    }
    return reached < g.rows() ? g["t"][reached] - g["t"][0] : std::nan("");
}

double power(const Csv& g, std::size_t i) {
    double p = 0;
    for (int j = 1; j <= 6; ++j)
        p += g["tau" + std::to_string(j)][i] * g["dq" + std::to_string(j)][i];
    return p;
}

double signedWork(const Csv& g, bool positive) {
    const double dt = (g["t"][g.rows() - 1] - g["t"][0]) / static_cast<double>(g.rows() - 1);
    double w = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        const double p = power(g, i);
        if ((p > 0) == positive) w += p * dt;
    }
    return w;
}

std::vector<double> torqueLimits() {
    std::vector<double> l;
    for (const Joint& j : loadModelFile(defaultModelPath()).joints) l.push_back(j.torque_limit);
    return l;
}

// max_i (peak |Γ_i| / limit_i), its joint (1-based) and its peak.
struct Worst {
    double ratio = 0, peak = 0;
    int joint = 0;
};
Worst worstTorque(const Csv& g) {
    const std::vector<double> lim = torqueLimits();
    Worst w;
    for (int j = 0; j < 6; ++j) {
        double peak = 0;
        for (const double t : g["tau" + std::to_string(j + 1)]) peak = std::max(peak, std::abs(t));
        if (peak / lim[j] > w.ratio) w = {peak / lim[j], peak, j + 1};
    }
    return w;
}

double timeAtLimit(const Csv& g) {
    const std::vector<double> lim = torqueLimits();
    double t = 0;
    for (std::size_t i = 0; i + 1 < g.rows(); ++i) {
        bool at = false;
        for (int j = 0; j < 6; ++j)
            at = at || std::abs(g["tau" + std::to_string(j + 1)][i]) >= lim[j] - 1e-9;
        if (at) t += g["t"][i + 1] - g["t"][i];
    }
    return t;
}

double angleTravelled(const Csv& g) {  // ∫|ω| dt by the rows
    const double dt = (g["t"][g.rows() - 1] - g["t"][0]) / static_cast<double>(g.rows() - 1);
    double a = 0;
    for (std::size_t i = 0; i < g.rows(); ++i)
        a += std::hypot(g["wx"][i], g["wy"][i], g["wz"][i]) * dt;
    return a;
}

const double kDeg = 180 / M_PI;

// The Euler tip against the slerp taken and its mirror about the opposite axis, q0 q̄ q0 with
// q = q0 r: the same angle about −u.
std::pair<double, double> geodesicDistances() {
    const Csv &q = csvAt(runs() / "exp2_quaternion.csv"), &e = csvAt(runs() / "exp2_euler.csv");
    const V4 q0 = quat(q, "qd", 0).normalized();
    double taken = 0, other = 0;
    for (std::size_t i = 0; i < std::min(q.rows(), e.rows()); ++i) {
        const V4 t = quat(q, "qd", i).normalized();
        const V4 mirror = mul(mul(q0, conj(t)), q0);
        taken = std::max(taken, angle(quat(e, "q", i), t));
        other = std::max(other, angle(quat(e, "q", i), mirror));
    }
    return {taken, other};
}

// The assignment's duration, from its formula, for the planned start and goal in the sidecar
// (the goal after the tie rule, the start as the arm was): 1.5|Δp|/vmax, √(6|Δp|/amax),
// 1.5|E⁺(θ₀)(θ_f − θ₀)|/wmax, with the handout's E⁺ for quaternions and, for Z-Y-Z angles,
// E⁺ = [z, Rz(φ) y, Rz(φ) Ry(θ) z].
struct Planned {
    double T = 0, peak_w = 0, phi = 0;
};
Planned assignmentPlan(const fs::path& file, bool quaternion) {
    const nlohmann::json side = sidecarOf(file);
    nlohmann::json plan;
    for (const nlohmann::json& c : side["commands"])
        if (c.contains("planned")) plan = c["planned"];
    const std::vector<double> x0 = plan["start"], xf = plan["goal"];
    const double vmax = side["vmax"], amax = side["amax"], wmax = side["wmax"];
    const double dp = std::hypot(xf[0] - x0[0], xf[1] - x0[1], xf[2] - x0[2]);
    Eigen::Vector3d chord;
    Planned p;
    if (quaternion) {
        const V4 l(x0[3], x0[4], x0[5], x0[6]), f(xf[3], xf[4], xf[5], xf[6]);
        Eigen::Matrix<double, 3, 4> E;
        E << -2 * l[1], 2 * l[0], -2 * l[3], 2 * l[2], -2 * l[2], 2 * l[3], 2 * l[0], -2 * l[1],
            -2 * l[3], -2 * l[2], 2 * l[1], 2 * l[0];
        chord = E * (f - l);
        p.phi = angle(l, f);
    } else {
        const double phi = x0[3], th = x0[4];
        Eigen::Matrix3d E;
        E.col(0) = Eigen::Vector3d::UnitZ();
        E.col(1) = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
        E.col(2) = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
        chord = E * Eigen::Vector3d(xf[3] - x0[3], xf[4] - x0[4], xf[5] - x0[5]);
    }
    p.T = std::max({1.5 * dp / vmax, std::sqrt(6 * dp / amax), 1.5 * chord.norm() / wmax});
    if (quaternion) {
        p.peak_w = 1.5 * p.phi / p.T;  // slerp: ṡ peaks at 1.5/T, the angle is φ s
    } else {  // Z-Y-Z: max over τ of 6τ(1−τ)|E⁺(θ(s)) Δθ| / T, sampled
        for (int i = 0; i <= 4000; ++i) {
            const double tau = i / 4000.0, s = tau * tau * (3 - 2 * tau);
            const double phi = x0[3] + s * (xf[3] - x0[3]), th = x0[4] + s * (xf[4] - x0[4]);
            Eigen::Matrix3d E;
            E.col(0) = Eigen::Vector3d::UnitZ();
            E.col(1) = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
            E.col(2) = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
            const double w =
                6 * tau * (1 - tau) *
                (E * Eigen::Vector3d(xf[3] - x0[3], xf[4] - x0[4], xf[5] - x0[5])).norm() / p.T;
            p.peak_w = std::max(p.peak_w, w);
        }
    }
    return p;
}

// The labels of the five and of the pair as the claims name them.
std::string labelOf(const std::string& id_part) {
    if (id_part == "track_ff") return "track + feed-forward";
    if (id_part == "ntrack_ff") return "ntrack + feed-forward";
    return id_part;
}

// Every claim of the report, recomputed.
std::vector<testing::ClaimChecker> checkers() {
    using M = std::smatch;
    auto csv = [](const std::string& label, bool sat = false) -> const Csv& {
        return csvAt(fileOf(label, sat));
    };
    const std::string run =
        "(ngoto|goto|ntrack|track|xtrack|ntrack \\+ feed-forward|track \\+ "
        "feed-forward)";
    return {
        {"param\\.vmax", [](const M&) { return sidecarOf(fileOf("goto"))["vmax"].get<double>(); }},
        {"param\\.torque_limit\\.(\\d)",
         [](const M& m) { return torqueLimits()[std::stoul(m[1]) - 1]; }},
        {"def\\.reach_mm", [](const M&) { return kReachMm; }},
        {"def\\.reach_rad", [](const M&) { return kReachRad; }},
        {"def\\.tie_threshold", [](const M&) { return 1e-9; }},
        {"exp1\\." + run + "\\.peak_v", [=](const M& m) { return peakSpeed(csv(m[1])); }},
        {"exp1\\." + run + "\\.line_mm", [=](const M& m) { return lineDistance(csv(m[1])) * 1e3; }},
        {"exp1\\.ngoto\\.over_vmax",
         [=](const M&) { return 100 * (peakSpeed(csv("ngoto")) / 0.3 - 1); }},
        {"exp1\\.(track|ntrack|track_ff|ntrack_ff)\\.rms_mm",
         [](const M& m) { return splineRms(fileOf(labelOf(m[1]))) * 1e3; }, 1e-3},
        {"exp1\\.track\\.predicted_rms_mm", [](const M&) { return predictedTrackRms() * 1e3; },
         0.02},
        {"exp1\\.ratio\\.decoupling",
         [](const M&) { return splineRms(fileOf("ntrack")) / splineRms(fileOf("track")); }, 1e-3},
        {"exp1\\.ratio\\.feedforward",
         [](const M&) { return splineRms(fileOf("track")) / splineRms(fileOf("track_ff")); }, 1e-3},
        {"exp1\\.ratio\\.both",
         [](const M&) { return splineRms(fileOf("ntrack")) / splineRms(fileOf("track_ff")); },
         1e-3},
        {"exp1\\.share\\.(decoupling|feedforward)",
         [](const M& m) {
             const double nt = splineRms(fileOf("ntrack")), tr = splineRms(fileOf("track")),
                          ff = splineRms(fileOf("track_ff"));
             return 100 * std::log(m[1] == "decoupling" ? nt / tr : tr / ff) / std::log(nt / ff);
         },
         1e-3},
        {"exp1\\." + run + "\\.time_to_reach", [=](const M& m) { return timeToReach(csv(m[1])); }},
        {"exp1\\." + run + "\\.net_work",
         [=](const M& m) {
             const Csv& g = csv(m[1]);
             return g["work"][g.rows() - 1] - g["work"][0];
         }},
        {"exp1\\.goto\\.positive_work", [=](const M&) { return signedWork(csv("goto"), true); },
         1e-9},
        {"exp1\\.goto\\.negative_work", [=](const M&) { return signedWork(csv("goto"), false); },
         1e-9},
        {"exp1\\.goto\\.friction_work",
         [=](const M&) {
             const Csv& g = csv("goto");
             return g["fwork"][g.rows() - 1] - g["fwork"][0];
         }},
        {"exp1\\.max_residual",
         [=](const M&) {
             double r = 0;
             for (const char* c : {"ngoto", "goto", "ntrack", "track", "xtrack"})
                 for (const double e : csv(c)["ebal"]) r = std::max(r, std::abs(e));
             return r;
         }},
        {"exp1\\." + run + "\\.worst_torque_percent",
         [=](const M& m) { return 100 * worstTorque(csv(m[1])).ratio; }},
        {"exp1\\." + run + "\\.worst_torque_joint",
         [=](const M& m) { return static_cast<double>(worstTorque(csv(m[1])).joint); }},
        {"exp1\\." + run + "\\.worst_torque_Nm",
         [=](const M& m) { return worstTorque(csv(m[1])).peak; }},
        {"exp1\\.torque\\.over",
         [=](const M&) {
             int n = 0;
             for (const char* c :
                  {"ngoto", "goto", "ntrack", "track", "xtrack", "track_ff", "ntrack_ff"})
                 n += worstTorque(csv(labelOf(c))).ratio > 1;
             return static_cast<double>(n);
         }},
        {"exp1\\.torque\\.runs", [](const M&) { return 7.0; }},
        {"sat\\.(\\w+)\\.time_at_limit", [=](const M& m) { return timeAtLimit(csv(m[1], true)); }},
        {"sat\\.(\\w+)\\.time_to_reach", [=](const M& m) { return timeToReach(csv(m[1], true)); }},
        {"sat\\.(\\w+)\\.peak_v", [=](const M& m) { return peakSpeed(csv(m[1], true)); }},
        {"sat\\.(\\w+)\\.line_mm", [=](const M& m) { return lineDistance(csv(m[1], true)) * 1e3; }},
        {"exp2\\.geodesic_deg",
         [](const M&) {
             const Csv& q = csvAt(runs() / "exp2_quaternion.csv");
             return angle(quat(q, "qd", 0), quat(q, "qd", q.rows() - 1)) * kDeg;
         }},
        {"exp2\\.q_dot",
         [](const M&) {
             const nlohmann::json side = sidecarOf(runs() / "exp2_quaternion.csv");
             for (const nlohmann::json& c : side["commands"])
                 if (c.contains("planned")) return c["planned"]["q_dot"].get<double>();
             return std::nan("");
         }},
        {"exp2\\.axis\\.([xyz])",
         [](const M& m) {
             // From the desired path: the axis of q̄0 q(t) a quarter of the way, in the base
             // frame (R0 u).
             const Csv& q = csvAt(runs() / "exp2_quaternion.csv");
             const V4 q0 = quat(q, "qd", 0).normalized(), r = mul(conj(q0), quat(q, "qd", 100));
             const Eigen::Vector3d u = r.tail<3>().normalized() * (r[0] < 0 ? -1 : 1);
             const Eigen::Vector3d w =
                 Eigen::Quaterniond(q0[0], q0[1], q0[2], q0[3]).toRotationMatrix() * u;
             return w[m.str(1) == "x" ? 0 : m.str(1) == "y" ? 1 : 2];
         },
         1e-3},
        {"exp2\\.other_sign_rows",
         [](const M&) {
             const Csv &a = csvAt(runs() / "exp2_quaternion.csv"),
                       &b = csvAt(runs() / "half_turn" / "exp2_other_sign.csv");
             double n = 0;
             for (std::size_t i = 0; i < std::min(a.rows(), b.rows()); ++i)
                 n += quat(a, "qd", i) != quat(b, "qd", i);
             return n;
         }},
        {"exp2\\.rows",
         [](const M&) {
             return static_cast<double>(
                 std::min(csvAt(runs() / "exp2_quaternion.csv").rows(),
                          csvAt(runs() / "half_turn" / "exp2_other_sign.csv").rows()));
         }},
        {"exp2\\.tie_typed_deg",
         [](const M&) {
             const Csv &a = csvAt(runs() / "exp2_quaternion.csv"),
                       &b = csvAt(runs() / "half_turn" / "exp2_quaternion.csv");
             double d = 0;
             for (std::size_t i = 0; i < std::min(a.rows(), b.rows()); ++i)
                 d = std::max(d, angle(quat(a, "qd", i), quat(b, "qd", i)));
             return d * kDeg;
         },
         1e-4},
        {"exp2\\.(euler|quaternion)\\.angle_deg",
         [](const M& m) {
             return angleTravelled(csvAt(runs() / ("exp2_" + m.str(1) + ".csv"))) * kDeg;
         }},
        {"exp2\\.euler\\.angle_ratio",
         [](const M&) {
             return angleTravelled(csvAt(runs() / "exp2_euler.csv")) /
                    angleTravelled(csvAt(runs() / "exp2_quaternion.csv"));
         }},
        {"exp2\\.to_taken_deg", [](const M&) { return geodesicDistances().first * kDeg; }, 1e-3},
        {"exp2\\.to_other_deg", [](const M&) { return geodesicDistances().second * kDeg; }, 1e-3},
        {"exp2\\.(euler|quaternion)\\.duration",
         [](const M& m) {
             return assignmentPlan(runs() / ("exp2_" + m.str(1) + ".csv"), m[1] == "quaternion").T;
         },
         1e-6},
        {"exp2\\.(euler|quaternion)\\.planned_peak_w",
         [](const M& m) {
             return assignmentPlan(runs() / ("exp2_" + m.str(1) + ".csv"), m[1] == "quaternion")
                 .peak_w;
         },
         1e-4},
        {"exp2\\.quaternion\\.over_wmax",
         [](const M&) {
             return assignmentPlan(runs() / "exp2_quaternion.csv", true).peak_w /
                    sidecarOf(runs() / "exp2_quaternion.csv")["wmax"].get<double>();
         },
         1e-4},
        {"exp2\\.exact_duration",
         [](const M&) {
             const Planned p = assignmentPlan(runs() / "exp2_quaternion.csv", true);
             return 1.5 * p.phi / sidecarOf(runs() / "exp2_quaternion.csv")["wmax"].get<double>();
         },
         1e-6},
    };
}

// ---- the tests ------------------------------------------------------------------------------

TEST(Lab4Study, EveryClaimOfTheReportIsRecomputedFromTheRuns) {
    testing::checkClaims(outDir(), checkers(),
                         {"PUMA 560", "Lab 4", "lab4", "Experiment 1", "experiment 1",
                          "Experiment 2", "experiment 2", "3-D", "Z-Y-Z"});
}

// The check itself fails where it must: a report whose sentence states a number its claim does
// not hold (the runs give another), and one with a number no claim records.
TEST(Lab4Study, TheClaimsCheckFailsOnAWrongOrAnUnrecordedNumber) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("claims_" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "claims.json") << R"([{"id": "x.peak", "value": 0.3, "format": "%.4g",
                                              "text": "0.3"}])";
    const std::vector<testing::ClaimChecker> peak = {
        {"x\\.peak", [](const std::smatch&) { return 0.3254; }}};
    std::ofstream(dir / "report.md") << "# T\n\nIt peaks at 0.3 m/s.\n";
    EXPECT_NONFATAL_FAILURE(testing::checkClaims(dir, peak, {}), "the runs give 0.3254");
    std::ofstream(dir / "report.md") << "# T\n\nIt peaks at 0.3 m/s in 4.5 s.\n";
    const std::vector<testing::ClaimChecker> right = {
        {"x\\.peak", [](const std::smatch&) { return 0.3; }}};
    EXPECT_NONFATAL_FAILURE(testing::checkClaims(dir, right, {}),
                            "a number no claim records: '4.5'");
    std::ofstream(dir / "report.md") << "# T\n\nIt peaks at 0.3 m/s in `wait 4.5`.\n";
    testing::checkClaims(dir, right, {});  // a command as typed is not a claim
}

TEST(Lab4Study, EveryRunIsRerunByteForByteFromItsSidecar) {
    EXPECT_EQ(testing::expectEveryRunReruns(runs()), 16);
}

// Every script run alone has the settings of the study's run (lab4/settings.osc): the same
// sidecar settings but the integrator's accuracy, which --quick lowers (and the study's runs
// state). So a script alone at the shell's default accuracy gives the full study's row.
TEST(Lab4Study, EachScriptAloneHasTheStudysSettings) {
    const fs::path scripts = fs::path(dataDirectory()) / "experiments";
    const RobotModel model = loadModelFile(defaultModelPath());
    for (const auto& [script, gather] : std::vector<std::pair<std::string, std::string>>{
             {"exp1_ngoto.osc", "exp1_ngoto.csv"},
             {"exp1_xtrack.osc", "exp1_xtrack.csv"},
             {"torqlim/exp1_goto.osc", "torqlim/exp1_goto.csv"},
             {"feedforward/exp1_track.osc", "feedforward/exp1_track.csv"},
             {"exp2_euler.osc", "exp2_euler.csv"},
             {"half_turn/tie_typed.osc", "half_turn/exp2_quaternion.csv"}}) {
        RunOptions opt;
        opt.setup_only = true;
        opt.out_dir = ::testing::TempDir();
        const RunOutcome r = runScript(model, (scripts / script).string(), opt);
        ASSERT_TRUE(r.ok()) << script << ": " << r.describe();
        nlohmann::json alone = nlohmann::json::parse(r.shell->settingsText());
        nlohmann::json ran = sidecarOf(runs() / gather);
        EXPECT_EQ(alone["accuracy"], 1e-6) << script;  // the shell's default
        EXPECT_EQ(ran["accuracy"], 1e-5) << script;    // --quick
        for (nlohmann::json* j : {&alone, &ran})
            for (const char* key : {"accuracy", "gather", "commands", "modes", "mode_at_start"})
                j->erase(key);
        EXPECT_EQ(alone.dump(1), ran.dump(1)) << script;
    }
}

TEST(Lab4Study, EveryRunCompletesAndReachesB) {
    ASSERT_EQ(study().exp1.size(), 7u);
    ASSERT_EQ(study().exp2.size(), 2u);
    for (const Exp1Metrics& m : study().exp1) {
        EXPECT_TRUE(m.ok) << m.controller << ": " << m.error;
        EXPECT_LT(m.final_position_error, 1e-3) << m.controller;
        EXPECT_LT(m.final_orientation_error, 0.01) << m.controller;
        EXPECT_FALSE(std::isnan(m.time_to_reach)) << m.controller;
    }
    for (const Exp2Metrics& m : study().exp2) EXPECT_TRUE(m.ok) << m.notation << ": " << m.error;
    EXPECT_EQ(exp1("xtrack").mode, "jtrack");  // labelled with the mode it ran under
    EXPECT_TRUE(exp1("track + feed-forward").feedforward);
    EXPECT_FALSE(exp1("track").feedforward);
}

// The assignment's law: track's error is the decoupled loop's lag behind a_d (predicted to 2 %
// from the gather file by the test's own integration), ntrack's far larger, and the
// feed-forward removes track's lag.
TEST(Lab4Study, TheGapBetweenTrackAndNtrackIsAttributed) {
    const double track = splineRms(fileOf("track")), ntrack = splineRms(fileOf("ntrack"));
    EXPECT_NEAR(study().track_predicted_rms, track, 0.02 * track);
    EXPECT_NEAR(predictedTrackRms(), track, 0.02 * track);
    EXPECT_GT(ntrack / track, 10);
    EXPECT_GT(track / splineRms(fileOf("track_ff")), 10);
    EXPECT_NEAR(exp1("track").rms_error, track, 1e-12);
}

TEST(Lab4Study, DynamicControllersKeepTheLimits) {
    const MotionLimits lim;
    for (const char* c : {"goto", "track"}) {
        EXPECT_NEAR(exp1(c).peak_v, lim.vmax, 0.02 * lim.vmax) << c;
    }
    EXPECT_LE(exp1("track").peak_a, lim.amax * 1.001);
}

// The half-turn: the handout's rule negated q_f because the rounding residue was negative (the
// desired path's midpoint along q_i − q_f as typed), the other typed sign gave the same path,
// and `tie typed` the other geodesic. The Euler run keeps −180° as typed.
TEST(Lab4Study, TheHalfTurnIsDecidedAsTheHandoutsRuleSays) {
    const HalfTurn& h = study().half_turn;
    EXPECT_LT(std::abs(h.q_dot), 1e-15);
    EXPECT_EQ(h.negated, h.q_dot < 0);
    const Csv& q = csvAt(runs() / "exp2_quaternion.csv");
    const V4 qi = quat(q, "qd", 0).normalized(), qf(.5, .5, -.5, .5);
    double mid_t = 0;
    const nlohmann::json side = sidecarOf(runs() / "exp2_quaternion.csv");
    for (const nlohmann::json& c : side["commands"])
        if (c.contains("planned"))
            mid_t = c["planned"]["t0"].get<double>() + c["planned"]["duration"].get<double>() / 2;
    std::size_t mid = 0;
    while (q["t"][mid] < mid_t) ++mid;
    const V4 expected = (qi + (h.negated ? -qf : qf)).normalized();
    EXPECT_GT(std::abs(quat(q, "qd", mid).normalized().dot(expected)), 1 - 1e-3);
    EXPECT_EQ(h.other_sign_rows, 0);
    EXPECT_GT(h.tie_typed, 3.0);  // about the opposite axis: nearly π apart mid-way
    EXPECT_NEAR(std::max(h.to_taken, h.to_other), M_PI, 0.05);
    const nlohmann::json euler = sidecarOf(runs() / "exp2_euler.csv");
    for (const nlohmann::json& c : euler["commands"])
        if (c.contains("planned")) {
            EXPECT_DOUBLE_EQ(c["planned"]["goal"][5].get<double>(), -M_PI);
        }
}

// Separate, plain code: peak speed and final position from the gather CSV's columns, and the
// written tables hold those numbers.
TEST(Lab4Study, TableNumbersRecomputedFromTheCsvMatch) {
    for (const char* c : {"ngoto", "goto", "ntrack", "track", "xtrack"}) {
        const Csv& g = csvAt(fileOf(c));
        EXPECT_NEAR(exp1(c).peak_v, peakSpeed(g), 1e-12) << c;
        const std::size_t n = g.rows() - 1;
        EXPECT_NEAR(exp1(c).final_position_error,
                    std::hypot(g["x"][n] - .9, g["y"][n] + .2, g["z"][n] + .1), 1e-12)
            << c;
    }
    const std::string motion = report::readFile(outDir() / "exp1_motion.csv");
    EXPECT_NE(motion.find("ngoto," + report::fmt(exp1("ngoto").time_to_reach) + "," +
                          report::fmt(exp1("ngoto").peak_v)),
              std::string::npos)
        << motion;
    const std::string tracking = report::readFile(outDir() / "exp1_tracking.csv");
    EXPECT_NE(tracking.find("RMS |p - p_d| over the spline (m)"), std::string::npos);
    EXPECT_NE(tracking.find("xtrack (ran as jtrack),"), std::string::npos) << tracking;
    EXPECT_NE(tracking.find("goto,(no spline)"), std::string::npos) << tracking;
    // The planned duration, not the last sampled row's: 5.123 s for track.
    EXPECT_NE(tracking.find("track," + report::fmt(exp1("track").spline_duration)),
              std::string::npos);
    EXPECT_NEAR(exp1("track").spline_duration, 1.5 * std::sqrt(1.05) / 0.3, 1e-6);  // |A − B|
    // No table of the study is as wide as the old one (20 columns).
    for (const char* t : {"exp1_motion.csv", "exp1_tracking.csv", "exp1_energy.csv"}) {
        const std::string text = report::readFile(outDir() / t);
        const std::string header = text.substr(0, text.find('\n'));
        EXPECT_LE(std::count(header.begin(), header.end(), ',') + 1, 9) << t;
    }
}

// The parameters table opens the report, from the sidecars: every run's value, the runs that
// differ (torque limits, feed-forward, the tie rule) named with their counts, and sources.
TEST(Lab4Study, TheReportOpensWithItsParameters) {
    const std::string md = report::readFile(study().report_md);
    const std::size_t table = md.find("| parameter | value | source |");
    ASSERT_NE(table, std::string::npos);
    EXPECT_LT(table, md.find("## Experiment 1"));
    for (const char* row :
         {"| operational kp | 400 1/s^2 | the kit's default |",
          "| vmax | 0.3 m/s | osclab's default (the handout's g_dxmax has no value) |",
          "| wmax | 60 deg/s (1.047 rad/s) |", "| integrator accuracy | 1e-05 |",
          "| torque limits (torqlim) | off (11 runs); on (5 runs) |",
          "| feed-forward a_d | off (14 runs); on (2 runs) | osclab's option where on |",
          "| spline duration rule | lab | the assignment's rule |",
          "| slerp tie rule | handout (15 runs); typed (1 runs) |",
          "| servo rate | 1000 Hz | the course's 1 kHz servo |"})
        EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md.substr(table, 3000);
}

TEST(Lab4Study, PlotsAreValidAndReportsComplete) {
    EXPECT_EQ(study().plots.size(), 20u);  // 10 figures × PNG and SVG
    for (const std::string& p : study().plots) {
        ASSERT_TRUE(fs::exists(p)) << p;
        EXPECT_GT(fs::file_size(p), 5000u) << p;
    }
    const std::string html = report::readFile(study().report_html);
    EXPECT_EQ(html.find("<img"), std::string::npos);  // self-contained: inline SVG only
    std::size_t svgs = 0;
    for (std::size_t at = html.find("<svg"); at != std::string::npos;
         at = html.find("<svg", at + 1))
        ++svgs;
    EXPECT_EQ(svgs, 10u);
    EXPECT_EQ(html.find('`'), std::string::npos);
    EXPECT_NE(html.find("<code>"), std::string::npos);
    // A run has one colour in the figures and in the 3-D view: xtrack's (the fifth) in both.
    EXPECT_EQ(view::runColors()[4], "#9467bd");
    EXPECT_NE(report::readFile(outDir() / "plots" / "exp1_speed.svg").find("rgb(148, 103, 189)"),
              std::string::npos);
    const std::size_t xtrack = html.find("\"label\":\"xtrack (ran as jtrack)\"");
    ASSERT_NE(xtrack, std::string::npos);
    const std::size_t run_start = html.rfind("{\"color\":", xtrack);
    EXPECT_EQ(html.substr(run_start, 18), "{\"color\":\"#9467bd\"");
}

// Energy with its signs: the arm descends from A to B, so the net actuator work is negative (the
// change of potential energy, the same for every controller since all end at rest at B); the
// positive and negative parts add up to it; friction is off; the balance closes.
TEST(Lab4Study, EnergyIsReportedWithItsSigns) {
    for (const Exp1Metrics& m : study().exp1) {
        EXPECT_LT(m.net_work, -50) << m.controller;
        EXPECT_NEAR(m.net_work, exp1("track").net_work, 0.1) << m.controller;
        EXPECT_GE(m.positive_work, 0) << m.controller;
        EXPECT_LE(m.negative_work, 0) << m.controller;
        EXPECT_NEAR(m.positive_work + m.negative_work, m.net_work,
                    0.02 * (m.positive_work - m.negative_work))
            << m.controller;
        EXPECT_EQ(m.friction_work, 0.0) << m.controller;
        EXPECT_LT(m.energy_residual, 1e-6) << m.controller;
    }
}

// Experiment 1 with the actuators saturating: every run still reaches B, no applied torque
// exceeds its limit (read back from the gather files), and only ngoto, whose ideal command
// exceeds joint 6's limit, spends time at a limit.
TEST(Lab4Study, SaturatingActuatorsStayWithinTheirLimits) {
    ASSERT_EQ(study().exp1_saturated.size(), 5u);
    const std::vector<double> limits = torqueLimits();
    for (std::size_t k = 0; k < 5; ++k) {
        const Exp1Metrics& m = study().exp1_saturated[k];
        ASSERT_TRUE(m.ok) << m.controller << ": " << m.error;
        EXPECT_LT(m.final_position_error, 1e-3) << m.controller;
        const GatherFile g(fileOf(m.controller, true).string());
        for (const GatherRow& r : g.rows())
            for (std::size_t j = 0; j < 6; ++j)
                ASSERT_LE(std::abs(r.tau[static_cast<Eigen::Index>(j)]), limits[j] + 1e-9)
                    << m.controller << " joint " << j + 1 << " t " << r.t;
        EXPECT_EQ(study().time_at_limit[k] > 0, m.controller == "ngoto") << m.controller;
    }
}

// A copy of data/experiments, edited.
fs::path copyOfData(const std::string& name) {
    const fs::path data = fs::path(::testing::TempDir()) / (name + std::to_string(getpid()));
    fs::remove_all(data);
    fs::create_directories(data);
    fs::copy(fs::path(dataDirectory()) / "models", data / "models", fs::copy_options::recursive);
    fs::copy(fs::path(dataDirectory()) / "experiments", data / "experiments",
             fs::copy_options::recursive);
    return data;
}

void edit(const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = report::readFile(file);
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    std::ofstream(file) << text;
}

TEST(Lab4Study, AFailedRunIsReportedAndTheOthersComplete) {
    // The experiment-1 motions fail at their first line.
    const fs::path data = copyOfData("lab4_data_");
    for (const auto& e : fs::directory_iterator(data / "experiments" / "lab4"))
        if (e.path().filename().string().rfind("exp1_", 0) == 0)
            edit(e.path(), "orientation quaternion", "goto 1 2 3");
    setenv("OSCLAB_DATA", data.c_str(), 1);
    StudyOptions o;
    o.out_dir = (data / "out").string();
    o.quick = true;
    std::ostringstream progress;
    const StudyResult r = runLab4Study(o, progress);
    unsetenv("OSCLAB_DATA");
    for (const Exp1Metrics& m : r.exp1) {
        EXPECT_FALSE(m.ok);
        EXPECT_NE(m.error.find(": goto:"), std::string::npos) << m.error;
    }
    for (const Exp2Metrics& m : r.exp2) EXPECT_TRUE(m.ok) << m.error;
    EXPECT_NE(progress.str().find("[1/16] exp1_ngoto: FAILED"), std::string::npos)
        << progress.str();
    EXPECT_NE(report::readFile(data / "out" / "exp1_motion.md").find("FAILED"), std::string::npos);
    const std::string md = report::readFile(r.report_md);
    EXPECT_NE(md.find("Not every run of experiment 1 completed"), std::string::npos);
    EXPECT_NE(md.find("What decides the half-turn"), std::string::npos);
}

// --scripts runs edited copies of the experiment scripts: here goto's motion lowers vmax to
// 0.15 m/s and every run waits 4 s; the study's goto peaks at the edited limit, not the 0.3.
TEST(Lab4Study, RunsStudentsEditedScripts) {
    const fs::path data = copyOfData("lab4_scripts_");
    const fs::path scripts = data / "experiments";
    edit(scripts / "lab4" / "exp1_goto.osc", "orientation quaternion",
         "vmax 0.15\norientation quaternion");
    for (const auto& e : fs::directory_iterator(scripts / "lab4"))
        edit(e.path(), "wait 20", "wait 4");
    StudyOptions o;
    o.out_dir = (data / "out").string();
    o.quick = true;
    o.scripts_dir = scripts.string();
    std::ostringstream progress;
    const StudyResult r = runLab4Study(o, progress);
    for (const Exp1Metrics& m : r.exp1) {
        ASSERT_TRUE(m.ok) << m.controller << ": " << m.error;
        if (m.controller == "goto") {
            EXPECT_NEAR(m.peak_v, 0.15, 0.005);
        }
        if (m.controller == "track") {
            EXPECT_NEAR(m.peak_v, 0.3, 0.01);  // unedited
        }
    }
}

// The report's 3-D views, drawn by a real browser with the frame at t = 1 s pinned.
TEST(Lab4Study, ReportViewsDrawInABrowser) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html, "Experiment 1 in 3-D",
                                    2);
}

}  // namespace
}  // namespace osclab::lab4_study_tests
