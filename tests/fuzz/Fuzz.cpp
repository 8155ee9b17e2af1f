// A seeded mutation fuzzer over osclab's front doors: shell scripts, model files (YAML and
// URDF), sweep specs, scene files with the force commands, sidecars under `rerun`, and the files
// a run writes when the disk takes no more. (The Python API's door is tests/fuzz/fuzz_python.py.)
//
//   osclab_fuzz shell|model|urdf|spec|scene|sidecar|write [--cases N] [--seed S] [--first K]
//               [--cap SECONDS] [--binary PATH] [--every N] [--save DIR]
//
// scene: a shipped scene (data/scenes) mutated as text (hostile numbers, surfaces copied past
// the limit, keys of the wrong type), loaded by a press script whose force lines (fcontrol,
// fdir, fdes, fgains, faxes, fapproach, fmax, fbound, fsensor, impedance, release ...) are mutated
// too; the script's checks are the shell door's. sidecar: a real run's sidecar tampered with (its
// gather.file absolute, "../", empty, a folder, with a NUL or a line break; lines inserted from
// the whole command table, with queries and control characters; keys deleted or of another
// type; the gather's index anywhere; the JSON text itself mutated) and rerun with and without
// overwrite; it must rerun or throw one RerunError line, and no file outside --out may be
// created, changed or removed.
//
// urdf: the shipped URDF files, also with a number attribute made hostile ("1.5kg", "0x10", an
// entity for nan, 1e300, a subnormal mass), elements nested up to 50000 deep, or a joint copied
// many times; each must load or be one ModelError line naming the file. spec: a sweep spec with
// entries of the wrong type, written twice or mutated as text; loadSpec must accept it or throw
// one SpecError line naming the file. write: `osclab run` of a shipped script under a random
// file-size limit (RLIMIT_FSIZE, as a full disk); it must exit 0, 1 (with one line naming the
// file and the OS error) or 2, every gather file it leaves ending in a whole row.
//
// Each case mutates one of the shipped scripts (data/experiments) or models (data/models) with
// 1-4 random edits (a token replaced by a hostile one, a number scaled, a line deleted, doubled
// or swapped, a random command inserted, a byte changed, the text cut short, a byte-order mark
// or CRLF added) and runs it in-process. A case fails on: a signal or a hang (the process dies;
// the case number is printed first, so it can be replayed with --first K --cases 1); an error
// message that is not one line or not in the FILE:LINE form; a library's own words in a message
// ("Simbody method", "Internal bug", "Required condition"); anything written to stderr by a
// library; "nan" in the results; a gather file or sidecar that is malformed or holds NaN; for
// models, an error other than ModelError. Every `--every`-th case also runs through the program
// itself (`osclab run` or `osclab shell --model`), which must exit 0 or 2. A wait longer than the
// cap is interrupted as Ctrl-C would (the shell's interrupt flag), so every case is bounded.
// Exit code: 0 when every case passed, 1 otherwise (the failures listed on stdout).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "model/ModelFile.h"
#include "shell/Rerun.h"
#include "shell/Shell.h"
#include "support/Fixtures.h"
#include "support/GatherChecks.h"
#include "sweep/SweepSpec.h"

namespace fs = std::filesystem;
using namespace osclab;

namespace {

// What the cases exercised, for the summary (a fuzzer whose cases all fail early tests little).
long g_loaded = 0, g_lines_ok = 0, g_lines_failed = 0;
// The interrupt every case's shell reads (Session::useInterruptFlag): the watchdog raises it.
std::atomic<bool> g_interrupt{false};

// The tokens a careless or hostile user types.
const std::vector<std::string>& hostileTokens() {
    static const std::vector<std::string> t = {"nan",
                                               "-nan",
                                               "inf",
                                               "-inf",
                                               "1e308",
                                               "-1e308",
                                               "1e-308",
                                               "0",
                                               "-0",
                                               "1e300",
                                               "-1",
                                               "0x1p3",
                                               "1e",
                                               ".",
                                               "",
                                               "~",
                                               "null",
                                               "[]",
                                               "{}",
                                               "\xc3\xa9",
                                               "\xef\xbb\xbf",
                                               "\x01",
                                               "\x7f",
                                               "\xff",
                                               "99999999999999999999999",
                                               "pi",
                                               "-pi/2",
                                               "90 deg",
                                               "on",
                                               "off",
                                               "overwrite",
                                               "quaternion",
                                               "euler-zyz",
                                               "axis-angle",
                                               "dcm",
                                               "rkm",
                                               "cpodes-bdf",
                                               "cvode-adams",
                                               "rk4",
                                               "euler",
                                               "continuous",
                                               "damped",
                                               "lab",
                                               "none",
                                               "exact",
                                               "joint",
                                               "op",
                                               "1e-17",
                                               "1000",
                                               "-500",
                                               "1e6",
                                               "0.5",
                                               "2",
                                               "360",
                                               "100000",
                                               std::string(10000, '7')};
    return t;
}

class Mutator {
  public:
    Mutator(std::uint64_t seed, std::vector<std::string> commands, std::string door = "shell")
        : rng_(seed), commands_(std::move(commands)), door_(std::move(door)) {}

