// osclab shell / osclab run: the lab's command shell, interactive or over a script.
#include <unistd.h>

#include <csignal>
#include <iostream>
#include <string>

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

// Parses [--model FILE] [--out DIR] [--keep-going] and, for run, the script.
bool parse(int argc, char** argv, bool want_script, ShellOptions& o, const char* who) {
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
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
    if (!parse(argc, argv, false, o, "shell")) return 2;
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
    if (!parse(argc, argv, true, o, "run")) return 2;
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
