// The Lab 4 study's tables and narrative: the tables of each experiment, the findings, every
// number from the runs and recorded as a claim (claims.json, checked by the study's test), and
// the report around them. The runs, their metrics and figures are in Lab4Study.cpp.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "study/Claims.h"
#include "study/Lab4Parts.h"
#include "study/Report.h"
#include "view/ViewerPage.h"

namespace osclab::lab4 {

// ---- tabulate ----------------------------------------------------------------------------------

namespace {

// A value the gather file (9 significant digits) cannot resolve from 0 is shown as such.
std::string small(double v) { return v == 0 ? "< 1e-9" : fmt(v); }

// One row per run: its label (with the mode it ran under) and cells, or FAILED.
template <typename Cells>
Table exp1Table(const std::vector<Exp1Metrics>& runs, std::vector<std::string> header,
                Cells cells) {
    Table t{std::move(header), {}};
    for (const Exp1Metrics& m : runs) {
        if (!m.ok) {
            t.rows.push_back({m.controller, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        std::vector<std::string> row{shownLabel(m)};
        for (const std::string& c : cells(m)) row.push_back(c);
        t.rows.push_back(row);
    }
    return t;
}

}  // namespace

Table motionTable(const StudyResult& result) {
    return exp1Table(result.exp1,
                     {"run", "time to reach B (s)", "peak speed (m/s)", "peak accel. (m/s^2)",
                      "peak ang. speed (rad/s)", "time over vmax", "time over amax",
                      "time over wmax", "max distance from line A-B (m)"},
                     [](const Exp1Metrics& m) {
                         return std::vector<std::string>{
                             fmt(m.time_to_reach), fmt(m.peak_v),           fmt(m.peak_a),
                             fmt(m.peak_w),        pct(m.over_v),           pct(m.over_a),
                             pct(m.over_w),        fmt(m.max_line_distance)};
                     });
}

Table trackingTable(const StudyResult& result) {
    return exp1Table(result.exp1,
                     {"run", "spline duration, planned (s)", "RMS |p - p_d| over the spline (m)",
                      "peak |p - p_d| over the spline (m)", "RMS |p - p_B| over the run (m)",
                      "final error (m)", "final error (rad)"},
                     [](const Exp1Metrics& m) {
                         const std::string none = "(no spline)";
                         return std::vector<std::string>{m.tracks ? fmt(m.spline_duration) : none,
                                                         m.tracks ? fmt(m.rms_error) : none,
                                                         m.tracks ? fmt(m.peak_error) : none,
                                                         fmt(m.rms_distance_to_B),
                                                         small(m.final_position_error),
                                                         small(m.final_orientation_error)};
                     });
}

Table energyTable(const StudyResult& result) {
    return exp1Table(
        result.exp1,
        {"run", "net actuator work (J)", "positive work (J)", "negative work (J)",
         "friction work (J)", "peak energy-balance residual (J)", "peak torque (N m)"},
        [](const Exp1Metrics& m) {
            return std::vector<std::string>{
                fmt(m.net_work),      fmt(m.positive_work),           fmt(m.negative_work),
                fmt(m.friction_work), fmt(m.energy_residual, "%.2g"), fmt(m.peak_torque)};
        });
}

// Peak |Γ_i| against each joint's actuator limit, per run (limits not enforced here).
Table torqueTable(const StudyResult& result, const std::vector<double>& limits) {
    Table t{{"run"}, {}};
    for (std::size_t j = 0; j < limits.size(); ++j) {
        t.header.push_back("joint " + std::to_string(j + 1) + " peak / limit (N m)");
    }
    t.header.push_back("largest peak / limit");
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        std::vector<std::string> row{shownLabel(m)};
        double worst = 0;
        for (std::size_t j = 0; j < limits.size() && j < m.peak_joint_torque.size(); ++j) {
            const double ratio = m.peak_joint_torque[j] / limits[j];
            worst = std::max(worst, ratio);
            row.push_back(fmt(m.peak_joint_torque[j], "%.3g") + " / " + fmt(limits[j], "%.3g") +
                          (ratio > 1 ? " OVER" : ""));
        }
        row.push_back(pct(worst));
        t.rows.push_back(row);
    }
    return t;
}

Table table2(const StudyResult& result) {
    Table t{{"notation", "duration, planned (s)", "set by", "planned peak ang. speed (rad/s)",
             "tip's peak ang. speed (rad/s)", "angle turned, planned (deg)",
             "angle turned by the tip (deg)", "geodesic angle (deg)",
             "max distance between the runs (deg)"},
            {}};
    for (const Exp2Metrics& m : result.exp2) {
        if (!m.ok) {
            t.rows.push_back({m.notation, "FAILED: " + m.error});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        // a law of one's own records no plan: its planned values are not known ("-")
        const auto planned = [](double v) { return std::isnan(v) ? std::string("-") : fmt(v); };
        t.rows.push_back({m.notation, planned(m.duration), m.binding, planned(m.planned_peak_w),
                          fmt(m.peak_w), planned(m.angle_desired * 180 / M_PI),
                          fmt(m.angle_travelled * 180 / M_PI), planned(m.geodesic * 180 / M_PI),
                          fmt(result.exp2_max_distance * 180 / M_PI)});
    }
    return t;
}

// Experiment 2's two geodesics against the Euler run.
Table geodesicTable(const StudyResult& result) {
    const HalfTurn& h = result.half_turn;
    Table t{{"geodesic from start to goal", "rotation (deg)",
             "largest angle from the Euler run's tip at equal times (deg)"},
            {}};
    t.rows.push_back({std::string("the slerp taken (the assignment's rule: q_f ") +
                          (h.negated ? "negated" : "as typed") + ")",
                      "180", fmt(h.to_taken * 180 / M_PI)});
    t.rows.push_back({"about the opposite axis", "180", fmt(h.to_other * 180 / M_PI)});
    return t;
}

// Experiment 1 with ideal and with saturating actuators, side by side.
Table saturationTable(const StudyResult& result) {
    Table t{
        {"run", "time at a torque limit (s)", "time to reach B (s): ideal / saturating",
         "peak speed (m/s): ideal / saturating", "max distance from line (m): ideal / saturating",
         "RMS |p - p_B| (m): ideal / saturating"},
        {}};
    for (std::size_t k = 0; k < result.exp1_saturated.size() && k < result.exp1.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok) {
            t.rows.push_back({a.controller, "FAILED: " + (a.ok ? b.error : a.error)});
            t.rows.back().resize(t.header.size(), "");
            continue;
        }
        auto pair = [](double x, double y) { return fmt(x) + " / " + fmt(y); };
        t.rows.push_back({shownLabel(a), fmt(result.time_at_limit[k], "%.3g"),
                          pair(a.time_to_reach, b.time_to_reach), pair(a.peak_v, b.peak_v),
                          pair(a.max_line_distance, b.max_line_distance),
                          pair(a.rms_distance_to_B, b.rms_distance_to_B)});
    }
    return t;
}

namespace {

// ---- narrate (every number from the runs, and recorded as a claim) ----------------------------

std::string limitFindings(const StudyResult& result, const MotionLimits& limits, Claims& c) {
    const Exp1Metrics *ng = findExp1(result, "ngoto"), *go = findExp1(result, "goto"),
                      *xt = findExp1(result, "xtrack"), *tr = findExp1(result, "track");
    if (!(ng && go && xt && tr))
        return "Not every run of experiment 1 completed; see the tables for the failures.";
    std::ostringstream f;
    f << "**Limits.** The dynamic controllers keep to them: goto peaks at "
      << c.say("exp1.goto.peak_v", go->peak_v) << " m/s and track at "
      << c.say("exp1.track.peak_v", tr->peak_v)
      << " m/s for vmax = " << c.say("param.vmax", limits.vmax) << " m/s, and goto stays within "
      << c.say("exp1.goto.line_mm", go->max_line_distance * 1000, "%.3g")
      << " mm of the straight line A-B. The non-dynamic ngoto ignores the arm's inertia: its "
         "speed reaches "
      << c.say("exp1.ngoto.peak_v", ng->peak_v) << " m/s ("
      << c.percent("exp1.ngoto.over_vmax", ng->peak_v / limits.vmax - 1)
      << " over vmax) and it strays up to "
      << c.say("exp1.ngoto.line_mm", ng->max_line_distance * 1000, "%.3g")
      << " mm from the line. xtrack moves in joint space (it runs jtrack's law on the IK of B): "
         "its tip leaves the line by up to "
      << c.say("exp1.xtrack.line_mm", xt->max_line_distance * 1000, "%.3g")
      << " mm, at a peak speed of " << c.say("exp1.xtrack.peak_v", xt->peak_v) << " m/s.";
    return f.str();
}

std::string trackingFindings(const StudyResult& result, Claims& c, bool own_laws) {
    const Exp1Metrics *nt = findExp1(result, "ntrack"), *tr = findExp1(result, "track"),
                      *ntf = findExp1(result, "ntrack + feed-forward"),
                      *trf = findExp1(result, "track + feed-forward");
    if (!(nt && tr && ntf && trf))
        return "Not every spline run of experiment 1 completed; see the tables.";
    const double decoupling = nt->rms_error / tr->rms_error;
    if (own_laws) {  // laws of one's own: no feed-forward, no plan to predict from
        std::ostringstream f;
        f << "**Tracking.** Over the spline, track's RMS error is "
          << c.say("exp1.track.rms_mm", tr->rms_error * 1000, "%.3g") << " mm and ntrack's "
          << c.say("exp1.ntrack.rms_mm", nt->rms_error * 1000, "%.3g") << " mm, "
          << c.say("exp1.ratio.decoupling", decoupling, "%.3g")
          << " times larger: what Λ, μ and p (the inertia decoupling) buy at equal gains.";
        return f.str();
    }
    const double feedforward = tr->rms_error / trf->rms_error;
    const double both = nt->rms_error / trf->rms_error;
    std::ostringstream f;
    f << "**Tracking, and what makes the difference.** Both spline controllers run the "
         "assignment's law, F = −kp E⁺(x − x_d) − kv(v − E⁺ẋ_d), without the desired "
         "acceleration. Over the spline, track's RMS error is "
      << c.say("exp1.track.rms_mm", tr->rms_error * 1000, "%.3g") << " mm and ntrack's "
      << c.say("exp1.ntrack.rms_mm", nt->rms_error * 1000, "%.3g") << " mm, "
      << c.say("exp1.ratio.decoupling", decoupling, "%.3g")
      << " times larger: that is what Λ, μ and p (the inertia decoupling) buy at equal gains. "
         "track's own error is the decoupled loop's lag behind the spline's acceleration: "
         "ë + kv ė + kp e = −a_d predicts "
      << c.say("exp1.track.predicted_rms_mm", result.track_predicted_rms * 1000, "%.3g")
      << " mm. With osclab's feed-forward (`feedforward on`, F + a_d) track's error falls to "
      << c.say("exp1.track_ff.rms_mm", trf->rms_error * 1000, "%.3g") << " mm ("
      << c.say("exp1.ratio.feedforward", feedforward, "%.3g") << " times less) and ntrack's to "
      << c.say("exp1.ntrack_ff.rms_mm", ntf->rms_error * 1000, "%.3g")
      << " mm. Between ntrack without feed-forward and track with it the errors differ "
      << c.say("exp1.ratio.both", both, "%.3g")
      << " times, the product of the two: in orders of magnitude, the decoupling is "
      << c.percent("exp1.share.decoupling", std::log(decoupling) / std::log(both))
      << " of that gap and the feed-forward "
      << c.percent("exp1.share.feedforward", std::log(feedforward) / std::log(both)) << ".";
    return f.str();
}

std::string timeAndEnergyFindings(const StudyResult& result, Claims& c) {
    std::vector<const Exp1Metrics*> five;
    for (std::size_t k = 0; k < kAssignmentControllers; ++k) {
        const Exp1Metrics* m = findExp1(result, exp1Runs()[k].label);
        if (!m) return "";
        five.push_back(m);
    }
    std::ostringstream f;
    f << "**Times and energy.** Times to reach B for good (within "
      << c.say("def.reach_mm", kReachMm) << " mm and " << c.say("def.reach_rad", kReachRad)
      << " rad):";
    for (const Exp1Metrics* m : five)
        f << " " << m->controller << " "
          << c.say("exp1." + m->controller + ".time_to_reach", m->time_to_reach) << " s"
          << (m == five.back() ? "." : ",");
    f << " The arm descends from A to B, so the actuators absorb energy: their net work is";
    double residual = 0;
    for (const Exp1Metrics* m : five) {
        f << " " << c.say("exp1." + m->controller + ".net_work", m->net_work) << " J ("
          << m->controller << ")" << (m == five.back() ? "" : ",");
        residual = std::max(residual, m->energy_residual);
    }
    const Exp1Metrics* go = five[1];
    f << "; goto's is " << c.say("exp1.goto.positive_work", go->positive_work) << " J positive and "
      << c.say("exp1.goto.negative_work", go->negative_work)
      << " J negative. Friction is off (friction work "
      << c.say("exp1.goto.friction_work", go->friction_work)
      << " J), and the energy balance closes to " << c.say("exp1.max_residual", residual, "%.2g")
      << " J in every run.";
    return f.str();
}

// Which controllers' torques exceed the actuators' limits, and by how much.
std::string torqueFindings(const StudyResult& result, const std::vector<double>& limits,
                           Claims& c) {
    std::ostringstream f;
    f << "Against the kit's actuator torque limits (";
    for (std::size_t j = 0; j < limits.size(); ++j)
        f << (j ? ", " : "") << c.say("param.torque_limit." + std::to_string(j + 1), limits[j]);
    f << " N m; not enforced in these runs, `torqlim on` clamps them):";
    int over = 0, runs = 0;
    for (const Exp1Metrics& m : result.exp1) {
        if (!m.ok) continue;
        ++runs;
        double worst = 0;
        std::size_t joint = 0;
        for (std::size_t j = 0; j < limits.size() && j < m.peak_joint_torque.size(); ++j) {
            if (m.peak_joint_torque[j] / limits[j] > worst) {
                worst = m.peak_joint_torque[j] / limits[j];
                joint = j;
            }
        }
        over += worst > 1;
        const std::string id = "exp1." + m.controller + ".worst_torque";
        f << " " << m.controller << " peaks at " << c.percent(id + "_percent", worst)
          << " of joint " << c.count(id + "_joint", static_cast<long>(joint + 1)) << "'s limit ("
          << c.say(id + "_Nm", m.peak_joint_torque[joint], "%.3g") << " N m);";
    }
    f << " " << c.count("exp1.torque.over", over) << " of " << c.count("exp1.torque.runs", runs)
      << " runs command more than an actuator can deliver.";
    return f.str();
}

// What saturation does: which runs reach a limit, for how long, and what changes.
std::string saturationFindings(const StudyResult& result, Claims& c) {
    std::ostringstream f;
    f << "The same runs with the actuators saturating (`torqlim on`, the shell's default, as the "
         "real arm's amplifiers do; the runs above have ideal actuators):";
    int limited = 0;
    for (std::size_t k = 0; k < result.exp1_saturated.size() && k < result.exp1.size(); ++k) {
        const Exp1Metrics &a = result.exp1[k], &b = result.exp1_saturated[k];
        if (!a.ok || !b.ok || result.time_at_limit[k] <= 0) continue;
        ++limited;
        const std::string id = "sat." + a.controller;
        f << " " << a.controller << " is at a limit for "
          << c.say(id + ".time_at_limit", result.time_at_limit[k], "%.3g") << " s; it reaches B in "
          << c.say(id + ".time_to_reach", b.time_to_reach) << " s (ideal "
          << c.say("exp1." + a.controller + ".time_to_reach", a.time_to_reach) << " s), peaks at "
          << c.say(id + ".peak_v", b.peak_v) << " m/s (ideal "
          << c.say("exp1." + a.controller + ".peak_v", a.peak_v) << ") and strays "
          << c.say(id + ".line_mm", b.max_line_distance * 1000, "%.3g")
          << " mm from the line (ideal "
          << c.say("exp1." + a.controller + ".line_mm", a.max_line_distance * 1000, "%.3g")
          << " mm).";
    }
    if (limited == 0) f << " no run reaches a torque limit.";
    f << " The others never command more than their actuators deliver, so saturation does not "
         "change them.";
    return f.str();
}

std::string findings2(const StudyResult& result, const MotionLimits& limits, Claims& c) {
    if (!(result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)) {
        return "Not every run of experiment 2 completed; see the table for the failures.";
    }
    const Exp2Metrics &q = result.exp2[0], &e = result.exp2[1];
    const HalfTurn& h = result.half_turn;
    const double deg = 180 / M_PI;
    std::ostringstream f;
    if (!h.planned) {  // a law of one's own: the plan is its own, not in the sidecar
        f << "**Experiment 2.** The quaternion run's tip turns through "
          << c.say("exp2.quaternion.angle_deg", q.angle_travelled * deg)
          << " deg and the Euler run's through "
          << c.say("exp2.euler.angle_deg", e.angle_travelled * deg)
          << " deg. Their laws are their own: the sidecars record no planned spline, so the "
             "planned durations and what decided the half-turn are not known here.";
        return f.str();
    }
    f << "**What decides the half-turn.** Both runs go from the same start to the same goal, "
      << c.say("exp2.geodesic_deg", q.geodesic * deg)
      << " deg apart: a half-turn. For the values typed (`setx .58 .1501 .43 .71 0 .71 0`, "
         "`track .41 -.02 .43 .5 .5 -.5 .5`) the product q_f·q_i is exactly zero; the run's "
         "start quaternion, computed from the arm's rotation at `setq 0 0 0 0 90 0`, gives "
         "q_f·q_i = "
      << c.say("exp2.q_dot", h.q_dot, "%.2g")
      << ", a rounding residue. The assignment's step 2 negates q_f when q_f·q_i < 0: here it "
      << (h.negated ? "does" : "does not") << ", so the slerp turns about u = ("
      << c.say("exp2.axis.x", h.axis.x(), "%.3f") << ", "
      << c.say("exp2.axis.y", h.axis.y(), "%.3f") << ", "
      << c.say("exp2.axis.z", h.axis.z(), "%.3f") << ") in the base frame, the axis of "
      << (h.negated ? "−q_f" : "q_f") << " as typed. ";
    if (h.other_sign_rows >= 0) {
        f << "The residue's sign, not the sign typed, decides: typing −q_f instead "
             "(`track .41 -.02 .43 -.5 -.5 .5 -.5`) gives a desired orientation that differs "
             "from this run's in "
          << c.count("exp2.other_sign_rows", h.other_sign_rows) << " of "
          << c.count("exp2.rows", h.rows)
          << " rows of the gather files, since the rule negates whichever goal has the negative "
             "product. ";
    }
    if (std::isfinite(h.tie_typed)) {
        f << "Under osclab's `tie typed`, which keeps the typed sign within "
          << c.say("def.tie_threshold", -tieThreshold(TieRule::Typed), "%.0e")
          << " of a half-turn, the same typed goal "
          << (h.tie_typed > 1 ? "takes the other geodesic, about −u" : "takes this geodesic too")
          << " (the two desired paths are up to "
          << c.say("exp2.tie_typed_deg", h.tie_typed * deg, "%.4g") << " deg apart). ";
    }
    f << "The Euler run interpolates (φ, θ, ψ) linearly from the start's angles to the goal's as "
         "typed (`track .41 -.02 .43 -90 90 -180`: ψ goes to −180°, not to +180°): its rotation "
         "axis wanders, and the tip turns through "
      << c.say("exp2.euler.angle_deg", e.angle_travelled * deg) << " deg in all, "
      << c.say("exp2.euler.angle_ratio", e.angle_travelled / q.angle_travelled, "%.3g")
      << " times the quaternion run's "
      << c.say("exp2.quaternion.angle_deg", q.angle_travelled * deg)
      << " deg. At equal times the Euler tip is up to "
      << c.say("exp2.to_taken_deg", h.to_taken * deg) << " deg from the geodesic the slerp takes "
      << "and up to " << c.say("exp2.to_other_deg", h.to_other * deg)
      << " deg from the other (figure exp2_geodesics). Durations, planned by the assignment's "
         "rule `t_f >= 1.5 |E+(theta_0)(theta_f - theta_0)| / wmax`: "
      << c.say("exp2.quaternion.duration", q.duration) << " s for the slerp, whose chord "
      << "E⁺(q_0)(q_f − q_0) is shorter than its arc, so its planned |ω| peaks at "
      << c.say("exp2.quaternion.planned_peak_w", q.planned_peak_w) << " rad/s, "
      << c.say("exp2.quaternion.over_wmax", q.planned_peak_w / limits.wmax, "%.3g")
      << " times ω_max; " << c.say("exp2.euler.duration", e.duration)
      << " s for the Euler run (planned peak "
      << c.say("exp2.euler.planned_peak_w", e.planned_peak_w)
      << " rad/s). osclab's exact rule (`spline exact`) would plan the slerp in "
      << c.say("exp2.exact_duration", h.exact_duration)
      << " s, bounding |ω| by ω_max along the whole path. The start's y, `.1501` m, is the kit "
         "model's at that configuration (`osclab inspect --deg --q 0 0 0 0 90 0`; the "
         "assignment's `0.135` is another arm's, and its text says to match the model).";
    return f.str();
}

}  // namespace

void narrate(const Lab4Setup& s, StudyResult& result, const std::vector<Table>& exp1_tables,
             const Table& torques, const Table& saturation, const Table& t2) {
    Report report("Lab 4: operational-space control of the PUMA 560");
    Claims claims;
    std::vector<fs::path> runs;
    for (const RunSpec& r : exp1Runs()) runs.push_back(gatherOf(s, r));
    for (std::size_t k = 0; k < kAssignmentControllers; ++k)
        runs.push_back(gatherOf(s, exp1Runs()[k], "torqlim"));
    for (const RunSpec* r : {&kQuaternion, &kEuler, &kOtherSign, &kTieTyped})
        runs.push_back(gatherOf(s, *r));
    if (!s.controllers.empty()) {
        std::string names;
        for (const std::string& c : s.controllers) names += (names.empty() ? "`" : ", `") + c + "`";
        report.paragraph(
            "**Whose laws.** Every run loaded the controllers of " + names +
            (s.replace
                 ? ", whose laws ran in place of the built-in laws they name (`--replace`): "
                   "the rows named ngoto, goto, ntrack and track are theirs (each run's "
                   "sidecar and `status` say so). osclab's options do not reach a law of "
                   "one's own: the \"+ feed-forward\" rows run the same laws as the rows "
                   "without it. A law of one's own records no planned spline: the tracking "
                   "table's window for track and ntrack is the time each run's own desired "
                   "path moves."
                 : ", beside the built-in laws (no `--replace`): the rows are the built-ins'."));
    }
    report.paragraph(
        "The assignment's two experiments on the kit model with its motor inertia, run through "
        "the scripts in `data/experiments/` (every setting they rely on is in "
        "`lab4/settings.osc`; gather files and their sidecars in `runs/`; any of them can be "
        "run again with `osclab rerun FILE.csv.json`). The laws and rules are the assignment's: "
        "osclab's options appear only where a run is named for them. The parameters, read from "
        "the runs' sidecars:");
    report.table(study::parametersTable(
        runs, {{"runs with osclab's feed-forward", "ntrack + feed-forward, track + feed-forward",
                "osclab's option, to attribute the gap (experiment 1)"},
               {"runs with saturating actuators", "runs/torqlim/ (torqlim on)",
                "the saturation table (experiment 1)"},
               {"runs under osclab's tie rule", "runs/half_turn/exp2_quaternion.csv (tie typed)",
                "to show what decides the half-turn (experiment 2)"}}));
    report.heading(
        "Experiment 1: A = (.4, .2, .7, .8, 0, .6, 0) to B = (.9, -.2, -.1, .5, .5, "
        ".5, .5)");
    report.paragraph(limitFindings(result, s.limits, claims));
    report.paragraph(trackingFindings(result, claims, s.replace && !s.controllers.empty()));
    report.paragraph(timeAndEnergyFindings(result, claims));
    std::vector<fs::path> exp1_files;
    std::vector<std::string> exp1_labels;
    for (std::size_t k = 0; k < exp1Runs().size(); ++k) {
        exp1_files.push_back(gatherOf(s, exp1Runs()[k]));
        exp1_labels.push_back(k < result.exp1.size() ? shownLabel(result.exp1[k])
                                                     : exp1Runs()[k].label);
    }
    report.view(study::gatherView(
        "exp1", "Experiment 1 in 3-D: the five controllers and the feed-forward pair, A to B",
        s.model, exp1_files, exp1_labels, view::Layout::SideBySide, false, exp1Colors()));
    report.figures(
        s.dirs.plots, "plots",
        {"exp1_path_xz", "exp1_speed", "exp1_accel", "exp1_omega", "exp1_tracking_error"});
    report.paragraph("**Motion.**");
    report.table(exp1_tables[0]);
    report.paragraph(
        "**Tracking.** The RMS tracking error is taken over the planned spline "
        "(from its start to its planned end), the distance to B over the whole run.");
    report.table(exp1_tables[1]);
    report.paragraph("**Energy.**");
    report.table(exp1_tables[2]);
    report.paragraph(torqueFindings(result, s.torque_limits, claims));
    report.table(torques);
    report.paragraph(saturationFindings(result, claims));
    report.table(saturation);
    report.heading("Experiment 2: the same motion in two notations");
    report.paragraph(findings2(result, s.limits, claims));
    report.view(study::gatherView(
        "exp2", "Experiment 2 in 3-D: quaternion (slerp) against Euler angles, overlaid", s.model,
        {gatherOf(s, kQuaternion), gatherOf(s, kEuler)}, {"quaternion", "Euler Z-Y-Z"},
        view::Layout::Overlay, /*tool_axes=*/true));
    report.figures(s.dirs.plots, "plots",
                   {"exp2_omega", "exp2_angle", "exp2_geodesics", "exp2_approach", "exp2_path"});
    report.table(t2);
    if (result.exp2.size() == 2 && result.exp2[0].ok && result.exp2[1].ok)
        report.table(geodesicTable(result));
    report.write(s.dirs.out);
    writeFile(s.dirs.out / "claims.json", claims.json());
    result.report_md = (s.dirs.out / "report.md").string();
    result.report_html = (s.dirs.out / "report.html").string();
    result.claims_json = (s.dirs.out / "claims.json").string();
}

}  // namespace osclab::lab4
