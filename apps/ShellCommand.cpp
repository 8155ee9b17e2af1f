// osclab shell / osclab run: the lab's command shell, interactive or over a script.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "Terminal.h"
#include "model/ModelFile.h"
#include "shell/Shell.h"
#include "view/LiveView.h"

namespace {

using namespace osclab;

// Raised by Ctrl-C; every shell of this program reads it (Session::useInterruptFlag).
std::atomic<bool> g_interrupted{false};
void onSigint(int) { g_interrupted = true; }

struct ShellOptions {
    cli::ModelChoice model;
    std::string out = ".";
    std::string script;
    bool keep_going = false;
    bool viz = false;
    std::string plant;               ///< --plant FILE: the true arm (the shell's `plant FILE`)
    std::string scene;               ///< --scene FILE: the surfaces (the shell's `scene FILE`)
    cli::ControllerPlugins plugins;  ///< --controllers LIB.so, --replace
};

const char* kShellUsage =
    "usage: osclab shell [--model FILE] [--base LINK] [--tip LINK] [--plant FILE] [--out DIR]\n"
    "                    [--scene FILE] [--controllers LIB.so [--replace]] [--keep-going]\n"
    "                    [--viz]\n"
    "  The lab's command shell: one command per line from the terminal or stdin (type help).\n"
    "  Gather files land in DIR (default .). On stdin, a bad line stops with exit code 2 unless\n"
    "  --keep-going. --viz shows the arm live in Simbody's Visualizer, paced to real time.\n";
const char* kRunUsage =
    "usage: osclab run SCRIPT [--out DIR] [--model FILE] [--base LINK] [--tip LINK]\n"
    "                         [--plant FILE] [--scene FILE] [--controllers LIB.so [--replace]]\n"
    "                         [--keep-going] [--viz]\n"
    "  Runs a script of shell commands; a bad line is reported as SCRIPT:LINE and stops the\n"
    "  script (exit code 2) unless --keep-going. --viz shows the arm live in Simbody's\n"
    "  Visualizer, paced to real time (the gather files are the same as without it).\n"
    "  --plant FILE: the plant simulates the arm in FILE while the controllers compute from\n"
    "  the model (as the shell's `plant FILE`, before the first line).\n"
    "  --scene FILE: surfaces the tool can touch (data/scenes/*.yaml; the shell's `scene FILE`).\n";

// Parses [--model FILE] [--base LINK] [--tip LINK] [--out DIR] [--keep-going] [--viz] and, for
// run, the script. Returns false on bad input (reported), and sets `help` for --help (usage
// printed).
bool parse(int argc, char** argv, bool want_script, ShellOptions& o, const char* who, bool& help) {
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a)) {
            std::cout << (want_script ? kRunUsage : kShellUsage) << cli::kModelFlags
                      << cli::kControllerFlags;
            help = true;
            return true;
        }
        try {
            if (o.model.take(argc, argv, i) || o.plugins.take(argc, argv, i)) continue;
        } catch (const cli::UsageError& e) {
            std::cerr << "osclab " << who << ": " << e.what() << "\n";
            return false;
        }
        if (a == "--out" && i + 1 < argc) {
            o.out = argv[++i];
        } else if (a == "--plant" && i + 1 < argc) {
            o.plant = argv[++i];
        } else if (a == "--scene" && i + 1 < argc) {
            o.scene = argv[++i];
        } else if (a == "--keep-going") {
            o.keep_going = true;
        } else if (a == "--viz") {
            o.viz = true;
        } else if (want_script && o.script.empty() && a.rfind("--", 0) != 0) {
            o.script = a;
        } else {
            std::cerr << "osclab " << who << ": unknown argument '" << a << "'\n";
            return false;
        }
    }
    if (want_script && o.script.empty()) {
        std::cerr
            << "osclab run: usage: osclab run SCRIPT [--out DIR] [--model FILE] [--keep-going]\n";
        return false;
    }
    return true;
}

// With --viz, the live view watching `shell`; without a display (or the visualizer program) one
// line says so and the run goes on without it.
std::unique_ptr<view::LiveView> liveView(const ShellOptions& o, Shell& shell, const char* who) {
    if (!o.viz) return nullptr;
    try {
        auto live = std::make_unique<view::LiveView>(shell.simulation().plant().model());
        shell.setWatcher(live.get());
        return live;
    } catch (const view::ViewError& e) {
        std::cerr << "osclab " << who << ": --viz: " << e.what()
                  << "; running without the live view\n";
        return nullptr;
    }
}

