#include "study/ForceStudy.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <ostream>
#include <sstream>

#include "contact/ContactLaw.h"
#include "control/ForceStability.h"
#include "model/ModelFile.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "simulation/Simulation.h"
#include "study/Report.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace force {

constexpr double kForce = 10.0;   // N, the press
constexpr double kRadius = 0.01;  // m, the scenes' tool sphere
// The PUMA's press: 4 cm above the table (its top at z = 0.1), the tool pointing down; the
// slide 20 cm along y on the table.
const Pose kAbove = Pose::with({0.6, 0.1, 0.15}, Orientation::quaternion(0, 1, 0, 0));
const Pose kSlideEnd = Pose::with({0.6, -0.1, 0.11}, Orientation::quaternion(0, 1, 0, 0));
// The FR3 on the tilted plane (data/scenes/tilted.yaml): its normal n = (0, sin 15°, cos 15°),
// the tool's z along −n (a turn of 165° about x), the slide 20 cm along x, in the plane.
const Vector3d kTiltNormal(0.0, std::sin(15 * M_PI / 180), std::cos(15 * M_PI / 180));
const Orientation kTiltTool =
    Orientation::quaternion(std::cos(82.5 * M_PI / 180), std::sin(82.5 * M_PI / 180), 0, 0);
const Vector3d kTiltStart = Vector3d(0.42, 0.0, 0.3) + (kRadius + 0.02) * kTiltNormal;
const Vector3d kTiltEnd = Vector3d(0.62, 0.0, 0.3) + kRadius * kTiltNormal;

// The FR3 in the corner of data/scenes/corner.yaml: the tool pointing down touching the block's
// face x = 0.55, 2 cm above the table, then the slide 20 cm along the edge (−y).
const Orientation kDown = Orientation::quaternion(0, 1, 0, 0);
const Vector3d kCornerStart(0.55 - kRadius, 0.1, 0.1 + kRadius + 0.02);
const Vector3d kCornerEnd(0.55 - kRadius, -0.1, 0.1 + kRadius);

std::string sceneText(double stiffness) {
    std::ostringstream s;
    s.precision(17);
    s << "# The table of data/scenes/table.yaml with the stiffness " << stiffness << " Pa.\n"
      << "name: table\ntool: {radius: " << kRadius << ", stiffness: 2e11}\nsurfaces:\n"
      << "  - {name: table, type: table, height: 0.1, stiffness: " << stiffness
      << ", dissipation: 0.5, mu_static: 0.4, mu_dynamic: 0.3, mu_viscous: 0.0}\n";
    return s.str();
}

// The kit PUMA at rest at `pose` with `scene` loaded, the lab's settings (ideal actuators, its
// gains and limits), the force task on.
std::unique_ptr<Session> puma(const std::string& scene, const Pose& pose, const study::Options& o,
                              double accuracy) {
    auto s = std::make_unique<Session>(loadModelFile(dataDirectory() + "/models/puma560.yaml"));
    s->setTorqueLimits(false);
    s->setElbow(2);
    s->setX(pose);
    s->setScene(scene);
    s->setIntegrator(o.integrator.empty() ? "rkm" : o.integrator,
                     o.accuracy > 0 ? o.accuracy : accuracy);
    s->setForceControl(true);
    s->setDesiredForce(kForce);
    return s;
}

// Runs `body` with the session gathered to `path` at `rate`; "" or the error that stopped it
// (the file whole up to there). A file the disk does not take (SessionFailure) is thrown on.
std::string gathered(Session& s, const fs::path& path, double rate,
                     const std::function<void()>& body) {
    Recorder rec(s, path.string(), rate, true);
    s.attach(rec);
    std::string error;
    try {
        body();
    } catch (const SessionFailure&) {
        s.detach(rec);
        throw;  // the disk took no more: the study stops, its files whole
    } catch (const SimulationError& e) {
        error = e.what();
    } catch (const SessionError& e) {
        error = e.what();
    }
    s.detach(rec);
    return error;
}

}  // namespace force

using namespace force;

std::string decadeName(double v) {
    char b[16];
    std::snprintf(b, sizeof b, "1e%d", static_cast<int>(std::lround(std::log10(v))));
    return b;
}

const std::vector<std::string>& forceLaws() {
    static const std::vector<std::string> v = {
        "unified", "direct", "nonunified", "nonunified-matched", "impedance", "impedance-matched"};
    return v;
}

double massAlongNormal(const Session& s) {
    return 1.0 / s.simulation().model().Lambda_inv(2, 2);  // d = −z: 1 / dᵀ Λ⁻¹ d
}

