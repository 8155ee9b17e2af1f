// osclab view: the animated 3-D view of any gather files, as one self-contained HTML page.
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "CommandLine.h"
#include "ExitCodes.h"
#include "model/ModelFile.h"
#include "study/Report.h"
#include "view/ViewerPage.h"

namespace {

using osclab::cli::UsageError;
namespace fs = std::filesystem;

const char* kUsage =
    "usage: osclab view GATHER.csv [GATHER.csv ..] [--model FILE] [--base LINK] [--tip LINK]\n"
    "                   [--out FILE.html] [--layout side|overlay] [--title TEXT]\n"
    "  An animated 3-D view of gather files written with the shell's startgather: the arm from\n"
    "  the gathered q (the model's kinematics), the tip's path and its desired path, the goal\n"
    "  frame and where the singularity fallback is active. One self-contained page (three.js\n"
    "  inlined), default view.html; open it in a browser, no network needed. The model is\n"
    "  --model, else the one each file's sidecar (FILE.json) names, else the kit PUMA. Several\n"
    "  files share one time axis, side by side (default) or overlaid in one scene.\n";

struct Options {
    std::vector<std::string> files;
    osclab::cli::ModelChoice model;
    std::string out = "view.html", title;
    osclab::view::Layout layout = osclab::view::Layout::SideBySide;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (osclab::cli::isHelp(a))
            throw osclab::cli::HelpRequested{std::string(kUsage) + osclab::cli::kModelFlags};
        if (o.model.take(argc, argv, i)) continue;
        if (a == "--out" || a == "--layout" || a == "--title") {
            if (i + 1 >= argc) throw UsageError(a + ": a value is missing");
            const std::string v = argv[++i];
            if (a == "--out") o.out = v;
            if (a == "--title") o.title = v;
            if (a == "--layout") {
                if (v != "side" && v != "overlay")
                    throw UsageError("--layout: '" + v + "' is not side or overlay");
                o.layout =
                    v == "side" ? osclab::view::Layout::SideBySide : osclab::view::Layout::Overlay;
            }
        } else if (a.rfind("--", 0) == 0) {
            throw UsageError("unknown argument '" + a + "'");
        } else {
            o.files.push_back(a);
        }
    }
    if (o.files.empty())
        throw UsageError("no gather file given (usage: osclab view GATHER.csv ..)");
    if (fs::is_directory(o.out)) throw UsageError("--out: '" + o.out + "' is a folder, not a file");
    return o;
}

// A run's label: its file's name without .csv, with its folder's when two files share a name
// (runs/lab/x.csv and runs/damped/x.csv are "lab/x" and "damped/x").
std::string label(const std::vector<std::string>& files, const std::string& file) {
    const fs::path p(file);
    int same = 0;
    for (const std::string& f : files) same += fs::path(f).stem() == p.stem();
    if (same < 2) return p.stem().string();
    return (p.parent_path().filename() / p.stem()).string();
}

}  // namespace

int runView(int argc, char** argv) {
    // An unreadable or foreign gather file, joints not the model's, an empty file: bad input.
    return osclab::cli::runProgram(
        "osclab view",
        [&] {
            const Options o = parse(argc, argv);
            std::map<std::string, osclab::RobotModel> models;  // by file, base and tip
            osclab::view::View view;
            view.id = "gather";
            view.layout = o.layout;
            for (const std::string& file : o.files) {
                const osclab::cli::ModelChoice choice =
                    osclab::cli::modelForGather(o.model, file, "view");
                const std::string m =
                    choice.path + "\n" + choice.chain.base + "\n" + choice.chain.tip;
                if (models.count(m) == 0) models.emplace(m, choice.load());
                const osclab::GatherFile g(file);
                view.runs.push_back(osclab::view::viewRun(models.at(m), g, label(o.files, file)));
            }
            view.title = o.title.empty() ? "3-D view of " + std::to_string(o.files.size()) +
                                               " gather file" + (o.files.size() > 1 ? "s" : "")
                                         : o.title;
            const std::string page = osclab::view::viewerPage(view.title, {view});
            // Written beside and renamed: the page is either the old one or complete.
            try {
                const fs::path tmp = o.out + ".part";
                osclab::report::writeFile(tmp, page);
                fs::rename(tmp, o.out);
            } catch (const std::exception& e) {  // a full disk, a folder not writable
                std::cerr << "osclab view: " << e.what() << "\n";
                return 1;
            }
            std::cout << "wrote " << o.out << " (" << page.size() / 1024 << " kB, "
                      << view.runs.size() << " run" << (view.runs.size() > 1 ? "s" : "") << ")\n";
            return 0;
        },
        osclab::cli::kRuntimeErrorIsInput | osclab::cli::kInvalidArgumentIsInput);
}
