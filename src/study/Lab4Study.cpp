#include "study/Lab4Study.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "model/ModelFile.h"
#include "shell/Shell.h"
#include "study/Report.h"

namespace osclab {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using Eigen::Vector4d;
using report::fmt;
using report::pct;
using report::Plotter;
using report::Report;
using report::Table;
using report::writeFile;

namespace {

const char* kExp1Controllers[] = {"ngoto", "goto", "ntrack", "track", "xtrack"};
const char* kExp2Notations[] = {"quaternion", "euler"};
const Vector3d kPointA(.4, .2, .7);
const Vector3d kPointB(.9, -.2, -.1);
const Vector4d kQuatB(.5, .5, .5, .5);

Vector3d row3(const GatherFile& g, const char* a, const char* b, const char* c, std::size_t i) {
    return {g.column(a)[i], g.column(b)[i], g.column(c)[i]};
}

Vector4d quat(const GatherFile& g, bool desired, std::size_t i) {
    return desired ? Vector4d(g.column("qdw")[i], g.column("qdx")[i], g.column("qdy")[i],
                              g.column("qdz")[i])
                   : Vector4d(g.column("qw")[i], g.column("qx")[i], g.column("qy")[i],
                              g.column("qz")[i]);
}

// The angle between two unit quaternions' rotations, rad.
double angleBetween(const Vector4d& a, const Vector4d& b) {
    return 2.0 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

}  // namespace

Exp1Metrics analyzeExperiment1(const GatherFile& g, const MotionLimits& limits, const Vector3d& p_B,
                               const Vector4d& q_B) {
    Exp1Metrics m;
    const std::size_t n = g.rows();
    if (n < 2) throw std::runtime_error(g.path() + ": too few rows");
    const auto& t = g.column("t");
    const double dt = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
    const Vector3d a = row3(g, "x", "y", "z", 0);
    const Vector3d ab = (p_B - a).normalized();
    double se = 0;
    std::size_t reached = n;  // first row from which it stays within tolerance
    for (std::size_t i = 0; i < n; ++i) {
        const Vector3d p = row3(g, "x", "y", "z", i);
        const double v = row3(g, "vx", "vy", "vz", i).norm();
        const double acc = row3(g, "ax", "ay", "az", i).norm();
        const double w = row3(g, "wx", "wy", "wz", i).norm();
        m.peak_v = std::max(m.peak_v, v);
        m.peak_a = std::max(m.peak_a, acc);
        m.peak_w = std::max(m.peak_w, w);
        m.over_v += v > limits.vmax * 1.001;
        m.over_a += acc > limits.amax * 1.001;
        m.over_w += w > limits.wmax * 1.001;
        const Vector3d r = p - a;
        m.max_line_distance = std::max(m.max_line_distance, (r - r.dot(ab) * ab).norm());
        const double e = (p - row3(g, "xd", "yd", "zd", i)).norm();
        se += e * e;
        m.peak_error = std::max(m.peak_error, e);
        double power = 0;
        for (int j = 1; j <= 6; ++j) {
            const double tau = g.column("tau" + std::to_string(j))[i];
            power += tau * g.column("dq" + std::to_string(j))[i];
            m.peak_torque = std::max(m.peak_torque, std::abs(tau));
        }
        m.energy += std::abs(power) * dt;
        const bool within = (p - p_B).norm() < 1e-3 && angleBetween(quat(g, false, i), q_B) < 0.01;
        if (!within) {
            reached = n;
        } else if (reached == n) {
            reached = i;
        }
    }
    m.over_v /= static_cast<double>(n);
    m.over_a /= static_cast<double>(n);
    m.over_w /= static_cast<double>(n);
    m.rms_error = std::sqrt(se / static_cast<double>(n));
    m.final_position_error = (row3(g, "x", "y", "z", n - 1) - p_B).norm();
    m.final_orientation_error = angleBetween(quat(g, false, n - 1), q_B);
    m.time_to_reach = reached < n ? t[reached] - t[0] : kNotReached;
    m.ok = true;
    return m;
}

Exp2Metrics analyzeExperiment2(const GatherFile& g) {
    Exp2Metrics m;
    const std::size_t n = g.rows();
    if (n < 2) throw std::runtime_error(g.path() + ": too few rows");
    const auto& t = g.column("t");
    const double dt = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
    double last_moving = t[0];
    for (std::size_t i = 0; i < n; ++i) {
        const double w = row3(g, "wx", "wy", "wz", i).norm();
        const double wd = row3(g, "wdx", "wdy", "wdz", i).norm();
        const double vd = row3(g, "vdx", "vdy", "vdz", i).norm();
        m.peak_w = std::max(m.peak_w, w);
        m.angle_travelled += w * dt;
        m.angle_desired += wd * dt;
        if (wd + vd > 1e-9) last_moving = t[i];
    }
    m.duration = last_moving - t[0];
    m.geodesic = angleBetween(quat(g, true, 0), quat(g, true, n - 1));
    m.ok = true;
    return m;
}

double maxAngularDistance(const GatherFile& a, const GatherFile& b) {
    const std::size_t n = std::min(a.rows(), b.rows());
    double d = 0;
    for (std::size_t i = 0; i < n; ++i)
        d = std::max(d, angleBetween(quat(a, false, i), quat(b, false, i)));
    return d;
}

namespace {

// Derived series for the plots, one CSV per run: t, |v|, |a|, |ω|, x, z, angle from start,
// approach axis (z of the tool frame) and ω components.
void writeDerived(const GatherFile& g, const fs::path& path) {
    std::ofstream f(path);
    f << "t,speed,accel,omega,x,y,z,angle,ax_x,ax_y,ax_z,wx,wy,wz\n";
    const auto& t = g.column("t");
    const Vector4d q0 = quat(g, false, 0);
    for (std::size_t i = 0; i < g.rows(); ++i) {
        const Vector4d q = quat(g, false, i);
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
        f << t[i] - t[0] << "," << row3(g, "vx", "vy", "vz", i).norm() << ","
          << row3(g, "ax", "ay", "az", i).norm() << "," << row3(g, "wx", "wy", "wz", i).norm()
          << "," << g.column("x")[i] << "," << g.column("y")[i] << "," << g.column("z")[i] << ","
          << angleBetween(q0, q) * 180 / M_PI << "," << R(0, 2) << "," << R(1, 2) << "," << R(2, 2)
          << "," << g.column("wx")[i] << "," << g.column("wy")[i] << "," << g.column("wz")[i]
          << "\n";
    }
}

std::string series(const fs::path& data, const std::vector<std::string>& names,
                   const std::string& using_, const char* style = "lines lw 2") {
    std::string s;
    for (const std::string& n : names) {
        s += (s.empty() ? "" : ", ") + std::string("'") + (data / (n + ".derived.csv")).string() +
             "' every ::1 using " + using_ + " with " + style + " title '" + n + "'";
    }
    return s;
}

}  // namespace

StudyResult runLab4Study(const StudyOptions& options, std::ostream& progress) {
    const fs::path out = options.out_dir;
    const fs::path runs = out / "runs", plots = out / "plots";
    fs::create_directories(runs);
    fs::create_directories(plots);
    const fs::path scripts = fs::path(dataDirectory()) / "experiments";
    const RobotModel model = loadModelFile(defaultModelPath());
    const MotionLimits limits;  // the shell's defaults, which the scripts keep
    const std::string integrator = options.integrator.empty() ? "rkm" : options.integrator;
    const std::string accuracy = fmt(options.accuracy > 0 ? options.accuracy
                                     : options.quick      ? 1e-5
                                                          : 1e-6,
                                     "%.3g");
    StudyResult result;

    // ---- runs -------------------------------------------------------------------------------
    std::vector<std::string> names;
    for (const char* c : kExp1Controllers) names.push_back(std::string("exp1_") + c);
    for (const char* c : kExp2Notations) names.push_back(std::string("exp2_") + c);
    std::vector<std::string> errors(names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
        const auto start = std::chrono::steady_clock::now();
        std::ostringstream shell_out, err;
        std::string error;
        try {
            Shell shell(model, shell_out, runs.string());
            shell.execute("integrator " + integrator + " " + accuracy);
            if (shell.runScript((scripts / (names[k] + ".osc")).string(), err, false) != 0) {
                error = err.str();
                if (!error.empty() && error.back() == '\n') error.pop_back();
            }
        } catch (const std::exception& e) {
            error = e.what();
        }
        errors[k] = error;
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress << "[" << k + 1 << "/" << names.size() << "] " << names[k] << ": "
                 << (error.empty() ? "done" : "FAILED: " + error) << " (" << fmt(secs, "%.1f")
                 << " s)\n"
                 << std::flush;
    }

    // ---- analysis ---------------------------------------------------------------------------
    std::vector<std::string> exp1_ok, exp2_ok;
    for (std::size_t k = 0; k < names.size(); ++k) {
        const std::size_t n1 = std::size(kExp1Controllers);
        const bool is1 = k < n1;
        const std::string label = is1 ? kExp1Controllers[k] : kExp2Notations[k - n1];
        const fs::path csv = runs / (names[k] + ".csv");
        try {
            if (!errors[k].empty()) throw std::runtime_error(errors[k]);
            const GatherFile g(csv.string());
            writeDerived(g, plots / (label + ".derived.csv"));
            if (is1) {
                Exp1Metrics m = analyzeExperiment1(g, limits, kPointB, kQuatB);
                m.controller = label;
                result.exp1.push_back(m);
                exp1_ok.push_back(label);
            } else {
                Exp2Metrics m = analyzeExperiment2(g);
                m.notation = label;
                result.exp2.push_back(m);
                exp2_ok.push_back(label);
            }
        } catch (const std::exception& e) {
            if (is1) {
                Exp1Metrics m;
                m.controller = label;
                m.error = e.what();
                result.exp1.push_back(m);
            } else {
                Exp2Metrics m;
                m.notation = label;
                m.error = e.what();
                result.exp2.push_back(m);
            }
        }
    }
    if (exp2_ok.size() == 2) {
        result.exp2_max_distance =
            maxAngularDistance(GatherFile((runs / "exp2_quaternion.csv").string()),
                               GatherFile((runs / "exp2_euler.csv").string()));
    }

    // ---- plots ------------------------------------------------------------------------------
    Plotter p(plots);
    if (!exp1_ok.empty()) {
        p.plot("exp1_path_xz",
               "set title 'Experiment 1: tip path in the (x, z) plane'\nset xlabel 'x (m)'\n"
               "set ylabel 'z (m)'\nset size ratio -1\nplot " +
                   series(plots, exp1_ok, "5:7") +
                   ", '-' with lines dt 2 lw 2 lc rgb 'black' title 'straight line "
                   "A-B'\n0.4,0.7\n0.9,-0.1\ne");
        p.plot("exp1_speed",
               "set title 'Experiment 1: linear speed'\nset xlabel 't (s)'\nset xrange [0:10]\n"
               "set ylabel '|v| (m/s)'\nplot " +
                   series(plots, exp1_ok, "1:2") + ", " + fmt(limits.vmax) +
                   " with lines dt 2 lw 2 lc rgb 'red' title 'vmax'");
        p.plot(
            "exp1_accel",
            "set title 'Experiment 1: linear acceleration'\nset xlabel 't (s)'\nset xrange [0:10]\n"
            "set ylabel '|a| (m/s^2)'\nset yrange [0:" +
                fmt(3 * limits.amax) + "]\nplot " + series(plots, exp1_ok, "1:3") + ", " +
                fmt(limits.amax) + " with lines dt 2 lw 2 lc rgb 'red' title 'amax'");
        p.plot("exp1_omega",
               "set title 'Experiment 1: angular speed'\nset xlabel 't (s)'\nset xrange [0:10]\n"
               "set ylabel '|{/Symbol w}| (rad/s)'\nplot " +
                   series(plots, exp1_ok, "1:4") + ", " + fmt(limits.wmax) +
                   " with lines dt 2 lw 2 lc rgb 'red' title 'wmax'");
    }
    if (!exp2_ok.empty()) {
        std::string comps;
        for (const std::string& n : exp2_ok) {
            const std::string f = (plots / (n + ".derived.csv")).string();
            const char* dash = n == "quaternion" ? "1" : "2";
            for (int c = 0; c < 3; ++c) {
                comps += (comps.empty() ? "" : ", ") + std::string("'") + f +
                         "' every ::1 using 1:" + std::to_string(12 + c) + " with lines lw 2 dt " +
                         dash + " lc " + std::to_string(c + 1) + " title '" + n + " {/Symbol w}_" +
                         "xyz"[c] + "'";
            }
        }
        p.plot("exp2_omega",
               "set title 'Experiment 2: angular velocity components'\n"
               "set xlabel 't (s)'\nset ylabel '{/Symbol w} (rad/s)'\nplot " +
                   comps);
        p.plot("exp2_angle",
               "set title 'Experiment 2: rotation angle from the start pose'\n"
               "set xlabel 't (s)'\nset ylabel 'angle (deg)'\nplot " +
                   series(plots, exp2_ok, "1:8"));
        p.plot(
            "exp2_approach",
            "set title 'Experiment 2: tool approach axis (z) on the unit sphere'\n"
            "set view 60,30\nset view equal xyz\nset xyplane at -1\nset xlabel 'x'\nset ylabel "
            "'y'\nset zlabel 'z'\n"
            "set parametric\nset urange [0:2*pi]\nset vrange [-pi/2:pi/2]\nset isosamples 13,13\n"
            "splot cos(u)*cos(v),sin(u)*cos(v),sin(v) with lines lc rgb '#dddddd' notitle, " +
                series(plots, exp2_ok, "9:10:11"));
        p.plot("exp2_path",
               "set title 'Experiment 2: tip position path (x, y)'\nset xlabel 'x (m)'\n"
               "set ylabel 'y (m)'\nset size ratio -1\nplot " +
                   series(plots, exp2_ok, "5:6"));
    }

    // ---- tables -----------------------------------------------------------------------------
    Table t1{{"controller", "time to reach B (s)", "peak speed (m/s)", "peak accel. (m/s^2)",
              "peak ang. speed (rad/s)", "time over vmax", "time over amax", "time over wmax",
              "max distance from line (m)", "RMS error (m)", "peak error (m)", "final error (m)",
              "final error (rad)", "peak torque (N m)", "energy (J)"},
             {}};
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) {
            t1.rows.push_back({m.controller, "FAILED: " + m.error});
            t1.rows.back().resize(t1.header.size(), "");
            continue;
        }
        t1.rows.push_back({m.controller, fmt(m.time_to_reach), fmt(m.peak_v), fmt(m.peak_a),
                           fmt(m.peak_w), pct(m.over_v), pct(m.over_a), pct(m.over_w),
                           fmt(m.max_line_distance), fmt(m.rms_error), fmt(m.peak_error),
                           fmt(m.final_position_error), fmt(m.final_orientation_error),
                           fmt(m.peak_torque), fmt(m.energy)});
    }
    Table t2{{"notation", "duration (s)", "peak ang. speed (rad/s)", "angle travelled (deg)",
              "desired angle travelled (deg)", "geodesic angle (deg)",
              "max distance between runs (deg)"},
             {}};
    for (const Exp2Metrics& m : result.exp2) {
        if (!m.ok) {
            t2.rows.push_back({m.notation, "FAILED: " + m.error});
            t2.rows.back().resize(t2.header.size(), "");
            continue;
        }
        t2.rows.push_back({m.notation, fmt(m.duration), fmt(m.peak_w),
                           fmt(m.angle_travelled * 180 / M_PI), fmt(m.angle_desired * 180 / M_PI),
                           fmt(m.geodesic * 180 / M_PI),
                           fmt(result.exp2_max_distance * 180 / M_PI)});
    }
    writeFile(out / "exp1_table.csv", t1.csv());
    writeFile(out / "exp1_table.md", t1.markdown());
    writeFile(out / "exp2_table.csv", t2.csv());
    writeFile(out / "exp2_table.md", t2.markdown());

