#include "study/RobustnessStudy.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "model/ModelFile.h"
#include "model/OperationalSpace.h"
#include "model/Plant.h"
#include "model/PumaInverseKinematics.h"
#include "session/Session.h"
#include "study/Claims.h"
#include "study/Report.h"
#include "study/RobustnessParts.h"
#include "study/Study.h"
#include "sweep/SweepRun.h"

namespace osclab {

namespace fs = std::filesystem;
using report::fmt;
using namespace robustness;

namespace {

// ---- the sweeps ---------------------------------------------------------------------------------

Grid grid(bool quick) {
    if (quick) return {{400, 1600, 6400}, {0, 0.3}, {0, 2.5, 5}, 2, "dopri5", 1e-5, true};
    return {{400, 1600, 6400},
            {0, 0.1, 0.2, 0.3},
            {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5},
            16,
            "dopri5",
            1e-6,
            false};
}
long gridCases(const Grid& g) {
    return static_cast<long>(g.kp.size() * g.eps.size() * g.payload.size()) * g.samples;
}

std::string list(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + sweep::formatValue(v[i]);
    return s + "]";
}

// The spec of one sweep: the grid, a uniform draw in [−1, 1) per link mass and centre of mass,
// and formulas for kv and the factors 1 + eps·u.
std::string specText(const SweepDef& d, const Grid& g, int links, const std::string& controllers) {
    const fs::path data = dataDirectory();
    std::ostringstream y;
    y << "# study_robustness: the " << d.title << " under " << d.controller
      << " (src/study/RobustnessStudy.h).\n# Run it alone: osclab sweep THIS.yaml --out DIR "
         "[--jobs J], or on Slurm: scripts/slurm/submit.sh THIS.yaml DIR N\n"
      << "script: "
      << (fs::path(d.script).is_absolute()
              ? std::string(d.script)
              : (data / "experiments" / "robustness" / (std::string(d.script) + ".osc")).string())
      << "\n";
    if (!controllers.empty()) y << "controllers: [\"" << controllers << "\"]\n";
    if (*d.model_file) y << "model: " << (data / "models" / d.model_file).string() << "\n";
    y << "seed: 17\nsamples: " << g.samples << "\nsettings: [\"integrator " << g.integrator << " "
      << sweep::formatValue(g.accuracy) << "\""
      << (*d.setting ? ", \"" + std::string(d.setting) + "\"" : std::string()) << "]\n"
      << (g.keep_gather ? "keep_gather: true\n" : "") << "parameters:\n"
      << "  - {name: kp, values: " << list(g.kp) << "}\n"
      << "  - {name: eps, values: " << list(g.eps) << "}\n"
      << "  - {name: payload, values: " << list(g.payload) << "}\n";
    for (int j = 1; j <= links; ++j)
        y << "  - {name: um" << j << ", uniform: [-1, 1]}\n  - {name: uc" << j
          << ", uniform: [-1, 1]}\n";
    y << "  - {name: kv, expr: \"2*sqrt(kp)\"}\n";
    for (int j = 1; j <= links; ++j)
        y << "  - {name: mass" << j << ", expr: \"1 + eps*um" << j << "\"}\n  - {name: com" << j
          << ", expr: \"1 + eps*uc" << j << "\"}\n";
    y << "lines:\n  - \"kp {kp} op\"\n  - \"kv {kv} op\"\n  - \"payload {payload}\"\n";
    for (int j = 1; j <= links; ++j)
        y << "  - \"perturb " << j << " mass {mass" << j << "}\"\n  - \"perturb " << j
          << " com {com" << j << "}\"\n";
    return y.str();
}

// The cases' wall times summed, from the sweep's table.walls.csv (s).
double summedWall(const fs::path& walls_csv) {
    const sweep::SweepTable t = sweep::parseTable(report::readFile(walls_csv));
    const std::size_t wall = t.column("wall_s");
    double sum = 0;
    for (const auto& r : t.rows)
        if (!r[wall].empty()) sum += std::stod(r[wall]);
    return sum;
}

// ---- the table ----------------------------------------------------------------------------------

double num(const std::string& s) { return s.empty() ? kNaN : std::stod(s); }

}  // namespace

double quantile(std::vector<double> v, double q) {
    if (v.empty()) throw std::invalid_argument("quantile of no values");
    std::sort(v.begin(), v.end());
    const double h = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<RobustnessCell> summarizeSweep(const std::string& csv, const std::string& sweep) {
    const sweep::SweepTable t = sweep::parseTable(csv);
    const std::size_t kp = t.column("kp"), eps = t.column("eps"), payload = t.column("payload"),
                      status = t.column("status"), rms = t.column("rms_error_m"),
                      fin = t.column("final_error_m"), goal = t.column("time_to_goal_s"),
                      torque = t.column("peak_torque_ratio");
    std::vector<RobustnessCell> cells;
    std::vector<std::vector<double>> rms_of, final_of;
    std::map<std::tuple<double, double, double>, std::size_t> index;
    for (const auto& r : t.rows) {
        const auto key = std::make_tuple(num(r[kp]), num(r[eps]), num(r[payload]));
        auto it = index.find(key);
        if (it == index.end()) {
            it = index.emplace(key, cells.size()).first;
            RobustnessCell c;
            c.sweep = sweep;
            std::tie(c.kp, c.eps, c.payload) = key;
            cells.push_back(c);
            rms_of.emplace_back();
            final_of.emplace_back();
        }
        RobustnessCell& c = cells[it->second];
        ++c.cases;
        if (r[status] != "ok") {
            ++c.failed;
            continue;
        }
        rms_of[it->second].push_back(num(r[rms]));
        final_of[it->second].push_back(num(r[fin]));
        c.reached += num(r[goal]) >= 0 ? 1 : 0;
        c.peak_torque = std::max(c.peak_torque, num(r[torque]));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
        RobustnessCell& c = cells[i];
        const int ok = c.cases - c.failed;
        if (ok == 0) {
            c.median = c.p10 = c.p90 = c.median_final = kNaN;
            continue;
        }
        c.median = quantile(rms_of[i], 0.5);
        c.p10 = quantile(rms_of[i], 0.1);
        c.p90 = quantile(rms_of[i], 0.9);
        c.median_final = quantile(final_of[i], 0.5);
        c.reached /= ok;
    }
    return cells;
}

PairedComparison comparePaired(const std::string& track_csv, const std::string& ntrack_csv) {
    const sweep::SweepTable a = sweep::parseTable(track_csv), b = sweep::parseTable(ntrack_csv);
    if (a.rows.size() != b.rows.size())
        throw std::runtime_error("the track and ntrack tables have different cases");
    const std::size_t rms = a.column("rms_error_m"), st = a.column("status");
    const std::size_t grid[] = {a.column("case"), a.column("kp"), a.column("eps"),
                                a.column("payload")};
    PairedComparison p;
    p.min_ratio = std::numeric_limits<double>::infinity();
    std::vector<double> ratios;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
        for (std::size_t c : grid)
            if (a.rows[i][c] != b.rows[i][b.column(a.header[c])])
                throw std::runtime_error("the track and ntrack tables differ at " + a.rows[i][0] +
                                         " (" + a.header[c] + ")");
        if (a.rows[i][st] != "ok" || b.rows[i][b.column("status")] != "ok") continue;
        const double ta = num(a.rows[i][rms]), tb = num(b.rows[i][b.column("rms_error_m")]);
        ++p.pairs;
        p.track_better += ta < tb;
        const double r = tb / ta;
        ratios.push_back(r);
        if (r < p.min_ratio) {
            p.min_ratio = r;
            p.at_kp = num(a.rows[i][grid[1]]);
            p.at_eps = num(a.rows[i][grid[2]]);
            p.at_payload = num(a.rows[i][grid[3]]);
        }
    }
    p.median_ratio = ratios.empty() ? kNaN : quantile(ratios, 0.5);
    p.max_ratio = ratios.empty() ? kNaN : *std::max_element(ratios.begin(), ratios.end());
    if (ratios.empty()) p.min_ratio = kNaN;
    return p;
}

double crossing(const std::vector<double>& x, const std::vector<double>& r) {
    for (std::size_t i = 0; i < x.size() && i < r.size(); ++i) {
        if (!(r[i] < 1)) continue;
        if (i == 0) return x[0];
        return x[i - 1] + (x[i] - x[i - 1]) * (r[i - 1] - 1) / (r[i - 1] - r[i]);
    }
    return kNaN;
}

PayloadStatics payloadStatics() {
    PayloadStatics s;
    try {
        const RobotModel model = loadModelFile(defaultModelPath());
        Plant plant(model);
        Eigen::VectorXd q_a(6);
        q_a << 10.8, -32.2, 23.5, -10.5, 82.3, -1.6;  // the experiment's setq (deg)
        q_a *= M_PI / 180;
        const Eigen::Matrix3d R_b = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).toRotationMatrix();
        // B on the branch of A (the closed form setx uses): where the track ends
        const Eigen::VectorXd q_b =
            PumaInverseKinematics(model).solveNear({0.9, -0.2, -0.1}, R_b, q_a);
        OpSpaceData d(plant), at_a(plant);
        computeOperationalSpace(plant, q_b, Eigen::VectorXd::Zero(6), d);
        computeOperationalSpace(plant, q_a, Eigen::VectorXd::Zero(6), at_a);
        // The load sits at the tool frame's origin (`payload M`), r from the operational point:
        // the wrench at the operational point is [m g; r × m g].
        const Eigen::Vector3d r = d.R_WT * (-model.tool.p_tool_op);
        Eigen::Matrix<double, 6, 1> w;
        w << model.gravity, r.cross(model.gravity);  // for m = 1 kg
        s.track = (d.Lambda_inv * w).head<3>().norm();
        s.ntrack = w.head<3>().norm();
        s.ntrack_lambda = (at_a.Lambda_inv * w).head<3>().norm();
        s.ok = true;
    } catch (const std::exception& e) {
        s.error = e.what();
    }
    return s;
}