    std::string mutate(std::string text) {
        const int edits = 1 + pickInt(4);
        for (int e = 0; e < edits; ++e) {
            if (door_ == "urdf" && pick(2) == 0)
                text = urdfEdit(text);
            else if (door_ == "spec" && pick(2) == 0)
                text = specEdit(text);
            else if (door_ == "scene" && pick(2) == 0)
                text = sceneEdit(text);
            else
                text = edit(text);
        }
        return text;
    }

  private:
    std::size_t pick(std::size_t n) {
        return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
    }
    int pickInt(int n) { return static_cast<int>(pick(static_cast<std::size_t>(n))); }

    static std::vector<std::string> lines(const std::string& text) {
        std::vector<std::string> v;
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);) v.push_back(l);
        if (v.empty()) v.emplace_back();
        return v;
    }
    static std::string join(const std::vector<std::string>& v, const char* eol = "\n") {
        std::string s;
        for (const std::string& l : v) s += l + eol;
        return s;
    }

    // A token of a line replaced: by a hostile one, or a number scaled by 10^k or negated.
    std::string replaceToken(const std::string& line) {
        std::vector<std::pair<std::size_t, std::size_t>> spans;  // tokens: begin, length
        for (std::size_t i = 0; i < line.size();) {
            while (i < line.size() &&
                   (line[i] == ' ' || line[i] == ',' || line[i] == ':' || line[i] == '{' ||
                    line[i] == '}' || line[i] == '[' || line[i] == ']'))
                ++i;
            const std::size_t b = i;
            while (i < line.size() && line[i] != ' ' && line[i] != ',' && line[i] != ':' &&
                   line[i] != '}' && line[i] != ']')
                ++i;
            if (i > b) spans.emplace_back(b, i - b);
        }
        if (spans.empty()) return line + " " + hostileTokens()[pick(hostileTokens().size())];
        const auto [b, n] = spans[pick(spans.size())];
        std::string token = line.substr(b, n);
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (pick(2) == 0 && end == token.c_str() + token.size() && !token.empty()) {
            char buf[40];
            std::snprintf(buf, sizeof buf, "%.6g",
                          pick(3) == 0 ? -v : v * std::pow(10.0, pickInt(13) - 6));
            token = buf;
        } else {
            token = hostileTokens()[pick(hostileTokens().size())];
        }
        return line.substr(0, b) + token + line.substr(b + n);
    }

    std::string randomCommand() {
        std::string l = commands_[pick(commands_.size())];
        const int args = pickInt(10);
        for (int i = 0; i < args; ++i) {
            if (pick(2) == 0) {
                char buf[32];
                std::snprintf(buf, sizeof buf, " %.4g",
                              std::uniform_real_distribution<double>(-2, 2)(rng_) *
                                  std::pow(10.0, pickInt(5) - 2));
                l += buf;
            } else {
                l += " " + hostileTokens()[pick(hostileTokens().size())];
            }
        }
        return l;
    }

    std::string edit(const std::string& text) {
        std::vector<std::string> v = lines(text);
        const std::size_t i = pick(v.size());
        switch (pick(10)) {
            case 0:
            case 1:
            case 2:
                v[i] = replaceToken(v[i]);
                break;
            case 3:
                v.erase(v.begin() + static_cast<long>(i));
                break;
            case 4:
                v.insert(v.begin() + static_cast<long>(i), v[i]);
                break;
            case 5:
                std::swap(v[i], v[pick(v.size())]);
                break;
            case 6:
                v.insert(v.begin() + static_cast<long>(i), randomCommand());
                break;
            case 7: {
                std::string s = join(v);
                if (!s.empty()) s[pick(s.size())] = static_cast<char>(pick(256));
                return s;
            }
            case 8:
                return text.substr(0, pick(text.size() + 1));
            default:
                return pick(2) == 0 ? "\xef\xbb\xbf" + text : join(v, "\r\n");
        }
        return join(v);
    }

    // A quoted attribute value replaced by a hostile number text, deep nesting, or a joint
    // element copied many times.
    std::string urdfEdit(const std::string& text) {
        static const std::vector<std::string> numbers = {
            "1.5kg",   "abc", "",      "0x10",  "0.0l",    "&#110;an",  "&#x6e;an",
            "nan",     "inf", "-inf",  "1e300", "-1e300",  "4.9e-324",  "1e-320",
            "1e999",   "+1",  " 1 ",   "1,5",   "1 2 3 4", "0 0 1e300", "1e4",
            "10.0001", "-0",  "&amp;", "&#0;"};
        switch (pick(4)) {
            case 0:
            case 1: {
                std::vector<std::size_t> quotes;
                for (std::size_t i = text.find("=\""); i != std::string::npos;
                     i = text.find("=\"", i + 1))
                    quotes.push_back(i + 2);
                for (std::size_t i = text.find("='"); i != std::string::npos;
                     i = text.find("='", i + 1))
                    quotes.push_back(i + 2);
                if (quotes.empty()) return text;
                const std::size_t b = quotes[pick(quotes.size())];
                const std::size_t e = text.find_first_of("\"'", b);
                if (e == std::string::npos) return text;
                return text.substr(0, b) + numbers[pick(numbers.size())] + text.substr(e);
            }
            case 2: {
                static const int depths[] = {10, 63, 64, 65, 1000, 50000};
                const int d = depths[pick(std::size(depths))];
                std::string open, close;
                for (int i = 0; i < d; ++i) {
                    open += "<n>";
                    close += "</n>";
                }
                const std::size_t at = text.find("<link");
                return at == std::string::npos
                           ? open + text + close
                           : text.substr(0, at) + open + close + text.substr(at);
            }
            default: {
                const std::size_t b = text.find("<joint");
                const std::size_t e = b == std::string::npos ? b : text.find("</joint>", b);
                if (e == std::string::npos) return text;
                const std::string joint = text.substr(b, e + 8 - b);
                std::string copies;
                const int n = 1 + pickInt(300);
                for (int i = 0; i < n; ++i) copies += joint + "\n";
                return text.substr(0, b) + copies + text.substr(b);
            }
        }
    }

    // A value of an entry replaced by one of another type, or an entry written twice.
    std::string specEdit(const std::string& text) {
        static const std::vector<std::string> values = {"abc",
                                                        "[a, b]",
                                                        "{x: 1}",
                                                        "\"kp {kp} op\"",
                                                        "~",
                                                        "",
                                                        "1e999",
                                                        "-1",
                                                        "true",
                                                        "maybe",
                                                        "0x10",
                                                        "[1, [2]]",
                                                        ".",
                                                        "many",
                                                        "[]",
                                                        "{}",
                                                        "\"a\\nb\"",
                                                        "1e6",
                                                        "0",
                                                        "[\"load x.osc\"]",
                                                        "[\"startgather /tmp/x.csv\"]",
                                                        "[quit]",
                                                        "3601",
                                                        "1e7"};
        std::vector<std::string> v = lines(text);
        const std::size_t i = pick(v.size());
        const std::size_t colon = v[i].find(':');
        if (pick(4) == 0) {
            v.insert(v.begin() + static_cast<long>(i), v[i]);  // written twice
        } else if (colon != std::string::npos) {
            v[i] = v[i].substr(0, colon + 1) + " " + values[pick(values.size())];
        }
        return join(v);
    }

    // A scene's surface line copied many times (past Scene::kMaxSurfaces), a mapping's value
    // replaced by one of another type, or a surface of an unknown type.
    std::string sceneEdit(const std::string& text) {
        static const std::vector<std::string> values = {"[0, 0]",
                                                        "[nan, 0, 0]",
                                                        "[1e300, 0, 0]",
                                                        "{}",
                                                        "~",
                                                        "abc",
                                                        "-1",
                                                        "0",
                                                        "1e-320",
                                                        "1e308",
                                                        "inf",
                                                        "sphere",
                                                        "\"\\x1b[2J\"",
                                                        "[1, 2, 3, 4]",
                                                        "\"a\\rb\""};
        std::vector<std::string> v = lines(text);
        const std::size_t i = pick(v.size());
        switch (pick(3)) {
            case 0: {
                if (v[i].find("- {") == std::string::npos) return join(v);
                const int n = 1 + pickInt(400);
                for (int c = 0; c < n; ++c) v.insert(v.begin() + static_cast<long>(i), v[i]);
                return join(v);
            }
            case 1: {
                const std::size_t colon = v[i].find(": ");
                if (colon == std::string::npos) return join(v);
                const std::size_t end = v[i].find_first_of(",}", colon);
                v[i] = v[i].substr(0, colon + 2) + values[pick(values.size())] +
                       (end == std::string::npos ? "" : v[i].substr(end));
                return join(v);
            }
            default:
                v.insert(v.begin() + static_cast<long>(i),
                         "  - {name: x, type: " + values[pick(values.size())] + "}");
                return join(v);
        }
    }

    std::mt19937_64 rng_;
    std::vector<std::string> commands_;
    std::string door_;
};