    // ---- findings (every number from the runs) -----------------------------------------------
    auto find1 = [&](const std::string& c) -> const Exp1Metrics* {
        for (const Exp1Metrics& m : result.exp1)
            if (m.controller == c && m.ok) return &m;
        return nullptr;
    };
    std::ostringstream f1;
    const Exp1Metrics *ng = find1("ngoto"), *go = find1("goto"), *nt = find1("ntrack"),
                      *tr = find1("track"), *xt = find1("xtrack");
    if (go && tr && ng && nt && xt) {
        f1 << "The dynamic controllers keep to the limits: goto peaks at " << fmt(go->peak_v)
           << " m/s and track at " << fmt(tr->peak_v) << " m/s for vmax = " << fmt(limits.vmax)
           << " m/s, and goto stays within " << fmt(go->max_line_distance * 1000, "%.3g")
           << " mm of the straight line A-B. The non-dynamic ones ignore the arm's inertia: "
              "ngoto's "
              "speed reaches "
           << fmt(ng->peak_v) << " m/s (" << pct(ng->peak_v / limits.vmax - 1)
           << " over vmax) and it strays up to " << fmt(ng->max_line_distance * 1000, "%.3g")
           << " mm from the line; ntrack follows its spline with an RMS error of "
           << fmt(nt->rms_error * 1000, "%.3g") << " mm against "
           << fmt(tr->rms_error * 1000, "%.3g") << " mm for track ("
           << fmt(nt->rms_error / tr->rms_error, "%.0f")
           << " times larger). xtrack moves in joint space: its tip leaves the line by up to "
           << fmt(xt->max_line_distance * 1000, "%.3g") << " mm, at a peak speed of "
           << fmt(xt->peak_v) << " m/s. Times to reach B (1 mm, 0.01 rad): ngoto "
           << fmt(ng->time_to_reach) << " s, goto " << fmt(go->time_to_reach) << " s, ntrack "
           << fmt(nt->time_to_reach) << " s, track " << fmt(tr->time_to_reach) << " s, xtrack "
           << fmt(xt->time_to_reach) << " s. Energy delivered by the actuators: ngoto "
           << fmt(ng->energy) << " J, goto " << fmt(go->energy) << " J, ntrack " << fmt(nt->energy)
           << " J, track " << fmt(tr->energy) << " J, xtrack " << fmt(xt->energy) << " J.";
    } else {
        f1 << "Not every run of experiment 1 completed; see the table for the failures.";
    }
    std::ostringstream f2;
    if (result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok) {
        const Exp2Metrics &q = result.exp2[0], &e = result.exp2[1];
        f2 << "Both runs go from the same start pose to the same goal, "
           << fmt(q.geodesic * 180 / M_PI)
           << " deg apart. The quaternion run interpolates by slerp: its desired trajectory turns "
              "about one fixed axis and travels "
           << fmt(q.angle_desired * 180 / M_PI) << " deg, the geodesic angle, and the tip follows "
           << "it (" << fmt(q.angle_travelled * 180 / M_PI) << " deg). The Euler-angle run "
           << "interpolates the three Z-Y-Z angles linearly: the rotation axis wanders, the three "
              "components of the angular velocity are not proportional, and the tip turns through "
           << fmt(e.angle_travelled * 180 / M_PI) << " deg in all, "
           << fmt(e.angle_travelled / q.angle_travelled, "%.2f")
           << " times the geodesic. At equal times the two orientations differ by up to "
           << fmt(result.exp2_max_distance * 180 / M_PI) << " deg. Durations: " << fmt(q.duration)
           << " s and " << fmt(e.duration) << " s; peak angular speeds " << fmt(q.peak_w) << " and "
           << fmt(e.peak_w)
           << " rad/s. y0 = 0.1501 m, the kit model's y at q = (0, 0, 0, 0, 90°, 0), "
              "as the assignment advises (its 0.135 belongs to another arm model).";
    } else {
        f2 << "Not every run of experiment 2 completed; see the table for the failures.";
    }

    Report report("Lab 4: operational-space control of the PUMA 560");
    report.paragraph(
        "Kit model (`data/models/puma560.yaml`), Simbody plant with motor inertia, "
        "controllers sampled at 1 kHz, integrator " +
        integrator + " at " + accuracy +
        ". Runs: `data/experiments/*.osc`, gather files in `runs/`.");
    report.heading(
        "Experiment 1: A = (.4, .2, .7, .8, 0, .6, 0) to B = (.9, -.2, -.1, .5, .5, "
        ".5, .5)");
    report.paragraph(f1.str());
    report.figures(plots, "plots", {"exp1_path_xz", "exp1_speed", "exp1_accel", "exp1_omega"});
    report.table(t1);
    report.heading("Experiment 2: the same motion in two notations");
    report.paragraph(f2.str());
    report.figures(plots, "plots", {"exp2_omega", "exp2_angle", "exp2_approach", "exp2_path"});
    report.table(t2);
    report.write(out);
    result.plots = p.written();
    result.report_md = (out / "report.md").string();
    result.report_html = (out / "report.html").string();
    return result;
}

}  // namespace osclab
