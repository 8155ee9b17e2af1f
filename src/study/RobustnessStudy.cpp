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
#include "study/Claims.h"
#include "study/Report.h"
#include "study/Study.h"
#include "sweep/SweepRun.h"

namespace osclab {

namespace fs = std::filesystem;
using report::fmt;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- the sweeps ---------------------------------------------------------------------------------

struct SweepDef {
    const char* name;
    const char* arm;
    const char* title;
    const char* controller;
    const char* model_file;  // in data/models; empty: the default (the kit PUMA)
    const char* script;      // data/experiments/robustness/SCRIPT.osc
    const char* setting;     // a shell line before the case's lines (osclab's options), or ""
    const char* label;       // in figures and tables
};
// The assignment's track and ntrack at equal gain numbers; ntrack at track's closed-loop
// stiffness (its F scaled by the model's Λ at the start: track's kp is an acceleration gain,
// its stiffness kp·Λ); track with osclab's feed-forward; and track on the FR3.
const SweepDef kSweeps[] = {
    {"puma_track", "puma", "kit PUMA 560", "track", "", "puma_track", "", "PUMA track"},
    {"puma_ntrack", "puma", "kit PUMA 560", "ntrack", "", "puma_ntrack", "", "PUMA ntrack"},
    {"puma_ntrack_lambda", "puma", "kit PUMA 560", "ntrack at matched stiffness", "", "puma_ntrack",
     "nstiffness lambda", "PUMA ntrack, stiffness kp Lambda"},
    {"puma_track_ff", "puma", "kit PUMA 560", "track with feed-forward", "", "puma_track",
     "feedforward on", "PUMA track + feed-forward"},
    {"fr3_track", "fr3", "Franka FR3", "track", "fr3.yaml", "fr3_track", "", "FR3 track"},
};

// The grid: the lab's gains and two stiffer sets (kv = 2√kp, critical damping), error sizes,
// payloads, and samples of the link errors per grid point.
struct Grid {
    std::vector<double> kp, eps, payload;
    int samples = 1;
    double accuracy = 1e-6;
    bool keep_gather = false;  // the quick study keeps every case's gather file (to rerun)
};
Grid grid(bool quick) {
    if (quick) return {{400, 1600, 6400}, {0, 0.3}, {0, 2.5, 5}, 2, 1e-5, true};
    return {{400, 1600, 6400},
            {0, 0.1, 0.2, 0.3},
            {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5},
            16,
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
std::string specText(const SweepDef& d, const Grid& g, int links) {
    const fs::path data = dataDirectory();
    std::ostringstream y;
    y << "# study_robustness: the " << d.title << " under " << d.controller
      << " (src/study/RobustnessStudy.h).\n# Run it alone: osclab sweep THIS.yaml --out DIR "
         "[--jobs J], or on Slurm: scripts/slurm/submit.sh THIS.yaml DIR N\n"
      << "script: "
      << (data / "experiments" / "robustness" / (std::string(d.script) + ".osc")).string() << "\n";
    if (*d.model_file) y << "model: " << (data / "models" / d.model_file).string() << "\n";
    y << "seed: 17\nsamples: " << g.samples << "\nsettings: [\"integrator rkm "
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

namespace {

// ---- run ----------------------------------------------------------------------------------------

struct Study {
    RobustnessStudyOptions o;
    study::Dirs dirs;
    Grid g;
    RobustnessStudyResult r;
    std::map<std::string, std::string> tables;  // sweep name -> table text
};

void writeSpecs(Study& s) {
    const fs::path specs = s.dirs.out / "specs";
    fs::create_directories(specs);
    for (const SweepDef& d : kSweeps) {
        const RobotModel model = loadModelFile(
            *d.model_file ? dataDirectory() + "/models/" + d.model_file : defaultModelPath());
        RobustnessSweep w;
        w.name = d.name;
        w.arm = d.arm;
        w.title = d.title;
        w.controller = d.controller;
        w.spec_path = (specs / (w.name + ".yaml")).string();
        w.table_path = (s.dirs.out / "sweeps" / w.name / "table.csv").string();
        report::writeFile(w.spec_path, specText(d, s.g, static_cast<int>(model.joints.size())));
        w.cases = sweep::caseCount(sweep::loadSpec(w.spec_path));
        s.r.sweeps.push_back(w);
    }
    s.r.full_cases = static_cast<long>(std::size(kSweeps)) * gridCases(grid(false));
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

// The units of a sweep's gains. track's kp is an acceleration gain (1/s^2: Λ turns its F into a
// force); the assignment's ntrack applies F as a force, so the same number is a stiffness (N/m
// along the position, N m/rad about the orientation); under `nstiffness lambda` ntrack's F is
// scaled by Λ_A and kp is an acceleration gain again.
struct GainUnits {
    const char* kp;
    const char* kv;
};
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
        for (const SweepDef& d : kSweeps) {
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
    std::string body = "set multiplot layout 1," + std::to_string(std::size(kSweeps)) +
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
    for (const SweepDef& d : kSweeps) {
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
    for (const SweepDef& d : kSweeps) {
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
      << " hours with one job per core here.";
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
    for (const SweepDef& d : kSweeps) {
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

}  // namespace

RobustnessStudyResult runRobustnessStudy(const RobustnessStudyOptions& o, std::ostream& progress) {
    Study s{o, study::Dirs(o.out_dir, false), grid(o.quick), {}, {}};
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
