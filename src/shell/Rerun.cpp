#include "shell/Rerun.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Version.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "shell/Shell.h"

namespace osclab {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string readAll(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The first line where two texts differ, or 0 when they are equal.
long firstDifference(const std::string& a, const std::string& b) {
    if (a == b) return 0;
    std::istringstream x(a), y(b);
    long line = 1;
    for (std::string u, v;; ++line) {
        const bool more_x = static_cast<bool>(std::getline(x, u));
        const bool more_y = static_cast<bool>(std::getline(y, v));
        if (!more_x || !more_y || u != v) return line;
    }
}

std::vector<std::string> words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string s; in >> s;) w.push_back(s);
    return w;
}

// `startgather FILE [RATE] [overwrite]` writing `file` instead, overwriting it. The options are
// the last two words at most (a path a program gave the API may hold spaces).
std::string redirected(const std::string& line, const std::string& file) {
    const std::vector<std::string> w = words(line);
    std::string rate;
    for (std::size_t i = w.size(); i-- > 2 && i + 2 >= w.size();) {
        char* end = nullptr;
        std::strtod(w[i].c_str(), &end);
        if (w[i] != "overwrite" && *end == '\0' && end != w[i].c_str()) rate = " " + w[i];
    }
    return "startgather " + file + rate + " overwrite";
}

const json& field(const json& j, const char* key, const std::string& where) {
    if (!j.contains(key)) throw RerunError(where + ": no \"" + key + "\"");
    return j.at(key);
}

}  // namespace

namespace {

// The model, as the run had it: its file and chain, refused when its digest is not the run's.
RobotModel sidecarModel(const json& j, const std::string& sidecar_path, std::ostream& notes) {
    UrdfChain chain;
    if (j.contains("base")) chain.base = j.at("base").get<std::string>();
    if (j.contains("tip")) chain.tip = j.at("tip").get<std::string>();
    const std::string model_path = field(j, "model", sidecar_path).get<std::string>();
    RobotModel model;
    try {
        model = loadModelFile(model_path, chain);
    } catch (const std::exception& e) {
        throw RerunError(sidecar_path + ": its model cannot be loaded: " + e.what());
    }
    const std::string digest = modelDigest(model);
    if (j.contains("model_digest") && j.at("model_digest").get<std::string>() != digest) {
        throw RerunError(sidecar_path + ": the model " + model_path +
                         " is not the one the run used (digest " + digest + ", the run's " +
                         j.at("model_digest").get<std::string>() + ")");
    }
    if (j.contains("commit") && j.at("commit").get<std::string>() != commit()) {
        notes << "rerun: " << sidecar_path << " was written by osclab "
              << j.at("commit").get<std::string>() << ", this is " << commit()
              << ": the file is the same only where the code computing it did not change\n";
    }
    return model;
}

// Where the file goes (out_dir/its name), never over the original.
fs::path rerunTarget(const json& gather, const std::string& out_dir, const std::string& original) {
    const std::string name = gather.at("file").get<std::string>();
    const fs::path target = fs::absolute(fs::path(out_dir) / name).lexically_normal();
    std::error_code ec;
    if (fs::exists(original) && fs::equivalent(target, original, ec)) {
        throw RerunError("the rerun would write over " + original + " itself: give another --out");
    }
    fs::create_directories(target.parent_path(), ec);
    return target;
}

// Command i of the run as it is run again: its own startgather into `target`, the session's
// other gather files into `scratch`.
std::string replayedLine(const json& c, std::size_t i, std::size_t own, const fs::path& target,
                         const fs::path& scratch) {
    const std::string line = c.at("line").get<std::string>();
    if (line.rfind("startgather", 0) != 0) return line;
    return redirected(
        line, i == own ? target.string() : (scratch / ("g" + std::to_string(i) + ".csv")).string());
}

// Runs the session's commands again in a new shell on `model`; returns how many ran.
long replay(const json& j, const RobotModel& model, const fs::path& target,
            const std::string& sidecar_path, std::ostream& notes) {
    const json& gather = field(j, "gather", sidecar_path);
    const json& commands = field(j, "commands", sidecar_path);
    const fs::path scratch =
        fs::temp_directory_path() / ("osclab-rerun-" + std::to_string(getpid()));
    std::error_code ec;
    fs::create_directories(scratch, ec);
    struct Cleanup {
        fs::path dir;
        ~Cleanup() {
            std::error_code e;
            fs::remove_all(dir, e);
        }
    } cleanup{scratch};
    std::ostringstream out, quiet;
    Shell shell(model, out, scratch.string());
    shell.setNotes(quiet);
    const std::size_t own = gather.at("command").get<std::size_t>();
    long ran = 0;
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const json& c = commands[i];
        const double t = c.at("t").get<double>(), now = shell.simulation().time();
        std::string line = replayedLine(c, i, own, target, scratch);
        if (std::abs(now - t) > 1e-9 * std::max(1.0, std::abs(t))) {
            notes << "rerun: command " << i + 1 << " (" << line << ") starts at t = " << now
                  << " s, the run's at " << t << " s\n";
        }
        if (c.value("interrupted", false)) {  // Ctrl-C stopped it: as far as it went
            char wait[64];
            std::snprintf(wait, sizeof wait, "wait %.17g", c.at("t_end").get<double>() - now);
            line = wait;
        }
        const bool failed = c.contains("error") && !c.value("interrupted", false);
        try {
            shell.execute(line);
            if (failed) {
                notes << "rerun: command " << i + 1 << " (" << line << ") failed in the run ("
                      << c.at("error").get<std::string>() << ") and not in the rerun\n";
            }
        } catch (const std::exception& e) {
            if (!failed) {
                throw RerunError(sidecar_path + ": command " + std::to_string(i + 1) + " (" + line +
                                 ") fails in the rerun: " + e.what());
            }
        }
        ++ran;
    }
    return ran;  // the shell closes the gather file
}

}  // namespace

