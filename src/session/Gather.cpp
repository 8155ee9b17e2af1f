#include "session/Gather.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/Files.h"

namespace osclab {

namespace fs = std::filesystem;

namespace {

// The columns after the joint blocks, in GatherRow's order.
const char* const kTail[] = {
    "x",    "y",         "z",           "qw",          "qx",        "qy",    "qz",       "vx",
    "vy",   "vz",        "wx",          "wy",          "wz",        "ax",    "ay",       "az",
    "xd",   "yd",        "zd",          "qdw",         "qdx",       "qdy",   "qdz",      "vdx",
    "vdy",  "vdz",       "wdx",         "wdy",         "wdz",       "mode",  "singular", "ke",
    "pe",   "sigma_min", "cond_lambda", "fallback",    "work",      "fwork", "ebal",     "qerr",
    "uerr", "null_tau",  "posture_err", "self_motion", "null_power"};
// With a scene, after them.
const char* const kContactTail[] = {"fsx", "fsy", "fsz", "msx",  "msy",    "msz",   "ftx",  "fty",
                                    "ftz", "mtx", "mty", "mtz",  "fdx",    "fdy",   "fdz",  "depth",
                                    "cx",  "cy",  "cz",  "slip", "cpower", "ediss", "phase"};
// Older files are still read, the missing columns as 0: those written before the null-space
// columns end at "uerr", those written before the null-space power at "self_motion".
constexpr std::size_t kNullSpaceColumns = 4;
constexpr std::size_t kPowerColumns = 1;

void appendNumber(std::string& line, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);  // no "-0"
    line += buf;
    line += ',';
}

template <typename Vec>
void appendAll(std::string& line, const Vec& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) appendNumber(line, v[i]);
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

// Reads one row's cells in order, with the file and line for messages.
class CellReader {
  public:
    CellReader(const std::vector<std::string>& cells, const std::string& where)
        : cells_(cells), where_(where) {}
    const std::string& text() { return cells_.at(next_++); }
    double number() {
        const std::string& c = text();
        char* end = nullptr;
        const double x = std::strtod(c.c_str(), &end);
        if (c.empty() || end != c.c_str() + c.size()) {
            throw std::runtime_error(where_ + ": '" + c + "' in column " + std::to_string(next_) +
                                     " is not a number");
        }
        return x;
    }
    template <typename Vec>
    void numbers(Vec& v) {
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = number();
    }

  private:
    const std::vector<std::string>& cells_;
    std::string where_;
    std::size_t next_ = 0;
};

GatherRow parseRow(const std::vector<std::string>& cells, int n, bool contact,
                   const std::string& where) {
    CellReader r(cells, where);
    GatherRow g;
    g.t = r.number();
    g.q.resize(n);
    g.dq.resize(n);
    g.tau.resize(n);
    r.numbers(g.q);
    r.numbers(g.dq);
    r.numbers(g.tau);
    r.numbers(g.p);
    r.numbers(g.quat);
    r.numbers(g.twist);
    r.numbers(g.accel);
    r.numbers(g.p_d);
    r.numbers(g.quat_d);
    r.numbers(g.twist_d);
    g.mode = r.text();
    g.singular = r.number() != 0;
    g.ke = r.number();
    g.pe = r.number();
    g.sigma_min = r.number();
    g.cond_lambda = r.number();
    g.fallback = r.number() != 0;
    g.work = r.number();
    g.fwork = r.number();
    g.ebal = r.number();
    g.qerr = r.number();
    g.uerr = r.number();
    const std::size_t full = gatherColumns(n, contact).size();
    if (cells.size() + kPowerColumns >= full) {
        g.null_tau = r.number();
        g.posture_err = r.number();
        g.self_motion = r.number();
    }
    if (cells.size() == full) g.null_power = r.number();
    if (contact) {
        g.has_contact = true;
        r.numbers(g.wrench_sensed);
        r.numbers(g.wrench_true);
        r.numbers(g.force_d);
        g.depth = r.number();
        r.numbers(g.contact_point);
        g.slip = r.number();
        g.cpower = r.number();
        g.ediss = r.number();
        g.phase = static_cast<int>(r.number());
    }
    return g;
}

}  // namespace

std::vector<std::string> gatherColumns(int joints, bool contact) {
    std::vector<std::string> v{"t"};
    for (const char* p : {"q", "dq", "tau"})
        for (int i = 1; i <= joints; ++i) v.push_back(p + std::to_string(i));
    for (const char* s : kTail) v.emplace_back(s);
    if (contact)
        for (const char* s : kContactTail) v.emplace_back(s);
    return v;
}

std::vector<double> gatherValues(const GatherRow& g) {
    std::vector<double> v{g.t};
    for (const Eigen::VectorXd* x : {&g.q, &g.dq, &g.tau})
        for (Eigen::Index i = 0; i < x->size(); ++i) v.push_back((*x)[i]);
    auto all = [&v](const auto& x) {
        for (Eigen::Index i = 0; i < x.size(); ++i) v.push_back(x[i]);
    };
    all(g.p);
    all(g.quat);
    all(g.twist);
    all(g.accel);
    all(g.p_d);
    all(g.quat_d);
    all(g.twist_d);
    v.push_back(std::nan(""));  // mode
    for (const double x : {g.singular ? 1.0 : 0.0, g.ke, g.pe, g.sigma_min, g.cond_lambda,
                           g.fallback ? 1.0 : 0.0, g.work, g.fwork, g.ebal, g.qerr, g.uerr,
                           g.null_tau, g.posture_err, g.self_motion, g.null_power})
        v.push_back(x);
    if (g.has_contact) {
        all(g.wrench_sensed);
        all(g.wrench_true);
        all(g.force_d);
        v.push_back(g.depth);
        all(g.contact_point);
        for (const double x : {g.slip, g.cpower, g.ediss, static_cast<double>(g.phase)})
            v.push_back(x);
    }
    return v;
}

