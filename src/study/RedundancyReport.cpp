// The redundancy study's tables and narrative: every number a claim (claims.json, checked by the
// study's test), and the report around them. The runs and figures are in RedundancyStudy.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "study/Claims.h"
#include "study/RedundancyParts.h"
#include "study/Report.h"

namespace osclab::redundancy {

namespace fs = std::filesystem;
using report::fmt;

namespace {

// ---- tabulate -----------------------------------------------------------------------------------

// One arm's runs by theme: the row's controller, variant and what it is compared with, then
// the theme's cells.
report::Table themeTable(
    const RedundancyStudyResult& result, const std::string& arm, std::vector<std::string> header,
    const std::function<std::vector<std::string>(const RedundancyMetrics&)>& cells) {
    report::Table t{{"controller", "variant"}, {}};
    t.header.insert(t.header.end(), header.begin(), header.end());
    for (const RedundancyMetrics& m : result.runs) {
        if (m.arm != arm) continue;
        const std::string title = variantNamed(m.variant).title;
        if (!m.ok) {
            t.rows.push_back({m.controller, title, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        std::vector<std::string> row{m.controller, title};
        for (const std::string& c : cells(m)) row.push_back(c);
        t.rows.push_back(row);
    }
    return t;
}

}  // namespace

std::vector<std::pair<std::string, report::Table>> tables(const RedundancyStudyResult& r,
                                                          const std::string& arm) {
    return {
        {"the task",
         themeTable(r, arm,
                    {"compared with", "max tip difference (m)", "max orientation difference (rad)",
                     "max elbow difference (m)", "RMS |p - p_d| over the run (m)",
                     "RMS angle from R_d over the run (rad)", "final |p - p_d| (m)"},
                    [](const RedundancyMetrics& m) {
                        return std::vector<std::string>{
                            variantNamed(variantNamed(m.variant).compare_with).title,
                            fmt(m.task_difference, "%.3g"),
                            fmt(m.orientation_difference, "%.3g"),
                            fmt(m.elbow_difference, "%.3g"),
                            fmt(m.rms_position_error, "%.3g"),
                            fmt(m.rms_orientation_error, "%.3g"),
                            fmt(m.final_position_error, "%.3g")};
                    })},
        {"the joints",
         themeTable(
             r, arm,
             {"|q_end - q_0| (rad)", "joint path, integral of |dq/dt| (rad)",
              "final posture error (rad)", "peak self-motion (rad/s)", "final self-motion (rad/s)"},
             [](const RedundancyMetrics& m) {
                 return std::vector<std::string>{
                     fmt(m.final_joint_travel, "%.3g"), fmt(m.joint_path_length, "%.3g"),
                     fmt(m.final_posture_error, "%.3g"), fmt(m.peak_self_motion, "%.3g"),
                     fmt(m.final_self_motion, "%.3g")};
             })},
        {"torque and energy",
         themeTable(r, arm,
                    {"peak null-space torque (N m)", "null-space energy in (J)",
                     "null-space energy out (J)", "actuator work (J)", "peak torque (N m)"},
                    [](const RedundancyMetrics& m) {
                        return std::vector<std::string>{
                            fmt(m.peak_null_torque, "%.3g"), fmt(m.null_energy_in, "%.3g"),
                            fmt(m.null_energy_out, "%.3g"), fmt(m.actuator_work, "%.4g"),
                            fmt(m.peak_torque, "%.4g")};
                    })},
    };
}

// ---- narrate ------------------------------------------------------------------------------------

namespace {

const RedundancyMetrics* get(const RedundancyStudyResult& r, const std::string& arm,
                             const std::string& controller, const std::string& variant) {
    for (const RedundancyMetrics& m : r.runs)
        if (m.arm == arm && m.controller == controller && m.variant == variant && m.ok) return &m;
    return nullptr;
}

// A difference between two runs for a sentence: 0 means equal in every printed digit.
std::string difference(report::Claims& c, const std::string& id, double v, const char* unit) {
    if (v == 0) {
        c.say(id, v, "%.2g");
        return std::string("nothing (") + unit + ": equal in every printed digit)";
    }
    return c.say(id, v, "%.2g") + " " + unit;
}

// The claim id of a run's metric: "red.ARM.CONTROLLER.VARIANT.METRIC".
std::string rid(const Arm& arm, const char* controller, const char* variant, const char* what) {
    return std::string("red.") + arm.name + "." + controller + "." + variant + "." + what;
}

std::string consistencyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Dynamic consistency.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *k = get(r, arm.name, ctl, "kinematic"),
                   *p1 = get(r, arm.name, ctl, "posture_1khz"),
                   *d = get(r, arm.name, ctl, "damping");
        if (!(p && k && p1 && d)) {
            f << ctl << ": not every run completed; see the table. ";
            continue;
        }
        auto say = [&](const RedundancyMetrics* m, const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            (void)m;
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << " the posture task's null-space torque peaks at "
          << say(p, "posture", "peak_null_torque", p->peak_null_torque)
          << " N m and moves the elbow up to "
          << say(p, "posture", "elbow_difference", p->elbow_difference)
          << " m from where it goes without null-space torque (damping alone moves it "
          << say(d, "damping", "elbow_difference", d->elbow_difference)
          << " m: the task's motion itself drives the self-motion, and either stops it), yet the "
             "tip's path differs from the run without null-space torque by at most "
          << difference(c, rid(arm, ctl, "posture", "task_difference"), p->task_difference, "m")
          << " and "
          << difference(c, rid(arm, ctl, "posture", "orientation_difference"),
                        p->orientation_difference, "rad")
          << " (damping alone: "
          << difference(c, rid(arm, ctl, "damping", "task_difference"), d->task_difference, "m")
          << "). Through the kinematic projector I − J⁺J the same posture task moves the tip by up "
             "to "
          << say(k, "kinematic", "task_difference", k->task_difference) << " m and "
          << say(k, "kinematic", "orientation_difference", k->orientation_difference)
          << " rad: N_kᵀ carries part of Γ₀ (with the null space's share of gravity) into the "
             "task, where the task's law does not expect it; its joints' path is "
          << say(k, "kinematic", "joint_path_length", k->joint_path_length)
          << " rad long (∫‖q̇‖dt, against "
          << say(p, "posture", "joint_path_length", p->joint_path_length) << " rad), and they end "
          << say(k, "kinematic", "final_joint_travel", k->final_joint_travel)
          << " rad from where they started (‖q_end − q_0‖, against "
          << say(p, "posture", "final_joint_travel", p->final_joint_travel) << " rad)";
        if (std::string(ctl) == "track")
            f << "; the RMS angle from R_d is "
              << say(k, "kinematic", "rms_orientation_error", k->rms_orientation_error)
              << " rad (against "
              << say(p, "posture", "rms_orientation_error", p->rms_orientation_error, "%.2g")
              << ")";
        f << ". At the servo's zero-order hold the consistent torque, held between ticks, moves "
             "the tip by "
          << say(p1, "posture_1khz", "task_difference", p1->task_difference, "%.2g") << " m. ";
    }
    return f.str();
}

std::string selfMotionFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Self-motion, and what the posture task adds to damping.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *n = get(r, arm.name, ctl, "none"),
                   *d = get(r, arm.name, ctl, "damping");
        if (!(p && n && d)) continue;
        auto say = [&](const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << ", with no null-space torque the self-motion reaches "
          << say("none", "peak_self_motion", n->peak_self_motion) << " rad/s and is still "
          << say("none", "final_self_motion", n->final_self_motion)
          << " rad/s at the end; its elbow ends "
          << say("none", "final_elbow_difference", n->final_elbow_difference)
          << " m from where the posture task holds it. Damping alone stops the self-motion too ("
          << say("damping", "final_self_motion", d->final_self_motion, "%.2g")
          << " rad/s at the end; the posture task's "
          << say("posture", "final_self_motion", p->final_self_motion, "%.2g")
          << "), but wherever the motion left the arm: its joints end "
          << say("damping", "final_joint_travel", d->final_joint_travel)
          << " rad from the start configuration, the posture task's "
          << say("posture", "final_joint_travel", p->final_joint_travel)
          << " rad (its posture is that configuration; no posture without null-space torque: "
          << say("none", "final_joint_travel", n->final_joint_travel)
          << " rad), and the two elbows end "
          << say("damping", "final_elbow_difference", d->final_elbow_difference)
          << " m apart. What the posture task adds is where the arm settles, not that it settles. ";
    }
    return f.str();
}

std::string energyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    std::ostringstream f;
    f << "**Energy.** ";
    for (const char* ctl : kControllers) {
        const auto *p = get(r, arm.name, ctl, "posture"), *d = get(r, arm.name, ctl, "damping"),
                   *k = get(r, arm.name, ctl, "kinematic");
        if (!(p && d && k)) continue;
        auto say = [&](const char* variant, const char* what, double v,
                       const char* format = "%.3g") {
            return c.say(rid(arm, ctl, variant, what), v, format);
        };
        f << "Under " << ctl << " the posture task's null-space torque puts in "
          << say("posture", "null_energy_in", p->null_energy_in) << " J and takes out "
          << say("posture", "null_energy_out_magnitude", -p->null_energy_out) << " J (net "
          << say("posture", "null_energy_net", p->null_energy_net) << " J, against "
          << say("posture", "actuator_work", p->actuator_work)
          << " J of actuator work in all); damping alone "
          << say("damping", "null_energy_in", d->null_energy_in) << " J in and "
          << say("damping", "null_energy_out_magnitude", -d->null_energy_out)
          << " J out (its Γ₀ also holds the null space's share of gravity and of b, which does "
             "work as the arm moves); the kinematic projector's "
          << say("kinematic", "null_energy_in", k->null_energy_in) << " J in and "
          << say("kinematic", "null_energy_out_magnitude", -k->null_energy_out) << " J out. ";
    }
    return f.str();
}

std::string hierarchyFindings(const RedundancyStudyResult& r, const Arm& arm, report::Claims& c) {
    const auto *h3 = get(r, arm.name, "track", "h3"), *h2 = get(r, arm.name, "track", "h2"),
               *h1 = get(r, arm.name, "track", "h1"),
               *h3k = get(r, arm.name, "track", "h3_kinematic"),
               *h2k = get(r, arm.name, "track", "h2_kinematic");
    if (!(h3 && h2 && h1 && h3k && h2k)) return "Not every hierarchy run completed; see the table.";
    auto say = [&](const char* variant, const char* what, double v, const char* format = "%.3g") {
        return c.say(rid(arm, "track", variant, what), v, format);
    };
    std::ostringstream f;
    f << "**Hierarchy.** The lowest level, the posture (`posture " << arm.hierarchy_posture
      << "`), has one dimension of seven left by the pose: the joints start "
      << say("h3", "start_posture_error", h3->start_posture_error) << " rad from it and end "
      << say("h3", "final_hierarchy_posture_distance", h3->final_hierarchy_posture_distance)
      << " rad from it, against "
      << say("h2", "final_hierarchy_posture_distance", h2->final_hierarchy_posture_distance)
      << " rad without the posture level: it is only partly achieved. It leaves the levels above "
         "alone: the tip's path differs from the hierarchy without it by "
      << difference(c, rid(arm, "track", "h3", "task_difference"), h3->task_difference, "m")
      << " and "
      << difference(c, rid(arm, "track", "h3", "orientation_difference"),
                    h3->orientation_difference, "rad")
      << ", while the elbow moves up to " << say("h3", "elbow_difference", h3->elbow_difference)
      << " m. The orientation level leaves the position level alone too: with the orientation "
         "controlled the tip's position differs from the position-only run by "
      << difference(c, rid(arm, "track", "h2", "task_difference"), h2->task_difference, "m")
      << ". Under the kinematic projectors the posture level moves the tip by "
      << say("h3_kinematic", "task_difference", h3k->task_difference) << " m and "
      << say("h3_kinematic", "orientation_difference", h3k->orientation_difference)
      << " rad, and the orientation level moves the position by "
      << say("h2_kinematic", "task_difference", h2k->task_difference) << " m.";
    return f.str();
}

// Every run's gather file.
std::vector<fs::path> runFiles(const RedundancySetup& s) {
    std::vector<fs::path> files;
    for (const Arm& arm : arms()) {
        for (const char* c : kControllers)
            for (const Variant& v : variants()) files.push_back(gatherPath(s, arm.name, c, v.name));
        for (const Variant& v : hierarchies())
            files.push_back(gatherPath(s, arm.name, "track", v.name));
    }
    return files;
}

}  // namespace

void narrate(const RedundancySetup& s, RedundancyStudyResult& result) {
    report::Report rep("Redundancy: the null space of the Franka FR3 and the KUKA iiwa 14");
    report::Claims c;
    rep.paragraph(
        "Lab 4's experiment-1 motion, its translation halved and its rotation kept, on two "
        "7-joint arms, built with the Session API (the scripts `data/experiments/redundancy/*.osc` "
        "run the same lines from the shell, every setting but the variants' in `settings.osc`, "
        "and give the same gather files), under `track` and `goto`: ideal actuators and no "
        "singularity switch, so "
        "that two runs differ only by their null-space torque; the servo is continuous (the "
        "controller evaluated at every step of the integrator) except in the two runs at the "
        "servo's rate. The posture task is Γ₀′ = −kp(q − q_p) − kv q̇ with q_p the configuration "
        "at the start; the arm's Γ = Jᵀ(ΛF + μ + p) + Nᵀ(MΓ₀′ + b + G) with the dynamically "
        "consistent N = I − J̄J, J̄ = M⁻¹JᵀΛ, or I − J⁺J (kinematic). Differences are at equal "
        "times, at every row of the gather files, and \"the elbow\" is the origin of the fourth "
        "link. The gather files print nine significant digits, so differences under about "
        "one nm (or one nrad) are below their resolution; the figures draw a difference of "
        "zero at the bottom of their axis. Gather files in `runs/VARIANT/`, each to be run "
        "again with `osclab rerun`. The parameters, read from the runs' sidecars:");
    rep.table(study::parametersTable(
        runFiles(s), {{"posture task kp, kv", "25 1/s^2, 10 1/s", "osclab's default"}}));
    for (const Arm& arm : arms()) {
        rep.heading(arm.title);
        rep.paragraph(consistencyFindings(result, arm, c));
        rep.paragraph(selfMotionFindings(result, arm, c));
        rep.paragraph(energyFindings(result, arm, c));
        rep.figures(s.dirs.plots, "plots", {arm.name + "_track", arm.name + "_goto"});
        rep.view(study::gatherView(
            arm.name + "_track_null",
            arm.title + ", track, in 3-D: posture task, damping only and no null-space torque",
            s.models.at(arm.name),
            {gatherPath(s, arm.name, "track", "posture"),
             gatherPath(s, arm.name, "track", "damping"), gatherPath(s, arm.name, "track", "none")},
            {"posture task", "damping only", "no null-space torque"}, view::Layout::SideBySide));
        rep.heading(arm.title + ": a three-level hierarchy");
        rep.paragraph(hierarchyFindings(result, arm, c));
        rep.figures(s.dirs.plots, "plots", {arm.name + "_hierarchy"});
        rep.view(study::gatherView(
            arm.name + "_hierarchy",
            arm.title + ", track, in 3-D: with and without the posture level",
            s.models.at(arm.name),
            {gatherPath(s, arm.name, "track", "h3"), gatherPath(s, arm.name, "track", "h2")},
            {"position > orientation > posture", "position > orientation"},
            view::Layout::SideBySide));
        for (const auto& [theme, table] : tables(result, arm.name)) {
            rep.heading(arm.title + ": every run, " + theme);
            rep.table(table);
        }
    }
    rep.write(s.dirs.out);
    report::writeFile(s.dirs.out / "claims.json", c.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
}

}  // namespace osclab::redundancy