RerunResult rerunGather(const std::string& sidecar_path, const std::string& out_dir,
                        std::ostream& notes) {
    std::ifstream in(sidecar_path);
    if (!in || fs::is_directory(sidecar_path)) throw RerunError(sidecar_path + ": cannot read");
    const json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) throw RerunError(sidecar_path + ": not JSON (a gather file's FILE.json)");
    if (!j.contains("commands") || !j.contains("gather")) {
        throw RerunError(sidecar_path +
                         ": records no commands (written before osclab recorded them, or not a "
                         "gather file's sidecar): nothing to run again");
    }
    RerunResult r;
    const std::string suffix = ".json";
    r.original = sidecar_path.size() > suffix.size() &&
                         sidecar_path.compare(sidecar_path.size() - suffix.size(), suffix.size(),
                                              suffix) == 0
                     ? sidecar_path.substr(0, sidecar_path.size() - suffix.size())
                     : sidecar_path;
    try {
        const RobotModel model = sidecarModel(j, sidecar_path, notes);
        const json& gather = field(j, "gather", sidecar_path);
        if (!gather.value("complete", false)) {
            notes << "rerun: " << sidecar_path
                  << " describes a file that was not closed (the run was stopped): the rerun "
                     "runs its commands to their end\n";
        }
        const fs::path target = rerunTarget(gather, out_dir, r.original);
        r.written = target.string();
        r.commands = replay(j, model, target, sidecar_path, notes);
        if (fs::exists(r.original)) {
            r.compared = true;
            const long line = firstDifference(readAll(r.original), readAll(r.written));
            r.identical = line == 0;
            if (!r.identical) r.difference = "line " + std::to_string(line);
        }
    } catch (const json::exception& e) {
        throw RerunError(sidecar_path + ": malformed sidecar: " + e.what());
    }
    return r;
}

}  // namespace osclab
