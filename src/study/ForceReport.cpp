// The force study's figures, tables and report (study/ForceStudy.h): every number a sentence
// states is a claim (claims.json), recomputed from the runs by tests/study/test_ForceStudy.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contact/Scene.h"
#include "model/ModelFile.h"
#include "session/Gather.h"
#include "study/Claims.h"
#include "study/ForceStudy.h"
#include "study/Report.h"

namespace osclab {

namespace fs = std::filesystem;
using report::fmt;

namespace {

const char* lawTitle(const std::string& law) {
    if (law == "unified") return "Khatib's unified law";
    if (law == "direct") return "the direct force command";
    if (law == "nonunified") return "the non-dynamic form (Lambda -> 1 kg)";
    if (law == "nonunified-matched") return "the non-dynamic form at matched stiffness";
    if (law == "impedance") return "impedance at its own gains";
    return "impedance matched to the unified law";
}

const ForceMetrics& run(const ForceStudyResult& r, const std::string& arm, const std::string& law) {
    for (const ForceMetrics& m : r.runs)
        if (m.arm == arm && m.law == law) return m;
    throw std::logic_error("no run " + arm + " " + law);
}

// t, the pressing force, its desired value, the path error along the surface (mm) of a run.
void writeSeries(const fs::path& gather, const Eigen::Vector3d& normal, const fs::path& out) {
    const GatherFile g(gather.string());
    std::ostringstream s;
    s << "t_s,pressing_N,desired_N,path_error_mm,height_mm\n";
    const double h0 = normal.dot(g[0].p);
    for (std::size_t i = 0; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        Eigen::Vector3d dp = r.p - r.p_d;
        dp -= normal * normal.dot(dp);
        s << r.t << "," << normal.dot(r.wrench_sensed.head<3>()) << "," << -normal.dot(r.force_d)
          << "," << 1e3 * dp.norm() << "," << 1e3 * (normal.dot(r.p) - h0) << "\n";
    }
    report::writeFile(out, s.str());
}

const char* const kCsv = "set datafile separator ','\n";

// The three laws' pressing force and path error against time.
void plotLaws(report::Plotter& p, const fs::path& out) {
    const fs::path runs = out / "runs";
    std::string force, path;
    const char* colors[] = {"#1f77b4", "#ff7f0e", "#d62728", "#9467bd", "#2ca02c", "#8c564b"};
    int i = 0;
    for (const std::string& law : forceLaws()) {
        const fs::path data = out / "plots" / ("puma_" + law + ".derived.csv");
        writeSeries(runs / ("puma_" + law + ".csv"), Eigen::Vector3d::UnitZ(), data);
        const std::string src = report::gnuplotFile(data) + " every ::1 using 1:";
        const std::string style = std::string(" with lines lw 2 dt ") + std::to_string(i + 1) +
                                  " lc rgb '" + colors[i] + "' title " +
                                  report::gnuplotString(lawTitle(law));
        force += (force.empty() ? "" : ", ") + src + "2" + style;
        path += (path.empty() ? "" : ", ") + src + "4" + style;
        ++i;
    }
    p.plot("force_time", std::string(kCsv) +
                             "set title 'PUMA 560: approach, press 10 N, slide 20 cm, lift off'\n"
                             "set xlabel 'time (s)'\nset ylabel 'pressing force f_s (N)'\n"
                             "set yrange [-2:40]\nset key top right\nplot " +
                             force + ", 10 with lines dt 3 lc rgb 'black' title 'desired 10 N'");
    p.plot("path_error", std::string(kCsv) +
                             "set title 'PUMA 560: the tip off its path along the table'\n"
                             "set xlabel 'time (s)'\nset ylabel 'path error along the surface "
                             "(mm)'\nset logscale y\nset yrange [1e-4:100]\nplot " +
                             path);
}

// A map's cells: one configuration, servo and delay.
struct MapGroup {
    std::string id, title, configuration;
    bool sampled;
    int delay;
};
const std::vector<MapGroup>& mapGroups() {
    static const std::vector<MapGroup> v = {
        {"stability_1khz", "the press, 1 kHz servo", "press", true, 0},
        {"stability_continuous", "the press, continuous servo", "press", false, 0},
        {"stability_delay1", "the press, 1 kHz servo, one tick of delay", "press", true, 1},
        {"stability_reach", "the reach (20 N), 1 kHz servo", "reach", true, 0}};
    return v;
}
bool inGroup(const StabilityCell& c, const MapGroup& g) {
    return c.configuration == g.configuration && c.sampled == g.sampled && c.delay == g.delay;
}

// The stability maps: measured (filled: stable, cross: not), predicted (the open square's
// colour: green stable, red unstable).
void plotMaps(report::Plotter& p, const ForceStudyResult& r, const fs::path& out) {
    for (const MapGroup& group : mapGroups()) {
        const fs::path data = out / "plots" / ("map_" + group.id + ".csv");
        std::ostringstream s;
        s << "stiffness_Pa,kfp,stable,predicted_stable\n";
        for (const StabilityCell& c : r.map)
            if (inGroup(c, group))
                s << c.stiffness << "," << c.kfp << "," << c.stable << "," << c.predicted_stable
                  << "\n";
        report::writeFile(data, s.str());
        const std::string src = report::gnuplotFile(data) + " every ::1 using 1";
        p.plot(group.id,
               std::string(kCsv) + "set title " +
                   report::gnuplotString("Khatib's law, " + group.title +
                                         ": stable (dot) or not (cross), predicted stable "
                                         "(green) or not (red)") +
                   "\nset logscale xy\nset format x '10^{%L}'\nset xrange [3e4:3e10]\n"
                   "set yrange [0.005:20]\nset xlabel 'surface stiffness k (Pa)'\n"
                   "set ylabel 'force gain k_{fp} (1/kg)'\nset key outside right top\n"
                   "plot " +
                   src +
                   ":($4 > 0 ? $2 : 1/0) with points pt 5 ps 4 lc rgb '#a0d8a0' "
                   "title 'predicted stable', " +
                   src +
                   ":($4 > 0 ? 1/0 : $2) with points pt 5 ps 4 "
                   "lc rgb '#f0a0a0' title 'predicted unstable', " +
                   src +
                   ":($3 > 0 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb 'black' title 'measured "
                   "stable', " +
                   src +
                   ":($3 > 0 ? 1/0 : $2) with points pt 2 ps 2 lw 2 lc rgb "
                   "'black' title 'measured unstable'",
               1100, 600);
    }
}

// Work–precision on the impact-and-slide run, and the FR3's pressing force.
void plotIntegratorsAndFr3(report::Plotter& p, const ForceStudyResult& r, const fs::path& out) {
    const fs::path runs = out / "runs";
    // Work–precision on the impact-and-slide run, one figure per stiffness.
    for (const double k : {1e7, 1e10}) {
        std::string curves;
        std::vector<std::string> names;
        for (const ForceIntegratorRun& x : r.integrators)
            if (std::find(names.begin(), names.end(), x.integrator) == names.end())
                names.push_back(x.integrator);
        for (const std::string& n : names) {
            const fs::path data = out / "plots" / ("wp_" + decadeName(k) + "_" + n + ".csv");
            std::ostringstream s;
            s << "evaluations,energy_residual_J,wall_s\n";
            int points = 0;
            for (const ForceIntegratorRun& x : r.integrators)
                if (x.integrator == n && x.stiffness == k && x.ok) {
                    s << x.evaluations << "," << std::max(x.energy_residual, 1e-16) << "," << x.wall
                      << "\n";
                    ++points;
                }
            report::writeFile(data, s.str());
            if (points == 0) continue;
            curves += (curves.empty() ? "" : ", ") + report::gnuplotFile(data) +
                      " every ::1 using 1:2 with linespoints lw 2 pt 7 title " +
                      report::gnuplotString(n);
        }
        if (curves.empty()) continue;
        p.plot("work_precision_" + decadeName(k),
               std::string(kCsv) + "set title 'Impact and slide on a " + decadeName(k) +
                   " Pa table: work-precision'\nset logscale xy\nset format x '10^{%L}'\n"
                   "set format y '10^{%L}'\nset xlabel 'derivative evaluations'\n"
                   "set ylabel 'peak energy-balance residual (J)'\nplot " +
                   curves);
    }
    const fs::path fr3 = out / "plots" / "fr3_unified.derived.csv";
    writeSeries(runs / "fr3_unified.csv",
                Eigen::Vector3d(0, std::sin(15 * M_PI / 180), std::cos(15 * M_PI / 180)), fr3);
    p.plot("fr3_force", std::string(kCsv) +
                            "set title 'FR3 wiping the 15 deg plane (posture task on)'\n"
                            "set xlabel 'time (s)'\nset ylabel 'pressing force (N)'\n"
                            "set yrange [-2:40]\nplot " +
                            report::gnuplotFile(fr3) +
                            " every ::1 using 1:2 with lines lw 2 title 'f_s', 10 with lines "
                            "dt 3 lc rgb 'black' title 'desired 10 N'");
}

// The flat tool's tilt against the plane's normal, free to turn and held.
void plotDisc(report::Plotter& p, const fs::path& out) {
    const Eigen::Vector3d n(0, std::sin(15 * M_PI / 180), std::cos(15 * M_PI / 180));
    std::string curves;
    for (const char* run : {"free", "held"}) {
        const GatherFile g((out / "runs" / ("fr3_disc_" + std::string(run) + ".csv")).string());
        std::ostringstream s;
        s << "t_s,tilt_deg,moment_Nm\n";
        for (std::size_t i = 0; i < g.size(); ++i) {
            const GatherRow& r = g[i];
            Eigen::Vector3d m = r.wrench_sensed.tail<3>();
            m -= n * n.dot(m);
            s << r.t << "," << tiltDegrees(r, n) << "," << m.norm() << "\n";
        }
        const fs::path data = out / "plots" / ("fr3_disc_" + std::string(run) + ".derived.csv");
        report::writeFile(data, s.str());
        curves += (curves.empty() ? "" : ", ") + report::gnuplotFile(data) +
                  " every ::1 using 1:2 with lines lw 2 title " +
                  report::gnuplotString(std::string(run) == "free"
                                            ? "free to turn (faxes surface 0 0 1 1 1 0)"
                                            : "orientation held (fdir alone)");
    }
    p.plot("fr3_disc", std::string(kCsv) +
                           "set title 'A flat tool pressed on the 15 deg plane: its face against "
                           "the plane'\nset xlabel 'time (s)'\nset ylabel 'tilt of the face "
                           "(deg)'\nset yrange [-1:20]\nplot " +
                           curves);
}

// The corner's two forces (the table's f_s·z, the face's −f_s·x) and their desired values.
void plotCorner(report::Plotter& p, const fs::path& out) {
    const GatherFile g((out / "runs" / "fr3_corner.csv").string());
    std::ostringstream s;
    s << "t_s,table_N,table_desired_N,face_N,face_desired_N\n";
    for (std::size_t i = 0; i < g.size(); ++i) {
        const GatherRow& r = g[i];
        s << r.t << "," << r.wrench_sensed[2] << "," << -r.force_d.z() << "," << -r.wrench_sensed[0]
          << "," << r.force_d.x() << "\n";
    }
    const fs::path data = out / "plots" / "fr3_corner.derived.csv";
    report::writeFile(data, s.str());
    const std::string f = report::gnuplotFile(data);
    p.plot("fr3_corner",
           std::string(kCsv) +
               "set title 'FR3 pressing into the corner along two axes (faxes surface 1 0 1 0 0 0 "
               "5 0 0)'\nset xlabel 'time (s)'\nset ylabel 'force (N)'\nset yrange [-2:25]\n"
               "plot " +
               f + " every ::1 using 1:2 with lines lw 2 title 'down on the table', " + f +
               " every ::1 using 1:3 with lines dt 3 lc rgb 'black' title 'desired (table)', " + f +
               " every ::1 using 1:4 with lines lw 2 title 'forward on the face', " + f +
               " every ::1 using 1:5 with lines dt 2 lc rgb 'gray40' title 'desired (face)'");
}

void plot(const ForceStudyResult& r, const fs::path& out, std::vector<std::string>& written) {
    report::Plotter p(out / "plots");
    plotLaws(p, out);
    plotMaps(p, r, out);
    plotIntegratorsAndFr3(p, r, out);
    plotCorner(p, out);
    plotDisc(p, out);
    written = p.written();
}

report::Table lawsTable(const ForceStudyResult& r) {
    report::Table t{{"arm",
                     "law",
                     "how compared",
                     "gains (SI)",
                     "impact peak (N)",
                     "settling after contact (s)",
                     "sliding (s)",
                     "force error RMS, sliding (N)",
                     "force error peak, sliding (N)",
                     "path error RMS, sliding (mm)",
                     "path error peak, sliding (mm)",
                     "holding after the stop (s)",
                     "force error RMS, holding (N)",
                     "force error peak, holding (N)",
                     "friction |f_t|/f_n",
                     "lift-off height (mm)",
                     "peak energy residual (J)",
                     "posture RMS, sliding (rad)",
                     "posture peak, sliding (rad)",
                     "status"},
                    {}};
    for (const ForceMetrics& m : r.runs)
        t.rows.push_back({m.arm,
                          m.law,
                          m.footing,
                          m.gains,
                          fmt(m.impact_peak),
                          fmt(m.settle_time),
                          fmt(m.sliding.duration),
                          fmt(m.sliding.force_rms),
                          fmt(m.sliding.force_peak),
                          fmt(1e3 * m.sliding.path_rms),
                          fmt(1e3 * m.sliding.path_peak),
                          fmt(m.holding.duration),
                          fmt(m.holding.force_rms),
                          fmt(m.holding.force_peak),
                          fmt(m.friction_ratio),
                          fmt(1e3 * m.lift),
                          fmt(m.peak_energy_residual, "%.2g"),
                          fmt(m.sliding.posture_rms),
                          fmt(m.sliding.posture_peak),
                          m.ok ? "ok" : m.error});
    return t;
}

report::Table mapTable(const ForceStudyResult& r) {
    report::Table t{
        {"configuration", "F_d (N)", "surface k (Pa)", "contact stiffness k_e (N/m)",
         "mass along d (kg)", "k_fp (1/kg)", "other gains (SI)", "servo", "delay (ticks)",
         "force swing, 0.5-1 s (N)", "force swing, 1-1.5 s (N)", "mean force (N)", "measured",
         "predicted (spectral radius | pole abscissa 1/s)", "prediction", "sqrt(k_e k_fp) T",
         "sqrt(k_e (1 + m k_fp) / m) T", "status"},
        {}};
    for (const StabilityCell& c : r.map)
        t.rows.push_back(
            {c.configuration, fmt(c.force), fmt(c.stiffness), fmt(c.k_e), fmt(c.m), fmt(c.kfp),
             "k_fi " + fmt(c.kfi) + " 1/(kg s), k_vf " + fmt(c.kvf) +
                 " 1/s (Khatib's); motion kp " + fmt(c.kp) + " 1/s^2, kv " + fmt(c.kv) + " 1/s",
             c.sampled ? "1 kHz" : "continuous", std::to_string(c.delay), fmt(c.swing_first),
             fmt(c.force_swing), fmt(c.force_mean), c.stable ? "stable" : "unstable",
             fmt(c.predicted), c.predicted_stable ? "stable" : "unstable",
             c.sampled ? fmt(c.criterion_gain) : "-", c.sampled ? fmt(c.criterion_frequency) : "-",
             c.ok ? "ok" : c.error});
    return t;
}

report::Table integratorTable(const ForceStudyResult& r) {
    report::Table t{{"surface k (Pa)", "integrator", "accuracy", "peak energy residual (J)",
                     "steps", "evaluations", "wall time (s)", "status"},
                    {}};
    for (const ForceIntegratorRun& x : r.integrators)
        t.rows.push_back({fmt(x.stiffness), x.integrator, fmt(x.accuracy),
                          fmt(x.energy_residual, "%.2g"), std::to_string(x.steps),
                          std::to_string(x.evaluations), fmt(x.wall, "%.3g"),
                          x.ok ? "ok" : x.error});
    return t;
}

// The report's parameters as its sentences state them, read from the unified run's sidecar and
// its scene (claims: the test reads them back from the same files its own way).
struct Stated {
    std::string force, approach, stiffness, kp, kv;
};
Stated stated(const fs::path& runs, report::Claims& c) {
    const nlohmann::json j =
        nlohmann::json::parse(report::readFile(runs / "puma_unified.csv.json"));
    const nlohmann::json& k = j.at("contact");
    const Scene scene = loadScene(k.at("scene").get<std::string>());
    Stated s;
    s.force = c.say("param.fdes", k.at("fdes_N").get<double>(), "%g");
    s.approach = c.say("param.approach_cm_s", 100 * k.at("fapproach")[0].get<double>(), "%g");
    s.stiffness = c.say("param.stiffness", scene.surfaces.at(0).material.stiffness, "%g");
    s.kp = c.say("param.op_kp", j.at("op_kp").get<double>(), "%g");
    s.kv = c.say("param.op_kv", j.at("op_kv").get<double>(), "%g");
    return s;
}

// "A, B and C" of the laws' titles in the order of `key` (smallest first).
std::string ordered(const ForceStudyResult& r, const std::vector<std::string>& laws,
                    const std::function<double(const ForceMetrics&)>& key) {
    std::vector<std::string> v = laws;
    std::stable_sort(v.begin(), v.end(), [&](const std::string& a, const std::string& b) {
        return key(run(r, "puma", a)) < key(run(r, "puma", b));
    });
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i)
        out += (i == 0 ? "" : i + 1 == v.size() ? " and " : ", ") + std::string(lawTitle(v[i]));
    return out;
}

// The six laws' value of `metric`, each a claim "puma.LAW.ID": "a N under X, b N under Y, ...".
std::string perLaw(const ForceStudyResult& r, report::Claims& c, const std::string& id,
                   const std::function<double(const ForceMetrics&)>& metric, const char* unit) {
    std::string out;
    const auto& laws = forceLaws();
    for (std::size_t i = 0; i < laws.size(); ++i) {
        out += (i == 0                 ? ""
                : i + 1 == laws.size() ? " and "
                                       : ", ") +
               c.say("puma." + laws[i] + "." + id, metric(run(r, "puma", laws[i])), "%.3g") + " " +
               unit + " under " + lawTitle(laws[i]);
    }
    return out;
}

std::string lawFindings(const ForceStudyResult& r, const Stated& p, report::Claims& c) {
    const ForceMetrics &u = run(r, "puma", "unified"), &z = run(r, "puma", "impedance"),
                       &zm = run(r, "puma", "impedance-matched"), &n = run(r, "puma", "nonunified"),
                       &nm = run(r, "puma", "nonunified-matched");
    std::ostringstream s;
    s << "The slide's window runs from the `track` to the `release` command. Sliding is its rows "
         "whose slip exceeds "
      << c.say("param.sliding_cm_s", 100 * kSlidingSlip, "%g")
      << " cm/s: " << c.say("puma.unified.sliding_s", u.sliding.duration, "%.3g")
      << " s of it under Khatib's law, as the tool slides "
      << c.say("puma.unified.slide_cm", 100 * u.slide_length, "%.0f")
      << " cm; the stop and the hold after the last of them are a window of their own ("
      << c.say("puma.unified.holding_s", u.holding.duration, "%.3g")
      << " s). Every law runs the same task from the same start; the table says how each is set "
         "against Khatib's law, its gains in SI units.\n\n";
    const auto rms = [](const ForceMetrics& m) { return m.sliding.force_rms; };
    s << "While the tool slides, the pressing force's error from " << p.force << " N is "
      << perLaw(r, c, "sliding_force_rms", rms, "N RMS") << ". Its peaks while sliding are "
      << perLaw(
             r, c, "sliding_force_peak", [](const ForceMetrics& m) { return m.sliding.force_peak; },
             "N")
      << ". By the RMS while sliding the order, best first, is " << ordered(r, forceLaws(), rms)
      << ".\n\n";
    s << "Holding after the stop, the errors are "
      << perLaw(
             r, c, "holding_force_rms", [](const ForceMetrics& m) { return m.holding.force_rms; },
             "N RMS")
      << "; the peaks there "
      << perLaw(
             r, c, "holding_force_peak", [](const ForceMetrics& m) { return m.holding.force_peak; },
             "N")
      << ".\n\n";
    s << "Along the surface, while sliding, Khatib's law keeps the tip "
      << c.say("puma.unified.sliding_path_rms_mm", 1e3 * u.sliding.path_rms, "%.3g")
      << " mm RMS off its path, its non-dynamic form "
      << c.say("puma.nonunified.sliding_path_rms_mm", 1e3 * n.sliding.path_rms, "%.3g")
      << " mm with Λ → 1 kg (the lab's gains then a spring of " << p.kp
      << " N/m against friction) and "
      << c.say("puma.nonunified-matched.sliding_path_rms_mm", 1e3 * nm.sliding.path_rms, "%.3g")
      << " mm at matched stiffness (Λ → Λ at the start). The impact at the approach speed peaks "
         "at "
      << c.say("puma.unified.impact_peak", u.impact_peak, "%.3g")
      << " N under Khatib's law; under impedance it peaks at "
      << c.say("puma.impedance.impact_peak", z.impact_peak, "%.3g") << " N at its own damping ("
      << c.say("param.impedance_D", z.impedance_damping, "%.4g") << " N s/m) and "
      << c.say("puma.impedance-matched.impact_peak", zm.impact_peak, "%.3g")
      << " N at the unified law's damping along d ("
      << c.say("param.matched_D", zm.impedance_damping, "%.4g") << " N s/m, with the stiffness "
      << c.say("param.matched_K", zm.impedance_stiffness, "%.4g")
      << " N/m). Khatib's law settles within 5 % of the desired force "
      << c.say("puma.unified.settle", u.settle_time, "%.3g")
      << " s after contact, impedance at its own gains "
      << c.say("puma.impedance.settle", z.settle_time, "%.3g") << " s and matched "
      << c.say("puma.impedance-matched.settle", zm.settle_time, "%.3g")
      << " s. Sliding, the tangential force is "
      << c.say("puma.unified.friction", u.friction_ratio, "%.3g")
      << " of the normal force, the scene's dynamic friction coefficient. The energy balance "
      << "closes to " << c.say("puma.unified.energy", u.peak_energy_residual, "%.2g")
      << " J through impact, holding, sliding and lift-off.";
    return s.str();
}

// The largest stable and the smallest unstable value of a criterion over `cells`, and whether
// it separates them.
struct Separation {
    double max_stable = 0, min_unstable = 1e300;
    long stable = 0, unstable = 0;
    bool separates() const { return stable > 0 && unstable > 0 && max_stable < min_unstable; }
};
Separation separation(const std::vector<const StabilityCell*>& cells,
                      double StabilityCell::*criterion) {
    Separation s;
    for (const StabilityCell* x : cells) {
        if (x->stable) {
            s.max_stable = std::max(s.max_stable, x->*criterion);
            ++s.stable;
        } else {
            s.min_unstable = std::min(s.min_unstable, x->*criterion);
            ++s.unstable;
        }
    }
    return s;
}

std::string separationText(const Separation& s, const std::string& id, const std::string& name,
                           report::Claims& c) {
    if (s.stable == 0 || s.unstable == 0)
        return name + " cannot be judged here (every cell " +
               (s.unstable == 0 ? "settled" : "oscillated") + ")";
    return name + (s.separates() ? " separates them" : " does not separate them") +
           " (largest stable " + c.say(id + ".max_stable", s.max_stable, "%.3g") +
           ", smallest unstable " + c.say(id + ".min_unstable", s.min_unstable, "%.3g") + ")";
}

std::string mapFindings(const ForceStudyResult& r, report::Claims& c) {
    std::ostringstream s;
    s << "Each cell presses the tool at rest 20 % past its desired force and holds for "
      << c.say("param.map_s", MapWindows{}.last_to, "%g")
      << " s. A cell is stable when the pressing force's peak-to-peak over the last 0.5 s is "
         "below "
      << c.say("param.settled_mN", 1e3 * kSettledSwing, "%g") << " mN, or at most "
      << c.say("param.decay_pct", 100 * kDecayRatio, "%g")
      << " % of that over the 0.5 s before it (from 0.5 s, past the press's first transient) "
         "with the contact held (the force above zero throughout): it settled, or it still "
         "decays. Any other swing, however small, is a sustained oscillation, and one that "
         "loses the contact a limit cycle. ";
    std::vector<const StabilityCell*> sampled_no_delay;
    for (const MapGroup& g : mapGroups()) {
        long cells = 0, unstable = 0, agree = 0;
        double mass = 0;
        for (const StabilityCell& x : r.map) {
            if (!inGroup(x, g)) continue;
            ++cells;
            unstable += !x.stable;
            agree += x.stable == x.predicted_stable;
            mass += x.m;
            if (g.sampled && g.delay == 0) sampled_no_delay.push_back(&x);
        }
        const std::string k = "map." + g.id.substr(10);  // "map.1khz", "map.delay1", ...
        mass /= static_cast<double>(
            std::max(cells, 1L));  // the cells' mean (the press sits deeper on softer tables)
        s << "For " << g.title << " (" << c.say(k + ".mass", mass, "%.3g") << " kg along d) "
          << c.count(k + ".unstable", unstable) << " of " << c.count(k + ".cells", cells)
          << " cells do not settle and the closed-loop model (control/ForceStability.h"
          << (g.sampled ? ", the sampled loop" : ", the continuous poles") << ") predicts "
          << c.count(k + ".agree", agree) << " of the outcomes. ";
    }
    s << "Over the 1 kHz cells without delay of both configurations, "
      << separationText(separation(sampled_no_delay, &StabilityCell::criterion_gain),
                        "map.criterion.gain", "sqrt(k_e k_fp) T", c)
      << "; "
      << separationText(separation(sampled_no_delay, &StabilityCell::criterion_frequency),
                        "map.criterion.frequency", "sqrt(k_e (1 + m k_fp) / m) T", c)
      << ". Under Khatib's law the force loop along d is m x'' = m F*_f + F_d - f_s, so its gain "
         "through the contact is k_e k_fp whatever the mass m.";
    return s.str();
}

std::string integratorFindings(const ForceStudyResult& r, report::Claims& c) {
    std::ostringstream s;
    for (const double k : {1e7, 1e10}) {
        const ForceIntegratorRun* best = nullptr;
        const ForceIntegratorRun *rkm = nullptr, *bdf = nullptr;
        for (const ForceIntegratorRun& x : r.integrators) {
            if (x.stiffness != k || !x.ok) continue;
            if (!best || x.energy_residual < best->energy_residual) best = &x;
            if (x.accuracy == 1e-6 && x.integrator == "rkm") rkm = &x;
            if (x.accuracy == 1e-6 && x.integrator == "cvode-bdf") bdf = &x;
        }
        if (!best || !rkm || !bdf) continue;
        const std::string e = decadeName(k);
        s << "On the " << e << " Pa table at accuracy 1e-6, rkm takes "
          << c.count("int." + e + ".rkm.evaluations", rkm->evaluations)
          << " evaluations (energy residual "
          << c.say("int." + e + ".rkm.energy", rkm->energy_residual, "%.2g")
          << " J) and CVODE's BDF "
          << c.count("int." + e + ".cvode-bdf.evaluations", bdf->evaluations) << " ("
          << c.say("int." + e + ".cvode-bdf.energy", bdf->energy_residual, "%.2g")
          << " J); the smallest residual, "
          << c.say("int." + e + ".best.energy", best->energy_residual, "%.2g") << " J, is "
          << best->integrator << "'s. ";
    }
    return s.str();
}

// A 3-D view of runs on a scene: the surfaces, the arms and the contact force as an arrow.
// Several axes under Khatib's law: the corner's two forces, the path along the edge, friction.
std::string cornerFindings(const ForceStudyResult& r, report::Claims& c) {
    const CornerMetrics& k = r.corner;
    if (!k.ok) return "The corner run stopped: " + k.error + ".";
    return "Several force axes under Khatib's law (osclab's option, `faxes surface 1 0 1 0 0 0 F "
           "0 0`): the FR3 presses " +
           c.say("corner.fdes_N", k.table_force, "%g") +
           " N down on the table and F = " + c.say("corner.face_N", k.face_force, "%g") +
           " N forward on the block's face at once, in the edge where they meet, and slides " +
           c.say("corner.slide_cm", 100 * k.slide_length, "%.0f") +
           " cm along it. The selection takes the surface frame's x and z (each force loop "
           "through Lambda, F = Lambda Omega F*_m + Omega~ W_d + Lambda Omega~ F*_f + mu + p); "
           "the motion law keeps y, the track, and the orientation. While it slides (" +
           c.say("corner.sliding_s", k.sliding_s, "%.2f") +
           " s of rows above 1 cm/s) the table's force is off by " +
           c.say("corner.table_rms", k.table_rms, "%.3g") + " N RMS (peak " +
           c.say("corner.table_peak", k.table_peak, "%.3g") + " N) and the face's by " +
           c.say("corner.face_rms", k.face_rms, "%.3g") + " N RMS (peak " +
           c.say("corner.face_peak", k.face_peak, "%.3g") +
           " N); neither contact is lost, the smallest forces being " +
           c.say("corner.table_min", k.table_min, "%.3g") + " N and " +
           c.say("corner.face_min", k.face_min, "%.3g") + " N. The tip is " +
           c.say("corner.path_rms_mm", 1e3 * k.path_rms, "%.3g") + " mm RMS (peak " +
           c.say("corner.path_peak_mm", 1e3 * k.path_peak, "%.3g") +
           " mm) off its path along the edge, against a friction along it of " +
           c.say("corner.friction", k.friction_ratio, "%.3f") +
           " times the two normal forces together (both surfaces' dynamic coefficient is " +
           c.say("param.mu_dynamic", 0.3, "%g") + ")." +
           (r.corner_fdir.ok
                ? " The same slide with fdir alone (`faxes off`), the face under the motion law "
                  "aimed at the tool just touching it, reads between " +
                      c.say("corner_fdir.face_min", r.corner_fdir.face_min, "%.3g") + " and " +
                      c.say("corner_fdir.face_max", r.corner_fdir.face_max, "%.3g") +
                      " N on the face while sliding, never pressing it (a reading below zero is "
                      "the table's friction along x, since the face can only push): a motion law "
                      "holds the position it is given, and pressing the face takes the face's "
                      "own force axis."
                : " The slide with fdir alone stopped: " + r.corner_fdir.error + ".");
}

// Orientation compliance: the flat tool's tilt and moment, free to turn and held.
std::string discFindings(const ForceStudyResult& r, report::Claims& c) {
    const DiscMetrics &f = r.disc_free, &h = r.disc_held;
    if (!f.ok || !h.ok) return "A flat-tool run stopped: " + (f.ok ? h.error : f.error) + ".";
    return "Orientation compliance (osclab's option, `faxes surface 0 0 1 1 1 0`: force along d, "
           "zero moment about the surface frame's x and y, `fgains moment` " +
           c.say("param.kmp", r.disc_moment_gains[0], "%g") + " " +
           c.say("param.kmi", r.disc_moment_gains[1], "%g") + " " +
           c.say("param.kmv", r.disc_moment_gains[2], "%g") +
           "): the FR3 presses a flat tool, three spheres on a " +
           c.say("param.disc_ring_cm",
                 100 * loadScene(dataDirectory() + "/scenes/disc.yaml").tool.ring, "%g") +
           " cm ring about its axis (data/scenes/disc.yaml), on the tilted plane with its face " +
           c.say("disc_free.tilt_start", f.tilt_start, "%.1f") +
           " deg off the plane, then slides it " +
           c.say("disc_free.slide_cm", 100 * f.slide_length, "%.0f") +
           " cm along the plane. Free to turn, the face "
           "lies flat by the end of the press (" +
           c.say("disc_free.tilt_contact", f.tilt_contact, "%.2g") + " deg off) and stays within " +
           c.say("disc_free.tilt_peak", f.tilt_peak, "%.2g") + " deg of it while it slides (" +
           c.say("disc_free.sliding_s", f.sliding_s, "%.2f") +
           " s above 1 cm/s), the moment about the tip across the normal " +
           c.say("disc_free.moment_rms", f.moment_rms, "%.3g") + " N m RMS (peak " +
           c.say("disc_free.moment_peak", f.moment_peak, "%.3g") +
           " N m) and the pressing force off by " +
           c.say("disc_free.force_rms", f.force_rms, "%.3g") +
           " N RMS. With fdir alone the motion law holds the orientation it was given: the face "
           "stays " +
           c.say("disc_held.tilt_contact", h.tilt_contact, "%.3g") +
           " deg off the plane, on the edge of its ring, and while it slides the moment is " +
           c.say("disc_held.moment_rms", h.moment_rms, "%.3g") + " N m RMS (peak " +
           c.say("disc_held.moment_peak", h.moment_peak, "%.3g") + " N m), the force off by " +
           c.say("disc_held.force_rms", h.force_rms, "%.3g") + " N RMS.";
}

view::View sceneView(const std::string& id, const std::string& title, const std::string& model,
                     const std::string& scene, const fs::path& runs,
                     const std::vector<std::pair<std::string, std::string>>& files) {
    const RobotModel arm = loadModelFile(dataDirectory() + "/models/" + model);
    view::View v;
    v.id = id;
    v.title = title;
    v.surfaces = loadScene(dataDirectory() + "/scenes/" + scene).surfaces;
    for (const auto& [label, file] : files)
        v.runs.push_back(view::viewRun(arm, GatherFile((runs / file).string()), label));
    return v;
}

}  // namespace

