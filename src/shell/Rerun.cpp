#include "shell/Rerun.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "Version.h"
#include "io/Files.h"
#include "io/Text.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "shell/CommandTable.h"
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
    if (!j.is_object() || !j.contains(key)) throw RerunError(where + ": no \"" + key + "\"");
    return j.at(key);
}

// A sidecar's value of the type its reader needs, or one line naming the key ("gather.file")
// and what it holds instead: a tampered or broken sidecar never reaches the JSON library's
// own message.
const char* typeName(const json& v) { return v.is_null() ? "null" : v.type_name(); }

std::string text(const json& j, const char* key, const std::string& where,
                 const std::string& path) {
    const json& v = field(j, key, where);
    if (!v.is_string())
        throw RerunError(where + ": \"" + path + "\" must be a string, is " + typeName(v));
    return v.get<std::string>();
}

double number(const json& j, const char* key, const std::string& where, const std::string& path) {
    const json& v = field(j, key, where);
    if (!v.is_number())
        throw RerunError(where + ": \"" + path + "\" must be a number, is " + typeName(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw RerunError(where + ": \"" + path + "\" is not finite");
    return x;
}

bool flag(const json& j, const char* key, const std::string& where, const std::string& path) {
    if (!j.is_object() || !j.contains(key)) return false;
    const json& v = j.at(key);
    if (!v.is_boolean())
        throw RerunError(where + ": \"" + path + "\" must be true or false, is " + typeName(v));
    return v.get<bool>();
}

}  // namespace

namespace {

// The model, as the run had it: its file and chain, refused when its digest is not the run's.
RobotModel sidecarModel(const json& j, const std::string& sidecar_path, std::ostream& notes) {
    UrdfChain chain;
    if (j.contains("base")) chain.base = text(j, "base", sidecar_path, "base");
    if (j.contains("tip")) chain.tip = text(j, "tip", sidecar_path, "tip");
    const std::string model_path = text(j, "model", sidecar_path, "model");
    RobotModel model;
    try {
        model = loadModelFile(model_path, chain);
    } catch (const std::exception& e) {
        throw RerunError(sidecar_path + ": its model cannot be loaded: " + e.what());
    }
    const std::string digest = modelDigest(model);
    if (j.contains("model_digest") &&
        text(j, "model_digest", sidecar_path, "model_digest") != digest) {
        throw RerunError(sidecar_path + ": the model " + model_path +
                         " is not the one the run used (digest " + digest + ", the run's " +
                         text(j, "model_digest", sidecar_path, "model_digest") + ")");
    }
    if (j.contains("commit") && text(j, "commit", sidecar_path, "commit") != commit()) {
        notes << "rerun: " << sidecar_path << " was written by osclab "
              << text(j, "commit", sidecar_path, "commit") << ", this is " << commit()
              << ": the file is the same only where the code computing it did not change\n";
    }
    return model;
}

// Where the file goes: out_dir/its file name, whatever folder the sidecar names (a sidecar is
// untrusted: an absolute path or a "../" must not take the rerun out of --out). Never over the
// original; over another existing file only with `overwrite`, given on the rerun's own command
// line.
fs::path rerunTarget(const json& gather, const std::string& out_dir, const std::string& original,
                     bool overwrite, const std::string& where) {
    const std::string recorded = text(gather, "file", where, "gather.file");
    const fs::path name = fs::path(recorded).filename();
    const bool control = io::hasControlCharacter(recorded);
    if (name.empty() || name == "." || name == ".." || control) {
        throw RerunError(where + ": \"gather.file\" (" + io::printable(recorded) + ") has " +
                         (control ? "a control character in it" : "no file name to write") +
                         " under --out");
    }
    const fs::path target = fs::absolute(fs::path(out_dir) / name).lexically_normal();
    std::error_code ec;
    for (const fs::path& f : {target, fs::path(target.string() + ".json")}) {
        if (fs::exists(original, ec) && fs::equivalent(f, original, ec)) {
            throw RerunError("the rerun would write over " + original +
                             " itself: give another --out");
        }
        if (fs::exists(fs::symlink_status(f, ec)) && !overwrite) {
            throw RerunError(f.string() +
                             " exists: give --overwrite to replace it, or another --out");
        }
        if (fs::is_directory(f, ec)) throw RerunError(f.string() + " is a folder");
    }
    fs::create_directories(target.parent_path(), ec);
    if (ec)
        throw RerunError("cannot create " + target.parent_path().string() + ": " + ec.message());
    return target;
}

// The controller plugins a rerun loads (runPlugins): each library with whether it replaces a
// built-in law, and the controllers' names, which the sidecar's lines may use.
struct RunPlugins {
    std::vector<std::pair<std::string, bool>> libraries;
    std::set<std::string> names;
    std::vector<RecordedController> others;  // registered by the caller's hook
    RegisterRecorded register_others;
    // Python controllers from a module given (--controllers MODULE.py): checked once loaded.
    std::vector<RecordedController> from_modules;
};

// A line the sidecar's commands may hold: a command a session records (a mode, a setting,
// time, a gather file), never a query, `load` (which would run another file) or a live plot.
// A sidecar that osclab wrote holds no other kind; a tampered one is refused before anything
// runs.
void requireRecordable(const std::string& line, std::size_t i, const std::string& where,
                       const std::set<std::string>& controllers) {
    if (io::hasControlCharacter(line, /*tab_allowed=*/true)) {
        throw RerunError(where + ": command " + std::to_string(i + 1) +
                         " holds a control character: not a line osclab recorded");
    }
    std::string name;
    const Shell::Command* c = Shell::findCommand(line, &name);
    if (name.empty() || (c != nullptr && !c->query && c->run != nullptr)) return;
    if (c == nullptr && controllers.count(name)) return;  // a controller the rerun was given
    throw RerunError(where + ": command " + std::to_string(i + 1) + " ('" + name +
                     "') is not one a session records: refused, nothing run");
}

// Command i of the run as it is run again: its own startgather into `target`, the session's
// other gather files into `scratch`.
std::string replayedLine(const json& c, std::size_t i, std::size_t own, const fs::path& target,
                         const fs::path& scratch, const std::string& where) {
    const std::string line = text(c, "line", where, "commands[" + std::to_string(i) + "].line");
    if (line.rfind("startgather", 0) != 0) return line;
    return redirected(
        line, i == own ? target.string() : (scratch / ("g" + std::to_string(i) + ".csv")).string());
}

// The first word of every command line a sidecar records (a tampered entry: skipped here, refused
// by the check of every line).
std::set<std::string> commandWords(const json& j) {
    std::set<std::string> words;
    if (!j.contains("commands") || !j.at("commands").is_array()) return words;
    for (const json& c : j.at("commands")) {
        if (!c.is_object() || !c.contains("line") || !c.at("line").is_string()) continue;
        std::istringstream line(c.at("line").get<std::string>());
        std::string w;
        if (line >> w) words.insert(w);
    }
    return words;
}

// Entry `key` of a sidecar's "controllers": every value of the type it needs, a plugin's file
// and SHA-256 required, names and origins without control characters.
RecordedController recordedEntry(const json& c, const std::string& key, const std::string& where) {
    if (!c.is_object()) throw RerunError(where + ": \"" + key + "\" must be an object");
    RecordedController rc;
    rc.name = text(c, "name", where, key + ".name");
    rc.kind = text(c, "kind", where, key + ".kind");
    rc.origin = text(c, "origin", where, key + ".origin");
    rc.replaces = flag(c, "replaces_built_in", where, key + ".replaces_built_in");
    if (io::hasControlCharacter(rc.name) || io::hasControlCharacter(rc.origin))
        throw RerunError(where + ": \"" + key + "\" holds a control character");
    const bool plugin = rc.kind == "plugin";
    for (auto [field, entry] :
         {std::pair{&rc.file, "file"}, std::pair{&rc.sha256, "sha256"},
          std::pair{&rc.class_name, "class"}, std::pair{&rc.arguments, "arguments"}}) {
        const bool required = plugin && (field == &rc.file || field == &rc.sha256);
        if (required || c.contains(entry)) *field = text(c, entry, where, key + "." + entry);
    }
    return rc;
}

// The plugins a rerun loads: the libraries the sidecar's "controllers" name, each one the user
// passed (--controllers) with the run's SHA-256, and the controllers' names. A sidecar never
// loads code by itself: a controller it names that the user did not pass refuses the rerun.
RunPlugins runPlugins(const json& j, const std::vector<std::string>& given,
                      const std::string& where, const RegisterRecorded& others) {
    RunPlugins r;
    r.register_others = others;
    std::map<std::string, std::string> by_hash;  // the given libraries, by SHA-256
    for (const std::string& lib : given) {
        std::string hash;
        try {
            io::requireInputFile(lib, "controller plugin");
            hash = io::sha256File(lib);
        } catch (const std::exception& e) {
            throw RerunError("--controllers: " + std::string(e.what()));
        }
        by_hash[hash] = fs::absolute(lib).lexically_normal().string();
    }
    if (!j.contains("controllers")) {
        if (!given.empty()) {
            throw RerunError("--controllers: " + where +
                             " records no controller of one's own: the run loaded no plugin");
        }
        return r;
    }
    // A built-in command whose law the run replaced is not the built-in's in the rerun either.
    const json& list = j.at("controllers");
    if (!list.is_array())
        throw RerunError(where + ": \"controllers\" must be an array, is " + typeName(list));
    const std::set<std::string> words = commandWords(j);
    std::map<std::string, bool> libraries;  // by path: whether a controller of it replaced
    std::set<std::string> used;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const RecordedController rc =
            recordedEntry(list[k], "controllers[" + std::to_string(k) + "]", where);
        const std::string &name = rc.name, &kind = rc.kind, &origin = rc.origin;
        const bool ran = words.count(name) > 0;  // a command of the run started it
        if (kind != "plugin" && !ran) continue;
        // A Python controller whose module the user gave (its SHA-256 the run's) loads as a
        // plugin does, through the session's module loader.
        const bool module_given = kind == "python" && by_hash.count(rc.sha256) > 0 &&
                                  Session::isControllerModule(by_hash.at(rc.sha256));
        if (kind != "plugin" && !module_given && others) {
            r.others.push_back(rc);
            r.names.insert(name);
            continue;
        }
        if (kind != "plugin" && !module_given) {
            throw RerunError(where + ": the run used the controller " + name + " (" +
                             io::printable(origin) + "), which `osclab rerun` cannot load" +
                             (kind == "python"
                                  ? ": pass its module with --controllers MODULE.py, or rerun "
                                    "it from Python, osclab.rerun(sidecar, out, "
                                    "controllers=[...])"
                                  : ": only a plugin (--controllers LIB.so) reruns"));
        }
        const std::string &file = rc.file, &sha256 = rc.sha256;
        const auto it = by_hash.find(sha256);
        if (it == by_hash.end() && !ran) continue;  // registered, never started: not needed
        if (it == by_hash.end()) {
            std::string why = "pass it with --controllers (a sidecar loads no code by itself)";
            for (const auto& [hash, path] : by_hash) {
                if (fs::path(path).filename() == fs::path(file).filename()) {
                    why = "the plugin " + path + " given is not the one the run used (sha256 " +
                          hash.substr(0, 12) + ", the run's " + sha256.substr(0, 12) +
                          "): refused, nothing run";
                }
            }
            throw RerunError(where + ": the run used the controller " + name + " from the plugin " +
                             io::printable(file) + " (sha256 " +
                             io::printable(sha256.substr(0, 12)) + "): " + why);
        }
        libraries[it->second] = libraries[it->second] || rc.replaces;
        used.insert(it->second);
        r.names.insert(name);
        if (module_given) r.from_modules.push_back(rc);
    }
    for (const auto& [hash, path] : by_hash) {
        if (!used.count(path)) {
            throw RerunError("--controllers: " + path + " (sha256 " + hash.substr(0, 12) +
                             ") is not a plugin the run used (" + where + ")");
        }
    }
    r.libraries.assign(libraries.begin(), libraries.end());
    return r;
}

// Runs the session's commands again in a new shell on `model`; returns how many ran.
long replay(const json& j, const RobotModel& model, const fs::path& target,
            const std::string& sidecar_path, std::ostream& notes, const RunPlugins& plugins) {
    const json& gather = field(j, "gather", sidecar_path);
    const json& commands = field(j, "commands", sidecar_path);
    if (!commands.is_array()) {
        throw RerunError(sidecar_path + ": \"commands\" must be an array, is " +
                         typeName(commands));
    }
    const double own_index = number(gather, "command", sidecar_path, "gather.command");
    if (own_index < 0 || own_index >= static_cast<double>(commands.size()) ||
        own_index != std::floor(own_index)) {
        throw RerunError(sidecar_path + ": \"gather.command\" (" + std::to_string(own_index) +
                         ") is not the index of one of its " + std::to_string(commands.size()) +
                         " commands");
    }
    // Every line checked before the first runs: a refused sidecar runs nothing.
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const std::string key = "commands[" + std::to_string(i) + "]";
        if (!commands[i].is_object())
            throw RerunError(sidecar_path + ": \"" + key + "\" must be an object");
        requireRecordable(text(commands[i], "line", sidecar_path, key + ".line"), i, sidecar_path,
                          plugins.names);
        number(commands[i], "t", sidecar_path, key + ".t");
        if (flag(commands[i], "interrupted", sidecar_path, key + ".interrupted"))
            number(commands[i], "t_end", sidecar_path, key + ".t_end");
        if (commands[i].contains("error")) text(commands[i], "error", sidecar_path, key + ".error");
    }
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
    for (const auto& [library, replace] : plugins.libraries) {
        try {
            shell.session().loadControllers(library, replace);
        } catch (const std::exception& e) {
            throw RerunError(sidecar_path + ": " + e.what());
        }
    }
    for (const RecordedController& rc : plugins.from_modules) {
        // The module's osclab_controllers() made it again: the run's class and arguments?
        if (!shell.session().hasController(rc.name)) {
            throw RerunError(sidecar_path + ": the module " + rc.file +
                             " given no longer declares the run's controller " + rc.name);
        }
        const ControllerSource& now = shell.session().controllerDeclaration(rc.name).source;
        if (now.class_name != rc.class_name ||
            (!rc.arguments.empty() && rc.arguments != "null" && now.arguments != rc.arguments)) {
            throw RerunError(sidecar_path + ": the module " + rc.file + " makes " + rc.name +
                             " as " + now.class_name + " with " + now.arguments +
                             ", the run's was " + rc.class_name + " with " + rc.arguments +
                             ": refused, nothing run");
        }
    }
    for (const RecordedController& rc : plugins.others)
        plugins.register_others(shell.session(), rc);
    const auto own = static_cast<std::size_t>(own_index);
    long ran = 0;
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const json& c = commands[i];
        const double t = c.at("t").get<double>(), now = shell.simulation().time();
        std::string line = replayedLine(c, i, own, target, scratch, sidecar_path);
        if (std::abs(now - t) > 1e-9 * std::max(1.0, std::abs(t))) {
            notes << "rerun: command " << i + 1 << " (" << io::printable(line)
                  << ") starts at t = " << now << " s, the run's at " << t << " s\n";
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
                notes << "rerun: command " << i + 1 << " (" << io::printable(line)
                      << ") failed in the run (" << io::printable(c.at("error").get<std::string>())
                      << ") and not in the rerun\n";
            }
        } catch (const std::exception& e) {
            if (!failed) {
                throw RerunError(sidecar_path + ": command " + std::to_string(i + 1) + " (" +
                                 io::printable(line) +
                                 ") fails in the rerun: " + io::printable(e.what()));
            }
        }
        ++ran;
    }
    return ran;  // the shell closes the gather file
}

}  // namespace

RerunResult rerunGather(const std::string& sidecar_path, const std::string& out_dir,
                        std::ostream& notes, bool overwrite,
                        const std::vector<std::string>& controllers,
                        const RegisterRecorded& others) {
    std::string sidecar_text;
    try {
        sidecar_text = io::readInput(sidecar_path, "sidecar");
    } catch (const std::runtime_error& e) {
        throw RerunError(e.what());
    }
    const json j = json::parse(sidecar_text, nullptr, /*allow_exceptions=*/false);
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
        if (!gather.is_object())
            throw RerunError(sidecar_path + ": \"gather\" must be an object, is " +
                             typeName(gather));
        if (!flag(gather, "complete", sidecar_path, "gather.complete")) {
            notes << "rerun: " << sidecar_path
                  << " describes a file that was not closed (the run was stopped): the rerun "
                     "runs its commands to their end\n";
        }
        const RunPlugins plugins = runPlugins(j, controllers, sidecar_path, others);
        const fs::path target = rerunTarget(gather, out_dir, r.original, overwrite, sidecar_path);
        r.written = target.string();
        r.commands = replay(j, model, target, sidecar_path, notes, plugins);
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
