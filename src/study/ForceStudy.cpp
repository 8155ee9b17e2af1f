#include "study/ForceStudy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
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
    static const std::vector<std::string> v = {"unified", "nonunified", "impedance"};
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
    double sf = 0, sp = 0, posture = 0, ratio = 0;
    double nf = 0, nr = 0;  // counts, as doubles for the means
    Vector3d c0 = Vector3d::Zero(), c1 = Vector3d::Zero();
    bool started = false;
    for (std::size_t i = first; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        const double f = pressing(r), e = std::abs(f - force);
        if (r.t <= m.t_contact + 0.3) m.impact_peak = std::max(m.impact_peak, f);
        if (r.t < t0 && e >= 0.05 * force) settled_at = r.t;
        m.peak_energy_residual = std::max(m.peak_energy_residual, std::abs(r.ebal));
        if (r.t < t0 || r.t > t1) continue;
        sf += e * e;
        m.force_peak = std::max(m.force_peak, e);
        Vector3d dp = r.p - r.p_d;
        dp -= normal * normal.dot(dp);  // along the surface
        sp += dp.squaredNorm();
        m.path_peak = std::max(m.path_peak, dp.norm());
        posture += r.posture_err * r.posture_err;
        ++nf;
        if (!started) c0 = r.contact_point;
        started = true;
        c1 = r.contact_point;
        if (r.t > t0 + (t1 - t0) / 3 && r.t < t0 + 2 * (t1 - t0) / 3 && r.slip > 0.01) {
            const Vector3d f_true = r.wrench_true.head<3>();
            const double fn = normal.dot(f_true);
            ratio += (f_true - normal * fn).norm() / fn;
            ++nr;
        }
    }
    for (std::size_t i = 0; i < g.size(); ++i)
        m.peak_energy_residual = std::max(m.peak_energy_residual, std::abs(g[i].ebal));
    m.settle_time = settled_at - m.t_contact;
    m.force_rms = nf ? std::sqrt(sf / nf) : 0;
    m.path_rms = nf ? std::sqrt(sp / nf) : 0;
    m.posture_rms = nf ? std::sqrt(posture / nf) : 0;
    m.slide_length = (c1 - c0).norm();
    m.friction_ratio = nr ? ratio / nr : 0;
    m.lift = normal.dot(g[g.size() - 1].p - g[first].p);
    return m;
}

