#include "sweep/SweepRun.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <thread>

#include "model/ModelFile.h"
#include "shell/RunScript.h"

namespace osclab::sweep {

namespace fs = std::filesystem;

namespace {

const char* const kMetricColumns[] = {"rms_error_m",       "final_error_m",
                                      "time_to_goal_s",    "peak_speed_m_s",
                                      "peak_torque_ratio", "fallback_s",
                                      "net_work_J",        "max_energy_residual_J",
                                      "integrator_steps",  "integrator_evaluations"};

std::string quoted(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// One CSV line's fields: the reader of what quoted() writes.
std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
            f.back() += '"';
            ++i;
        } else if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            f.emplace_back();
        } else {
            f.back() += c;
        }
    }
    return f;
}

// Written beside the target, then renamed: a file on disk is always whole. The part's name is
// the process's own, so shards sharing a directory never write one part together.
void writeWhole(const fs::path& path, const std::string& text) {
    const fs::path part = path.string() + ".part" + std::to_string(getpid());
    {
        std::ofstream f(part, std::ios::trunc);
        f << text;
        if (!f) throw std::runtime_error("cannot write " + part.string());
    }
    fs::rename(part, path);
}

std::string readText(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The case's row: case, seed, values, status, metrics, error.
std::string runCase(const Spec& spec, const RobotModel& model, const Case& c, const fs::path& dir,
                    double& wall) {
    const fs::path run_dir = dir / "runs" / c.id;
    fs::remove_all(run_dir);
    fs::create_directories(run_dir);
    ::osclab::RunOptions opt;
    opt.out_dir = run_dir.string();
    opt.settings = spec.settings;
    opt.settings.insert(opt.settings.end(), c.lines.begin(), c.lines.end());
    const auto start = std::chrono::steady_clock::now();
    std::string row = c.id + "," + std::to_string(c.seed);
    for (double v : c.values) row += "," + formatValue(v);
    std::string metrics, error;
    try {
        const RunOutcome r = runScript(model, spec.script, opt);
        if (!r.ok()) throw std::runtime_error(r.describe());
        std::vector<fs::path> gathers;
        for (const auto& e : fs::directory_iterator(run_dir))
            if (e.path().extension() == ".csv") gathers.push_back(e.path());
        if (gathers.empty()) throw std::runtime_error("the script wrote no gather file");
        std::sort(gathers.begin(), gathers.end());
        std::vector<double> limits;
        for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
        const CaseMetrics m = caseMetrics(GatherFile(gathers.front().string()), limits);
        const IntegratorStatistics st = r.shell->simulation().integratorStatistics();
        for (double v : {m.rms_error, m.final_error, m.time_to_goal, m.peak_speed,
                         m.peak_torque_ratio, m.fallback_time, m.net_work, m.energy_residual})
            metrics += "," + formatValue(v);
        metrics += "," + std::to_string(st.steps) + "," + std::to_string(st.evaluations);
    } catch (const std::exception& e) {
        error = e.what();
        metrics = std::string(std::size(kMetricColumns), ',');
    }
    if (!spec.keep_gather) fs::remove_all(run_dir);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row + (error.empty() ? ",ok" : ",error") + metrics + "," +
           (error.empty() ? "" : quoted(error)) + "\n";
}

long indexOf(const fs::path& row_file) {
    const std::string stem = row_file.stem().string();  // case-00042
    return stem.rfind("case-", 0) == 0 ? std::atol(stem.c_str() + 5) : -1;
}

long rowsDone(const fs::path& cases, int shard, int shards) {
    long n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(cases, ec)) {
        const long i = e.path().extension() == ".csv" ? indexOf(e.path()) : -1;
        if (i >= 0 && i % shards == shard) ++n;
    }
    return n;
}

void progressLine(std::ostream& out, long done, long total, double seconds) {
    const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
    out << "[" << done << "/" << total << "] cases, " << formatValue(std::round(rate * 100) / 100)
        << " per s";
    if (rate > 0 && done < total)
        out << ", about " << static_cast<long>(std::ceil(static_cast<double>(total - done) / rate))
            << " s left";
    out << "\n" << std::flush;
}

