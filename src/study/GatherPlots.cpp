#include "study/GatherPlots.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "shell/Gather.h"
#include "study/Report.h"
#include "study/Study.h"
#include "view/ViewerPage.h"

namespace osclab {

namespace fs = std::filesystem;

namespace {

// t, the largest |Γ_i|/limit_i over the joints (%), W − W₀, W_f − W_f0 and E − E₀ (J).
void writeEffortSeries(const GatherFile& g, const std::vector<double>& limits,
                       const fs::path& path) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path.string());
    f << "t,torque_percent,work,friction_work,energy_change\n";
    const GatherRow& r0 = g[0];
    for (const GatherRow& r : g.rows()) {
        double ratio = 0;
        for (std::size_t j = 0; j < limits.size(); ++j)
            ratio = std::max(ratio, std::abs(r.tau[static_cast<Eigen::Index>(j)]) / limits[j]);
        f << r.t << "," << 100 * ratio << "," << r.work - r0.work << "," << r.fwork - r0.fwork
          << "," << (r.ke + r.pe) - (r0.ke + r0.pe) << "\n";
    }
}

// One figure's curves: for each file and each (suffix, column, title) its own dash pattern, in
// the file's colour.
struct Curve {
    const char* suffix;  // ".derived.csv", ".effort.csv"
    std::string using_;  // "1:2"
    std::string what;    // appended to the file's name in the key
};
std::string curves(const fs::path& dir, const std::vector<std::string>& names,
                   const std::vector<Curve>& each) {
    std::string s;
    int dash = 0;
    const std::vector<std::string>& palette = view::runColors();
    for (std::size_t i = 0; i < names.size(); ++i) {
        for (const Curve& c : each) {
            s += (s.empty() ? "" : ", ") + std::string("'") +
                 (dir / (names[i] + c.suffix)).string() + "' every ::1 using " + c.using_ +
                 " with lines lw 2 dt " + std::to_string(dash++ % 5 + 1) + " lc rgb '" +
                 palette[i % palette.size()] + "' title '" + names[i] + c.what + "' noenhanced";
        }
    }
    return s;
}

}  // namespace

GatherPlotFiles plotGatherFiles(const std::vector<std::string>& files,
                                const std::vector<RobotModel>& models, const fs::path& out) {
    if (models.size() != files.size())
        throw std::invalid_argument("plotGatherFiles: " + std::to_string(files.size()) +
                                    " files, " + std::to_string(models.size()) + " models");
    fs::create_directories(out);
    std::vector<std::string> names;
    GatherPlotFiles written;
    for (std::size_t k = 0; k < files.size(); ++k) {
        const std::string& file = files[k];
        const RobotModel& model = models[k];
        const GatherFile g(file);
        if (g.joints() != model.dof()) {
            throw std::runtime_error(file + ": " + std::to_string(g.joints()) +
                                     " joints, the model " + model.name + " has " +
                                     std::to_string(model.dof()));
        }
        if (g.size() < 2) throw std::runtime_error(file + ": too few rows to plot");
        std::vector<double> limits;
        for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
        const std::string name = fs::path(file).stem().string();
        study::writeMotionSeries(g, out / (name + ".derived.csv"));
        writeEffortSeries(g, limits, out / (name + ".effort.csv"));
        written.data.push_back((out / (name + ".derived.csv")).string());
        written.data.push_back((out / (name + ".effort.csv")).string());
        names.push_back(name);
    }
    report::Plotter p(out);
    const std::string time = "set xlabel 't (s)'\nset key outside below\n";
    const char* d = ".derived.csv";
    const char* e = ".effort.csv";
    p.plot("path_xz",
           "set title 'tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nset key outside below\nplot " +
               curves(out, names, {{d, "5:7", ""}}));
    p.plot("path_desired",
           "set title 'tip path against the desired path, (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nset key outside below\nplot " +
               curves(out, names, {{d, "5:7", ": actual"}, {d, "15:17", ": desired"}}));
    p.plot("tracking_error", "set title 'tracking error against the desired pose'\n" + time +
                                 "set ylabel '|p - p_d| (m)'\nset y2label 'angle (deg)'\n"
                                 "set ytics nomirror\nset y2tics\nplot " +
                                 curves(out, names,
                                        {{d, "1:18", ": |p - p_d| (m)"},
                                         {d, "1:19 axes x1y2", ": angle from R_d (deg)"}}));
    p.plot("speed", "set title 'linear speed'\n" + time + "set ylabel '|v| (m/s)'\nplot " +
                        curves(out, names, {{d, "1:2", ""}}));
    p.plot("acceleration", "set title 'linear acceleration'\n" + time +
                               "set ylabel '|a| (m/s^2)'\nplot " +
                               curves(out, names, {{d, "1:3", ""}}));
    p.plot("omega", "set title 'angular speed'\n" + time + "set ylabel '|ω| (rad/s)'\nplot " +
                        curves(out, names, {{d, "1:4", ""}}));
    p.plot("torque", "set title 'largest joint torque against its actuator limit'\n" + time +
                         "set ylabel 'max_i |Γ_i| / limit_i (%)'\nplot " +
                         curves(out, names, {{e, "1:2", ""}}) +
                         ", 100 with lines dt 2 lw 2 lc rgb 'red' title 'limit'");
    p.plot("energy",
           "set title 'energy flow'\n" + time + "set ylabel 'J'\nplot " +
               curves(out, names, {{e, "1:3", ": actuator work W"}, {e, "1:5", ": E - E_0"}}));
    written.figures = p.written();
    return written;
}

}  // namespace osclab