namespace {

// One press-slide-lift run of the PUMA under `law`.
ForceMetrics pumaRun(const std::string& law, const study::Dirs& dirs, const study::Options& o) {
    auto s = puma(dataDirectory() + "/scenes/table.yaml", kAbove, o, 1e-6);
    const Law l = law == "nonunified" ? Law::NonDynamic : Law::Dynamic;
    if (law == "impedance") s->setForceLaw(ForceLaw::ImpedanceNatural);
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
    return m;
}

// The FR3 wiping the tilted plane under the unified law, its posture task on.
ForceMetrics fr3Run(const study::Dirs& dirs, const study::Options& o) {
    Session s(loadModelFile(dataDirectory() + "/models/fr3.yaml"));
    s.setTorqueLimits(false);
    s.setX(Pose::with(kTiltStart, kTiltTool));
    s.setScene(dataDirectory() + "/scenes/tilted.yaml");
    s.setIntegrator(o.integrator.empty() ? "rkm" : o.integrator,
                    o.accuracy > 0 ? o.accuracy : 1e-6);
    s.setPosture(true);
    s.setForceControl(true);
    s.setForceDirection(-kTiltNormal);
    s.setDesiredForce(kForce);
    const fs::path file = dirs.runs / "fr3_unified.csv";
    double t0 = 0, t1 = 0;
    const std::string error = gathered(s, file, 1000.0, [&] {
        s.hold();
        s.run(2.0);
        t0 = s.time();
        s.track(Pose::with(kTiltEnd, kTiltTool));
        s.run(2.5);
        t1 = s.time();
        s.release();
        s.run(1.5);
    });
    ForceMetrics m = analyzeForceRun(GatherFile(file.string()), kForce, t0, t1, kTiltNormal);
    m.arm = "fr3";
    m.law = "unified";
    m.ok = error.empty();
    m.error = error;
    return m;
}

// One cell of the map: the tool pressed into the table of stiffness k at rest, 20 % deeper in
// force than the desired 10 N (so that the loop starts in contact, off its equilibrium), force
// gain kfp; the safety bound raised so that an unstable loop shows as such.
StabilityCell mapCell(double k, double kfp, bool sampled, const study::Dirs& dirs,
                      const study::Options& o) {
    const fs::path scene = dirs.runs / "map" / ("table_" + decadeName(k) + ".yaml");
    if (!fs::exists(scene)) report::writeFile(scene, sceneText(k));
    const Scene table = loadScene(scene.string());
    const double depth = contact::depthAtForce(
        contact::pairLaw(table.surfaces[0].material, toolMaterial(table)), kRadius, 1.2 * kForce);
    auto s =
        puma(scene.string(),
             Pose::with({0.6, 0.1, 0.1 + kRadius - depth}, Orientation::quaternion(0, 1, 0, 0)), o,
             1e-6);
    s->setForceBound(1e4);
    const ForceGains defaults = ForceTask{}.unified;
    s->setForceGains(kfp, defaults.kfi, defaults.kvf);
    if (!sampled) s->setContinuous();
    StabilityCell c;
    c.stiffness = k;
    c.kfp = kfp;
    c.sampled = sampled;
    std::ostringstream name;
    name << "k" << decadeName(k) << "_kfp" << kfp << (sampled ? "_1khz" : "_continuous") << ".csv";
    const fs::path file = dirs.runs / "map" / name.str();
    // The loop's parameters at the press (ForceStability.h).
    const Scene& sc = s->scene();
    const contact::PairLaw pair = contact::pairLaw(sc.surfaces[0].material, toolMaterial(sc));
    const Matrix6d& Li = s->simulation().model().Lambda_inv;
    c.m = 1.0 / Li(2, 2);  // d = −z: dᵀ Λ⁻¹ d
    c.k_e = contact::linearStiffness(pair, sc.tool.radius, kForce);
    // Khatib's law along d: m ẍ = m F*_f + (F_d − f_s), the loop of force gains m·k.
    ForceLoop loop{
        c.m, c.k_e, 1.5 * pair.c * kForce, c.m * kfp, c.m * defaults.kfi, c.m * defaults.kvf};
    if (sampled) {
        c.predicted = sampledSpectralRadius(loop, 1e-3);
        c.predicted_stable = c.predicted < 1.0;
    } else {
        c.predicted = continuousAbscissa(loop);
        c.predicted_stable = c.predicted < 0.0;
    }
    c.error = gathered(*s, file, 1000.0, [&] {
        s->hold();
        s->run(1.5);
    });
    c.ok = c.error.empty();
    // The force's swing (max − min) over two windows: a loop that settles, or still decays,
    // is stable; one whose swing holds or grows (a limit cycle, contact lost and regained) is not.
    const GatherFile g(file.string());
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
        return n ? hi - lo : 1e300;
    };
    const double middle = swing(0.6, 0.9, nullptr);
    c.force_swing = swing(1.2, 1.5, &c.force_mean);
    c.stable = c.ok && (c.force_swing < 0.05 * kForce || c.force_swing < 0.5 * middle);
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
    r.error = gathered(*s, file, 250.0, [&] {
        s->hold();
        run(0.4);
        s->track(Pose::with({0.6, 0.05, 0.11}, Orientation::quaternion(0, 1, 0, 0)));
        run(0.8);
    });
    r.wall = wall();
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
    const std::size_t total = forceLaws().size() + 1 + 2 * ks.size() * gains.size() +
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
    for (const bool sampled : {true, false})
        for (const double stiffness : ks)
            for (const double kfp : gains) {
                StabilityCell c;
                const double t =
                    study::runTimed([&] { c = mapCell(stiffness, kfp, sampled, dirs, o); });
                told("map k " + decadeName(stiffness) + " kfp " + report::fmt(kfp) +
                         (sampled ? " 1 kHz" : " continuous"),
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
    r.plots = writeForceReport(r, o);
    r.report_md = (dirs.out / "report.md").string();
    r.report_html = (dirs.out / "report.html").string();
    return r;
}

}  // namespace osclab
