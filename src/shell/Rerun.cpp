#include "shell/Rerun.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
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

// `startgather FILE [RATE] [overwrite]` writing `file` instead, overwriting it.
std::string redirected(const std::string& line, const std::string& file) {
    const std::vector<std::string> w = words(line);
    std::string out = "startgather " + file;
    for (std::size_t i = 2; i < w.size(); ++i)
        if (w[i] != "overwrite") out += " " + w[i];
    return out + " overwrite";
}

const json& field(const json& j, const char* key, const std::string& where) {
    if (!j.contains(key)) throw RerunError(where + ": no \"" + key + "\"");
    return j.at(key);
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
    const json& gather = field(j, "gather", sidecar_path);
    const json& commands = field(j, "commands", sidecar_path);
    try {
        // The model, as the run had it.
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
        if (!gather.value("complete", false)) {
            notes << "rerun: " << sidecar_path
                  << " describes a file that was not closed (the run was stopped): the rerun "
                     "runs its commands to their end\n";
        }
        // Where the file and the session's other gather files go.
        const std::string name = gather.at("file").get<std::string>();
        const fs::path target = fs::absolute(fs::path(out_dir) / name).lexically_normal();
        std::error_code ec;
        if (fs::exists(r.original) && fs::equivalent(target, r.original, ec)) {
            throw RerunError("the rerun would write over " + r.original +
                             " itself: give another --out");
        }
        fs::create_directories(target.parent_path(), ec);
        r.written = target.string();
        const fs::path scratch =
            fs::temp_directory_path() / ("osclab-rerun-" + std::to_string(getpid()));
        fs::create_directories(scratch, ec);
        struct Cleanup {
            fs::path dir;
            ~Cleanup() {
                std::error_code e;
                fs::remove_all(dir, e);
            }
        } cleanup{scratch};

        std::ostringstream out, quiet;
        {
            Shell shell(model, out, scratch.string());
            shell.setNotes(quiet);
            const std::size_t own = gather.at("command").get<std::size_t>();
            for (std::size_t i = 0; i < commands.size(); ++i) {
                const json& c = commands[i];
                std::string line = c.at("line").get<std::string>();
                if (line.rfind("startgather", 0) == 0) {
                    line = redirected(
                        line, i == own ? target.string()
                                       : (scratch / ("g" + std::to_string(i) + ".csv")).string());
                }
                const double t = c.at("t").get<double>();
                if (std::abs(shell.simulation().time() - t) > 1e-9 * std::max(1.0, std::abs(t))) {
                    notes << "rerun: command " << i + 1 << " (" << line
                          << ") starts at t = " << shell.simulation().time() << " s, the run's at "
                          << t << " s\n";
                }
                if (c.value("interrupted", false)) {
                    // Ctrl-C stopped it: as far as it went.
                    char wait[64];
                    std::snprintf(wait, sizeof wait, "wait %.17g",
                                  c.at("t_end").get<double>() - shell.simulation().time());
                    line = wait;
                }
                const bool failed = c.contains("error") && !c.value("interrupted", false);
                try {
                    shell.execute(line);
                    if (failed) {
                        notes << "rerun: command " << i + 1 << " (" << line
                              << ") failed in the run (" << c.at("error").get<std::string>()
                              << ") and not in the rerun\n";
                    }
                } catch (const std::exception& e) {
                    if (!failed) {
                        throw RerunError(sidecar_path + ": command " + std::to_string(i + 1) +
                                         " (" + line + ") fails in the rerun: " + e.what());
                    }
                }
                ++r.commands;
            }
        }  // the shell closes the gather file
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
