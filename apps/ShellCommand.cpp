// osclab shell / osclab run: the lab's command shell, interactive or over a script.
#include <unistd.h>

#include <csignal>
#include <iostream>
#include <string>

#include "CommandLine.h"
#include "model/ModelFile.h"
#include "shell/Shell.h"

namespace {

using namespace osclab;

void onSigint(int) { Shell::interrupted() = true; }

struct ShellOptions {
    std::string model = defaultModelPath();
    std::string out = ".";
    std::string script;
    bool keep_going = false;
};

const char* kShellUsage =
    "usage: osclab shell [--model FILE] [--out DIR] [--keep-going]\n"
    "  The lab's command shell: one command per line from the terminal or stdin (type help).\n"
    "  Gather files land in DIR (default .). On stdin, a bad line stops with exit code 2 unless\n"
    "  --keep-going.\n";
const char* kRunUsage =
    "usage: osclab run SCRIPT [--out DIR] [--model FILE] [--keep-going]\n"
    "  Runs a script of shell commands; a bad line is reported as SCRIPT:LINE and stops the\n"
    "  script (exit code 2) unless --keep-going.\n";

// Parses [--model FILE] [--out DIR] [--keep-going] and, for run, the script. Returns false on
// bad input (reported), and sets `help` for --help (usage printed).
bool parse(int argc, char** argv, bool want_script, ShellOptions& o, const char* who, bool& help) {
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a)) {
            std::cout << (want_script ? kRunUsage : kShellUsage);
            help = true;
            return true;
        }
        if ((a == "--model" || a == "--out") && i + 1 < argc) {
            (a == "--model" ? o.model : o.out) = argv[++i];
        } else if (a == "--keep-going") {
            o.keep_going = true;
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

}  // namespace

int runShell(int argc, char** argv) {
    ShellOptions o;
    bool help = false;
    if (!parse(argc, argv, false, o, "shell", help)) return 2;
    if (help) return 0;
    try {
        Shell shell(loadModelFile(o.model), std::cout, o.out);
        std::signal(SIGINT, onSigint);
        const bool tty = isatty(STDIN_FILENO) != 0;
        int line_no = 0, failed = 0;
        for (std::string line;;) {
            if (tty) std::cout << "osclab> " << std::flush;
            if (!std::getline(std::cin, line)) break;
            ++line_no;
            try {
                if (!shell.execute(line)) break;
            } catch (const std::exception& e) {
                ++failed;
                if (tty) {
                    std::cerr << e.what() << "\n";
                } else {
                    std::cerr << "stdin:" << line_no << ": " << e.what() << "\n";
                    if (!o.keep_going) return 2;
                }
            }
        }
        return failed > 0 && !tty ? 2 : 0;
    } catch (const ModelError& e) {
        std::cerr << "osclab shell: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "osclab shell: " << e.what() << "\n";
        return 1;
    }
}

int runScriptCommand(int argc, char** argv) {
    ShellOptions o;
    bool help = false;
    if (!parse(argc, argv, true, o, "run", help)) return 2;
    if (help) return 0;
    try {
        Shell shell(loadModelFile(o.model), std::cout, o.out);
        std::signal(SIGINT, onSigint);
        const int failed = shell.runScript(o.script, std::cerr, o.keep_going);
        if (failed < 0) return 2;
        return failed > 0 ? 2 : 0;
    } catch (const ModelError& e) {
        std::cerr << "osclab run: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "osclab run: " << e.what() << "\n";
        return 1;
    }
}