struct Options {
    std::string door;
    long cases = 1000, first = 0, every = 100;
    std::uint64_t seed = 1;
    double cap = 0.5;
    std::string binary;
    std::string save;  // where a failing case's text is written (FAIL lines name the file)
};

// What a case did wrong ("" when nothing).
std::string messageProblem(const std::string& msg) {
    for (const char* internal : {"Simbody method", "Internal bug", "Required condition",
                                 "Eigen::", "[CPODES", "terminate called"}) {
        if (msg.find(internal) != std::string::npos) return "a library's message: " + msg;
    }
    return {};
}

// Every line of `err` is one message in the FILE:LINE form of `script`.
std::string errorProblem(const std::string& err, const std::string& script, int failed) {
    std::istringstream in(err);
    int n = 0;
    for (std::string line; std::getline(in, line); ++n) {
        if (line.rfind(script + ":", 0) != 0) return "not FILE:LINE: " + line.substr(0, 200);
        const std::string p = messageProblem(line);
        if (!p.empty()) return p.substr(0, 300);
    }
    if (n != failed) {
        return std::to_string(failed) + " failed lines gave " + std::to_string(n) +
               " message lines: " + err.substr(0, 300);
    }
    return {};
}

std::string gatherProblems(const fs::path& dir, int dof) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().extension() == ".csv") {
            const std::string p = osclab::testing::gatherProblem(e.path().string(), dof);
            if (!p.empty()) return p;
        }
    }
    return {};
}

