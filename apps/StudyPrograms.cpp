// The five study programs behind one main (study_main.cpp, built once per program): one table of
// programs (name, usage, their own flags, how to run), one command line, one exit-code path
// (ExitCodes.h): 0 everything ran, 1 a run or the output failed, 2 bad input.
#include "StudyPrograms.h"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "ExitCodes.h"
#include "PythonHandOff.h"
#include "StudyCommandLine.h"
#include "io/Files.h"
#include "session/Session.h"
#include "study/ForceStudy.h"
#include "study/IntegratorStudy.h"
#include "study/Lab4Study.h"
#include "study/RedundancyStudy.h"
#include "study/RobustnessStudy.h"
#include "study/SingularityStudy.h"

namespace osclab::cli {

namespace {

// What the programs take beyond the common flags.
struct StudyExtras {
    std::string scripts_dir;                    // study_lab4 --scripts DIR
    std::vector<std::string> integrators;       // study_integrators --integrators A,B,..
    double cap_seconds = 0;                     // study_integrators --cap SECONDS
    int jobs = 0;                               // study_robustness --jobs J
    bool specs_only = false;                    // study_robustness --specs-only
    std::string controllers, controller;        // --controllers LIB.so --controller NAME
    std::vector<std::string> lab4_controllers;  // study_lab4 --controllers X [--replace]
    bool replace = false;
};

struct StudyProgram {
    const char* name;
    const char* usage;  // its first line is the short usage an unknown argument quotes
    bool common_flags;  // takes --integrator and --accuracy
    // Takes argv[i] (and its value) when it is one of the program's own flags.
    bool (*flag)(int argc, char** argv, int& i, StudyExtras& x);
    // Runs the study; its result says whether everything ran (exit 0) or not (1).
    study::Result (*run)(const study::Options& common, const StudyExtras& x);
};

std::string valueOf(int argc, char** argv, int& i) {
    if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + ": a value is missing");
    return argv[++i];
}

bool noFlags(int, char**, int&, StudyExtras&) { return false; }

// --controllers LIB.so (or MODULE.py) and --controller NAME: a controller of one's own beside the
// built-ins.
bool ownController(int argc, char** argv, int& i, StudyExtras& x) {
    const std::string a = argv[i];
    if (a == "--controllers") {
        x.controllers =
            std::filesystem::absolute(valueOf(argc, argv, i)).lexically_normal().string();
        return true;
    }
    if (a == "--controller") {
        x.controller = valueOf(argc, argv, i);
        return true;
    }
    return false;
}

template <class Options>
Options withCommon(const study::Options& common) {
    Options o;
    if (!common.out_dir.empty()) o.out_dir = common.out_dir;
    o.quick = common.quick;
    o.integrator = common.integrator;
    o.accuracy = common.accuracy;
    return o;
}

study::Result runLab4(const study::Options& c, const StudyExtras& x) {
    StudyOptions o = withCommon<StudyOptions>(c);
    o.scripts_dir = x.scripts_dir;
    o.controllers = x.lab4_controllers;
    o.replace = x.replace;
    if (o.replace && o.controllers.empty())
        throw UsageError("--replace: no --controllers LIB.so to take the laws from");
    for (const std::string& lib : o.controllers) {  // one that does not load: one line, nothing run
        Session probe(loadModelFile(defaultModelPath()));
        try {
            probe.loadControllers(lib, o.replace);
        } catch (const SessionError& e) {
            throw UsageError(e.what());
        }
    }
    return runLab4Study(o, std::cerr);
}

study::Result runForce(const study::Options& c, const StudyExtras&) {
    return runForceStudy(withCommon<ForceStudyOptions>(c), std::cerr);
}

study::Result runSingularity(const study::Options& c, const StudyExtras& x) {
    SingularityStudyOptions o = withCommon<SingularityStudyOptions>(c);
    o.controllers = x.controllers;
    o.controller = x.controller;
    try {
        return runSingularityStudy(o, std::cerr);
    } catch (const std::invalid_argument& e) {  // --controller, --controllers
        throw UsageError(e.what());
    } catch (const SessionError& e) {  // a plugin that does not load
        throw UsageError(e.what());
    }
}

study::Result runRedundancy(const study::Options& c, const StudyExtras&) {
    return runRedundancyStudy(withCommon<RedundancyStudyOptions>(c), std::cerr);
}

study::Result runIntegrators(const study::Options& c, const StudyExtras& x) {
    IntegratorStudyOptions o = withCommon<IntegratorStudyOptions>(c);
    o.integrators = x.integrators;
    if (x.cap_seconds > 0) o.cap_seconds = x.cap_seconds;
    try {
        return runIntegratorStudy(o, std::cerr);
    } catch (const std::invalid_argument& e) {  // an unknown name in --integrators
        throw UsageError(e.what());
    }
}

study::Result runRobustness(const study::Options& c, const StudyExtras& x) {
    RobustnessStudyOptions o = withCommon<RobustnessStudyOptions>(c);
    o.jobs = x.jobs;
    o.specs_only = x.specs_only;
    o.controllers = x.controllers;
    o.controller = x.controller;
    RobustnessStudyResult r;
    try {
        r = runRobustnessStudy(o, std::cerr);
    } catch (const std::invalid_argument& e) {  // --controller, --controllers
        throw UsageError(e.what());
    } catch (const SessionError& e) {  // a plugin that does not load
        throw UsageError(e.what());
    }
    if (o.specs_only)
        for (const auto& w : r.sweeps) std::cout << w.spec_path << ": " << w.cases << " cases\n";
    return r;
}

const StudyProgram kPrograms[] = {
    {"study_lab4",
     "usage: study_lab4 [--out DIR] [--quick] [--integrator NAME] [--accuracy A] [--scripts DIR]\n"
     "                  [--controllers LIB.so [--replace]]\n"
     "  Runs the Lab 4 experiments (exp1_*.osc, exp2_*.osc) and writes gather files, figures,\n"
     "  tables and report.md / report.html under DIR (default out/lab4).\n"
     "  --quick         integrator accuracy 1e-5 instead of 1e-6\n"
     "  --integrator    any of the shell's integrators (default rkm)\n"
     "  --accuracy A    the integrator's accuracy, 0 < A < 1\n"
     "  --scripts DIR   run edited copies of the experiment scripts from DIR (same file names)\n"
     "  --controllers LIB.so (or MODULE.py) [--replace]: every run loads the controllers; with\n"
     "                  --replace their laws run in place of the built-ins they name (a\n"
     "                  student's Lab 4 kit, docs/teaching.md); the report says whose laws ran\n",
     true,
     [](int argc, char** argv, int& i, StudyExtras& x) {
         const std::string a = argv[i];
         if (a == "--replace") {
             x.replace = true;
             return true;
         }
         if (a == "--controllers") {
             x.lab4_controllers.push_back(
                 std::filesystem::absolute(valueOf(argc, argv, i)).lexically_normal().string());
             return true;
         }
         if (a != "--scripts") return false;
         x.scripts_dir = valueOf(argc, argv, i);
         return true;
     },
     runLab4},
    {"study_integrators",
     "usage: study_integrators [--out DIR] [--quick] [--integrators A,B,..] [--cap SECONDS]\n"
     "  Every integrator at accuracies 1e-2 .. 1e-10 on two scenarios against a confirmed\n"
     "  reference; work-precision figures, tables and a report under DIR (default\n"
     "  out/integrators). --cap stops a run after SECONDS of wall time (default 10; quick 2).\n",
     false,
     [](int argc, char** argv, int& i, StudyExtras& x) {
         const std::string a = argv[i];
         if (a == "--integrators") {
             std::stringstream list(valueOf(argc, argv, i));
             for (std::string n; std::getline(list, n, ',');) x.integrators.push_back(n);
             return true;
         }
         if (a != "--cap") return false;
         const std::string v = valueOf(argc, argv, i);
         if (!parseDouble(v, x.cap_seconds) || !(x.cap_seconds > 0))
             throw UsageError("--cap: '" + v + "' is not a positive number of seconds");
         return true;
     },
     runIntegrators},
    {"study_force",
     "usage: study_force [--out DIR] [--quick] [--integrator NAME] [--accuracy A]\n"
     "  Motion and force on a surface: the PUMA presses 10 N, slides 20 cm and lifts off under\n"
     "  the unified law, its non-dynamic counterpart and impedance; the stability map of\n"
     "  surface stiffness x force gain; the integrators on stiff contact; the FR3 wiping a\n"
     "  tilted plane. Figures, tables and a report under DIR (default out/force).\n"
     "  --integrator and --accuracy apply to the laws' and the map's runs.\n",
     true, noFlags, runForce},
    {"study_singularity",
     "usage: study_singularity [--out DIR] [--quick] [--integrator NAME] [--accuracy A]\n"
     "                         [--controllers LIB.so --controller NAME]\n"
     "  Three motions near the PUMA's singularities under goto and track with three OpDynamics\n"
     "  policies; figures, tables and a report under DIR (default out/singularity).\n"
     "  --controller NAME from the plugin --controllers LIB.so or the Python module MODULE.py\n"
     "  (a command taking a pose, docs/controllers.md): run beside goto and track on every\n"
     "  motion and policy.\n",
     true, ownController, runSingularity},
    {"study_redundancy",
     "usage: study_redundancy [--out DIR] [--quick] [--integrator NAME] [--accuracy A]\n"
     "  Lab 4's experiment-1 motion on the Franka FR3 and the KUKA iiwa 14, with the null space\n"
     "  handled four ways and a three-level hierarchy; figures, tables and a report under DIR\n"
     "  (default out/redundancy). --quick: integrator accuracy 1e-8 instead of 1e-10.\n",
     true, noFlags, runRedundancy},
    {"study_robustness",
     "usage: study_robustness [--out DIR] [--quick] [--jobs J] [--specs-only]\n"
     "                        [--controllers LIB.so --controller NAME]\n"
     "  Lab 4's experiment 1 under track and ntrack on the kit PUMA and track on the Franka FR3,\n"
     "  with an unmodelled payload (0-5 kg) and link mass and centre-of-mass errors (up to +-30 "
     "%,\n"
     "  seeded draws), at the lab's gains and two stiffer sets: one sweep per arm and controller\n"
     "  (DIR/specs/, rows in DIR/sweeps/), figures, tables and a report under DIR (default\n"
     "  out/robustness). Rows already in DIR are kept, so a study whose sweeps ran on a cluster\n"
     "  only analyses. --quick: 108 cases instead of 6336. --jobs J: cases at a time (default:\n"
     "  one per core). --specs-only: write the specs and stop. --controller NAME from the plugin\n"
     "  --controllers LIB.so or the Python module MODULE.py (a command taking a pose,\n"
     "  docs/controllers.md): its own sweep puma_NAME, the PUMA's track with NAME in place of\n"
     "  track, beside the built-ins in every table and figure. Exit code 0: every case ran; 1:\n"
     "  a case or the output failed; 2: bad input.\n",
     false,
     [](int argc, char** argv, int& i, StudyExtras& x) {
         const std::string a = argv[i];
         if (a == "--specs-only") {
             x.specs_only = true;
             return true;
         }
         if (ownController(argc, argv, i, x)) return true;
         if (a != "--jobs") return false;
         const std::string v = valueOf(argc, argv, i);
         const auto r = std::from_chars(v.data(), v.data() + v.size(), x.jobs);
         if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x.jobs < 1 || x.jobs > 256)
             throw UsageError("--jobs: '" + v + "' is not a whole number in [1, 256]");
         return true;
     },
     runRobustness},
};

