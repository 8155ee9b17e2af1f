// osclab lab4 init DIR [--python] and osclab check lab4 DIR: the lab as students do it
// (docs/teaching.md).
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "lab4/Check.h"
#include "lab4/RemoteKit.h"
#include "lab4/StarterKit.h"
#include "session/Session.h"

namespace {

using osclab::cli::UsageError;

const char* kInitUsage =
    "usage: osclab lab4 init DIR [--python]\n"
    "  Writes a student's Lab 4 project into DIR (a new folder): lab4.cpp with the handout's\n"
    "  functions (OpDynamics, nhold, ngoto, ntrack, hold, goto, track) as stubs in the course\n"
    "  kit's names, its CMakeLists.txt (find_package(osclab)) and a README; --python: lab4.py\n"
    "  and a README. Then `osclab check lab4 DIR` grades it.\n";

const char* kCheckUsage =
    "usage: osclab check lab4 DIR [--out OUT] [--seed S] [--pairs N] [--hidden FILE]\n"
    "                        [--items A,B,..] [--cpu SECONDS] [--memory MB] [--no-experiments]\n"
    "       osclab check lab4 --class SUBMISSIONS --out OUT [--jobs J] [--shard I/N] [--merge]\n"
    "                        [the same flags]\n"
    "  Builds the student's kit in DIR (CMakeLists.txt) or takes its lab4.py, and checks each\n"
    "  requirement of the handout on the plant, each item in a child process of its own under\n"
    "  limits: one line an item with its measured value, its tolerance and pass or fail, and\n"
    "  OUT/grade.json (default OUT: DIR/check).\n"
    "  --seed S        the random pose pairs' seed (default 1; printed)\n"
    "  --pairs N       random pose pairs per motion item beside the handout's, 0..20 (default 2)\n"
    "  --hidden FILE   an instructor's pose pairs, a line each: x y z qw qx qy qz (from) and\n"
    "                  the same (to)\n"
    "  --items A,B     only these items\n"
    "  --cpu SECONDS   each child's CPU time (default 300), --memory MB its memory (default\n"
    "                  4096)\n"
    "  --no-experiments  skip experiments 1 and 2 through the Lab 4 study (run on your laws and\n"
    "                  the reference's, reported in OUT/report.html, not graded; skipped with\n"
    "                  --items too)\n"
    "  --class SUBMISSIONS: every folder in it checked into OUT/NAME, J at a time (--jobs), this\n"
    "                  shard's (--shard I/N: index % N == I, for GNU parallel or a Slurm\n"
    "                  array); then OUT/class.csv, a row per submission (--merge: the table\n"
    "                  alone, from every shard's grades)\n"
    "  Exit code 0: every item passes; 1: some fail; 2: bad input, or the code does not build\n"
    "  or load (its compiler's or interpreter's lines shown).\n";

std::string value(int argc, char** argv, int& i) {
    if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + ": a value is missing");
    return argv[++i];
}

template <class T>
T number(const std::string& flag, const std::string& v, T low, T high) {
    T x{};
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < low || x > high) {
        std::ostringstream s;
        s << flag << ": '" << v << "' is not a number in [" << low << ", " << high << "]";
        throw UsageError(s.str());
    }
    return x;
}

// The program the children run: this one, or under Python `python3 -m osclab`.
std::vector<std::string> thisProgram() {
    if (osclab::Session::canLoadControllerModules()) return {"/usr/bin/python3", "-m", "osclab"};
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("cannot find this program (/proc/self/exe)");
    return {self.string()};
}

int init(int argc, char** argv) {
    std::string dir;
    bool python = false;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a)) throw osclab::cli::HelpRequested{kInitUsage};
        if (a == "--python") {
            python = true;
        } else if (a.rfind("--", 0) == 0 || !dir.empty()) {
            throw UsageError("unknown argument '" + a + "' (usage: osclab lab4 init DIR)");
        } else {
            dir = a;
        }
    }
    if (dir.empty()) throw UsageError("no folder given (usage: osclab lab4 init DIR [--python])");
    std::vector<std::string> written;
    try {
        written = osclab::lab4::writeStarterKit(dir, python);
    } catch (const std::invalid_argument& e) {  // a file there already: nothing written
        throw UsageError(e.what());
    }
    for (const std::string& f : written) std::cout << "wrote " << f << "\n";
    std::cout << "next: " << (python ? "" : "build it (README.md), then ") << "osclab check lab4 "
              << dir << "\n";
    return 0;
}

