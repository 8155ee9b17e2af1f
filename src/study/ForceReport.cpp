// The force study's figures, tables and report (study/ForceStudy.h): every number a sentence
// states is a claim (claims.json), recomputed from the runs by tests/study/test_ForceStudy.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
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
    if (law == "unified") return "unified, dynamic (through Lambda)";
    if (law == "nonunified") return "unified, non-dynamic (J^T F + G)";
    return "impedance (Hogan), natural inertia";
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
    const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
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

// The stability maps, at 1 kHz and continuous.
void plotMaps(report::Plotter& p, const ForceStudyResult& r, const fs::path& out) {
    // The stability map: measured (filled: stable, cross: not), predicted (the open square's
    // colour: green stable, red unstable).
    for (const bool sampled : {true, false}) {
        const fs::path data =
            out / "plots" / (std::string("map_") + (sampled ? "1khz" : "continuous") + ".csv");
        std::ostringstream s;
        s << "stiffness_Pa,kfp,stable,predicted_stable\n";
        for (const StabilityCell& c : r.map)
            if (c.sampled == sampled)
                s << c.stiffness << "," << c.kfp << "," << c.stable << "," << c.predicted_stable
                  << "\n";
        report::writeFile(data, s.str());
        const std::string src = report::gnuplotFile(data) + " every ::1 using 1";
        p.plot(std::string("stability_") + (sampled ? "1khz" : "continuous"),
               std::string(kCsv) + "set title 'Unified law, " +
                   (sampled ? std::string("1 kHz servo") : std::string("continuous servo")) +
                   ": stable (dot) or not (cross), predicted stable (green) or not (red)'\n"
                   "set logscale xy\nset format x '10^{%L}'\nset xrange [3e4:3e10]\n"
                   "set yrange [0.05:200]\nset xlabel 'surface stiffness k (Pa)'\n"
                   "set ylabel 'force gain k_{fp}'\nset key outside right top\n"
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

void plot(const ForceStudyResult& r, const fs::path& out, std::vector<std::string>& written) {
    report::Plotter p(out / "plots");
    plotLaws(p, out);
    plotMaps(p, r, out);
    plotIntegratorsAndFr3(p, r, out);
    written = p.written();
}

report::Table lawsTable(const ForceStudyResult& r) {
    report::Table t{
        {"arm", "law", "impact peak (N)", "settling after contact (s)",
         "force error RMS, slide (N)", "force error peak, slide (N)", "path error RMS (mm)",
         "path error peak (mm)", "friction |f_t|/f_n", "lift-off height (mm)",
         "peak energy residual (J)", "posture RMS (rad)", "status"},
        {}};
    for (const ForceMetrics& m : r.runs)
        t.rows.push_back({m.arm, m.law, fmt(m.impact_peak), fmt(m.settle_time), fmt(m.force_rms),
                          fmt(m.force_peak), fmt(1e3 * m.path_rms), fmt(1e3 * m.path_peak),
                          fmt(m.friction_ratio), fmt(1e3 * m.lift),
                          fmt(m.peak_energy_residual, "%.2g"), fmt(m.posture_rms),
                          m.ok ? "ok" : m.error});
    return t;
}

report::Table mapTable(const ForceStudyResult& r) {
    report::Table t{{"surface k (Pa)", "contact stiffness k_e (N/m)", "mass along d (kg)", "kfp",
                     "servo", "force swing, 1.2-1.5 s (N)", "mean force (N)", "measured",
                     "predicted (spectral radius | pole abscissa 1/s)", "prediction", "status"},
                    {}};
    for (const StabilityCell& c : r.map)
        t.rows.push_back({fmt(c.stiffness), fmt(c.k_e), fmt(c.m), fmt(c.kfp),
                          c.sampled ? "1 kHz" : "continuous", fmt(c.force_swing), fmt(c.force_mean),
                          c.stable ? "stable" : "unstable", fmt(c.predicted),
                          c.predicted_stable ? "stable" : "unstable", c.ok ? "ok" : c.error});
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

std::string lawFindings(const ForceStudyResult& r, const Stated& p, report::Claims& c) {
    const ForceMetrics &u = run(r, "puma", "unified"), &n = run(r, "puma", "nonunified"),
                       &z = run(r, "puma", "impedance");
    std::ostringstream s;
    s << "While the tool slides " << c.say("puma.unified.slide_cm", 100 * u.slide_length, "%.0f")
      << " cm on the table, the unified law holds the pressing force within "
      << c.say("puma.unified.force_peak", u.force_peak, "%.3g") << " N of " << p.force << " N ("
      << c.say("puma.unified.force_rms", u.force_rms, "%.3g") << " N RMS); its non-dynamic "
      << "counterpart within " << c.say("puma.nonunified.force_peak", n.force_peak, "%.3g")
      << " N and impedance within " << c.say("puma.impedance.force_peak", z.force_peak, "%.3g")
      << " N. Along the surface the dynamic law keeps the tip "
      << c.say("puma.unified.path_rms_mm", 1e3 * u.path_rms, "%.3g")
      << " mm RMS off its path, the non-dynamic one "
      << c.say("puma.nonunified.path_rms_mm", 1e3 * n.path_rms, "%.3g")
      << " mm: without Λ the lab's gains are a soft spring against friction. The impact at "
      << "the approach speed peaks at " << c.say("puma.unified.impact_peak", u.impact_peak, "%.3g")
      << " N under the unified law and "
      << c.say("puma.impedance.impact_peak", z.impact_peak, "%.3g")
      << " N under impedance, which has no force loop: the surface and the spring ring until the "
      << "damping stops them. The unified law settles within 5 % of the desired force "
      << c.say("puma.unified.settle", u.settle_time, "%.3g") << " s after contact. Sliding, "
      << "the tangential force is " << c.say("puma.unified.friction", u.friction_ratio, "%.3g")
      << " of the normal force, the scene's dynamic friction coefficient. The energy balance "
      << "closes to " << c.say("puma.unified.energy", u.peak_energy_residual, "%.2g")
      << " J through impact, holding, sliding and lift-off.";
    return s.str();
}

std::string mapFindings(const ForceStudyResult& r, report::Claims& c) {
    long sampled = 0, agree = 0, unstable = 0, cont = 0, cont_stable = 0, cont_agree = 0;
    for (const StabilityCell& x : r.map) {
        if (x.sampled) {
            ++sampled;
            agree += x.stable == x.predicted_stable;
            unstable += !x.stable;
        } else {
            ++cont;
            cont_stable += x.stable;
            cont_agree += x.stable == x.predicted_stable;
        }
    }
    std::ostringstream s;
    s << "At the 1 kHz servo " << c.count("map.sampled.unstable", unstable) << " of "
      << c.count("map.sampled.cells", sampled)
      << " cells do not settle (their force's swing holds or grows), where the contact is stiff "
         "and the force gain high: the loop "
      << "along the pressed direction is a mass on the contact's spring whose force is sampled "
      << "and held, and its discrete poles leave the unit circle once the contact's natural "
      << "frequency times the period grows past what the gain allows. The closed-loop model "
      << "(control/ForceStability.h) predicts " << c.count("map.sampled.agree", agree)
      << " of these outcomes. With the continuous servo "
      << c.count("map.continuous.stable", cont_stable) << " of the same cells settle and "
      << "the model, whose continuous poles have negative real parts for every positive gain "
      << "here, predicts " << c.count("map.continuous.agree", cont_agree) << ".";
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
        ", its limits); the force law, along the "
        "table's normal, is osclab's addition: Khatib's unified motion/force control and Hogan's "
        "impedance (docs/control.md).");
    rep.heading("Three laws, one task");
    rep.figures(out / "plots", "plots", {"force_time", "path_error"});
    rep.paragraph(lawFindings(r, p, c));
    rep.view(sceneView("force-puma",
                       "in 3-D: the three laws on the table, the contact force as an arrow",
                       "puma560.yaml", "table.yaml", out / "runs",
                       {{"unified", "puma_unified.csv"},
                        {"non-dynamic", "puma_nonunified.csv"},
                        {"impedance", "puma_impedance.csv"}}));
    rep.table(laws);
    rep.heading("Where the force loop goes unstable");
    rep.figures(out / "plots", "plots", {"stability_1khz", "stability_continuous"});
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
        " cm along it, its posture task in the null space of the pose. The force stays within " +
        c.say("fr3.unified.force_peak", f.force_peak, "%.3g") + " N of " + p.force + " N (" +
        c.say("fr3.unified.force_rms", f.force_rms, "%.3g") + " N RMS) and the tip " +
        c.say("fr3.unified.path_rms_mm", 1e3 * f.path_rms, "%.3g") +
        " mm RMS off its path along the plane.");
    rep.view(sceneView("force-fr3", "in 3-D: the FR3 on the tilted plane", "fr3.yaml",
                       "tilted.yaml", out / "runs", {{"unified", "fr3_unified.csv"}}));
    rep.write(out);
    report::writeFile(out / "claims.json", c.json());
    return written;
}

}  // namespace osclab