int runStudy(const StudyProgram& p, int argc, char** argv) {
    keepCommandLine(p.name, argc, argv);
    handOffToPythonIfNeeded(controllersGiven(argc, argv));  // a Python controller module
    StudyFlags f;
    StudyExtras x;
    const std::string usage = p.usage, short_usage = usage.substr(0, usage.find('\n'));
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (isHelp(a)) throw HelpRequested{usage};
        if (p.flag(argc, argv, i, x)) continue;
        if (takeStudyFlag(argc, argv, i, f)) continue;
        throw UsageError("unknown argument '" + a + "' (" + short_usage + ")");
    }
    if (!p.common_flags && (!f.integrator.empty() || f.accuracy > 0)) {
        throw UsageError(std::string("--integrator and --accuracy do not apply to ") + p.name +
                         " (" + short_usage + ")");
    }
    const study::Options common{f.out_dir, f.quick, f.integrator, f.accuracy};
    const study::Result r = p.run(common, x);
    if (!r.report_html.empty())
        std::cout << "report: " << r.report_html << " and " << r.report_md << "\n";
    return r.complete ? 0 : 1;
}

}  // namespace

int studyMain(const std::string& name, int argc, char** argv) {
    io::reportFileSizeLimitAsError();  // a write past ulimit -f fails, reported
    for (const StudyProgram& p : kPrograms)
        if (name == p.name) return runProgram(p.name, [&] { return runStudy(p, argc, argv); });
    std::cerr << name << ": not a study program (study_lab4, study_integrators, "
              << "study_singularity, study_redundancy, study_robustness, study_force)\n";
    return 2;
}

}  // namespace osclab::cli