CpodesFailures cpodesFailures(const std::string& printed, std::string& rest) {
    const std::string tag = "[CPODES ERROR]";
    CpodesFailures f;
    rest.clear();
    std::istringstream lines(printed);
    bool inside = false;
    for (std::string line; std::getline(lines, line);) {
        const auto b = line.find_first_not_of(" \t");
        if (line.rfind(tag, 0) == 0) {  // a block: the tag, its lines, a blank line
            inside = true;
            ++f.count;
            continue;
        }
        if (inside) {
            if (b == std::string::npos) {
                inside = false;
            } else if (f.count == 1 && f.first.size() < 200) {
                f.first += (f.first.empty() ? "" : " ") + line.substr(b);
            }
            continue;
        }
        if (b != std::string::npos || !rest.empty()) rest += line + "\n";
    }
    return f;
}

const std::vector<MapConfiguration>& mapConfigurations() {
    // The study's press (7.07 kg along d), and the arm reaching nearer its base, its
    // mass along d other, pressing 20 N (a stiffer contact: Hertz's k_e grows with F^(1/3)).
    static const std::vector<MapConfiguration> v = {{"press", {0.6, 0.1, 0}, 10.0},
                                                    {"reach", {0.35, 0.3, 0}, 20.0}};
    return v;
}

std::vector<double> mapStiffnesses(bool quick) {
    if (quick) return {1e6, 1e8, 1e10};
    return {1e5, 1e6, 1e7, 1e8, 1e9, 1e10};
}

// Khatib's k_fp, 1/kg (times the PUMA's 7.07 kg along d: 0.07 to 71 as a force gain).
std::vector<double> mapGains(bool quick) {
    if (quick) return {0.01, 0.5, 5};
    return {0.01, 0.1, 0.5, 1, 5, 10};
}

ForceMetrics analyzeForceRun(const GatherFile& g, double force, double t0, double t1,
                             const Vector3d& normal) {
    if (g.size() < 10) throw std::runtime_error(g.path() + ": too few rows");
    if (!g.hasContact()) throw std::runtime_error(g.path() + ": no contact columns");
    ForceMetrics m;
    m.ok = true;
    const auto pressing = [&](const GatherRow& r) { return normal.dot(r.wrench_sensed.head<3>()); };
    std::size_t first = g.size();
    for (std::size_t i = 0; i < g.size() && first == g.size(); ++i)
        if (g[i].phase == 2) first = i;
    if (first == g.size()) throw std::runtime_error(g.path() + ": no contact");
    m.t_contact = g[first].t;
    double settled_at = m.t_contact;
    std::size_t last_sliding = 0;  // the last sliding row of the window (0: none)
    for (std::size_t i = first; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        const double e = std::abs(pressing(r) - force);
        if (r.t <= m.t_contact + 0.3) m.impact_peak = std::max(m.impact_peak, pressing(r));
        if (r.t < t0 && e >= 0.05 * force) settled_at = r.t;
        if (r.t >= t0 && r.t <= t1 && r.slip > kSlidingSlip) last_sliding = i;
    }
    const double period = (g[g.size() - 1].t - g[0].t) / static_cast<double>(g.size() - 1);
    struct Sums {
        double f = 0, p = 0, q = 0, n = 0;
    } sums[2];
    double ratio = 0, nr = 0;
    Vector3d c0 = Vector3d::Zero(), c1 = Vector3d::Zero();
    bool started = false;
    for (std::size_t i = first; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        if (r.t < t0 || r.t > t1) continue;
        if (!started) c0 = r.contact_point;
        started = true;
        c1 = r.contact_point;
        const bool sliding = r.slip > kSlidingSlip;
        if (!sliding && i < last_sliding) continue;  // a row at rest amid the slide: neither
        WindowMetrics& w = sliding ? m.sliding : m.holding;
        Sums& s = sums[sliding ? 0 : 1];
        const double e = std::abs(pressing(r) - force);
        Vector3d dp = r.p - r.p_d;
        dp -= normal * normal.dot(dp);  // along the surface
        s.f += e * e;
        s.p += dp.squaredNorm();
        s.q += r.posture_err * r.posture_err;
        ++s.n;
        w.force_peak = std::max(w.force_peak, e);
        w.path_peak = std::max(w.path_peak, dp.norm());
        w.posture_peak = std::max(w.posture_peak, r.posture_err);
        if (sliding && r.t > t0 + (t1 - t0) / 3 && r.t < t0 + 2 * (t1 - t0) / 3) {
            const Vector3d f_true = r.wrench_true.head<3>();
            const double fn = normal.dot(f_true);
            ratio += (f_true - normal * fn).norm() / fn;
            ++nr;
        }
    }
    for (int k = 0; k < 2; ++k) {
        WindowMetrics& w = k == 0 ? m.sliding : m.holding;
        const Sums& s = sums[k];
        w.duration = s.n * period;
        w.force_rms = s.n ? std::sqrt(s.f / s.n) : 0;
        w.path_rms = s.n ? std::sqrt(s.p / s.n) : 0;
        w.posture_rms = s.n ? std::sqrt(s.q / s.n) : 0;
    }
    for (std::size_t i = 0; i < g.size(); ++i)
        m.peak_energy_residual = std::max(m.peak_energy_residual, std::abs(g[i].ebal));
    m.settle_time = settled_at - m.t_contact;
    m.slide_length = (c1 - c0).norm();
    m.friction_ratio = nr ? ratio / nr : 0;
    m.lift = normal.dot(g[g.size() - 1].p - g[first].p);
    return m;
}

