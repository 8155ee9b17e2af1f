#pragma once
// Command-line parsing shared by the osclab subcommands: numbers after a flag, strictly parsed.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/ModelFile.h"
#include "session/Gather.h"
#include "session/Session.h"
#include "trajectory/Orientation.h"

namespace osclab::cli {

/// Bad command-line input: reported in one line, exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// --help or -h: the program prints `usage` on stdout and exits 0.
struct HelpRequested {
    std::string usage;
};
inline bool isHelp(const std::string& arg) { return arg == "--help" || arg == "-h"; }

/// The whole of `text` as a number (strtod syntax).
inline bool parseDouble(const std::string& text, double& out) {
    if (text.empty()) return false;
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size();
}

/// The numbers following argv[i] up to the next "--flag" (negative numbers are values); advances
/// i past them. Throws UsageError naming `flag` for a non-number or a non-finite value.
inline std::vector<double> takeNumbers(int argc, char** argv, int& i, const std::string& flag) {
    std::vector<double> values;
    while (i + 1 < argc) {
        const std::string next = argv[i + 1];
        if (next.rfind("--", 0) == 0) break;
        double v = 0.0;
        if (!parseDouble(next, v)) throw UsageError(flag + ": '" + next + "' is not a number");
        if (!std::isfinite(v)) throw UsageError(flag + ": '" + next + "' is not finite");
        values.push_back(v);
        ++i;
    }
    return values;
}

/// The representation named after argv[i] (`flag NAME`), advancing i. Throws UsageError naming
/// `flag` when the name is missing or unknown.
inline Representation takeRepresentation(int argc, char** argv, int& i, const std::string& flag) {
    if (i + 1 >= argc) throw UsageError(flag + ": missing name");
    try {
        return parseRepresentation(argv[++i]);
    } catch (const std::invalid_argument& e) {
        throw UsageError(flag + ": " + e.what());
    }
}

/// Which arm a command works on: --model FILE (default the kit PUMA) and, for a URDF model, the
/// chain's --base LINK and --tip LINK (over the model file's base: and tip:).
struct ModelChoice {
    std::string path = defaultModelPath();
    UrdfChain chain;
    bool path_given = false;  ///< --model was on the command line

    /// Takes argv[i] and its value when it is one of the three flags, advancing i; false for
    /// any other argument. Throws UsageError when the value is missing.
    bool take(int argc, char** argv, int& i) {
        const std::string flag = argv[i];
        std::string* value = flag == "--model"  ? &path
                             : flag == "--base" ? &chain.base
                             : flag == "--tip"  ? &chain.tip
                                                : nullptr;
        if (!value) return false;
        if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
            throw UsageError(flag + ": a value is missing");
        *value = argv[++i];
        path_given = path_given || value == &path;
        return true;
    }
    RobotModel load() const { return loadModelFile(path, chain); }
};

/// The model of a gather file: `given` when --model was on the command line, else the one its
/// sidecar (FILE.json) names when that file exists (its chain, unless --base or --tip says
/// otherwise), else the kit PUMA (with one line on stderr, from `who`, when the sidecar names a
/// model that is gone).
// The joint count a gather file's header names (its q columns before dq1), 0 when it names none.
inline int gatherHeaderJoints(const std::string& file) {
    std::ifstream in(file);
    std::string header;
    std::getline(in, header);
    int joints = 0;
    std::size_t at = 0;
    while ((at = header.find(",q", at)) != std::string::npos) {
        ++at;
        if (at + 1 < header.size() && std::isdigit(static_cast<unsigned char>(header[at + 1])))
            ++joints;
    }
    return header.rfind("t,q1,", 0) == 0 ? joints : 0;
}

/// The model of a gather file: --model when given, else its sidecar's; a file without a sidecar
/// is the kit PUMA's only when its header has six joints (else "no sidecar: --model").
inline ModelChoice modelForGather(const ModelChoice& given, const std::string& file,
                                  const char* who) {
    if (given.path_given) return given;
    const SidecarModel named = sidecarModel(file);
    ModelChoice m;
    std::error_code ec;
    if (!named.path.empty() && std::filesystem::is_regular_file(named.path, ec)) {
        m.path = named.path;
        m.chain = named.chain;
        if (!given.chain.base.empty()) m.chain.base = given.chain.base;
        if (!given.chain.tip.empty()) m.chain.tip = given.chain.tip;
        return m;
    }
    const int joints = named.path.empty() && std::filesystem::is_regular_file(file, ec)
                           ? gatherHeaderJoints(file)
                           : 0;
    if (joints > 0 && joints != 6) {
        throw UsageError(file + ": no sidecar (" + file +
                         ".json) names its model: name the model with --model FILE");
    }
    if (!named.path.empty()) {
        std::cerr << "osclab " << who << ": " << file << ": its sidecar names the model "
                  << named.path << ", which is not there; using the kit PUMA (pass --model FILE)\n";
    }
    return m;  // a missing gather file: its reading says so
}

/// --controllers LIB.so (repeatable) and --replace: controller plugins (control/
/// ControllerPlugin.h) loaded into a session, a built-in law replaced only with --replace.
struct ControllerPlugins {
    std::vector<std::string> libraries;
    bool replace = false;

    /// Takes argv[i] (and its value) when it is one of the two flags, advancing i.
    bool take(int argc, char** argv, int& i) {
        const std::string flag = argv[i];
        if (flag == "--replace") {
            replace = true;
            return true;
        }
        if (flag != "--controllers") return false;
        if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
            throw UsageError("--controllers: a plugin library (LIB.so) is missing");
        libraries.push_back(argv[++i]);
        return true;
    }
    /// Loads them into `s` (SessionError in one line: bad input).
    void load(Session& s) const {
        if (replace && libraries.empty())
            throw UsageError("--replace: no --controllers LIB.so to take the laws from");
        for (const std::string& lib : libraries) s.loadControllers(lib, replace);
    }
};

inline constexpr const char* kControllerFlags =
    "  --controllers LIB.so: controllers of one's own from a plugin library (docs/\n"
    "  controllers.md), each a command of its own; --replace: its controllers named as the\n"
    "  lab's laws (ngoto, track, ...) replace the built-ins (status and the sidecar say so).\n";

/// The usage text's lines for the three flags.
inline constexpr const char* kModelFlags =
    "  --model FILE: a model file (.yaml, or .urdf: docs/model-format.md), default the kit PUMA;\n"
    "  --base LINK, --tip LINK: a URDF model's chain (default the file's, else the root and the\n"
    "  single leaf).\n";

}  // namespace osclab::cli