// The cases one process runs: `mine`, each row written whole.
void runCases(const Spec& spec, const RobotModel& model, const std::vector<long>& mine,
              const fs::path& dir, std::ostream* progress, long total, long already) {
    const auto start = std::chrono::steady_clock::now();
    long done = already;
    for (long index : mine) {
        const Case c = makeCase(spec, index);
        double wall = 0;
        const std::string row = runCase(spec, model, c, dir, wall);
        writeWhole(dir / "cases" / (c.id + ".csv"), tableHeader(spec) + row);
        writeWhole(dir / "cases" / (c.id + ".wall"), formatValue(wall) + "\n");
        ++done;
        if (progress)
            progressLine(
                *progress, done, total,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
}

}  // namespace

std::string sweepIdentity(const Spec& spec) {
    nlohmann::ordered_json j;
    j["spec"] = fs::absolute(spec.path).lexically_normal().string();
    j["cases"] = caseCount(spec);
    j["header"] = tableHeader(spec);
    // the texts too: a spec or script edited since is another sweep, whose rows do not mix
    j["spec_text"] = readText(spec.path);
    j["script_text"] = readText(spec.script);
    return j.dump(2) + "\n";
}

CaseMetrics caseMetrics(const GatherFile& g, const std::vector<double>& limits) {
    CaseMetrics m;
    const std::size_t n = g.size();
    if (n == 0) throw std::runtime_error(g.path() + ": no rows");
    const GatherRow& last = g[n - 1];
    double se = 0;
    double reached = -1;
    for (std::size_t i = 0; i < n; ++i) {
        const GatherRow& r = g[i];
        const double dt = i + 1 < n ? g[i + 1].t - r.t : 0.0;
        const double e = (r.p - r.p_d).norm();
        se += e * e;
        m.peak_speed = std::max(m.peak_speed, r.twist.head<3>().norm());
        for (std::size_t j = 0; j < limits.size() && j < static_cast<std::size_t>(r.tau.size());
             ++j)
            m.peak_torque_ratio = std::max(
                m.peak_torque_ratio, std::abs(r.tau[static_cast<Eigen::Index>(j)]) / limits[j]);
        if (r.fallback) m.fallback_time += dt;
        m.energy_residual = std::max(m.energy_residual, std::abs(r.ebal));
        const bool near = (r.p - last.p_d).norm() < 1e-3;
        if (!near) reached = -1;
        if (near && reached < 0) reached = r.t - g[0].t;
    }
    m.rms_error = std::sqrt(se / static_cast<double>(n));
    m.final_error = (last.p - last.p_d).norm();
    m.time_to_goal = reached;
    m.net_work = last.work - g[0].work;
    return m;
}

std::string tableHeader(const Spec& spec) {
    std::string h = "case,seed";
    for (const Parameter& p : spec.parameters) h += "," + p.name;
    h += ",status";
    for (const char* c : kMetricColumns) h += std::string(",") + c;
    return h + ",error\n";
}

RunSummary runSweep(const Spec& spec, const SweepOptions& o, std::ostream& progress) {
    const fs::path dir = o.out_dir;
    fs::create_directories(dir / "cases");
    const fs::path id_file = dir / "sweep.json";
    if (fs::exists(id_file) && readText(id_file) != sweepIdentity(spec))
        throw std::runtime_error(dir.string() + " holds another sweep (" + id_file.string() + ")");
    writeWhole(id_file, sweepIdentity(spec));
    const RobotModel model = loadModelFile(spec.model.empty() ? defaultModelPath() : spec.model);
    RunSummary sum;
    std::vector<long> todo;
    for (long i = o.shard; i < caseCount(spec); i += o.shards) {
        ++sum.total;
        const fs::path row = dir / "cases" / (makeCase(spec, i).id + ".csv");
        if (o.resume && fs::exists(row)) {
            ++sum.skipped;
        } else {
            todo.push_back(i);
        }
    }
    if (o.jobs <= 1 || todo.size() <= 1) {
        runCases(spec, model, todo, dir, &progress, sum.total, sum.skipped);
    } else {
        // Processes, not threads: each case is a whole shell and simulation.
        progress << std::flush;
        std::vector<pid_t> children;
        for (int j = 0; j < o.jobs; ++j) {
            std::vector<long> mine;
            for (std::size_t k = static_cast<std::size_t>(j); k < todo.size();
                 k += static_cast<std::size_t>(o.jobs))
                mine.push_back(todo[k]);
            const pid_t pid = fork();
            if (pid < 0) throw std::runtime_error("cannot start a job process");
            if (pid == 0) {
                int code = 0;
                try {
                    runCases(spec, model, mine, dir, nullptr, 0, 0);
                } catch (...) {
                    code = 1;
                }
                _exit(code);
            }
            children.push_back(pid);
        }
        const auto start = std::chrono::steady_clock::now();
        long shown = -1;
        for (std::size_t left = children.size(); left > 0;) {
            int status = 0;
            const pid_t pid = waitpid(-1, &status, WNOHANG);
            if (pid > 0) {
                --left;
                if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
                    throw std::runtime_error("a job process failed (its cases have no rows)");
            } else {
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
            }
            const long done = rowsDone(dir / "cases", o.shard, o.shards);
            if (done != shown) {
                progressLine(progress, done, sum.total,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                                 .count());
                shown = done;
            }
        }
    }
    for (long i = o.shard; i < caseCount(spec); i += o.shards) {
        const std::string row = readText(dir / "cases" / (makeCase(spec, i).id + ".csv"));
        if (row.find(",error,") != std::string::npos) ++sum.failed;
    }
    if (rowsDone(dir / "cases", 0, 1) == caseCount(spec)) {
        writeWhole(dir / "table.csv", mergeTables({dir.string()}));
        writeWhole(dir / "table.walls.csv", mergeWalls({dir.string()}));
    }
    return sum;
}

std::string mergeTables(const std::vector<std::string>& dirs) {
    std::string id, header;
    long cases = 0;
    std::map<long, std::string> rows;
    for (const std::string& d : dirs) {
        const fs::path id_file = fs::path(d) / "sweep.json";
        if (!fs::exists(id_file))
            throw std::runtime_error(d + ": not a sweep directory (no sweep.json)");
        const std::string this_id = readText(id_file);
        if (id.empty()) {
            id = this_id;
            const nlohmann::json j = nlohmann::json::parse(this_id);
            cases = j.at("cases").get<long>();
            header = j.at("header").get<std::string>();
        } else if (this_id != id) {
            throw std::runtime_error(d + " holds another sweep than " + dirs.front());
        }
        for (const auto& e : fs::directory_iterator(fs::path(d) / "cases")) {
            const long i = e.path().extension() == ".csv" ? indexOf(e.path()) : -1;
            if (i < 0) continue;
            const std::string text = readText(e.path());
            rows[i] = text.substr(text.find('\n') + 1);
        }
    }
    std::string missing;
    long n_missing = 0;
    for (long i = 0; i < cases; ++i) {
        if (rows.count(i)) continue;
        if (++n_missing <= 5) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
    if (n_missing > 0)
        throw std::runtime_error(std::to_string(n_missing) + " of " + std::to_string(cases) +
                                 " cases have no row (case " + missing +
                                 (n_missing > 5 ? ", ..." : "") + "): run their shards");
    std::string table = header;
    for (const auto& [i, row] : rows) table += row;
    return table;
}

std::string mergeWalls(const std::vector<std::string>& dirs) {
    std::map<long, std::string> walls;
    for (const std::string& d : dirs) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(fs::path(d) / "cases", ec)) {
            const long i = e.path().extension() == ".csv" ? indexOf(e.path()) : -1;
            if (i < 0) continue;
            fs::path wall = e.path();
            wall.replace_extension(".wall");
            std::string w = fs::exists(wall) ? readText(wall) : std::string();
            if (!w.empty() && w.back() == '\n') w.pop_back();
            walls[i] = e.path().stem().string() + "," + w + "\n";
        }
    }
    std::string table = "case,wall_s\n";
    for (const auto& [i, row] : walls) table += row;
    return table;
}

std::size_t SweepTable::column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error("the sweep table has no column " + name);
    return static_cast<std::size_t>(it - header.begin());
}

SweepTable parseTable(const std::string& csv) {
    SweepTable t;
    std::istringstream in(csv);
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error("the sweep table is empty");
    t.header = splitCsv(line);
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        t.rows.push_back(splitCsv(line));
        if (t.rows.back().size() != t.header.size())
            throw std::runtime_error("the sweep table's row " + std::to_string(t.rows.size()) +
                                     " has " + std::to_string(t.rows.back().size()) +
                                     " fields, not " + std::to_string(t.header.size()));
    }
    return t;
}

}  // namespace osclab::sweep