namespace {

// The run's gains in SI units and how it is compared, as the table states them.
void describeGains(const Session& s, const std::string& law, ForceMetrics& m) {
    using report::fmt;
    const ForceTask& f = s.forceTask();
    const Gains& g = s.parameters().operational_gains;
    const double mass = m.mass_along_d;
    const std::string motion = "motion kp " + fmt(g.kp) + " 1/s^2, kv " + fmt(g.kv) + " 1/s";
    const std::string khatib = "force k_fp " + fmt(f.unified.kfp) + " 1/kg, k_fi " +
                               fmt(f.unified.kfi) + " 1/(kg s), k_vf " + fmt(f.unified.kvf) +
                               " 1/s";
    if (law == "unified") {
        m.footing = "Khatib's law, the reference";
        m.gains = khatib + " (x " + fmt(mass) + " kg along d: " + fmt(mass * f.unified.kfp) + ", " +
                  fmt(mass * f.unified.kfi) + " 1/s, " + fmt(mass * f.unified.kvf) + " N s/m); " +
                  motion + ", through Lambda";
    } else if (law == "direct") {
        m.footing = "the force command added directly (osclab's option)";
        m.gains = "force k_fp " + fmt(f.direct.kfp) + ", k_fi " + fmt(f.direct.kfi) +
                  " 1/s, k_vf " + fmt(f.direct.kvf) + " N s/m; " + motion + ", through Lambda";
    } else if (law == "nonunified") {
        m.footing = "the lab's non-dynamic form: Lambda -> 1 kg";
        m.gains = khatib + " x 1 kg; motion kp " + fmt(g.kp) + " N/m, kv " + fmt(g.kv) + " N s/m";
    } else if (law == "nonunified-matched") {
        m.footing = "matched stiffness: Lambda -> Lambda at the start (nstiffness lambda)";
        m.gains = khatib + ", " + motion + ", through Lambda(q0) (" + fmt(mass) + " kg along d)";
    } else if (law == "impedance") {
        m.footing = "impedance at its own defaults";
        m.gains = "K " + fmt(f.stiffness) + " N/m, D " + fmt(f.damping) + " N s/m";
    } else {
        m.footing = "impedance matched to the unified law along d: K = m kp, D = m k_vf";
        m.gains = "K " + fmt(f.stiffness) + " N/m, D " + fmt(f.damping) + " N s/m (m " + fmt(mass) +
                  " kg)";
    }
}

// One press-slide-lift run of the PUMA under `law` (forceLaws()): Khatib's unified law, the
// direct option, the non-dynamic form (S = 1, and S = Λ at the start: matched stiffness), and
// impedance at its own defaults and matched to the unified law along d (K = m kp, D = m k_vf
// with m the mass along d at the start).
ForceMetrics pumaRun(const std::string& law, const study::Dirs& dirs, const study::Options& o) {
    auto s = puma(dataDirectory() + "/scenes/table.yaml", kAbove, o, 1e-6);
    const Law l = law.rfind("nonunified", 0) == 0 ? Law::NonDynamic : Law::Dynamic;
    if (law == "direct") s->setForceLaw(ForceLaw::Direct);
    if (law == "nonunified-matched") s->setMatchedStiffness(true);
    if (law.rfind("impedance", 0) == 0) s->setForceLaw(ForceLaw::ImpedanceNatural);
    const double mass = massAlongNormal(*s);
    if (law == "impedance-matched") {
        const double m = mass;
        s->setImpedance(m * s->parameters().operational_gains.kp, m * s->forceTask().unified.kvf);
    }
    const fs::path file = dirs.runs / ("puma_" + law + ".csv");
    double t0 = 0, t1 = 0;
    const std::string error = gathered(*s, file, 1000.0, [&] {
        s->hold(l);
        s->run(2.0);
        t0 = s->time();
        s->track(kSlideEnd, l);
        s->run(2.5);
        t1 = s->time();
        s->release();
        s->run(1.5);
    });
    ForceMetrics m = analyzeForceRun(GatherFile(file.string()), kForce, t0, t1, Vector3d::UnitZ());
    m.arm = "puma";
    m.law = law;
    m.ok = error.empty();
    m.error = error;
    m.mass_along_d = mass;
    m.impedance_stiffness = s->forceTask().stiffness;
    m.impedance_damping = s->forceTask().damping;
    describeGains(*s, law, m);
    return m;
}

// The FR3 at rest at `pose` with `scene` loaded, torque limits off, its posture task on, the
// force task on along d pressing kForce (the study's integrator, rkm 1e-6 by default).
std::unique_ptr<Session> fr3Session(const std::string& scene, const Pose& pose, const Vector3d& d,
                                    const study::Options& o) {
    auto s = std::make_unique<Session>(loadModelFile(dataDirectory() + "/models/fr3.yaml"));
    s->setTorqueLimits(false);
    s->setX(pose);
    s->setScene(scene);
    s->setIntegrator(o.integrator.empty() ? "rkm" : o.integrator,
                     o.accuracy > 0 ? o.accuracy : 1e-6);
    s->setPosture(true);
    s->setForceControl(true);
    s->setForceDirection(d);
    s->setDesiredForce(kForce);
    return s;
}

// The FR3's runs, gathered to `file` at 1 kHz: hold (approach and press) 2 s, track to `end` for
// 2.5 s, release and `after` s more; t0 and t1 the track's and the release's times; "" or the
// error that stopped the run.
std::string pressSlideRelease(Session& s, const fs::path& file, const Pose& end, double after,
                              double& t0, double& t1) {
    return gathered(s, file, 1000.0, [&] {
        s.hold();
        s.run(2.0);
        t0 = s.time();
        s.track(end);
        s.run(2.5);
        t1 = s.time();
        s.release();
        s.run(after);
    });
}

// The FR3 wiping the tilted plane under the unified law, its posture task on.
ForceMetrics fr3Run(const study::Dirs& dirs, const study::Options& o) {
    const std::unique_ptr<Session> fr3 =
        fr3Session(dataDirectory() + "/scenes/tilted.yaml", Pose::with(kTiltStart, kTiltTool),
                   -kTiltNormal, o);
    Session& s = *fr3;
    const Eigen::Matrix3d Li = s.simulation().model().Lambda_inv.topLeftCorner<3, 3>();
    const double mass = 1.0 / kTiltNormal.dot(Li * kTiltNormal);
    const fs::path file = dirs.runs / "fr3_unified.csv";
    double t0 = 0, t1 = 0;
    const std::string error =
        pressSlideRelease(s, file, Pose::with(kTiltEnd, kTiltTool), 1.5, t0, t1);
    ForceMetrics m = analyzeForceRun(GatherFile(file.string()), kForce, t0, t1, kTiltNormal);
    m.arm = "fr3";
    m.law = "unified";
    m.ok = error.empty();
    m.error = error;
    m.mass_along_d = mass;
    describeGains(s, "unified", m);
    return m;
}

}  // namespace

