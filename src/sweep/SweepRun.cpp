#include "sweep/SweepRun.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "io/Files.h"
#include "model/ModelFile.h"
#include "shell/RunScript.h"
#include "sweep/SweepCases.h"

namespace osclab::sweep {

namespace fs = std::filesystem;
using namespace detail;

namespace {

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

using io::writeWhole;

std::string readText(const fs::path& p) { return io::readWhole(p); }

// The row of a case that did not end by itself (timed out).
std::string errorRow(const Case& c, const std::string& error) {
    std::string row = c.id + "," + std::to_string(c.seed);
    for (double v : c.values) row += "," + formatValue(v);
    return row + ",error" + std::string(std::size(kMetricColumns), ',') + "," + quoted(error) +
           "\n";
}

long indexOf(const fs::path& row_file) {
    const std::string stem = row_file.stem().string();  // case-00042
    return stem.rfind("case-", 0) == 0 ? std::atol(stem.c_str() + 5) : -1;
}

// The row file's text if it is a whole row of this sweep, else empty.
std::string wholeRow(const fs::path& file, const std::string& header) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return {};
    try {
        std::string text = io::readWhole(file);
        return isWholeRow(text, header) ? text : std::string();
    } catch (const io::FileError&) {
        return {};
    }
}

bool isErrorRow(const std::string& text) {
    const std::vector<std::string> f =
        splitCsv(text.substr(0, text.size() - 1).substr(text.find('\n') + 1));
    return std::find(f.begin(), f.end(), "error") != f.end() &&
           std::find(f.begin(), f.end(), "ok") == f.end();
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

// ---- signals: SIGINT and SIGTERM end the sweep between cases ------------------------------------

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal(int sig) { g_stop_signal = sig; }

class StopSignals {
  public:
    StopSignals() {
        g_stop_signal = 0;
        struct sigaction sa {};
        sa.sa_handler = onStopSignal;
        sigemptyset(&sa.sa_mask);
        ::sigaction(SIGINT, &sa, &old_int_);
        ::sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopSignals() {
        ::sigaction(SIGINT, &old_int_, nullptr);
        ::sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    struct sigaction old_int_ {
    }, old_term_{};
};

std::string signalName(int sig) {
    const char* d = ::strsignal(sig);
    return "signal " + std::to_string(sig) + (d ? std::string(" (") + d + ")" : std::string());
}

}  // namespace

bool isWholeRow(const std::string& text, const std::string& header) {
    if (text.size() <= header.size() || text.compare(0, header.size(), header) != 0 ||
        text.back() != '\n')
        return false;
    const std::string row = text.substr(header.size(), text.size() - header.size() - 1);
    if (row.empty() || row.find('\n') != std::string::npos) return false;
    const std::vector<std::string> h = splitCsv(header.substr(0, header.size() - 1));
    const std::vector<std::string> f = splitCsv(row);
    if (f.size() != h.size()) return false;
    const auto status = std::find(h.begin(), h.end(), "status");
    if (status == h.end()) return false;
    const std::string& st = f[static_cast<std::size_t>(status - h.begin())];
    return st == "ok" || st == "error";
}

std::string sweepIdentity(const Spec& spec) {
    nlohmann::ordered_json j;
    j["spec"] = fs::absolute(spec.path).lexically_normal().string();
    if (!spec.base.empty()) j["base"] = spec.base;  // a URDF's chain is another arm
    if (!spec.tip.empty()) j["tip"] = spec.tip;
    j["cases"] = caseCount(spec);
    j["header"] = tableHeader(spec);
    // the texts too: a spec or script edited since is another sweep, whose rows do not mix
    j["spec_text"] = readText(spec.path);
    j["script_text"] = readText(spec.script);
    if (!spec.controllers.empty()) {  // another plugin is another sweep (its hash, not its path)
        nlohmann::ordered_json c = nlohmann::ordered_json::array();
        for (const std::string& lib : spec.controllers) c.push_back(io::sha256File(lib));
        j["controllers_sha256"] = c;
        j["replace"] = spec.replace;
    }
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

namespace {

// What a case that ended leaves: its row and wall time, or a failure of the machine (no row).
struct EndedCase {
    std::string row, wall, failure;
};
EndedCase endedCase(const Spec& spec, const Running& r, double timeout) {
    const Case c = makeCase(spec, r.index);
    if (r.timed_out)
        return {errorRow(c, "timed out after " + formatValue(timeout) + " s"), formatValue(timeout),
                ""};
    if (r.report.rfind("R", 0) == 0) {
        const std::size_t sep = r.report.find('\x1f');
        return {r.report.substr(1, sep - 1),
                sep == std::string::npos ? std::string() : r.report.substr(sep + 1), ""};
    }
    return {"", "", c.id + ": " + r.report.substr(1)};
}

// The sweep stopped by `failure`: what it says, with the whole rows there are (--resume runs the
// others).
SweepFailure stopped(const Spec& spec, const SweepOptions& o, const std::string& header,
                     const std::string& failure, long total) {
    long rows = 0;
    for (long i = o.shard; i < caseCount(spec); i += o.shards)
        rows += wholeRow(fs::path(o.out_dir) / "cases" / (makeCase(spec, i).id + ".csv"), header)
                        .empty()
                    ? 0
                    : 1;
    return SweepFailure(failure + "; " + std::to_string(rows) + " of " + std::to_string(total) +
                        " cases of this shard have whole rows, --resume runs the others");
}

// DIR for a sweep of `identity`: refused (SpecError) when it holds another sweep; made, with its
// sweep.json, otherwise. Throws SweepFailure when it cannot be written.
void claimFolder(const fs::path& dir, const std::string& identity) {
    const fs::path id_file = dir / "sweep.json";
    if (fs::exists(id_file) && io::readWhole(id_file) != identity) {
        std::string other = "another spec";
        try {
            other = nlohmann::json::parse(io::readWhole(id_file)).at("spec").get<std::string>();
        } catch (const std::exception&) {
        }
        throw SpecError(dir.string() + " holds another sweep (of " + other +
                        ", or of an earlier text of this spec or its script): give another "
                        "--out, or remove " +
                        dir.string() + " to start this one afresh");
    }
    try {
        fs::create_directories(dir / "cases");
        if (!fs::exists(id_file)) writeWhole(id_file, identity);
    } catch (const fs::filesystem_error& e) {
        throw SweepFailure(e.what());
    } catch (const io::FileError& e) {
        throw SweepFailure(e.what());
    }
}

// After the shard's cases: the error rows among them; and the table, when every case of the spec
// has a whole row in DIR.
long finishShard(const Spec& spec, const SweepOptions& o, const std::string& header) {
    const fs::path dir = o.out_dir;
    auto rowFile = [&](long i) { return dir / "cases" / (makeCase(spec, i).id + ".csv"); };
    long failed = 0;
    bool all = true;
    for (long i = o.shard; i < caseCount(spec); i += o.shards) {
        const std::string row = wholeRow(rowFile(i), header);
        if (row.empty())
            all = false;
        else if (isErrorRow(row))
            ++failed;
    }
    try {
        for (long i = 0; i < caseCount(spec) && all; ++i)
            all = !wholeRow(rowFile(i), header).empty();
        if (all) {
            writeWhole(dir / "table.csv", mergeTables({dir.string()}));
            writeWhole(dir / "table.walls.csv", mergeWalls({dir.string()}));
        }
    } catch (const io::FileError& e) {
        throw SweepFailure(e.what());
    }
    return failed;
}

}  // namespace

namespace {

// The shard's cases: those to run (todo), those whose rows were there at the start (stale: run
// again unless --resume keeps them), and the count kept.
struct ShardPlan {
    RunSummary sum;
    std::set<long> stale;
    std::deque<long> todo;
};
ShardPlan planShard(const Spec& spec, const SweepOptions& o, const fs::path& cases,
                    const std::string& header) {
    ShardPlan p;
    for (long i = o.shard; i < caseCount(spec); i += o.shards) {
        // A folder of many rows takes a while to read: Ctrl-C ends the setup too.
        if (g_stop_signal)
            throw SweepFailure("interrupted by " + signalName(g_stop_signal) +
                               " while reading the rows already done; nothing was run");
        ++p.sum.total;
        const fs::path row_file = cases / (makeCase(spec, i).id + ".csv");
        const std::string row = wholeRow(row_file, header);
        const bool keep = o.resume && !row.empty() && !(o.retry_errors && isErrorRow(row));
        if (keep) {
            ++p.sum.skipped;
            continue;
        }
        if (fs::exists(row_file)) p.stale.insert(i);
        p.todo.push_back(i);
    }
    return p;
}

}  // namespace

RunSummary runSweep(const Spec& spec, const SweepOptions& o, std::ostream& progress) {
    const fs::path dir = o.out_dir;
    // Ctrl-C and SIGTERM are seen from the start: the setup (the model, the rows already done)
    // ends on them as the cases do.
    const StopSignals signals;
    const std::string identity = sweepIdentity(spec);
    // Everything that can refuse the start does so before anything is written.
    UrdfChain chain;
    chain.base = spec.base;
    chain.tip = spec.tip;
    const RobotModel model =
        loadModelFile(spec.model.empty() ? defaultModelPath() : spec.model, chain);
    const double timeout = o.case_timeout > 0 ? o.case_timeout : spec.case_timeout;
    claimFolder(dir, identity);
    const std::string header = tableHeader(spec);
    if (g_stop_signal)
        throw SweepFailure("interrupted by " + signalName(g_stop_signal) +
                           " while loading the model; nothing was run");
    const fs::path cases = dir / "cases";
    auto rowFile = [&](long i) { return cases / (makeCase(spec, i).id + ".csv"); };
    auto lockFile = [&](long i) { return cases / (makeCase(spec, i).id + ".lock"); };

    ShardPlan plan = planShard(spec, o, cases, header);
    RunSummary& sum = plan.sum;
    const std::set<long>& stale = plan.stale;
    std::deque<long>& todo = plan.todo;

    CaseRunner runner(spec, model, dir, timeout);
    const auto start = std::chrono::steady_clock::now();
    long done = sum.skipped;
    std::string failure;
    std::deque<long> deferred;  // claimed by another sweep when we came to them
    auto finished = [&]() {
        ++done;
        progressLine(
            progress, done, sum.total,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    };
    auto writeRow = [&](long i, const std::string& row, const std::string& wall) {
        try {
            writeWhole(rowFile(i), header + row);
            if (!wall.empty()) writeWhole(cases / (makeCase(spec, i).id + ".wall"), wall + "\n");
        } catch (const io::FileError& e) {
            if (failure.empty()) failure = e.what();
        }
    };
    while (failure.empty() && !g_stop_signal &&
           (!todo.empty() || !deferred.empty() || runner.running() > 0)) {
        while (failure.empty() && !g_stop_signal &&
               runner.running() < static_cast<std::size_t>(std::max(1, o.jobs)) && !todo.empty()) {
            const long i = todo.front();
            todo.pop_front();
            try {
                std::optional<Claim> claim = Claim::tryTake(lockFile(i));
                if (!claim) {
                    deferred.push_back(i);
                    continue;
                }
                // A row written since the start, by a sweep sharing the folder, is done.
                if (!stale.count(i) && !wholeRow(rowFile(i), header).empty()) {
                    ++sum.skipped;
                    finished();
                    continue;
                }
                runner.start(i, std::move(*claim));
            } catch (const SweepFailure& e) {
                failure = e.what();
            }
        }
        if (todo.empty() && runner.running() == 0 && !deferred.empty()) {
            // Only cases another sweep is running are left: wait for it, then take any it gave up.
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            todo.swap(deferred);
            continue;
        }
        for (Running& r : runner.wait(100)) {
            const EndedCase e = endedCase(spec, r, timeout);
            if (!e.failure.empty() && failure.empty()) failure = e.failure;
            if (e.row.empty()) continue;  // a failure, or stopped by a signal: no row
            writeRow(r.index, e.row, e.wall);
            if (!failure.empty()) continue;
            finished();
        }
    }
    runner.killAll();
    if (g_stop_signal && failure.empty()) failure = "interrupted by " + signalName(g_stop_signal);
    if (!failure.empty()) throw stopped(spec, o, header, failure, sum.total);
    sum.failed = finishShard(spec, o, header);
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
            if (!isWholeRow(text, header))
                throw std::runtime_error(e.path().string() +
                                         ": not a whole row of this sweep (osclab sweep SPEC "
                                         "--out " +
                                         d + " --resume runs its case again)");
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