// Raises the shell's interrupt flag once a case has run `cap` seconds (Ctrl-C), and aborts the
// process when it has run 60 s more: a hang.
class Watchdog {
  public:
    explicit Watchdog(double cap) : cap_(cap), thread_([this] { watch(); }) {}
    ~Watchdog() {
        stop_ = true;
        thread_.join();
    }
    void start(long case_no) {
        case_no_ = case_no;
        started_ = now();
        running_ = true;
    }
    void finish() { running_ = false; }

  private:
    static double now() {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
            .count();
    }
    void watch() {
        while (!stop_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (!running_) continue;
            const double ran = now() - started_;
            if (ran > cap_) g_interrupt = true;
            if (ran > cap_ + 60) {
                std::printf("FAIL case %ld: hang (no end 60 s after the interrupt)\n",
                            case_no_.load());
                std::fflush(stdout);
                std::abort();
            }
        }
    }
    double cap_;
    std::atomic<bool> stop_{false}, running_{false};
    std::atomic<long> case_no_{0};
    std::atomic<double> started_{0};
    std::thread thread_;
};

// Runs `args` on the program with a wall-time limit; the exit code, or 128+signal.
int runProgram(const std::string& binary, const std::string& args, const std::string& input,
               std::string& err) {
    const fs::path dir =
        fs::temp_directory_path() / ("osclab_fuzz_proc_" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "stdin") << input;
    const std::string cmd = "cd " + dir.string() + " && timeout -s INT 60 " + binary + " " + args +
                            " < stdin > stdout 2> stderr";
    // std::system: for `timeout` and the redirections; the words are the fuzzer's own binary
    // and temporary paths (the mutated text goes in a file, never on the command line).
    const int status = std::system(cmd.c_str());
    err = osclab::testing::readAll((dir / "stderr").string());
    fs::remove_all(dir);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return WEXITSTATUS(status);
}

std::vector<fs::path> corpus(const std::string& door) {
    std::vector<fs::path> v;
    const bool scripts = door == "shell" || door == "write";
    const fs::path root = fs::path(dataDirectory()) / (scripts           ? "experiments"
                                                       : door == "scene" ? "scenes"
                                                                         : "models");
    const char* ext = scripts ? ".osc" : door == "urdf" ? ".urdf" : ".yaml";
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() == ext) v.push_back(e.path());
    }
    std::sort(v.begin(), v.end());
    return v;
}

// The sweep specs the spec door mutates: docs/sweeps.md's example and a small one.
std::vector<std::string> specCorpus() {
    return {"script: hold.osc\nmodel: " + dataDirectory() +
                "/models/puma560.yaml\nseed: 7\nsamples: 2\n"
                "settings: [\"integrator rkm 1e-5\", \"torqlim off\"]\nparameters:\n"
                "  - {name: payload, values: [0, 1, 2.5]}\n  - {name: kp, range: [100, 400, 150]}\n"
                "  - {name: mass2, uniform: [0.7, 1.3]}\n  - {name: com3, normal: [1.0, 0.1]}\n"
                "  - {name: kv, expr: \"2*sqrt(kp)\"}\nlines:\n  - \"payload {payload}\"\n"
                "  - \"kp {kp} op\"\n  - \"kv {kv} op\"\n  - \"perturb 2 mass {mass2}\"\n"
                "keep_gather: false\ncase_timeout: 600\n",
            "script: hold.osc\nparameters:\n  - name: kp\n    values: [100, 200]\n"
            "lines: [\"kp {kp} op\"]\nallow_session_commands: false\nbase: \"\"\n"};
}

// The shipped scripts wait tens of seconds; a case needs a fraction of one.
std::string shortened(const std::string& script) {
    std::istringstream in(script);
    std::string out;
    for (std::string l; std::getline(in, l);) {
        if (l.rfind("wait ", 0) == 0 || l.rfind("settle", 0) == 0) l = "wait 0.05";
        out += l + "\n";
    }
    return out;
}

// A path a mutated script may write or read: relative and inside the case's folder.
bool confined(const std::string& script) {
    std::istringstream in(script);
    for (std::string l; std::getline(in, l);) {
        std::istringstream w(l);
        std::string cmd, arg;
        w >> cmd >> arg;
        const bool path = cmd == "startgather" || cmd == "load";
        if (path && !arg.empty() &&
            (arg[0] == '/' || arg[0] == '~' || arg.find("..") != std::string::npos))
            return false;
    }
    return true;
}

std::string shellCase(const std::string& text, const fs::path& dir, const RobotModel& model) {
    const std::string script = (dir / "case.osc").string();
    std::ofstream(script, std::ios::binary) << text;
    std::ostringstream out, err, notes;
    Shell shell(model, out, dir.string());
    shell.setNotes(notes);
    shell.session().useInterruptFlag(g_interrupt);
    g_interrupt = false;
    const Shell::ScriptStatus st = shell.runScriptLines(script, err, true, false);
    g_lines_failed += st.failed;
    g_lines_ok += static_cast<long>(std::count(text.begin(), text.end(), '\n')) - st.failed;
    std::string p = errorProblem(err.str(), script, st.failed);
    if (p.empty() && out.str().find("nan") != std::string::npos)
        p = "nan in the results: " + out.str().substr(0, 300);
    if (p.empty()) p = messageProblem(notes.str());
    return p;
}