CornerMetrics analyzeCornerRun(const GatherFile& g, double table, double face, double t0,
                               double t1) {
    if (g.size() < 10) throw std::runtime_error(g.path() + ": too few rows");
    if (!g.hasContact()) throw std::runtime_error(g.path() + ": no contact columns");
    CornerMetrics m;
    m.ok = true;
    m.table_force = table;
    m.face_force = face;
    std::size_t first = g.size();
    for (std::size_t i = 0; i < g.size() && first == g.size(); ++i)
        if (g[i].phase == 2) first = i;
    if (first == g.size()) throw std::runtime_error(g.path() + ": no contact");
    m.t_contact = g[first].t;
    const double period = (g[g.size() - 1].t - g[0].t) / static_cast<double>(g.size() - 1);
    double st = 0, sf = 0, sp = 0, ratio = 0, n = 0;
    m.table_min = m.face_min = std::numeric_limits<double>::infinity();
    m.face_max = -std::numeric_limits<double>::infinity();
    bool started = false;
    Vector3d c0 = Vector3d::Zero(), c1 = Vector3d::Zero();
    for (std::size_t i = first; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        if (r.t < t0 || r.t > t1) continue;
        if (!started) c0 = r.contact_point;
        started = true;
        c1 = r.contact_point;
        if (r.slip <= kSlidingSlip) continue;
        const double f_table = r.wrench_sensed[2], f_face = -r.wrench_sensed[0];
        const double et = std::abs(f_table - table), ef = std::abs(f_face - face);
        const double ep = std::abs(r.p.y() - r.p_d.y());
        st += et * et;
        sf += ef * ef;
        sp += ep * ep;
        ++n;
        m.table_peak = std::max(m.table_peak, et);
        m.face_peak = std::max(m.face_peak, ef);
        m.path_peak = std::max(m.path_peak, ep);
        m.table_min = std::min(m.table_min, f_table);
        m.face_min = std::min(m.face_min, f_face);
        m.face_max = std::max(m.face_max, f_face);
        const Vector3d f = r.wrench_true.head<3>();
        ratio += std::abs(f.y()) / (f.z() - f.x());
    }
    if (n == 0) throw std::runtime_error(g.path() + ": no sliding rows");
    m.sliding_s = n * period;
    m.table_rms = std::sqrt(st / n);
    m.face_rms = std::sqrt(sf / n);
    m.path_rms = std::sqrt(sp / n);
    m.friction_ratio = ratio / n;
    m.slide_length = (c1 - c0).norm();
    return m;
}