GatherWriter::GatherWriter(const std::string& path, int joints, double rate, bool overwrite,
                           const std::string& sidecar_json, bool contact)
    : path_(path), joints_(joints), rate_(rate), contact_(contact) {
    io::requireNoNul(path, "gather file");
    if (path.empty()) throw std::runtime_error("no gather file named (an empty path)");
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw std::runtime_error(path + " is a folder (give a file name: FOLDER/run.csv)");
    if (!overwrite && fs::exists(fs::symlink_status(path, ec))) {
        throw std::runtime_error(path + " exists (add 'overwrite' to replace it)");
    }
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    out_ = io::LineFile(path);
    try {
        writeSidecar(sidecar_json);
        std::string header;
        for (const std::string& c : gatherColumns(joints, contact))
            header += (header.empty() ? "" : ",") + c;
        out_.append(header + "\n");
    } catch (...) {  // refused before its first row: no empty file left behind
        out_ = io::LineFile();
        fs::remove(path, ec);
        fs::remove(path + ".json", ec);
        throw;
    }
}

void GatherWriter::write(const GatherRow& g) {
    if (g.q.size() != joints_ || g.dq.size() != joints_ || g.tau.size() != joints_) {
        throw std::invalid_argument("GatherWriter::write: expected joint vectors of size " +
                                    std::to_string(joints_) + ", got " +
                                    std::to_string(g.q.size()));
    }
    std::string& line = line_;
    line.clear();
    appendNumber(line, g.t);
    appendAll(line, g.q);
    appendAll(line, g.dq);
    appendAll(line, g.tau);
    appendAll(line, g.p);
    appendAll(line, g.quat);
    appendAll(line, g.twist);
    appendAll(line, g.accel);
    appendAll(line, g.p_d);
    appendAll(line, g.quat_d);
    appendAll(line, g.twist_d);
    line += g.mode + ",";
    line += g.singular ? "1," : "0,";
    appendNumber(line, g.ke);
    appendNumber(line, g.pe);
    appendNumber(line, g.sigma_min);
    if (std::isfinite(g.cond_lambda)) {
        appendNumber(line, g.cond_lambda);
    } else {
        line += "inf,";
    }
    line += g.fallback ? "1," : "0,";
    for (const double v : {g.work, g.fwork, g.ebal, g.qerr, g.uerr, g.null_tau, g.posture_err,
                           g.self_motion, g.null_power})
        appendNumber(line, v);
    if (contact_) {
        appendAll(line, g.wrench_sensed);
        appendAll(line, g.wrench_true);
        appendAll(line, g.force_d);
        appendNumber(line, g.depth);
        appendAll(line, g.contact_point);
        for (const double v : {g.slip, g.cpower, g.ediss, static_cast<double>(g.phase)})
            appendNumber(line, v);
    }
    line.back() = '\n';
    out_.append(line);
    ++rows_;
}

void GatherWriter::writeSidecar(const std::string& sidecar_json) const {
    io::writeWhole(path_ + ".json", sidecar_json + "\n");
}

GatherFile::GatherFile(const std::string& path) : path_(path) {
    std::istringstream in(io::readInput(path, "gather file", io::kMaxGatherBytes));
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty gather file");
    const std::vector<std::string> header = split(line);
    for (std::size_t c = 1; c < header.size() && header[c] != "dq1"; ++c) ++joints_;
    std::vector<std::string> older = gatherColumns(joints_), oldest = older;
    older.resize(older.size() - kPowerColumns);
    oldest.resize(oldest.size() - kNullSpaceColumns);
    contact_ = header == gatherColumns(joints_, true);
    if (!contact_ && header != gatherColumns(joints_) && header != older && header != oldest) {
        throw std::runtime_error(path + ":1: not a gather file header (docs/shell.md)");
    }
    for (int line_no = 2; std::getline(in, line); ++line_no) {
        const std::string where = path + ":" + std::to_string(line_no);
        const std::vector<std::string> cells = split(line);
        if (cells.size() != header.size()) {
            throw std::runtime_error(where + ": " + std::to_string(cells.size()) +
                                     " cells, the header has " + std::to_string(header.size()));
        }
        rows_.push_back(parseRow(cells, joints_, contact_, where));
    }
}

SidecarModel sidecarModel(const std::string& gather_path) {
    std::error_code ec;
    if (!std::filesystem::exists(gather_path + ".json", ec)) return {};
    const nlohmann::json j = nlohmann::json::parse(io::readInput(gather_path + ".json", "sidecar"),
                                                   nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("model") || !j["model"].is_string()) return {};
    SidecarModel m;
    m.path = j["model"].get<std::string>();
    if (j.contains("base") && j["base"].is_string()) m.chain.base = j["base"].get<std::string>();
    if (j.contains("tip") && j["tip"].is_string()) m.chain.tip = j["tip"].get<std::string>();
    return m;
}

}  // namespace osclab