// A model that loaded: the shell must run it, or refuse each line with one message.
std::string loadedModelProblem(const RobotModel& model, const fs::path& dir) {
    ++g_loaded;
    std::ostringstream out, notes;
    Shell shell(model, out, dir.string());
    shell.setNotes(notes);
    shell.session().useInterruptFlag(g_interrupt);
    g_interrupt = false;
    for (const char* line : {"startgather g.csv", "jhold", "wait 0.02", "jpos", "xpos", "torq",
                             "hold", "wait 0.02", "jgoto 10 -20 30 0 20 0", "wait 0.02",
                             "goto .4 .2 .5 1 0 0 0", "wait 0.02", "stopgather"}) {
        try {
            shell.execute(line);
        } catch (const ShellError& e) {
            const std::string msg = e.what();
            if (msg.find('\n') != std::string::npos)
                return std::string(line) + ": several lines: " + msg;
            const std::string p = messageProblem(msg);
            if (!p.empty()) return p;
        }
    }
    if (out.str().find("nan") != std::string::npos) return "nan in the results: " + out.str();
    return gatherProblems(dir, model.dof());  // the model's own joints
}

std::string modelCase(const std::string& text, const fs::path& dir) {
    // Named as if beside the shipped models, so that an overlay's relative urdf: is found.
    static const std::string origin = dataDirectory() + "/models/fuzz.yaml";
    RobotModel model;
    try {
        model = parseModelText(text, origin);
    } catch (const ModelError& e) {
        const std::string msg = e.what();
        if (msg.find('\n') != std::string::npos) return "a message of several lines: " + msg;
        if (msg.rfind(origin + ":", 0) != 0) return "not FILE:LINE: " + msg;
        return messageProblem(msg);
    }
    return loadedModelProblem(model, dir);
}

// The chain a shipped URDF's overlay names (data/models/*.yaml: urdf:, base:, tip:).
UrdfChain overlayChain(const fs::path& urdf) {
    UrdfChain chain;
    for (const auto& e : fs::directory_iterator(urdf.parent_path())) {
        if (e.path().extension() != ".yaml") continue;
        std::istringstream in(osclab::testing::readAll(e.path().string()));
        UrdfChain c;
        bool names = false;
        for (std::string l; std::getline(in, l);) {
            auto value = [&](const std::string& key) {
                std::string v = l.substr(key.size());
                v.erase(0, v.find_first_not_of(" \""));
                v.erase(v.find_last_not_of(" \"") + 1);
                return v;
            };
            if (l.rfind("urdf:", 0) == 0) names = value("urdf:") == urdf.filename().string();
            if (l.rfind("base:", 0) == 0) c.base = value("base:");
            if (l.rfind("tip:", 0) == 0) c.tip = value("tip:");
        }
        if (names) chain = c;
    }
    return chain;
}

std::string urdfCase(const std::string& text, const fs::path& dir, const UrdfChain& chain) {
    const std::string path = (dir / "m.urdf").string();
    std::ofstream(path, std::ios::binary) << text;
    RobotModel model;
    try {
        model = loadModelFile(path, chain);
    } catch (const ModelError& e) {
        const std::string msg = e.what();
        if (msg.find('\n') != std::string::npos) return "a message of several lines: " + msg;
        if (msg.rfind(path + ":", 0) != 0) return "not FILE: " + msg.substr(0, 300);
        return messageProblem(msg);
    }
    return loadedModelProblem(model, dir);
}

std::string specCase(const std::string& text, const fs::path& dir) {
    std::ofstream(dir / "hold.osc") << "hold\nstartgather g.csv\nwait 0.1\nstopgather\n";
    const std::string path = (dir / "s.yaml").string();
    std::ofstream(path, std::ios::binary) << text;
    try {
        const sweep::Spec spec = sweep::loadSpec(path);
        ++g_loaded;
        const long n = sweep::caseCount(spec);
        for (long i : {0L, n / 2, n - 1}) sweep::makeCase(spec, i);
        if (!spec.allow_session_commands)
            for (const std::vector<std::string>* ls : {&spec.settings, &spec.lines})
                for (const std::string& l : *ls) {
                    std::istringstream words(l);
                    std::string first;
                    words >> first;
                    if (first == "load" || first == "quit" || first == "exit")
                        return "a session command accepted: " + l;
                }
    } catch (const sweep::SpecError& e) {
        const std::string msg = e.what();
        if (msg.find('\n') != std::string::npos) return "a message of several lines: " + msg;
        if (msg.rfind(path + ":", 0) != 0) return "not FILE: " + msg.substr(0, 300);
        if (msg.find("yaml-cpp") != std::string::npos ||
            msg.find("bad conversion") != std::string::npos)
            return "yaml-cpp's words: " + msg;
    }
    return {};
}