namespace {

// The FR3 pressing into the corner along two axes under Khatib's law (`axes_on`; else along d
// alone, the face under the motion law), its posture task on.
CornerMetrics cornerRun(bool axes_on, const study::Dirs& dirs, const study::Options& o) {
    const std::unique_ptr<Session> fr3 =
        fr3Session(dataDirectory() + "/scenes/corner.yaml", Pose::with(kCornerStart, kDown),
                   -Vector3d::UnitZ(), o);
    Session& s = *fr3;
    ForceAxes axes;
    axes.on = true;
    axes.frame = ForceFrame::Surface;  // z = d (down), x the base's x (into the face)
    axes.force = {true, false, true};
    axes.force_other = Vector3d(kCornerFaceForce, 0, 0);
    if (axes_on) s.setForceAxes(axes);
    const fs::path file = dirs.runs / (axes_on ? "fr3_corner.csv" : "fr3_corner_fdir.csv");
    double t0 = 0, t1 = 0;
    const std::string error =
        pressSlideRelease(s, file, Pose::with(kCornerEnd, kDown), 1.5, t0, t1);
    CornerMetrics m = analyzeCornerRun(GatherFile(file.string()), kForce, kCornerFaceForce, t0, t1);
    m.ok = error.empty();
    m.error = error;
    return m;
}

}  // namespace

double tiltDegrees(const GatherRow& r, const Vector3d& normal) {
    const Eigen::Quaterniond q(r.quat[0], r.quat[1], r.quat[2], r.quat[3]);
    const double c = -normal.dot(q.normalized().toRotationMatrix().col(2));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
}

DiscMetrics analyzeDiscRun(const GatherFile& g, const Vector3d& normal, double force, double t0,
                           double t1) {
    if (g.size() < 10) throw std::runtime_error(g.path() + ": too few rows");
    if (!g.hasContact()) throw std::runtime_error(g.path() + ": no contact columns");
    const auto tilt = [&](const GatherRow& r) { return tiltDegrees(r, normal); };
    DiscMetrics m;
    m.ok = true;
    m.tilt_start = tilt(g[0]);
    double st = 0, sm = 0, sf = 0, n = 0;
    bool at_track = false;
    Vector3d p0 = Vector3d::Zero(), p1 = Vector3d::Zero();
    for (std::size_t i = 0; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        if (!at_track && r.t >= t0) {
            m.tilt_contact = tilt(r);
            p0 = r.p;
            at_track = true;
        }
        if (r.t <= t1) p1 = r.p;
        if (r.t < t0 || r.t > t1 || r.slip <= kSlidingSlip) continue;
        const double a = tilt(r);
        Vector3d mo = r.wrench_sensed.tail<3>();
        mo -= normal * normal.dot(mo);
        const double ef = normal.dot(r.wrench_sensed.head<3>()) - force;
        st += a * a;
        sm += mo.squaredNorm();
        sf += ef * ef;
        ++n;
        m.tilt_peak = std::max(m.tilt_peak, a);
        m.moment_peak = std::max(m.moment_peak, mo.norm());
    }
    if (n == 0) throw std::runtime_error(g.path() + ": no sliding rows");
    const double period = (g[g.size() - 1].t - g[0].t) / static_cast<double>(g.size() - 1);
    m.sliding_s = n * period;
    m.tilt_rms = std::sqrt(st / n);
    m.moment_rms = std::sqrt(sm / n);
    m.force_rms = std::sqrt(sf / n);
    m.slide_length = (p1 - p0).norm();
    return m;
}

