// osclab sweep: a parameter sweep's cases run in this process or in jobs, one shard of it, or
// the shards' rows merged into one table (docs/sweeps.md).
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "PythonHandOff.h"
#include "model/ModelFile.h"
#include "session/Session.h"
#include "study/Report.h"
#include "sweep/SweepRun.h"

namespace osclab {

namespace {

const char* kRunUsage =
    "usage: osclab sweep SPEC.yaml --out DIR [--shard I/N] [--jobs J] [--resume [--retry-errors]] "
    "[--case-timeout S] [--base LINK] [--tip LINK] [--controllers LIB.so [--replace]] (osclab "
    "sweep --help)";

const char* kUsage =
    "usage: osclab sweep SPEC.yaml --out DIR [--shard I/N] [--jobs J] [--resume [--retry-errors]]\n"
    "                    [--case-timeout S] [--base LINK] [--tip LINK]\n"
    "                    [--controllers LIB.so [--replace]]\n"
    "       osclab sweep merge DIR... --out FILE\n"
    "  Runs every case of SPEC (docs/sweeps.md), or those with index % N == I, J processes at a\n"
    "  time, one row per case in DIR/cases/; DIR/table.csv when every case is done there.\n"
    "  --resume skips cases whose whole row exists; --retry-errors runs their error rows again.\n"
    "  --case-timeout S (0 < S <= 1e6, default the spec's case_timeout, 3600) ends a case that\n"
    "  runs longer as an error row. --base/--tip choose a URDF model's chain (over the spec's).\n"
    "  --controllers LIB.so: a controller plugin every case loads (after the spec's\n"
    "  controllers:), --replace: its laws named as the built-ins' replace them.\n"
    "  Sweeps of one spec may share DIR at once: each case runs in the one that claims it first.\n"
    "  merge combines shards' rows into FILE (CSV), and their wall times into FILE's name with\n"
    "  .walls.csv (machine-dependent, so apart).\n"
    "  Exit code 0: every case ran; 1: a case failed (its row says why), rows are missing, a file\n"
    "  could not be written or the sweep was interrupted (the rows on disk are whole: --resume);\n"
    "  2: bad input.\n";

int number(const std::string& flag, const std::string& text, int lo, int hi) {
    int v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi)
        throw cli::UsageError(flag + ": '" + text + "' is not a whole number in [" +
                              std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

int merge(int argc, char** argv) {
    std::vector<std::string> dirs;
    std::string out;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out") {
            if (i + 1 >= argc) throw cli::UsageError("--out: a file is missing");
            out = argv[++i];
        } else if (a.rfind("--", 0) == 0) {
            throw cli::UsageError("unknown argument '" + a + "'");
        } else {
            dirs.push_back(a);
        }
    }
    if (dirs.empty() || out.empty())
        throw cli::UsageError("usage: osclab sweep merge DIR... --out FILE");
    const std::string table = sweep::mergeTables(dirs);
    report::writeFile(out, table);
    std::filesystem::path walls = out;
    walls.replace_extension(".walls.csv");
    report::writeFile(walls, sweep::mergeWalls(dirs));
    std::cout << out << ": " << std::count(table.begin(), table.end(), '\n') - 1 << " cases\n";
    return 0;
}

int run(int argc, char** argv) {
    std::string spec_path, base, tip;
    std::vector<std::string> plugins;  // --controllers, after the spec's controllers:
    bool retry = false, replace = false;
    sweep::SweepOptions o;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw cli::UsageError(a + ": a value is missing");
            return argv[++i];
        };
        if (a == "--out") {
            o.out_dir = value();
        } else if (a == "--shard") {
            const std::string v = value();
            const auto slash = v.find('/');
            if (slash == std::string::npos)
                throw cli::UsageError("--shard: expected I/N, got '" + v + "'");
            o.shards = number("--shard", v.substr(slash + 1), 1, 1000000);
            o.shard = number("--shard", v.substr(0, slash), 0, o.shards - 1);
        } else if (a == "--jobs") {
            o.jobs = number("--jobs", value(), 1, 1024);
        } else if (a == "--resume") {
            o.resume = true;
        } else if (a == "--retry-errors") {
            retry = true;
        } else if (a == "--case-timeout") {
            const std::string v = value();
            double t = 0;
            const auto r = std::from_chars(v.data(), v.data() + v.size(), t);
            if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !(t > 0) || t > 1e6)
                throw cli::UsageError("--case-timeout: '" + v +
                                      "' is not a number of seconds in (0, 1e6]");
            o.case_timeout = t;
        } else if (a == "--controllers") {
            plugins.push_back(value());
        } else if (a == "--replace") {
            replace = true;
        } else if (a == "--base") {
            base = value();
        } else if (a == "--tip") {
            tip = value();
        } else if (a.rfind("--", 0) == 0 || !spec_path.empty()) {
            throw cli::UsageError("unknown argument '" + a + "'");
        } else {
            spec_path = a;
        }
    }
    if (spec_path.empty() || o.out_dir.empty()) throw cli::UsageError(kRunUsage);
    if (retry && !o.resume) throw cli::UsageError("--retry-errors: goes with --resume");
    o.retry_errors = retry;
    sweep::Spec spec = sweep::loadSpec(spec_path);
    if (!base.empty()) spec.base = base;
    if (!tip.empty()) spec.tip = tip;
    for (const std::string& lib : plugins) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(lib, ec))
            throw cli::UsageError("--controllers: cannot find the plugin " + lib);
        spec.controllers.push_back(std::filesystem::absolute(lib).lexically_normal().string());
    }
    if (replace && spec.controllers.empty())
        throw cli::UsageError("--replace: no --controllers LIB.so to take the laws from");
    spec.replace = spec.replace || replace;
    cli::handOffToPythonIfNeeded(spec.controllers);  // the spec's controllers: a Python module
    if (!spec.controllers.empty()) {  // a plugin that does not load is one line, not a row each
        Session probe(loadModelFile(spec.model.empty() ? defaultModelPath() : spec.model,
                                    UrdfChain{spec.base, spec.tip}));
        for (const std::string& lib : spec.controllers) probe.loadControllers(lib, spec.replace);
    }
    const sweep::RunSummary s = sweep::runSweep(spec, o, std::cerr);
    std::cout << o.out_dir << ": " << s.total << " cases in this shard, " << s.skipped
              << " already done, " << s.failed << " failed\n";
    return s.failed > 0 ? 1 : 0;
}

}  // namespace

}  // namespace osclab

int runSweepCommand(int argc, char** argv) {
    using namespace osclab;
    return cli::runProgram("osclab sweep", [&] {
        for (int i = 0; i < argc; ++i)
            if (cli::isHelp(argv[i])) throw cli::HelpRequested{kUsage};
        if (argc >= 1 && std::string(argv[0]) == "merge") return merge(argc, argv);
        return run(argc, argv);
    });
}