// On a terminal, after a line that started a motion: one line saying so, with the planned
// duration when the command planned one ("track: started, 0.798 s; wait or settle to run it").
void sayStarted(const Shell& shell, const std::string& line, std::size_t logged_before) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    const std::vector<std::string> modes = Shell::modeCommandNames();
    if (std::find(modes.begin(), modes.end(), name) == modes.end()) return;
    if (name.find("hold") != std::string::npos || name == "float") return;  // no motion
    if (shell.commandLog().size() <= logged_before) return;  // refused, or nothing ran
    std::string duration;
    const std::string& planned = shell.commandLog().back().planned;
    if (!planned.empty()) {
        const nlohmann::json j = nlohmann::json::parse(planned, nullptr, false);
        if (j.is_object() && j.contains("duration") && j["duration"].is_number()) {
            std::ostringstream d;
            d << ", " << std::setprecision(3) << j["duration"].get<double>() << " s";
            duration = d.str();
        }
    }
    std::cout << name << ": started" << duration << "; wait or settle to run it\n";
}

// The interactive loop: line editing and history (libedit), a line saying a motion started, the
// nearest names for an unknown command. A bad line is reported and the session goes on.
int terminalLoop(Shell& shell) {
    terminal::LineEditor editor;
    for (;;) {
        const std::optional<std::string> line = editor.readLine("osclab> ");
        if (!line) break;
        g_interrupted = false;  // a Ctrl-C at the prompt is not one for the next wait
        const std::size_t logged = shell.commandLog().size();
        try {
            if (!shell.execute(*line)) break;
            sayStarted(shell, *line, logged);
        } catch (const std::exception& e) {
            std::string said = e.what();
            std::istringstream words(*line);
            std::string name;
            words >> name;
            if (said.rfind("unknown command '", 0) == 0) {
                const std::vector<std::string> near = Shell::nearestCommands(name);
                for (std::size_t k = 0; k < near.size(); ++k)
                    said += (k == 0                 ? "; did you mean "
                             : k + 1 == near.size() ? " or "
                                                    : ", ") +
                            near[k];
                if (!near.empty()) said += "?";
            }
            std::cerr << io::printable(said) << "\n";
        }
    }
    return 0;
}

// --plant FILE and --scene FILE: the shell's `plant FILE` and `scene FILE` before the first
// line, each error named by its flag.
void plantFromOption(Shell& shell, const ShellOptions& o) {
    for (const auto& [flag, command, file] :
         {std::tuple{"--plant", "plant ", o.plant}, std::tuple{"--scene", "scene ", o.scene}}) {
        if (file.empty()) continue;
        try {
            shell.execute(command + file);
        } catch (const ShellError& e) {
            throw ShellError(std::string(flag) + ": " + e.what());
        }
    }
}

}  // namespace

int runShell(int argc, char** argv) {
    ShellOptions o;
    bool help = false;
    if (!parse(argc, argv, false, o, "shell", help)) return 2;
    if (help) return 0;
    return cli::runProgram("osclab shell", [&] {
        Shell shell(o.model.load(), std::cout, o.out);
        shell.session().useInterruptFlag(g_interrupted);
        std::signal(SIGINT, onSigint);  // Ctrl-C from here on: the flag every long step reads
        o.plugins.load(shell.session());
        plantFromOption(shell, o);
        if (g_interrupted.exchange(false))
            throw std::runtime_error("interrupted (Ctrl-C) while loading --plant or --scene");
        const std::unique_ptr<view::LiveView> live = liveView(o, shell, "shell");
        if (isatty(STDIN_FILENO) != 0) return terminalLoop(shell);
        int line_no = 0, failed = 0;
        for (std::string line; std::getline(std::cin, line);) {
            ++line_no;
            try {
                if (!shell.execute(line)) break;
                if (g_interrupted.exchange(false))
                    throw ShellError(interruptedNow(shell.session().time()));
            } catch (const std::exception& e) {
                ++failed;
                std::cerr << "stdin:" << line_no << ": " << io::printable(e.what()) << "\n";
                if (dynamic_cast<const ShellFailure*>(&e) != nullptr)
                    return 1;  // the disk takes no more: stop, files whole
                if (isInterruption(e.what())) return 1;  // Ctrl-C: stop, files whole
                if (!o.keep_going) return 2;
            }
        }
        return failed > 0 ? 2 : 0;
    });
}

int runScriptCommand(int argc, char** argv) {
    ShellOptions o;
    bool help = false;
    if (!parse(argc, argv, true, o, "run", help)) return 2;
    if (help) return 0;
    return cli::runProgram("osclab run", [&] {
        Shell shell(o.model.load(), std::cout, o.out);
        shell.session().useInterruptFlag(g_interrupted);
        std::signal(SIGINT, onSigint);  // Ctrl-C from here on: the flag every long step reads
        o.plugins.load(shell.session());
        plantFromOption(shell, o);
        if (g_interrupted.exchange(false))
            throw std::runtime_error("interrupted (Ctrl-C) while loading --plant or --scene");
        const std::unique_ptr<view::LiveView> live = liveView(o, shell, "run");
        const Shell::ScriptStatus st =
            shell.runScriptLines(o.script, std::cerr, o.keep_going, false);
        // A file the disk did not take, or Ctrl-C: every file written is whole.
        if (st.failure || st.interrupted) return 1;
        if (st.failed < 0) return 2;
        return st.failed > 0 ? 2 : 0;
    });
}