namespace {

// The flat tool on the tilted plane, its face pointing straight down (15° off the plane's
// normal): pressed along −n, then slid 20 cm along x in the plane; its x and y moments under
// zero-moment control (`free`) or its orientation under the motion law.
DiscMetrics discRun(bool free, const study::Dirs& dirs, const study::Options& o) {
    const Vector3d start = Vector3d(0.5, 0.0, 0.3) + 0.03 * kTiltNormal;
    const std::unique_ptr<Session> fr3 = fr3Session(dataDirectory() + "/scenes/disc.yaml",
                                                    Pose::with(start, kDown), -kTiltNormal, o);
    Session& s = *fr3;
    if (free) {
        ForceAxes axes;
        axes.on = true;
        axes.frame = ForceFrame::Surface;  // z = d = −n, x the base's x (along the plane)
        axes.force = {false, false, true};
        axes.moment = {true, true, false};
        s.setForceAxes(axes);
    }
    const fs::path file = dirs.runs / (free ? "fr3_disc_free.csv" : "fr3_disc_held.csv");
    double t0 = 0, t1 = 0;
    const std::string error = pressSlideRelease(
        s, file, Pose::with(start + Vector3d(0.2, 0, 0) - 0.02 * kTiltNormal, kDown), 1.0, t0, t1);
    DiscMetrics m = analyzeDiscRun(GatherFile(file.string()), kTiltNormal, kForce, t0, t1);
    m.ok = error.empty();
    m.error = error;
    return m;
}

// One cell of the map: the tool pressed into the table of stiffness k at rest at the
// configuration's point, 20 % deeper in force than its desired force (so that the loop starts in
// contact, off its equilibrium), Khatib's force gain kfp, `delay` ticks between the sample and
// its command; the safety bound raised so that an unstable loop shows as such.
StabilityCell mapCell(const MapConfiguration& at, double k, double kfp, bool sampled, int delay,
                      const study::Dirs& dirs, const study::Options& o) {
    const fs::path scene = dirs.runs / "map" / ("table_" + decadeName(k) + ".yaml");
    if (!fs::exists(scene)) report::writeFile(scene, sceneText(k));
    const Scene table = loadScene(scene.string());
    const double depth = contact::depthAtForce(
        contact::pairLaw(table.surfaces[0].material, toolMaterial(table)), kRadius, 1.2 * at.force);
    auto s = puma(scene.string(),
                  Pose::with({at.at.x(), at.at.y(), 0.1 + kRadius - depth},
                             Orientation::quaternion(0, 1, 0, 0)),
                  o, 1e-6);
    s->setDesiredForce(at.force);
    s->setForceBound(1e4);
    const ForceGains defaults = ForceTask{}.unified;
    s->setForceGains(kfp, defaults.kfi, defaults.kvf);
    if (!sampled) s->setContinuous();
    if (delay > 0) s->setServoDelay(delay);
    StabilityCell c;
    c.configuration = at.name;
    c.force = at.force;
    c.stiffness = k;
    c.kfp = kfp;
    c.kfi = s->forceTask().unified.kfi;
    c.kvf = s->forceTask().unified.kvf;
    c.kp = s->parameters().operational_gains.kp;
    c.kv = s->parameters().operational_gains.kv;
    c.sampled = sampled;
    c.delay = delay;
    std::ostringstream name;
    name << (at.name == "press" ? "" : at.name + "_") << "k" << decadeName(k) << "_kfp" << kfp
         << (sampled ? "_1khz" : "_continuous") << (delay ? "_delay" + std::to_string(delay) : "")
         << ".csv";
    const fs::path file = dirs.runs / "map" / name.str();
    // The loop's parameters at the press (ForceStability.h).
    const Scene& sc = s->scene();
    const contact::PairLaw pair = contact::pairLaw(sc.surfaces[0].material, toolMaterial(sc));
    const Matrix6d& Li = s->simulation().model().Lambda_inv;
    c.m = 1.0 / Li(2, 2);  // d = −z: 1 / dᵀ Λ⁻¹ d
    c.k_e = contact::linearStiffness(pair, sc.tool.radius, at.force);
    // Khatib's law along d: m ẍ = m F*_f + (F_d − f_s), the loop of force gains m·k.
    const ForceLoop loop{
        c.m, c.k_e, 1.5 * pair.c * at.force, c.m * kfp, c.m * defaults.kfi, c.m * defaults.kvf};
    const double T = 1e-3;
    c.criterion_gain = std::sqrt(c.k_e * kfp) * T;
    c.criterion_frequency = std::sqrt(c.k_e * (1 + c.m * kfp) / c.m) * T;
    if (sampled) {
        c.predicted = sampledSpectralRadius(loop, T, delay);
        c.predicted_stable = c.predicted < 1.0;
    } else {
        c.predicted = continuousAbscissa(loop);
        c.predicted_stable = c.predicted < 0.0;
    }
    const MapWindows w;
    c.error = gathered(*s, file, 1000.0, [&] {
        s->hold();
        s->run(w.last_to);
    });
    c.ok = c.error.empty();
    // The force's swing (max − min) over the two windows: a loop that settles, or still
    // decays, is stable; one whose swing holds or grows (a limit cycle, contact lost and
    // regained), however small, is not.
    const GatherFile g(file.string());
    double lowest = 0;
    const auto swing = [&](double from, double to, double* mean) {
        double lo = 1e300, hi = -1e300, sum = 0, n = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            if (g[i].t < from || g[i].t > to) continue;
            const double f = g[i].wrench_sensed[2];  // the pressing force: d = −z
            lo = std::min(lo, f);
            hi = std::max(hi, f);
            sum += f;
            ++n;
        }
        if (mean) *mean = n ? sum / n : 0;
        lowest = lo;
        return n ? hi - lo : 1e300;
    };
    c.swing_first = swing(w.first_from, w.first_to, nullptr);
    c.force_swing = swing(w.last_from, w.last_to, &c.force_mean);
    c.contact_held = lowest > 0;
    c.stable = c.ok && (c.force_swing < kSettledSwing ||
                        (c.force_swing <= kDecayRatio * c.swing_first && c.contact_held));
    return c;
}