// The press the scene door runs on each mutated scene (s.yaml in the case's folder): the tool
// 0.5 mm above the table, in contact within 10 ms, pressing, released; in 3 cases of 4 its lines
// mutated among the force commands.
const char* kPress =
    "torqlim off\nelbow 2\nsetx 0.6 0.1 0.1105 0 1 0 0\nscene s.yaml\nfcontrol on\nfdes 10\n"
    "fdir 0 0 -1\nfgains 1 0.1 5\nfapproach 0.05 2\nfmax 50\nfbound 200\nstartgather g.csv 500\n"
    "hold\nwait 0.2\nfread\nrelease\nwait 0.05\nstopgather\nwforce\nfread\n";

std::string sceneCase(const std::string& scene, std::uint64_t seed, const fs::path& dir,
                      const RobotModel& model) {
    std::ofstream(dir / "s.yaml", std::ios::binary) << scene;
    static const std::vector<std::string> force = {
        "fcontrol", "flaw",      "fdir",    "fdes",    "fgains", "fapproach", "flift", "fmax",
        "fbound",   "impedance", "fsensor", "release", "fread",  "scene",     "faxes"};
    Mutator m(seed ^ 0x5ce7e, force);
    return shellCase(seed % 4 != 0 ? m.mutate(kPress) : std::string(kPress), dir, model);
}

// A file's size and bytes, by path relative to `root`: what the sidecar door compares.
std::map<std::string, std::string> filesBelow(const fs::path& root) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(root))
        if (e.is_regular_file())
            files[fs::relative(e.path(), root).string()] =
                osclab::testing::readAll(e.path().string());
    return files;
}

// The sidecar door's original: a short recorded run (runs/g.csv and its sidecar), its JSON.
nlohmann::json recordedSidecar(const fs::path& runs, const RobotModel& model) {
    fs::create_directories(runs);
    std::ostringstream out, notes;
    Shell shell(model, out, runs.string());
    shell.setNotes(notes);
    for (const char* l :
         {"setq 0 -45 160 0 45 0", "hold", "startgather g.csv 100", "wait 0.05", "stopgather"})
        shell.execute(l);
    return nlohmann::json::parse(osclab::testing::readAll((runs / "g.csv.json").string()));
}

long g_reran = 0, g_refused = 0;

std::string sidecarCase(const nlohmann::json& base, std::uint64_t seed, const fs::path& dir) {
    std::mt19937_64 rng(seed);
    const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
    static const std::vector<std::string> names = Shell::commandNames();
    const std::string victim = (dir / "victim.csv").string();
    const fs::path runs = dir / "runs";
    const std::vector<std::string> files = {victim,
                                            "../../victim.csv",
                                            "../victim.csv",
                                            "",
                                            ".",
                                            "..",
                                            "/",
                                            (runs / "g.csv").string(),
                                            "a/b/../../c.csv",
                                            "x\ny.csv",
                                            std::string("n\0ul.csv", 7),
                                            "x\x1b[2J.csv",
                                            "/etc/passwd",
                                            "sub/",
                                            "ok.csv"};
    const std::vector<nlohmann::json> values = {
        nullptr, 3, -1, 1e300, "text", true, nlohmann::json::array(), nlohmann::json::object()};
    nlohmann::json j = base;
    for (int m = 0, count = 1 + static_cast<int>(pick(3)); m < count; ++m) {
        switch (pick(5)) {
            case 0:
                if (j["gather"].is_object()) j["gather"]["file"] = files[pick(files.size())];
                break;
            case 1: {
                std::string line = names[pick(names.size())];
                if (pick(2)) line += " " + files[pick(files.size())];
                if (pick(4) == 0) line += std::string(1, static_cast<char>(pick(32)));
                auto& c = j["commands"];
                if (c.is_array())
                    c.insert(c.begin() + static_cast<long>(pick(c.size() + 1)),
                             nlohmann::json::object({{"t", 0.0}, {"line", line}}));
                break;
            }
            case 2: {
                const char* keys[] = {"model", "gather", "commands", "model_digest", "tip"};
                j[keys[pick(5)]] = values[pick(values.size())];
                break;
            }
            case 3:
                if (j["gather"].is_object())
                    j["gather"]["command"] = static_cast<int>(pick(12)) - 2;
                break;
            default: {
                auto& c = j["commands"];
                if (c.is_array() && !c.empty() && c[0].is_object())
                    c[pick(c.size())]["line"] = values[pick(values.size())];
            }
        }
    }
    std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
    if (pick(4) == 0) text = Mutator(seed, names, "sidecar").mutate(text);  // broken as text
    std::ofstream(runs / "t.csv.json", std::ios::binary) << text;
    const std::map<std::string, std::string> before = filesBelow(dir);
    const fs::path out = dir / "out";
    try {
        std::ostringstream notes;
        rerunGather((runs / "t.csv.json").string(), out.string(), notes, pick(2) == 0);
        ++g_reran;
    } catch (const RerunError& e) {
        ++g_refused;
        const std::string msg = e.what();
        if (msg.find('\n') != std::string::npos) return "a message of several lines: " + msg;
        const std::string p = messageProblem(msg);
        if (!p.empty()) return p;
    }
    std::map<std::string, std::string> after = filesBelow(dir);
    for (auto it = after.begin(); it != after.end();)
        it = it->first.rfind("out/", 0) == 0 ? after.erase(it) : std::next(it);
    if (after != before) {
        for (const auto& [f, bytes] : before)
            if (!after.count(f) || after[f] != bytes)
                return f + " changed or removed outside --out";
        for (const auto& [f, bytes] : after)
            if (!before.count(f)) return f + " created outside --out";
    }
    fs::remove_all(out);
    return {};
}