namespace robustness {

// ---- run ----------------------------------------------------------------------------------------

void defineSweeps(Study& s) {
    s.sweeps.assign(std::begin(kSweeps), std::end(kSweeps));
    if (s.o.controller.empty() && s.o.controllers.empty()) return;
    const std::string& name = s.o.controller;
    // One line now, not an error row per case.
    study::requirePoseController(loadModelFile(defaultModelPath()), s.o.controllers, name,
                                 "as track does");
    // The PUMA's track script with NAME in place of track.
    const fs::path data = fs::path(dataDirectory()) / "experiments" / "robustness";
    std::string script = report::readFile(data / "puma_track.osc");
    const auto replace = [&](const std::string& from, const std::string& to) {
        const auto at = script.find(from);
        if (at == std::string::npos)
            throw std::runtime_error("puma_track.osc has no '" + from + "' line to replace");
        script.replace(at, from.size(), to);
    };
    replace("\ntrack ", "\n" + name + " ");
    replace("\nload settings.osc", "\nload " + (data / "settings.osc").string());
    replace("startgather puma_track.csv", "startgather puma_" + name + ".csv");
    s.user_name = "puma_" + name;
    s.user_title = "kit PUMA 560";
    s.user_label = "PUMA " + name;
    s.user_script = (s.dirs.out / "specs" / (s.user_name + ".osc")).string();
    fs::create_directories(s.dirs.out / "specs");
    report::writeFile(s.user_script, "# study_robustness --controller " + name + " (from " +
                                         s.o.controllers + "): puma_track.osc with " + name +
                                         " in place of track\n" + script);
    s.sweeps.push_back({s.user_name.c_str(), "puma", s.user_title.c_str(), name.c_str(), "",
                        s.user_script.c_str(), "", s.user_label.c_str()});
}

void writeSpecs(Study& s) {
    const fs::path specs = s.dirs.out / "specs";
    fs::create_directories(specs);
    for (const SweepDef& d : s.sweeps) {
        const RobotModel model = loadModelFile(
            *d.model_file ? dataDirectory() + "/models/" + d.model_file : defaultModelPath());
        RobustnessSweep w;
        w.name = d.name;
        w.arm = d.arm;
        w.title = d.title;
        w.controller = d.controller;
        w.spec_path = (specs / (w.name + ".yaml")).string();
        w.table_path = (s.dirs.out / "sweeps" / w.name / "table.csv").string();
        const bool own = !s.user_name.empty() && d.name == s.user_name;
        report::writeFile(w.spec_path, specText(d, s.g, static_cast<int>(model.joints.size()),
                                                own ? s.o.controllers : std::string()));
        w.cases = sweep::caseCount(sweep::loadSpec(w.spec_path));
        s.r.sweeps.push_back(w);
    }
    s.r.full_cases = static_cast<long>(s.sweeps.size()) * gridCases(grid(false));
}

void runSweeps(Study& s, std::ostream& progress) {
    const int jobs = s.o.jobs > 0
                         ? s.o.jobs
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    for (RobustnessSweep& w : s.r.sweeps) {
        const sweep::Spec spec = sweep::loadSpec(w.spec_path);
        const fs::path dir = fs::path(w.table_path).parent_path();
        // Rows of another spec (the study run --quick before, say) are stale: start afresh.
        if (fs::exists(dir / "sweep.json") &&
            report::readFile(dir / "sweep.json") != sweep::sweepIdentity(spec)) {
            progress << w.name << ": " << dir.string() << " holds another sweep; starting afresh\n";
            fs::remove_all(dir);
        }
        progress << w.name << ": " << w.cases << " cases, " << jobs << " jobs\n";
        sweep::SweepOptions so;
        so.out_dir = dir.string();
        so.jobs = jobs;
        so.resume = true;
        const sweep::RunSummary sum = sweep::runSweep(spec, so, progress);
        w.failed = sum.failed;
        w.cpu_seconds = summedWall(dir / "table.walls.csv");
        s.tables[w.name] = report::readFile(w.table_path);
        const std::vector<RobustnessCell> cells = summarizeSweep(s.tables[w.name], w.name);
        s.r.cells.insert(s.r.cells.end(), cells.begin(), cells.end());
    }
    s.r.paired = comparePaired(s.tables.at("puma_track"), s.tables.at("puma_ntrack"));
    s.r.paired_lambda = comparePaired(s.tables.at("puma_track"), s.tables.at("puma_ntrack_lambda"));
    s.r.paired_ff = comparePaired(s.tables.at("puma_track_ff"), s.tables.at("puma_track"));
    s.r.statics = payloadStatics();
}

// ---- look-ups -----------------------------------------------------------------------------------

const RobustnessCell* cell(const Study& s, const std::string& sweep, double kp, double eps,
                           double payload) {
    for (const RobustnessCell& c : s.r.cells)
        if (c.sweep == sweep && c.kp == kp && c.eps == eps && c.payload == payload) return &c;
    return nullptr;
}
double median(const Study& s, const std::string& sweep, double kp, double eps, double payload) {
    const RobustnessCell* c = cell(s, sweep, kp, eps, payload);
    return c ? c->median : kNaN;
}
std::string kpName(double kp) { return "kp " + fmt(kp, "%.0f"); }

// ---- plot ---------------------------------------------------------------------------------------

std::string tag(double v) { return sweep::formatValue(v); }

std::string payloadFile(const Study& s, const std::string& sweep, double kp, double eps) {
    const fs::path f =
        s.dirs.plots / ("payload_" + sweep + "_k" + tag(kp) + "_e" + tag(eps) + ".dat");
    std::ostringstream d;
    d << "# payload (kg), RMS error median, p10, p90 (mm)\n";
    for (double m : s.g.payload)
        if (const RobustnessCell* c = cell(s, sweep, kp, eps, m))
            d << m << "," << 1e3 * c->median << "," << 1e3 * c->p10 << "," << 1e3 * c->p90 << "\n";
    report::writeFile(f, d.str());
    return f.string();
}

// A sweep's median (ntrack's, by default) over track's, along the payload (at one eps) or along
// eps (at one payload).
std::vector<double> ratios(const Study& s, double kp, double eps, double payload, bool along_eps,
                           const std::string& over = "puma_ntrack") {
    std::vector<double> r;
    for (double x : along_eps ? s.g.eps : s.g.payload) {
        const double e = along_eps ? x : eps, m = along_eps ? payload : x;
        r.push_back(median(s, over, kp, e, m) / median(s, "puma_track", kp, e, m));
    }
    return r;
}
std::string ratioFile(const Study& s, double kp, double eps, double payload, bool along_eps,
                      const std::string& over = "puma_ntrack") {
    const fs::path f =
        s.dirs.plots / ("ratio_" + over + "_k" + tag(kp) +
                        (along_eps ? "_p" + tag(payload) : "_e" + tag(eps)) + ".dat");
    const std::vector<double> r = ratios(s, kp, eps, payload, along_eps, over);
    const std::vector<double>& x = along_eps ? s.g.eps : s.g.payload;
    std::ostringstream d;
    d << (along_eps ? "# link error (%), " : "# payload (kg), ")
      << "median RMS error ntrack / track\n";
    for (std::size_t i = 0; i < x.size(); ++i)
        d << (along_eps ? 100 * x[i] : x[i]) << "," << r[i] << "\n";
    report::writeFile(f, d.str());
    return f.string();
}

GainUnits gainUnits(const std::string& sweep) {
    for (const SweepDef& d : kSweeps)
        if (sweep == d.name && std::string(d.controller) == "ntrack") return {"N/m", "N s/m"};
    return {"1/s^2", "1/s"};
}

std::string gainsTitle(double kp, const std::string& sweep) {
    const GainUnits u = gainUnits(sweep);
    return "kp " + fmt(kp, "%.0f") + " " + u.kp + ", kv " + fmt(2 * std::sqrt(kp), "%.0f") + " " +
           u.kv;
}

void plotPayload(Study& s, report::Plotter& p) {
    const double e_max = s.g.eps.back();
    std::string body =
        "set multiplot layout 1,3 title 'RMS tracking error against the unmodelled "
        "payload: median, and 10-90 % of the link-error draws (band)'\n"
        "set xlabel 'payload (kg)'\nset ylabel 'RMS ||p - p_d|| (mm)'\n"
        "set logscale y\nset key inside top left font ',8'\n"
        "set style fill transparent solid 0.2 noborder\n";
    for (double kp : s.g.kp) {
        body += "set title 'kp " + fmt(kp, "%.0f") + ", kv " + fmt(2 * std::sqrt(kp), "%.0f") +
                " (track: 1/s^2, 1/s; ntrack: N/m, N s/m)'\nplot ";
        int color = 1;
        for (const SweepDef& d : s.sweeps) {
            const std::string label = d.label;
            const std::string f1 = report::gnuplotFile(payloadFile(s, d.name, kp, e_max)),
                              f0 = report::gnuplotFile(payloadFile(s, d.name, kp, 0));
            const std::string lc = " lc " + std::to_string(color++);
            body += f1 + " using 1:3:4 with filledcurves" + lc + " notitle, " + f1 +
                    " using 1:2 with linespoints lw 2 pt 7 ps 0.6" + lc + " title '" + label +
                    ", links +-" + fmt(100 * e_max, "%.0f") + " %', " + f0 +
                    " using 1:2 with lines dt 2" + lc + " title '" + label + ", links exact', ";
        }
        body.resize(body.size() - 2);
        body += "\n";
    }
    p.plot("robustness_payload", body + "unset multiplot\n", 1500, 560);
}

void plotHeatMap(Study& s, report::Plotter& p) {
    std::string body = "set multiplot layout 1," + std::to_string(s.sweeps.size()) +
                       " title 'Median RMS tracking error (mm) over the "
                       "gains and the link errors, no payload'\n"
                       "set xlabel 'gains'\nset ylabel 'link mass and centre-of-mass error, up to "
                       "+- (%)'\nset logscale cb\nset cblabel '(mm)'\n"
                       "set palette rgb 33,13,10\nunset key\nset xtics (";
    for (std::size_t i = 0; i < s.g.kp.size(); ++i)
        body += (i ? ", '" : "'") + kpName(s.g.kp[i]) + "' " + std::to_string(i);
    body += ")\nset ytics (";
    for (std::size_t i = 0; i < s.g.eps.size(); ++i)
        body += (i ? ", '" : "'") + fmt(100 * s.g.eps[i], "%.0f") + "' " + std::to_string(i);
    double lo = kNaN, hi = kNaN;  // one colour scale for the three panels
    for (const RobustnessCell& c : s.r.cells)
        if (c.payload == 0 && c.median > 0) {
            lo = std::isnan(lo) ? c.median : std::min(lo, c.median);
            hi = std::isnan(hi) ? c.median : std::max(hi, c.median);
        }
    body += ")\n";
    if (!std::isnan(lo))
        body += "set cbrange [" + fmt(1e3 * lo * 0.9, "%.3g") + ":" + fmt(1e3 * hi * 1.1, "%.3g") +
                "]\n";
    for (const SweepDef& d : s.sweeps) {
        const fs::path f = s.dirs.plots / ("heat_" + std::string(d.name) + ".dat");
        std::ostringstream t;
        t << "# gain index, error index, median RMS error (mm) at payload 0\n";
        for (std::size_t i = 0; i < s.g.kp.size(); ++i) {
            for (std::size_t j = 0; j < s.g.eps.size(); ++j)
                t << i << "," << j << "," << 1e3 * median(s, d.name, s.g.kp[i], s.g.eps[j], 0)
                  << "\n";
            t << "\n";
        }
        report::writeFile(f, t.str());
        body += "set title '" + std::string(d.label) + "' font ',9'\nplot " +
                report::gnuplotFile(f) + " using 1:2:3 with image, " + report::gnuplotFile(f) +
                " using 1:2:(sprintf('%.3g', $3)) with labels font ',9'\n";
    }
    p.plot("robustness_heatmap", body + "unset multiplot\n", 2000, 500);
}

void plotCrossover(Study& s, report::Plotter& p) {
    const double e_max = s.g.eps.back();
    std::string left =
                    "set title 'at equal gain numbers (ntrack)'\nset xlabel 'payload (kg)'\nplot ",
                right =
                    "set title 'at equal closed-loop stiffness (ntrack, F scaled by Lambda at A)'\n"
                    "set xlabel 'payload (kg)'\nplot ";
    int color = 1;
    for (double kp : s.g.kp) {
        const std::string lc = " lc " + std::to_string(color++), k = kpName(kp);
        for (auto [side, over] :
             {std::pair{&left, "puma_ntrack"}, std::pair{&right, "puma_ntrack_lambda"}}) {
            *side += report::gnuplotFile(ratioFile(s, kp, e_max, 0, false, over)) +
                     " using 1:2 with linespoints lw 2 pt 7" + lc + " title '" + k + ", links +-" +
                     fmt(100 * e_max, "%.0f") + " %', " +
                     report::gnuplotFile(ratioFile(s, kp, 0, 0, false, over)) +
                     " using 1:2 with lines dt 2" + lc + " title '" + k + ", links exact', ";
        }
    }
    const std::string one = "1 with lines lc 'black' dt 3 lw 2 title 'crossover: ntrack as good'\n";
    const std::string body =
        "set multiplot layout 1,2 title 'Where does track stop beating ntrack? PUMA, median RMS "
        "error of ntrack over track'\nset ylabel 'ntrack / track'\nset logscale y\n"
        "set key inside top right font ',8'\n" +
        left + one + right + one + "unset multiplot\n";
    p.plot("robustness_crossover", body, 1300, 560);
}

}  // namespace robustness

RobustnessStudyResult runRobustnessStudy(const RobustnessStudyOptions& o, std::ostream& progress) {
    Study s{o, study::Dirs(o.out_dir, false), grid(o.quick), {}, {}, {}, {}, {}, {}, {}};
    defineSweeps(s);
    writeSpecs(s);
    if (o.specs_only) return s.r;
    runSweeps(s, progress);
    report::Plotter p(s.dirs.plots);
    plotPayload(s, p);
    plotHeatMap(s, p);
    plotCrossover(s, p);
    s.r.plots = p.written();
    writeReport(s);
    for (const RobustnessSweep& w : s.r.sweeps) s.r.complete = s.r.complete && w.failed == 0;
    return s.r;
}

}  // namespace osclab