// The impact-and-slide run under one integrator: a press from 2 mm above and a 5 cm slide.
ForceIntegratorRun integratorRun(const std::string& name, double accuracy, double k,
                                 const study::Dirs& dirs, double cap) {
    const fs::path scene = dirs.runs / "map" / ("table_" + decadeName(k) + ".yaml");
    if (!fs::exists(scene)) report::writeFile(scene, sceneText(k));
    study::Options o;
    o.integrator = name;
    o.accuracy = accuracy;
    auto s =
        puma(scene.string(),
             Pose::with({0.6, 0.1, 0.1 + kRadius + 0.002}, Orientation::quaternion(0, 1, 0, 0)), o,
             accuracy);
    s->setForceBound(1e4);  // the impact on the stiffest table passes 200 N
    ForceIntegratorRun r;
    r.integrator = name;
    r.accuracy = accuracy;
    r.stiffness = k;
    std::ostringstream file_name;
    file_name << name << "_" << accuracy << "_k" << decadeName(k) << ".csv";
    const fs::path file = dirs.runs / "integrators" / file_name.str();
    const auto start = std::chrono::steady_clock::now();
    const auto wall = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    // In steps of 0.05 s, so that a run past the wall-time cap stops (reported as capped).
    const auto run = [&](double seconds) {
        for (double done = 0; done < seconds - 1e-9; done += 0.05) {
            if (wall() > cap)
                throw SessionError("capped at " + report::fmt(cap) + " s of wall time");
            s->run(0.05);
        }
    };
    // CPODES prints its failures (mxstep, a step it could not take) to stderr and goes on: what
    // it printed is this run's, read back here and never shown raw (the study runs one run at a
    // time); a run it printed failures for is failed, named by its first message.
    const bool cpodes = name.rfind("cpodes", 0) == 0;
    std::string printed;
    {
        study::CapturedStderr capture(cpodes);
        r.error = gathered(*s, file, 250.0, [&] {
            s->hold();
            run(0.4);
            s->track(Pose::with({0.6, 0.05, 0.11}, Orientation::quaternion(0, 1, 0, 0)));
            run(0.8);
        });
        printed = capture.text();
    }
    r.wall = wall();
    std::string rest;
    const CpodesFailures failures = cpodesFailures(printed, rest);
    std::cerr << rest;  // what else was printed (the session's notes), as it was
    if (failures.count > 0 && r.error.empty()) {
        r.error = "CPODES reported " + std::to_string(failures.count) + " failure" +
                  (failures.count == 1 ? "" : "s") + " (first: " + failures.first + ")";
    }
    r.ok = r.error.empty();
    const IntegratorStatistics st = s->simulation().integratorStatistics();
    r.steps = st.steps;
    r.evaluations = st.evaluations;
    const GatherFile g(file.string());
    for (std::size_t i = 0; i < g.size(); ++i)
        r.energy_residual = std::max(r.energy_residual, std::abs(g[i].ebal));
    return r;
}

}  // namespace