// `binary run SCRIPT` in `dir` under a file-size limit of `limit` bytes; the exit code (128 +
// signal), stderr in `err`.
int runLimited(const std::string& binary, const fs::path& dir, const std::string& script,
               rlim_t limit, std::string& err) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0) _exit(126);
        std::FILE* e = std::freopen("stderr.txt", "w", stderr);  // written before the limit
        if (e == nullptr || !std::freopen("/dev/null", "w", stdout)) _exit(125);
        const rlimit lim{limit, limit};
        setrlimit(RLIMIT_FSIZE, &lim);
        alarm(60);  // a hang
        execl(binary.c_str(), binary.c_str(), "run", script.c_str(), "--out", "out",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    err = osclab::testing::readAll((dir / "stderr.txt").string());
    return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

// A shipped script run where it is (its `load`s are relative to it), its files into DIR/out.
std::string writeCase(const fs::path& script, const fs::path& dir, const std::string& binary,
                      std::mt19937_64& rng) {
    if (binary.empty()) return "the write door needs --binary";
    fs::create_directories(dir / "out");
    const rlim_t limit = std::uniform_int_distribution<rlim_t>(0, 120000)(rng);
    std::string err;
    const int code = runLimited(binary, dir, script.string(), limit, err);
    if (code != 0 && code != 1 && code != 2)
        return "exit " + std::to_string(code) + " at a limit of " + std::to_string(limit) +
               " bytes: " + err.substr(0, 300);
    if (code == 1) {
        ++g_lines_failed;  // runs that met the limit
        std::istringstream in(err);
        std::string last;
        for (std::string l; std::getline(in, l);) last = l;
        if (last.find("File too large") == std::string::npos)
            return "exit 1 without the OS error: " + err.substr(0, 300);
    }
    ++g_loaded;
    for (const auto& e : fs::recursive_directory_iterator(dir / "out")) {
        if (e.path().extension() != ".csv" || fs::file_size(e.path()) == 0) continue;
        std::string p = osclab::testing::gatherProblem(e.path().string(), 6);
        if (code == 1 && p.size() > 14 && p.compare(p.size() - 14, 14, ".json: missing") == 0)
            p.clear();  // the sidecar did not fit either: the message said so
        if (!p.empty()) return "at a limit of " + std::to_string(limit) + " bytes: " + p;
    }
    return {};
}

bool parseOptions(int argc, char** argv, Options& o) {
    if (argc < 2) return false;
    o.door = argv[1];
    if (o.door != "shell" && o.door != "model" && o.door != "urdf" && o.door != "spec" &&
        o.door != "scene" && o.door != "sidecar" && o.door != "write")
        return false;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--cases")
            o.cases = std::stol(v);
        else if (a == "--first")
            o.first = std::stol(v);
        else if (a == "--seed")
            o.seed = std::stoull(v);
        else if (a == "--cap")
            o.cap = std::stod(v);
        else if (a == "--every")
            o.every = std::stol(v);
        else if (a == "--binary")
            o.binary = fs::absolute(v).string();
        else if (a == "--save")
            o.save = v;
        else
            return false;
    }
    return true;
}

