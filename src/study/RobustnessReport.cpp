// The robustness study's tables and narrative: every number a claim (claims.json, checked by the
// study's test), and the report around them. The sweeps and figures are in RobustnessStudy.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "model/ModelFile.h"
#include "study/Claims.h"
#include "study/Report.h"
#include "study/RobustnessParts.h"

namespace osclab::robustness {

namespace fs = std::filesystem;
using report::fmt;

namespace {

// ---- tabulate -----------------------------------------------------------------------------------

report::Table cellTable(const Study& s, const std::string& sweep) {
    const GainUnits u = gainUnits(sweep);
    report::Table t{
        {std::string("kp (") + u.kp + ")", std::string("kv (") + u.kv + ")", "link error (+-%)",
         "payload (kg)", "cases", "failed", "median RMS error (mm)", "10 % (mm)", "90 % (mm)",
         "median final error (mm)", "reached within 1 mm", "peak |torque|/limit"},
        {}};
    for (const RobustnessCell& c : s.r.cells) {
        if (c.sweep != sweep) continue;
        t.rows.push_back({fmt(c.kp, "%.0f"), fmt(2 * std::sqrt(c.kp), "%.0f"),
                          fmt(100 * c.eps, "%.0f"), fmt(c.payload, "%.3g"), std::to_string(c.cases),
                          std::to_string(c.failed), fmt(1e3 * c.median, "%.3g"),
                          fmt(1e3 * c.p10, "%.3g"), fmt(1e3 * c.p90, "%.3g"),
                          fmt(1e3 * c.median_final, "%.3g"), report::pct(c.reached),
                          fmt(c.peak_torque, "%.3g")});
    }
    return t;
}

// Per sweep and gain set: the worst cell and how often the goal is reached, over all cells and
// at the largest errors.
report::Table gainTable(const Study& s) {
    report::Table t{
        {"arm, controller", "gains", "worst median RMS (mm)", "worst 90 % (mm)",
         "reached within 1 mm (all cases)", "reached at the largest errors", "peak |torque|/limit"},
        {}};
    for (const SweepDef& d : s.sweeps) {
        for (double kp : s.g.kp) {
            double worst = 0, worst90 = 0, reached = 0, torque = 0;
            int n = 0;
            for (const RobustnessCell& c : s.r.cells) {
                if (c.sweep != d.name || c.kp != kp) continue;
                worst = std::max(worst, c.median);
                worst90 = std::max(worst90, c.p90);
                reached += c.reached;
                torque = std::max(torque, c.peak_torque);
                ++n;
            }
            const RobustnessCell* big = cell(s, d.name, kp, s.g.eps.back(), s.g.payload.back());
            t.rows.push_back({std::string(d.title) + ", " + d.controller, gainsTitle(kp, d.name),
                              fmt(1e3 * worst, "%.3g"), fmt(1e3 * worst90, "%.3g"),
                              report::pct(n ? reached / n : 0),
                              big ? report::pct(big->reached) : "", fmt(torque, "%.3g")});
        }
    }
    return t;
}

// ---- narrate (every number a claim: claims.json) ----------------------------------------------

// The narrative's words for grid values and results, each recorded as a claim.
struct Say {
    const Study& s;
    report::Claims& c;
    // "kp 400": the grid's i-th gain.
    std::string kp(double v) {
        const auto i = std::find(s.g.kp.begin(), s.g.kp.end(), v) - s.g.kp.begin();
        return "kp " + c.say("grid.kp." + std::to_string(i), v, "%.0f");
    }
    std::string eps(double v) {  // "±30 %"
        const auto i = std::find(s.g.eps.begin(), s.g.eps.end(), v) - s.g.eps.begin();
        return "±" + c.say("grid.eps." + std::to_string(i), 100 * v, "%.0f") + " %";
    }
    std::string kg(double v) {
        const auto i = std::find(s.g.payload.begin(), s.g.payload.end(), v) - s.g.payload.begin();
        return c.say("grid.payload." + std::to_string(i), v, "%.3g") + " kg";
    }
    // A cell's median RMS (or final) error, "20.3 mm".
    std::string median(const std::string& sweep, double kp, double e, double m,
                       bool final = false) {
        const RobustnessCell* x = cell(s, sweep, kp, e, m);
        const double v = x ? (final ? x->median_final : x->median) : kNaN;
        const auto ki = std::find(s.g.kp.begin(), s.g.kp.end(), kp) - s.g.kp.begin();
        const auto ei = std::find(s.g.eps.begin(), s.g.eps.end(), e) - s.g.eps.begin();
        const auto mi = std::find(s.g.payload.begin(), s.g.payload.end(), m) - s.g.payload.begin();
        return c.say("cell." + sweep + "." + std::to_string(ki) + "." + std::to_string(ei) + "." +
                         std::to_string(mi) + (final ? ".median_final_mm" : ".median_mm"),
                     1e3 * v, "%.3g") +
               " mm";
    }
};

std::string sizeFindings(const Study& s, report::Claims& c) {
    long cases = 0, failed = 0;
    double cpu = 0;
    for (const RobustnessSweep& w : s.r.sweeps) {
        cases += w.cases;
        failed += w.failed;
        cpu += w.cpu_seconds;
    }
    const double per_case = cases ? cpu / static_cast<double>(cases) : 0;
    const double hours = static_cast<double>(s.r.full_cases) * per_case / 3600;
    std::ostringstream f;
    f << "**Size.** This run: " << c.count("size.cases", cases) << " cases in "
      << c.count("size.sweeps", static_cast<long>(s.r.sweeps.size())) << " sweeps ("
      << c.count("size.failed", failed) << " failed), " << c.say("size.cpu_s", cpu, "%.0f")
      << " CPU-seconds of cases, " << c.say("size.per_case_s", per_case, "%.2f")
      << " s per case on this machine. The full study (`study_robustness` without `--quick`: its "
         "grid is in the specs, `--specs-only` writes them) has "
      << c.count("size.full_cases", s.r.full_cases) << " cases, about "
      << c.say("size.full_cpu_hours", hours, "%.1f")
      << " CPU-hours at this run's rate per case (the servo, not the accuracy, sets the steps): "
         "a cluster job (see the last section), or "
      << c.say("size.full_hours_per_core",
               hours / std::max(1u, std::thread::hardware_concurrency()), "%.1f")
      << " hours with one job per core here. Every case is integrated by `" << s.g.integrator
      << "` at the accuracy its spec sets: osclab's option, not the default `rkm` (Dormand and "
         "Prince's error-controlled pair on osclab's own joint-space dynamics, without a Simbody "
         "realization per evaluation; docs/control.md and docs/performance.md).";
    return f.str();
}

std::string payloadFindings(const Study& s, report::Claims& c) {
    Say say{s, c};
    const double m = s.g.payload.back(), lab = s.g.kp.front(), stiff = s.g.kp.back();
    const std::vector<std::string> compared = {"puma_track", "puma_ntrack", "fr3_track"};
    std::ostringstream f;
    f << "**Payload.** With the links exact, the median RMS error grows with the unmodelled "
         "payload. At "
      << say.kg(m) << " and the lab's gains: ";
    for (const std::string& w : compared)
        f << w << " " << say.median(w, lab, 0, m) << " (" << say.median(w, lab, 0, 0)
          << " without payload); ";
    f << "at " << say.kp(stiff) << ": ";
    for (const std::string& w : compared) f << w << " " << say.median(w, stiff, 0, m) << "; ";
    f << c.say("payload.gain_ratio", stiff / lab, "%.3g")
      << " times the gain divides the error by ";
    for (const std::string& w : compared)
        f << c.say("payload.divides." + w, median(s, w, lab, 0, m) / median(s, w, stiff, 0, m),
                   "%.3g")
          << " (" << w << ")" << (w == compared.back() ? "" : ", ");
    f << ": against a constant load the loop is a spring of stiffness kp (track: kp·Λ).";
    if (s.r.statics.ok) {
        const PayloadStatics& st = s.r.statics;
        const RobustnessCell *t = cell(s, "puma_track", stiff, 0, m),
                             *n = cell(s, "puma_ntrack", stiff, 0, m);
        f << " **Why.** The load hangs at the flange, "
          << c.say("statics.r_m", loadModelFile(defaultModelPath()).tool.p_tool_op.norm(), "%.3g")
          << " m from the operational point: there it is the wrench w = [m g; r × m g]. At rest "
             "at B it is balanced under track when Λ F = −w, that is e = Λ⁻¹w/kp, and under "
             "ntrack when F = −w, e = w/kp. From the model's Λ at B: "
          << c.say("statics.track_mm", 1e3 * st.track * m / stiff, "%.3g") << " mm (track) and "
          << c.say("statics.ntrack_mm", 1e3 * st.ntrack * m / stiff, "%.3g") << " mm (ntrack) at "
          << say.kg(m) << " and " << say.kp(stiff);
        if (t && n)
            f << "; the runs end at " << say.median("puma_track", stiff, 0, m, true) << " and "
              << say.median("puma_ntrack", stiff, 0, m, true);
        f << ". Λ at B divides the same load's displacement by "
          << c.say("statics.lambda_ratio", st.ntrack / st.track, "%.3g") << ".";
    } else {
        f << " (The statics could not be computed: " << s.r.statics.error << ".)";
    }
    return f.str();
}

std::string linkFindings(const Study& s, report::Claims& c) {
    Say say{s, c};
    const double e = s.g.eps.back();
    std::ostringstream f;
    f << "**Link errors.** Without payload, link mass and centre-of-mass errors of up to "
      << say.eps(e) << " give median RMS errors of ";
    for (const std::string w : {"puma_track", "puma_ntrack", "fr3_track"}) {
        f << w << ": ";
        for (double kp : s.g.kp) {
            const RobustnessCell* x = cell(s, w, kp, e, 0);
            if (!x) continue;
            const auto ki = std::find(s.g.kp.begin(), s.g.kp.end(), kp) - s.g.kp.begin();
            f << say.median(w, kp, e, 0) << " (the 90th percentile "
              << c.say("cell." + w + "." + std::to_string(ki) + ".p90_mm", 1e3 * x->p90, "%.3g")
              << " mm, exact links " << say.median(w, kp, 0, 0) << ") at " << say.kp(kp)
              << (kp == s.g.kp.back() ? "; " : ", ");
        }
    }
    f << "the errors of the model act like an unmodelled load of their own (a wrong G and p), so "
         "they too fall with the gain.";
    return f.str();
}

std::string comparisonFindings(const Study& s, report::Claims& c) {
    Say say{s, c};
    const PairedComparison &pc = s.r.paired, &pl = s.r.paired_lambda;
    const double stiff = s.g.kp.back(), m = s.g.payload.back();
    std::ostringstream f;
    f << "**What \"equal gains\" compares.** The lab's comparison gives both laws the same gain "
         "numbers, but they are not the same quantity: track's kp is an acceleration gain "
         "(1/s², its F an acceleration that Λ turns into a force), so its closed-loop stiffness "
         "is kp·Λ (N/m); ntrack's kp is the stiffness itself (its F a force). At equal gain "
         "numbers, case by case (the same payload and link-error draws), track's RMS error is the "
         "smaller in "
      << c.count("paired.gains.track_better", pc.track_better) << " of "
      << c.count("paired.gains.pairs", pc.pairs) << " cases; ntrack's is "
      << c.say("paired.gains.median_ratio", pc.median_ratio, "%.3g")
      << " times track's at the median and "
      << c.say("paired.gains.min_ratio", pc.min_ratio, "%.3g") << " times at the narrowest. ";
    f << "At equal closed-loop stiffness, ntrack's F scaled by the model's Λ at the start A "
         "(`nstiffness lambda`, so that its stiffness is kp·Λ_A where track's is kp·Λ(q)): "
         "track is the smaller in "
      << c.count("paired.stiffness.track_better", pl.track_better) << " of "
      << c.count("paired.stiffness.pairs", pl.pairs) << " cases, ntrack's error "
      << c.say("paired.stiffness.median_ratio", pl.median_ratio, "%.3g")
      << " times track's at the median (from "
      << c.say("paired.stiffness.min_ratio", pl.min_ratio, "%.3g") << " to "
      << c.say("paired.stiffness.max_ratio", pl.max_ratio, "%.3g") << "). ";
    const PayloadStatics& st = s.r.statics;
    if (st.ok) {
        const bool stiffer = st.ntrack_lambda < st.track;
        f << "Against the load the matched ntrack balances Λ_A F = −w at B: e = Λ_A⁻¹w/kp, "
          << c.say("statics.ntrack_lambda_mm", 1e3 * st.ntrack_lambda * m / stiff, "%.3g")
          << " mm at " << say.kg(m) << " and " << say.kp(stiff) << " (the run ends at "
          << say.median("puma_ntrack_lambda", stiff, 0, m, true) << "), against track's Λ_B⁻¹w/kp ("
          << say.median("puma_track", stiff, 0, m, true) << " at the end): the model's Λ, "
          << (stiffer ? "frozen at A, is heavier along the load than the arm's own at B"
                      : "frozen at A, is lighter along the load than the arm's own at B")
          << ". So under a load the lab's comparison is decided by the stiffness each law's gain "
             "number stands for, not by the decoupling. Without a load, where the decoupling "
             "acts on the motion itself, the matched ntrack's error is "
          << say.median("puma_ntrack_lambda", s.g.kp.front(), 0, 0) << " against track's "
          << say.median("puma_track", s.g.kp.front(), 0, 0)
          << " (links exact, the lab's gains): what ntrack lacks there is μ, p and Λ's change "
             "along the path. ";
    }
    return f.str();
}

std::string feedforwardFindings(const Study& s, report::Claims& c) {
    Say say{s, c};
    const PairedComparison& pf = s.r.paired_ff;
    const double lab = s.g.kp.front(), m = s.g.payload.back();
    std::ostringstream f;
    f << "**The feed-forward's share.** With osclab's feed-forward (`feedforward on`) track's "
         "RMS error is the smaller in "
      << c.count("paired.ff.better", pf.track_better) << " of "
      << c.count("paired.ff.pairs", pf.pairs) << " cases. Without payload and with the links "
      << "exact it falls from " << say.median("puma_track", lab, 0, 0) << " to "
      << say.median("puma_track_ff", lab, 0, 0)
      << " at the lab's gains: there the error is "
         "the lag behind the spline's acceleration. At "
      << say.kg(m) << " it is " << say.median("puma_track_ff", lab, 0, m) << " against "
      << say.median("puma_track", lab, 0, m)
      << ": the static droop under a load is not the feed-forward's to remove.";
    return f.str();
}

std::string gainFindings(const Study& s, report::Claims& c) {
    Say say{s, c};
    const double e = s.g.eps.back();
    std::ostringstream f;
    f << "**Which gains survive.** The largest payload up to which the median final error stays "
         "below "
      << c.say("def.survive_mm", 1.0, "%.0f") << " mm, with links " << say.eps(e) << ": ";
    double best = -1;
    std::string best_name;
    for (const SweepDef& d : s.sweeps) {
        f << d.name << ": ";
        for (double kp : s.g.kp) {
            double up_to = -1;
            for (double pm : s.g.payload) {
                const RobustnessCell* x = cell(s, d.name, kp, e, pm);
                if (!x || !(x->median_final < 1e-3)) break;
                up_to = pm;
            }
            f << say.kp(kp) << " "
              << (up_to < 0    ? "none"
                  : up_to == 0 ? "without payload only"
                               : "up to " + say.kg(up_to))
              << (kp == s.g.kp.back() ? "; " : ", ");
            if (up_to > best) {
                best = up_to;
                best_name = std::string(d.name) + " at kp " + fmt(kp, "%.0f");
            }
        }
    }
    if (best < 0) {
        f << "no gain set holds it at these link errors.";
    } else {
        f << "the gain table below gives every gain set's worst case.";
    }
    return f.str();
}

std::string clusterSection(const Study& s) {
    std::ostringstream f;
    f << "The specs are in `" << (s.dirs.out / "specs").string()
      << "/` (one per sweep). This study ran them with `--jobs` here; to run the "
         "full study on Slurm, write its specs (`study_robustness --out DIR --specs-only`), "
         "submit each as a job array into `DIR/sweeps/NAME` (`scripts/slurm/submit.sh "
         "DIR/specs/NAME.yaml DIR/sweeps/NAME 64` for each NAME), and when the merges are done "
         "run `study_robustness --out DIR` again: it finds every row and only analyses "
         "(docs/sweeps.md).";
    return f.str();
}

}  // namespace

void writeReport(Study& s) {
    report::Report rep("Robustness: operational-space control under model error");
    report::Claims c;
    rep.paragraph(
        "The controller computes Λ, μ, p and J̄ from the model; the plant carries what the model "
        "does not know: a payload at the tool and link mass and centre-of-mass errors (each "
        "link's factors 1 + eps·u, u uniform in [−1, 1), drawn per case from the sweep's seed). "
        "Lab 4's experiment-1 motion A → B under the assignment's track and ntrack on the kit "
        "PUMA, the same under ntrack at track's closed-loop stiffness and under track with "
        "osclab's feed-forward, and the redundancy study's version of it under track on the "
        "Franka FR3; each at the lab's gains and two stiffer sets (kv = 2√kp). Error: RMS "
        "‖p − p_d‖ over the run (the spline and a second of settling on the PUMA). Sweeps: "
        "`sweeps/NAME/`, one row per case. The parameters of the runs (from the scripts' "
        "settings; the gains, payloads and link errors are the sweeps'):");
    std::vector<fs::path> samples;  // one case's gather file per sweep (the quick study keeps them)
    for (const RobustnessSweep& w : s.r.sweeps) {
        const fs::path runs = fs::path(w.table_path).parent_path() / "runs";
        std::error_code ec;
        for (const auto& e : fs::recursive_directory_iterator(runs, ec))
            if (e.path().extension() == ".csv") {
                samples.push_back(e.path());
                break;
            }
    }
    if (!samples.empty()) rep.table(study::parametersTable(samples));
    rep.heading("Findings");
    for (const std::string& f :
         {sizeFindings(s, c), payloadFindings(s, c), linkFindings(s, c), comparisonFindings(s, c),
          feedforwardFindings(s, c), gainFindings(s, c)})
        rep.paragraph(f);
    rep.heading("Figures");
    rep.figures(s.dirs.plots, "plots",
                {"robustness_payload", "robustness_heatmap", "robustness_crossover"});
    rep.heading("Gains");
    rep.table(gainTable(s));
    report::writeFile(s.dirs.out / "gains.csv", gainTable(s).csv());
    for (const RobustnessSweep& w : s.r.sweeps) {
        rep.heading(w.name + ": " + w.title + " under " + w.controller + " (table: sweeps/" +
                    w.name + "/table.csv)");
        const report::Table t = cellTable(s, w.name);
        rep.table(t);
        report::writeFile(s.dirs.out / (w.name + "_cells.csv"), t.csv());
    }
    rep.heading("Running it on a cluster");
    rep.paragraph(clusterSection(s));
    rep.write(s.dirs.out);
    report::writeFile(s.dirs.out / "claims.json", c.json());
    s.r.report_md = (s.dirs.out / "report.md").string();
    s.r.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace osclab::robustness