std::vector<std::string> writeForceReport(const ForceStudyResult& r, const ForceStudyOptions& o) {
    const fs::path out = o.out_dir;
    std::vector<std::string> written;
    plot(r, out, written);
    const report::Table laws = lawsTable(r), map = mapTable(r), ints = integratorTable(r);
    report::writeFile(out / "table_laws.csv", laws.csv());
    report::writeFile(out / "table_map.csv", map.csv());
    report::writeFile(out / "table_integrators.csv", ints.csv());

    report::Report rep("Motion and force: pressing, sliding and lifting off a surface");
    report::Claims c;
    const Stated p = stated(out / "runs", c);
    rep.paragraph(
        "The kit PUMA 560 approaches a table at " + p.approach + " cm/s, presses with " + p.force +
        " N, slides along a line holding the force and lifts off (data/scenes/table.yaml: a hard "
        "rubber, E/(1 - nu^2) = " +
        p.stiffness +
        " Pa, under a 1 cm steel sphere at the tool, "
        "Simbody's Hertz contact with Hunt-Crossley dissipation and friction). The motion law is "
        "the lab's (kp " +
        p.kp + ", kv " + p.kv +
        ", its limits); the force law, along the table's normal, is osclab's addition "
        "(docs/control.md): Khatib's unified motion/force control (1987, the default), "
        "F = Lambda Omega F*_m + Omega~ F_d + Lambda Omega~ F*_f + mu + p, its force loop "
        "through Lambda; beside it the direct force command (an option), the non-dynamic form "
        "(Lambda -> 1, and Lambda at the start: matched stiffness) and Hogan's impedance at its "
        "own gains and matched to the unified law along d.");
    rep.heading("Six laws, one task");
    rep.figures(out / "plots", "plots", {"force_time", "path_error"});
    {
        const std::string text = lawFindings(r, p, c);  // paragraphs apart by blank lines
        std::size_t from = 0;
        for (std::size_t at; (at = text.find("\n\n", from)) != std::string::npos; from = at + 2)
            rep.paragraph(text.substr(from, at - from));
        rep.paragraph(text.substr(from));
    }
    rep.view(sceneView("force-puma",
                       "in 3-D: three of the laws on the table, the contact force as an arrow",
                       "puma560.yaml", "table.yaml", out / "runs",
                       {{"unified", "puma_unified.csv"},
                        {"non-dynamic", "puma_nonunified.csv"},
                        {"impedance", "puma_impedance.csv"}}));
    rep.table(laws);
    rep.heading("Where the force loop goes unstable");
    rep.figures(out / "plots", "plots",
                {"stability_1khz", "stability_continuous", "stability_delay1", "stability_reach"});
    rep.paragraph(mapFindings(r, c));
    rep.table(map);
    rep.heading("Integrators on stiff contact");
    rep.figures(out / "plots", "plots", {"work_precision_1e7", "work_precision_1e10"});
    rep.paragraph(integratorFindings(r, c));
    rep.table(ints);
    rep.heading("The FR3 wiping a tilted plane");
    rep.figures(out / "plots", "plots", {"fr3_force"});
    const ForceMetrics& f = run(r, "fr3", "unified");
    rep.paragraph(
        "The FR3 presses " + p.force + " N on a plane tilted 15 deg and slides " +
        c.say("fr3.unified.slide_cm", 100 * f.slide_length, "%.0f") +
        " cm along it, its posture task in the null space of the pose. While it slides the "
        "force's error is " +
        c.say("fr3.unified.sliding_force_rms", f.sliding.force_rms, "%.3g") + " N RMS (peak " +
        c.say("fr3.unified.sliding_force_peak", f.sliding.force_peak, "%.3g") + " N) and the tip " +
        c.say("fr3.unified.sliding_path_rms_mm", 1e3 * f.sliding.path_rms, "%.3g") +
        " mm RMS off its path along the plane. Its posture strays from the posture task's "
        "goal by up to " +
        c.say("fr3.unified.sliding_posture_peak", f.sliding.posture_peak, "%.3g") + " rad (" +
        c.say("fr3.unified.sliding_posture_rms", f.sliding.posture_rms, "%.3g") +
        " rad RMS) while sliding: the pose task takes six of the arm's seven directions and "
        "the posture task acts only in the one left, through the null-space projector, so the "
        "elbow drifts as the slide carries the hand away; the posture is not held, only "
        "pulled on.");
    rep.view(sceneView("force-fr3", "in 3-D: the FR3 on the tilted plane", "fr3.yaml",
                       "tilted.yaml", out / "runs", {{"unified", "fr3_unified.csv"}}));
    rep.heading("A flat tool free to turn: orientation compliance");
    rep.figures(out / "plots", "plots", {"fr3_disc"});
    rep.paragraph(discFindings(r, c));
    rep.heading("The FR3 pressing into a corner along two axes");
    rep.figures(out / "plots", "plots", {"fr3_corner"});
    rep.paragraph(cornerFindings(r, c));
    rep.write(out);
    report::writeFile(out / "claims.json", c.json());
    return written;
}

}  // namespace osclab