// Redirects the process's stderr (fd 2) to a file, so that a library printing on its own is
// seen; returns the file.
fs::path captureStderr() {
    const fs::path p =
        fs::temp_directory_path() / ("osclab_fuzz_stderr_" + std::to_string(getpid()));
    std::FILE* f = std::fopen(p.c_str(), "w");
    if (f != nullptr) {
        dup2(fileno(f), 2);
        std::fclose(f);
    }
    return p;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parseOptions(argc, argv, o)) {
        std::fprintf(stderr,
                     "usage: osclab_fuzz shell|model|urdf|spec|scene|sidecar|write [--cases N] "
                     "[--seed S] [--first K] "
                     "[--cap SECONDS] [--every N] [--binary PATH] [--save DIR]\n");
        return 2;
    }
    std::vector<std::string> texts;
    std::vector<UrdfChain> chains;  // the urdf door's: each file's chain, as its overlay names it
    const bool own_corpus = o.door == "spec" || o.door == "sidecar";
    const std::vector<fs::path> paths = own_corpus ? std::vector<fs::path>{} : corpus(o.door);
    if (o.door == "spec") {
        texts = specCorpus();
    } else if (o.door == "sidecar") {
        texts = {""};  // the sidecar is recorded below, once
    } else {
        for (const fs::path& p : paths) {
            const std::string t = osclab::testing::readAll(p.string());
            texts.push_back(o.door == "shell" || o.door == "write" ? shortened(t) : t);
            chains.push_back(o.door == "urdf" ? overlayChain(p) : UrdfChain{});
        }
    }
    const std::vector<std::string> commands = Shell::commandNames();
    const RobotModel model = loadModelFile(defaultModelPath());
    const fs::path sidecar_runs =
        fs::temp_directory_path() / ("osclab_fuzz_sidecar_" + std::to_string(getpid()));
    const nlohmann::json sidecar =
        o.door == "sidecar" ? recordedSidecar(sidecar_runs, model) : nlohmann::json{};
    const fs::path stderr_file = captureStderr();
    Watchdog dog(o.cap);
    long failures = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = o.first; k < o.first + o.cases; ++k) {
        const std::uint64_t case_seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(k);
        Mutator m(case_seed, commands, o.door);
        std::string text = texts[static_cast<std::size_t>(k) % texts.size()];
        // The write door runs the scripts as shipped: the file-size limit is its mutation.
        if (o.door != "write" && o.door != "sidecar") text = m.mutate(text);
        if ((o.door == "shell" || o.door == "write") && !confined(text)) continue;
        const fs::path dir = fs::temp_directory_path() /
                             ("osclab_fuzz_" + std::to_string(getpid()) + "_" + std::to_string(k));
        fs::create_directories(dir);
        if (o.door == "sidecar") {
            fs::copy(sidecar_runs, dir / "runs");
            std::ofstream(dir / "victim.csv") << "precious\n";
        }
        std::printf("case %ld\r", k);
        std::fflush(stdout);
        dog.start(k);
        std::string problem;
        try {
            std::mt19937_64 rng(case_seed);
            problem = o.door == "shell"   ? shellCase(text, dir, model)
                      : o.door == "model" ? modelCase(text, dir)
                      : o.door == "urdf"
                          ? urdfCase(text, dir, chains[static_cast<std::size_t>(k) % chains.size()])
                      : o.door == "spec"  ? specCase(text, dir)
                      : o.door == "scene" ? sceneCase(text, case_seed, dir, model)
                      : o.door == "sidecar"
                          ? sidecarCase(sidecar, case_seed, dir)
                          : writeCase(paths[static_cast<std::size_t>(k) % paths.size()], dir,
                                      o.binary, rng);
        } catch (const std::exception& e) {
            problem = std::string("escaped: ") + e.what();
        }
        dog.finish();
        if (problem.empty() && (o.door == "shell" || o.door == "scene"))
            problem = gatherProblems(dir, 6);
        if (problem.empty() && fs::file_size(stderr_file) > 0) {
            problem = "a library wrote to stderr: " +
                      osclab::testing::readAll(stderr_file.string()).substr(0, 300);
            std::FILE* f = std::fopen(stderr_file.c_str(), "w");  // empty it for the next case
            if (f != nullptr) std::fclose(f);
        }
        if (problem.empty() && !o.binary.empty() && k % o.every == 0 &&
            (o.door == "shell" || o.door == "model")) {
            std::string err;
            const std::string file = (dir / (o.door == "shell" ? "case.osc" : "m.yaml")).string();
            if (o.door == "model") std::ofstream(file, std::ios::binary) << text;
            const int code =
                o.door == "shell"
                    ? runProgram(o.binary, "run " + file + " --out " + dir.string(), "", err)
                    : runProgram(o.binary, "shell --model " + file + " --out " + dir.string(),
                                 "jhold\nwait 0.02\njpos\n", err);
            if (code != 0 && code != 2)
                problem = "the program exited " + std::to_string(code) + ": " + err.substr(0, 300);
        }
        fs::remove_all(dir);
        if (!problem.empty()) {
            ++failures;
            std::printf("FAIL case %ld (%s): %s\n", k, o.door.c_str(), problem.c_str());
            if (!o.save.empty()) {
                const fs::path f = fs::path(o.save) / ("fuzz_" + o.door + "_" + std::to_string(k) +
                                                       (o.door == "shell" ? ".osc" : ".yaml"));
                std::ofstream(f, std::ios::binary) << text;
                std::printf("  the case: %s\n", f.c_str());
            }
        }
    }
    fs::remove(stderr_file);
    fs::remove_all(sidecar_runs);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %ld cases from %ld (seed %llu) in %.1f s, %ld failed", o.door.c_str(), o.cases,
                o.first, static_cast<unsigned long long>(o.seed), wall, failures);
    if (o.door == "sidecar") {
        std::printf(" (%ld reran, %ld refused, none wrote outside --out)\n", g_reran, g_refused);
    } else if (o.door == "shell" || o.door == "scene") {
        std::printf(" (script lines: %ld ran, %ld refused)\n", g_lines_ok, g_lines_failed);
    } else if (o.door == "spec") {
        std::printf(" (%ld mutated specs accepted)\n", g_loaded);
    } else if (o.door == "write") {
        std::printf(" (%ld runs checked, %ld of them stopped by the limit)\n", g_loaded,
                    g_lines_failed);
    } else {
        std::printf(" (%ld mutated models loaded and ran)\n", g_loaded);
    }
    return failures == 0 ? 0 : 1;
}
