#include "study/GatherPlots.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "shell/Gather.h"
#include "study/Report.h"
#include "study/Study.h"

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
        f << r.t - r0.t << "," << 100 * ratio << "," << r.work - r0.work << ","
          << r.fwork - r0.fwork << "," << (r.ke + r.pe) - (r0.ke + r0.pe) << "\n";
    }
}

std::string efforts(const fs::path& dir, const std::vector<std::string>& names, int column,
                    const std::string& what) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
        s += (s.empty() ? "" : ", ") + std::string("'") +
             (dir / (names[i] + ".effort.csv")).string() +
             "' every ::1 using 1:" + std::to_string(column) + " with lines lw 2 dt " +
             std::to_string(i % 5 + 1) + " title '" + names[i] + what + "' noenhanced";
    }
    return s;
}

}  // namespace

std::vector<std::string> plotGatherFiles(const std::vector<std::string>& files,
                                         const RobotModel& model, const fs::path& out) {
    fs::create_directories(out);
    std::vector<double> limits;
    for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
    std::vector<std::string> names;
    for (const std::string& file : files) {
        const GatherFile g(file);
        if (g.joints() != model.dof()) {
            throw std::runtime_error(file + ": " + std::to_string(g.joints()) +
                                     " joints, the model " + model.name + " has " +
                                     std::to_string(model.dof()));
        }
        if (g.size() < 2) throw std::runtime_error(file + ": too few rows to plot");
        const std::string name = fs::path(file).stem().string();
        study::writeMotionSeries(g, out / (name + ".derived.csv"));
        writeEffortSeries(g, limits, out / (name + ".effort.csv"));
        names.push_back(name);
    }
    report::Plotter p(out);
    const std::string time = "set xlabel 't (s)'\n";
    p.plot("path_xz",
           "set title 'tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
           "set ylabel 'z (m)'\nset size ratio -1\nplot " +
               study::series(out, names, "5:7"));
    p.plot("speed", "set title 'linear speed'\n" + time + "set ylabel '|v| (m/s)'\nplot " +
                        study::series(out, names, "1:2"));
    p.plot("acceleration", "set title 'linear acceleration'\n" + time +
                               "set ylabel '|a| (m/s^2)'\nplot " +
                               study::series(out, names, "1:3"));
    p.plot("omega", "set title 'angular speed'\n" + time + "set ylabel '|ω| (rad/s)'\nplot " +
                        study::series(out, names, "1:4"));
    p.plot("torque", "set title 'largest joint torque against its actuator limit'\n" + time +
                         "set ylabel 'max_i |Γ_i| / limit_i (%)'\nplot " +
                         efforts(out, names, 2, "") +
                         ", 100 with lines dt 2 lw 2 lc rgb 'red' title 'limit'");
    p.plot("energy", "set title 'energy flow'\n" + time + "set ylabel 'J'\nplot " +
                         efforts(out, names, 3, ": actuator work W") + ", " +
                         efforts(out, names, 5, ": E - E_0"));
    return p.written();
}

}  // namespace osclab