ForceStudyResult runForceStudy(const ForceStudyOptions& o, std::ostream& progress) {
    ForceStudyResult r;
    const study::Dirs dirs(o.out_dir);
    fs::create_directories(dirs.runs / "map");
    fs::create_directories(dirs.runs / "integrators");
    const std::vector<double> ks = mapStiffnesses(o.quick), gains = mapGains(o.quick);
    const std::vector<std::string> integrators =
        o.quick ? std::vector<std::string>{"rkm", "rk3", "cvode-bdf", "cvode-adams"}
                : std::vector<std::string>{"rkm",        "rk3",       "rk2",
                                           "cpodes-bdf", "cvode-bdf", "cvode-adams"};
    const std::vector<double> accuracies =
        o.quick ? std::vector<double>{1e-4, 1e-6} : std::vector<double>{1e-4, 1e-6, 1e-8};
    const std::vector<double> stiff = {1e7, 1e10};
    const std::size_t total = forceLaws().size() + 5 + 4 * ks.size() * gains.size() +
                              integrators.size() * accuracies.size() * stiff.size();
    std::size_t k = 0;
    const auto told = [&](const std::string& what, bool ok, double seconds) {
        study::progress(progress, ++k, total, what, ok ? "ok" : "stopped", seconds);
    };
    for (const std::string& law : forceLaws()) {
        ForceMetrics m;
        const double t = study::runTimed([&] { m = pumaRun(law, dirs, o); });
        told("puma " + law, m.ok, t);
        r.runs.push_back(m);
    }
    {
        ForceMetrics m;
        const double t = study::runTimed([&] { m = fr3Run(dirs, o); });
        told("fr3 unified on the tilted plane", m.ok, t);
        r.runs.push_back(m);
    }
    for (const bool axes : {true, false}) {
        CornerMetrics& m = axes ? r.corner : r.corner_fdir;
        const double t = study::runTimed([&] { m = cornerRun(axes, dirs, o); });
        told(axes ? "fr3 into the corner along two axes" : "fr3 along the corner, fdir alone", m.ok,
             t);
    }
    for (const bool free : {true, false}) {
        DiscMetrics& m = free ? r.disc_free : r.disc_held;
        const double t = study::runTimed([&] { m = discRun(free, dirs, o); });
        const ForceGains g = ForceTask{}.moment;
        r.disc_moment_gains = Vector3d(g.kfp, g.kfi, g.kvf);
        told(free ? "fr3 flat tool on the tilted plane, free to turn"
                  : "fr3 flat tool on the tilted plane, orientation held",
             m.ok, t);
    }
    // The maps: the press at 1 kHz, continuous and with one tick of delay; the reach at 1 kHz.
    struct MapRun {
        const MapConfiguration* at;
        bool sampled;
        int delay;
    };
    const std::vector<MapRun> maps = {{&mapConfigurations()[0], true, 0},
                                      {&mapConfigurations()[0], false, 0},
                                      {&mapConfigurations()[0], true, 1},
                                      {&mapConfigurations()[1], true, 0}};
    for (const MapRun& m : maps)
        for (const double stiffness : ks)
            for (const double kfp : gains) {
                StabilityCell c;
                const double t = study::runTimed(
                    [&] { c = mapCell(*m.at, stiffness, kfp, m.sampled, m.delay, dirs, o); });
                told("map " + m.at->name + " k " + decadeName(stiffness) + " kfp " +
                         report::fmt(kfp) + (m.sampled ? " 1 kHz" : " continuous") +
                         (m.delay ? " delay " + std::to_string(m.delay) : ""),
                     c.ok, t);
                r.map.push_back(c);
            }
    const double cap = o.quick ? 20.0 : 120.0;
    for (const double stiffness : stiff)
        for (const std::string& name : integrators)
            for (const double a : accuracies) {
                const ForceIntegratorRun x = integratorRun(name, a, stiffness, dirs, cap);
                told(name + " " + report::fmt(a) + " k " + decadeName(stiffness), x.ok, x.wall);
                r.integrators.push_back(x);
            }
    for (const ForceMetrics& m : r.runs) r.complete = r.complete && m.ok;
    r.complete = r.complete && r.corner.ok && r.corner_fdir.ok && r.disc_free.ok && r.disc_held.ok;
    r.plots = writeForceReport(r, o);
    r.report_md = (dirs.out / "report.md").string();
    r.report_html = (dirs.out / "report.html").string();
    return r;
}

}  // namespace osclab