// check lab4 --class SUBMISSIONS: every submission checked with the flags `o` took.
int checkClassOf(osclab::lab4::ClassOptions cls, const osclab::lab4::CheckOptions& o) {
    if (!o.kit_dir.empty())
        throw UsageError("--class SUBMISSIONS: a folder of submissions, not also " + o.kit_dir);
    if (o.out_dir.empty()) throw UsageError("--class: --out OUT is missing");
    for (std::size_t k = 0; k + 1 < cls.check_args.size(); ++k)  // each check reads it
        if (cls.check_args[k] == "--hidden")
            cls.check_args[k + 1] = std::filesystem::absolute(o.hidden).string();
    cls.out_dir = o.out_dir;
    cls.program = thisProgram();
    try {
        return osclab::lab4::checkClass(cls, std::cout, std::cerr) == 0 ? 0 : 1;
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
}

int check(int argc, char** argv) {
    if (argc < 1 || std::string(argv[0]) != "lab4") {
        for (int i = 0; i < argc; ++i)
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kCheckUsage};
        throw UsageError("expected `check lab4 DIR` (the one assignment it grades)");
    }
    osclab::lab4::CheckOptions o;
    osclab::lab4::ClassOptions cls;
    std::string item;
    bool serve = false;
    osclab::lab4::ItemContext child;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a)) throw osclab::cli::HelpRequested{kCheckUsage};
        // the flags each check of a class is given
        const auto forward = [&] {
            for (int k = a == "--no-experiments" ? i : i - 1; k <= i; ++k)
                cls.check_args.push_back(argv[k]);
        };
        if (a == "--class") {
            cls.submissions = value(argc, argv, i);
        } else if (a == "--jobs") {
            cls.jobs = number<int>(a, value(argc, argv, i), 1, 256);
        } else if (a == "--shard") {
            const std::string v = value(argc, argv, i);
            const auto slash = v.find('/');
            if (slash == std::string::npos)
                throw UsageError("--shard: expected I/N, got '" + v + "'");
            cls.shards = number<int>(a, v.substr(slash + 1), 1, 100000);
            cls.shard = number<int>(a, v.substr(0, slash), 0, cls.shards - 1);
        } else if (a == "--merge") {
            cls.merge_only = true;
        } else if (a == "--no-experiments") {
            o.experiments = false;
            forward();
        } else if (a == "--out") {
            o.out_dir = value(argc, argv, i);
        } else if (a == "--seed") {
            o.seed = number<std::uint64_t>(a, value(argc, argv, i), 0, UINT64_MAX);
            forward();
        } else if (a == "--pairs") {
            o.pairs = number<int>(a, value(argc, argv, i), 0, 20);
            forward();
        } else if (a == "--hidden") {
            o.hidden = value(argc, argv, i);
            forward();
        } else if (a == "--items") {
            std::stringstream list(value(argc, argv, i));
            for (std::string n; std::getline(list, n, ',');) o.items.push_back(n);
            forward();
        } else if (a == "--cpu") {
            o.limits.cpu_seconds = number<int>(a, value(argc, argv, i), 1, 86400);
            o.limits.wall_seconds = 2 * o.limits.cpu_seconds + 60;
            forward();
        } else if (a == "--memory") {
            o.limits.memory_bytes =
                static_cast<unsigned long long>(number<int>(a, value(argc, argv, i), 64, 1 << 20))
                << 20;
            forward();
        } else if (a == "--item") {  // the child's side (Check.cpp runs it)
            item = value(argc, argv, i);
        } else if (a == "--controllers" || a == "--kit") {  // the server's, the item's
            child.kit = value(argc, argv, i);
        } else if (a == "--serve") {  // the confined child serving the kit (RemoteKit.h)
            serve = true;
        } else if (a.rfind("--", 0) == 0 || !o.kit_dir.empty()) {
            throw UsageError("unknown argument '" + a + "' (usage: osclab check lab4 DIR)");
        } else {
            o.kit_dir = a;
        }
    }
    if (serve) return osclab::lab4::serveKit(child.kit);
    if (!item.empty()) {
        child.out = o.out_dir;
        child.seed = o.seed;
        child.pairs = o.pairs;
        child.hidden = o.hidden;
        child.limits = o.limits;
        child.program = thisProgram();
        child.readable = osclab::lab4::childReadable(
            child.program, std::filesystem::path(child.kit).parent_path().string());
        return osclab::lab4::runItemChild(item, child);
    }
    if (!cls.submissions.empty()) return checkClassOf(cls, o);
    if (cls.jobs != 1 || cls.shards != 1 || cls.merge_only)
        throw UsageError("--jobs, --shard and --merge go with --class SUBMISSIONS");
    if (o.kit_dir.empty()) throw UsageError("no folder given (usage: osclab check lab4 DIR)");
    if (o.out_dir.empty()) o.out_dir = (std::filesystem::path(o.kit_dir) / "check").string();
    o.program = thisProgram();
    try {
        const osclab::lab4::CheckResult r = osclab::lab4::checkLab4(o, std::cout, std::cerr);
        return r.allPassed() ? 0 : 1;
    } catch (const osclab::lab4::KitError& e) {
        std::cerr << "osclab check: " << e.what()
                  << (std::string(e.what()).back() == '\n' ? "" : "\n");
        return 2;
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
}

}  // namespace

int runLab4Command(int argc, char** argv) {
    return osclab::cli::runProgram("osclab lab4", [&] {
        if (argc >= 1 && std::string(argv[0]) == "init") return init(argc - 1, argv + 1);
        for (int i = 0; i < argc; ++i)
            if (osclab::cli::isHelp(argv[i])) throw osclab::cli::HelpRequested{kInitUsage};
        throw UsageError("expected `lab4 init DIR [--python]`");
    });
}

int runCheckCommand(int argc, char** argv) {
    return osclab::cli::runProgram("osclab check", [&] { return check(argc, argv); });
}
