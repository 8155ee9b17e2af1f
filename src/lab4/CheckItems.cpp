// The items of `osclab check lab4` (lab4/CheckItems.h): each run on the kit PUMA under the
// lab's settings (data/experiments/lab4/settings.osc), the student's laws beside the reference
// laws on the same plant, every value measured from the recorded runs.
#include "lab4/CheckItems.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "control/Controllers.h"
#include "control/PoseLaws.h"
#include "control/UserControllers.h"
#include "io/Text.h"
#include "lab4/RemoteKit.h"
#include "model/ChainStructure.h"
#include "model/ModelFile.h"
#include "model/OpSpaceData.h"
#include "model/Singularity.h"
#include "session/Recorder.h"
#include "session/Session.h"
#include "shell/Shell.h"
#include "simulation/Simulation.h"

namespace osclab::lab4 {

namespace {

namespace fs = std::filesystem;

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;

// ---- the items ----------------------------------------------------------------------------------

const std::vector<ItemInfo> kItems = {
    {"opdynamics.regular",
     "OpDynamics(F): Gamma = J^T (Lambda F + mu + p) (relative error at seeded random states)"},
    {"opdynamics.wrist",
     "OpDynamics(F) reverts to Gamma = J^T F + G where g_singularities is set: the wrist"},
    {"opdynamics.elbow", "... the elbow (the arm stretched)"},
    {"opdynamics.head", "... the head (the wrist centre over the base axis)"},
    {"nhold", "nhold: the pose held (drift under 1 mm, 0.01 rad 2 s after a push); J^T F + G"},
    {"hold", "hold: the pose held (drift under 1 mm, 0.01 rad 2 s after a push); OpDynamics"},
    {"ngoto", "ngoto: v < vmax and w < wmax, the goal reached (its straying reported)"},
    {"goto", "goto: v < vmax and w < wmax, the goal reached, a straight line (within 1 mm)"},
    {"ntrack", "ntrack: v < vmax, a < amax, w < wmax, the goal reached, the spline's duration"},
    {"track", "track: v < vmax, a < amax, w < wmax, the goal reached, the spline's duration"},
    {"track.quaternion",
     "track, quaternions: the slerp takes the short way (q_f . q_i >= 0, the handout's step 2)"},
    {"track.euler", "track, Euler angles: the straight line in the angles (experiment 2)"},
};

// The handout's poses (experiment 1) and the arm's configuration at the first.
constexpr const char* kSetq1 = "setq 10.8 -32.2 23.5 -10.5 82.3 -1.6";
const std::vector<double> kPoseA = {0.4, 0.2, 0.7, 0.8, 0, 0.6, 0};
const std::vector<double> kPoseB = {0.9, -0.2, -0.1, 0.5, 0.5, 0.5, 0.5};

constexpr double kRate = 1000;        // Hz: every servo tick recorded
constexpr double kLimitSlack = 0.01;  // 1 %: the handout's limits' tolerance

std::string num(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

std::string shown(double v, int digits = 4) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    return s.str();
}

std::string poseText(const std::vector<double>& x) {
    std::string s;
    for (double v : x) s += (s.empty() ? "" : " ") + num(v);
    return s;
}

std::string settingsLine() { return "load " + dataDirectory() + "/experiments/lab4/settings.osc"; }

// ---- a recorded run ----

struct Motion {
    std::string error;  // how the run ended early (the student's exception, a divergence), or ""
    VectorXd t;
    MatrixXd p, quat, v, w, a, p_d, q, dq;  // rows: samples
    double t0 = 0;                          // when the command started
};

MatrixXd columns(const Recorder& r, const std::vector<std::string>& names) {
    MatrixXd m(r.rowCount(), static_cast<Eigen::Index>(names.size()));
    for (std::size_t k = 0; k < names.size(); ++k)
        m.col(static_cast<Eigen::Index>(k)) = r.column(names[k]);
    return m;
}

std::vector<std::string> indexed(const std::string& stem, int n) {
    std::vector<std::string> v;
    for (int i = 1; i <= n; ++i) v.push_back(stem + std::to_string(i));
    return v;
}

struct RunSpec {
    std::vector<std::string> setup;  // after the lab's settings
    std::string command;
    double seconds = 3;
    double push_at = -1;  // s after the command: a push at the tip (hold's disturbance)
    Eigen::Matrix<double, 6, 1> push = Eigen::Matrix<double, 6, 1>::Zero();  // N s, N m s
};

// The student's controllers in `s`, in place of the lab's laws of their names: served by the
// item's confined child.
void registerKit(Session& s, KitServer& kit) {
    for (ControllerDeclaration& d : kit.declarations()) s.addController(std::move(d), true);
}

// Runs `spec` on a fresh shell: the student's laws in place of the lab's (kit given), else the
// reference laws.
Motion runMotion(const RobotModel& model, KitServer* kit, const RunSpec& spec,
                 const std::string& dir) {
    Motion m;
    std::ostringstream out, notes;
    Shell shell(model, out, dir);
    shell.setNotes(notes);
    if (kit != nullptr) registerKit(shell.session(), *kit);
    shell.execute(settingsLine());
    for (const std::string& line : spec.setup) shell.execute(line);
    Recorder rec(shell.session(), kRate);
    shell.session().attach(rec);
    m.t0 = shell.session().time();
    try {
        shell.execute(spec.command);
        if (spec.push_at >= 0) {
            shell.session().run(spec.push_at);
            shell.simulation().applyTipImpulse(spec.push);
            shell.session().run(spec.seconds - spec.push_at);
        } else {
            shell.session().run(spec.seconds);
        }
    } catch (const std::exception& e) {
        m.error = io::printable(e.what());
    }
    shell.session().detach(rec);
    const int n = shell.session().dof();
    m.t = rec.column("t");
    m.p = columns(rec, {"x", "y", "z"});
    m.quat = columns(rec, {"qw", "qx", "qy", "qz"});
    m.v = columns(rec, {"vx", "vy", "vz"});
    m.w = columns(rec, {"wx", "wy", "wz"});
    m.a = columns(rec, {"ax", "ay", "az"});
    m.p_d = columns(rec, {"xd", "yd", "zd"});
    m.q = columns(rec, indexed("q", n));
    m.dq = columns(rec, indexed("dq", n));
    return m;
}

// The peak of a column triple's norm after the command's first tick: the first row is the
// state when the command starts, its acceleration still the previous mode's (float: gravity).
double peakNorm(const MatrixXd& m) {
    return m.rows() > 2 ? m.bottomRows(m.rows() - 2).rowwise().norm().maxCoeff() : 0.0;
}

Matrix3d rotationOf(const Vector4d& q) {
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

double angleBetween(const Vector4d& a, const Vector4d& b) {
    const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
    return 2 * std::acos(d);
}

// ---- pose pairs ----

struct PosePair {
    std::string name;
    std::string setq;          // the start's joints (a setq line)
    std::vector<double> from;  // quaternion poses [p; w x y z]
    std::vector<double> to;
};

std::vector<double> poseAt(const RobotModel& model, const VectorXd& q) {
    const ChainStructure arm(model);
    OpSpaceData d(arm);
    computeKinematics(arm, q, d);
    const Eigen::Quaterniond r(d.R_WT);
    Vector4d w(r.w(), r.x(), r.y(), r.z());
    if (w[0] < 0) w = -w;
    return {d.p_WT.x(), d.p_WT.y(), d.p_WT.z(), w[0], w[1], w[2], w[3]};
}

bool regularAt(const RobotModel& model, const VectorXd& q, double margin) {
    const ChainStructure arm(model);
    OpSpaceData d(arm);
    computeOperationalSpace(arm, q, VectorXd::Zero(q.size()), d);
    const SingularityReport r = computeSingularities(d);
    return r.wrist > margin && r.elbow > margin && r.head > margin;
}

std::string setqOf(const VectorXd& q) {
    std::string s = "setq";
    for (int i = 0; i < q.size(); ++i) s += " " + num(q[i] * 180 / M_PI);
    return s;
}

// Seeded pairs in the PUMA's comfortable workspace: both ends and the straight line between
// them away from the singularities (measures above 0.3), 0.15 to 0.5 m apart, turning by less
// than 60 degrees.
std::vector<PosePair> randomPairs(const RobotModel& model, std::uint64_t seed, int count) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const VectorXd centre = (VectorXd(6) << 0.2, -0.6, 0.5, 0.0, 1.2, 0.0).finished();
    const VectorXd spread = (VectorXd(6) << 0.6, 0.35, 0.35, 0.6, 0.4, 0.6).finished();
    std::vector<PosePair> pairs;
    for (int attempt = 0; attempt < 20000 && static_cast<int>(pairs.size()) < count; ++attempt) {
        VectorXd qa(6), qb(6);
        for (int i = 0; i < 6; ++i) {
            qa[i] = centre[i] + spread[i] * u(rng);
            qb[i] = centre[i] + spread[i] * u(rng);
        }
        bool ok = true;
        for (double s = 0; s <= 1.0 && ok; s += 0.125)
            ok = regularAt(model, qa + s * (qb - qa), 0.3);
        if (!ok) continue;
        const std::vector<double> a = poseAt(model, qa), b = poseAt(model, qb);
        const double dist = (Vector3d(a[0], a[1], a[2]) - Vector3d(b[0], b[1], b[2])).norm();
        const double turn =
            angleBetween(Vector4d(a[3], a[4], a[5], a[6]), Vector4d(b[3], b[4], b[5], b[6]));
        if (dist < 0.15 || dist > 0.5 || turn > M_PI / 3) continue;
        pairs.push_back({"random " + std::to_string(pairs.size() + 1), setqOf(qa), a, b});
    }
    return pairs;
}

// An instructor's pairs: one per line, 14 numbers (from, to: quaternion poses), '#' comments.
std::vector<PosePair> hiddenPairs(const RobotModel& model, const std::string& path) {
    std::vector<PosePair> pairs;
    if (path.empty()) return pairs;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::vector<double> v;
        for (double x; words >> x;) v.push_back(x);
        if (v.empty()) continue;
        if (v.size() != 14) continue;  // the parent checked the file; a bad line is skipped
        PosePair p;
        p.name = "hidden " + std::to_string(pairs.size() + 1);
        p.setq = kSetq1;  // from the handout's branch of the arm, then setx to the start
        p.from.assign(v.begin(), v.begin() + 7);
        p.to.assign(v.begin() + 7, v.end());
        pairs.push_back(p);
    }
    (void)model;
    return pairs;
}

std::vector<PosePair> motionPairs(const RobotModel& model, const ItemContext& c) {
    std::vector<PosePair> pairs = {{"handout", kSetq1, kPoseA, kPoseB}};
    for (const PosePair& p : randomPairs(model, c.seed, c.pairs)) pairs.push_back(p);
    for (const PosePair& p : hiddenPairs(model, c.hidden)) pairs.push_back(p);
    return pairs;
}

std::vector<std::string> startAt(const PosePair& p) {
    std::vector<std::string> lines = {"orientation quaternion"};
    if (!p.setq.empty()) lines.push_back(p.setq);
    lines.push_back("setx " + poseText(p.from));
    return lines;
}

// ---- the model quantities at a state, as a servo tick gives them ----

struct State {
    explicit State(const RobotModel& model) : arm(model), data(arm) {}
    ChainStructure arm;
    OpSpaceData data;
    SingularityReport report;
    VectorXd q;
    void at(const VectorXd& q_, const VectorXd& dq, double sbound) {
        q = q_;
        computeOperationalSpace(arm, q, dq, data);
        report = computeSingularityFlags(data, sbound);
    }
};

// The student's `opdynamics` controller's torques at the state, with F.
VectorXd studentOpDynamics(const Session& s, const State& st, const ControllerParameters& par,
                           const OpDynamicsPolicy& policy, const Vector6d& F) {
    const ControlInput in{0.0, st.data, st.q, st.report};
    const ControllerInputView view(in, par, &policy, ControllerInputView::Given::Flags);
    std::vector<double> numbers(F.data(), F.data() + 6);
    const ControllerStart start{view,       par,     OperationalVector(),
                                VectorXd(), numbers, view.pose(nullptr)};
    const auto controller = s.controllerDeclaration("opdynamics").make(start);
    ControllerOutput out;
    out.tau = VectorXd::Zero(st.q.size());
    controller->torques(view, out);
    if (out.tau.size() != st.q.size())
        throw std::runtime_error("OpDynamics gave " + std::to_string(out.tau.size()) + " torques");
    return out.tau;
}

double relative(const VectorXd& a, const VectorXd& ref) {
    if (!a.allFinite()) return INFINITY;
    return (a - ref).norm() / std::max(ref.norm(), 1e-12);
}

// ---- the items ----

ItemResult opDynamicsItem(const std::string& which, const ItemContext& c) {
    ItemResult r;
    r.unit = "relative";
    r.tolerance = 1e-9;
    const RobotModel model = loadModelFile(defaultModelPath());
    Session s(model);
    registerKit(s, *c.server);
    const ControllerParameters par = publicParameters(s.parameters());
    const LabFallbackPolicy policy;
    State st(model);
    std::mt19937_64 rng(c.seed * 7919 + std::hash<std::string>{}(which));
    std::uniform_real_distribution<double> u(-1, 1);
    const int wanted = which == "regular" ? 200 : 20;
    int done = 0, flagged = 0;
    double worst = 0;
    for (int attempt = 0; attempt < 100 * wanted && done < wanted; ++attempt) {
        VectorXd q(6), dq(6);
        for (int i = 0; i < 6; ++i) {
            q[i] = M_PI * u(rng) * (i == 1 || i == 2 ? 0.6 : 1.0);
            dq[i] = u(rng);
        }
        if (which == "wrist") q[4] = 0;
        if (which == "elbow" || which == "head") {
            // the joint whose scan reaches the singularity: q3 stretches the arm, q2 puts the
            // wrist centre over the base axis
            const int j = which == "elbow" ? 2 : 1;
            double best = INFINITY, at = q[j];
            for (int k = 0; k <= 7200; ++k) {
                VectorXd x = q;
                x[j] = -M_PI + 2 * M_PI * k / 7200;
                st.at(x, dq, par.sbound);
                const SingularityReport full = computeSingularities(st.data, par.sbound);
                const double m = which == "elbow" ? full.elbow : full.head;
                if (m < best) best = m, at = x[j];
            }
            q[j] = at;
        }
        st.at(q, dq, par.sbound);
        const SingularityReport full = computeSingularities(st.data, par.sbound);
        const bool want_singular = which != "regular";
        if (st.report.singular() != want_singular) continue;
        if (which == "wrist" && !full.wrist_lock) continue;
        if (which == "elbow" && !full.elbow_lock) continue;
        if (which == "head" && !full.head_lock) continue;
        Vector6d F;
        for (int i = 0; i < 6; ++i) F[i] = 20 * u(rng);
        const OpSpaceData& d = st.data;
        const VectorXd ref = want_singular
                                 ? VectorXd(d.J.transpose() * F + d.G)
                                 : VectorXd(d.J.transpose() * (d.Lambda * F + d.mu + d.p));
        const VectorXd tau = studentOpDynamics(s, st, par, policy, F);
        worst = std::max(worst, relative(tau, ref));
        flagged += st.report.singular();
        ++done;
    }
    if (done == 0)
        throw std::runtime_error("no " + which + " state found (seed " + std::to_string(c.seed) +
                                 ")");
    r.measured = worst;
    r.passed = worst <= r.tolerance;
    r.detail =
        std::to_string(done) + " seeded states" +
        (which == "regular" ? std::string(" (none singular)") : ", g_singularities set at each") +
        ": the largest |Gamma - Gamma_ref| / |Gamma_ref| is " + shown(worst, 3) +
        (which == "regular" ? " against J^T(Lambda F + mu + p)" : " against J^T F + G");
    return r;
}

// hold, nhold: held at the handout's pose A through a push at the tip.
ItemResult holdItem(bool dynamic, const ItemContext& c) {
    ItemResult r;
    const RobotModel model = loadModelFile(defaultModelPath());
    RunSpec spec;
    spec.setup = {"orientation quaternion", kSetq1, "setx " + poseText(kPoseA)};
    spec.command = dynamic ? "hold" : "nhold";
    spec.seconds = 2.2;
    spec.push_at = 0.2;
    spec.push << 0.2, -0.15, 0.15, 0.01, 0.01, -0.01;
    const Motion mine = runMotion(model, c.server, spec, c.out);
    const Motion ref = runMotion(model, nullptr, spec, c.out);
    r.unit = "mm";
    r.tolerance = 1.0;
    if (!mine.error.empty()) {
        r.detail = "the run ended: " + mine.error;
        r.measured = INFINITY;
        return r;
    }
    const Eigen::Index last = mine.t.size() - 1;
    const double drift = (mine.p.row(last) - mine.p.row(0)).norm() * 1000;
    const double turn = angleBetween(mine.quat.row(last), mine.quat.row(0));
    const double moved = (mine.p.rowwise() - mine.p.row(0)).rowwise().norm().maxCoeff() * 1000;
    const Eigen::Index rl = ref.t.size() - 1;
    const double ref_drift = (ref.p.row(rl) - ref.p.row(0)).norm() * 1000;
    // The law against the reference's at the run's own states (every 10th tick).
    const ControllerParameters par = [&] {  // the lab's settings' parameters
        std::ostringstream o;
        Shell sh(model, o, c.out);
        sh.execute(settingsLine());
        return publicParameters(sh.session().parameters());
    }();
    Session s(model);
    registerKit(s, *c.server);
    const LabFallbackPolicy policy;
    State st(model);
    st.at(mine.q.row(0).transpose(), mine.dq.row(0).transpose(), par.sbound);
    double worst_law = 0;
    {
        const ControlInput in0{0.0, st.data, st.q, st.report};
        const ControllerInputView v0(in0, par, &policy, ControllerInputView::Given::Flags);
        const OperationalVector x0 = v0.pose(nullptr);
        const ControllerStart start{v0, par, OperationalVector(), VectorXd(), {}, x0};
        const auto student = s.controllerDeclaration(dynamic ? "hold" : "nhold").make(start);
        const OperationalHoldLaw reference(x0, dynamic, par.representation, par.operational);
        for (Eigen::Index k = 0; k <= last; k += 10) {
            st.at(mine.q.row(k).transpose(), mine.dq.row(k).transpose(), par.sbound);
            const ControlInput in{mine.t[k], st.data, st.q, st.report};
            const ControllerInputView view(in, par, &policy, ControllerInputView::Given::Flags);
            ControllerOutput a, b;
            a.tau = VectorXd::Zero(6);
            b.tau = VectorXd::Zero(6);
            student->torques(view, a);
            reference.torques(view, b);
            worst_law = std::max(worst_law, relative(a.tau, b.tau));
        }
    }
    r.measured = drift;
    const bool held = drift < 1.0 && turn < 0.01;
    const bool law = worst_law <= 1e-6;
    r.passed = held && law;
    r.lines.push_back("pushed (0.2, -0.15, 0.15) N s at 0.2 s: moved up to " + shown(moved, 3) +
                      " mm; 2 s later " + shown(drift, 3) + " mm and " + shown(turn, 3) +
                      " rad from the held pose (the reference's: " + shown(ref_drift, 3) + " mm)");
    r.lines.push_back("its torques against the reference law's at " +
                      std::to_string(last / 10 + 1) +
                      " of the run's states: largest relative "
                      "difference " +
                      shown(worst_law, 3) + " (tolerance 1e-06)");
    r.detail = held ? (law ? "held, and the law is the handout's"
                           : "held, but the torques are not the handout's law's")
                    : "not held: " + shown(drift, 3) + " mm, " + shown(turn, 3) + " rad";
    return r;
}

// The time after which the tip stays within `tol` m of `goal` (−1: never).
double timeToGoal(const Motion& m, const Vector3d& goal, double tol) {
    double t = -1;
    for (Eigen::Index k = m.t.size() - 1; k >= 0; --k) {
        if ((m.p.row(k).transpose() - goal).norm() > tol) break;
        t = m.t[k] - m.t0;
    }
    return t;
}

double segmentDistance(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
    const Vector3d d = b - a;
    const double s = std::clamp((x - a).dot(d) / std::max(d.squaredNorm(), 1e-30), 0.0, 1.0);
    return (x - (a + s * d)).norm();
}

struct Peaks {
    double v = 0, a = 0, w = 0;
};
Peaks peaksOf(const Motion& m) { return {peakNorm(m.v), peakNorm(m.a), peakNorm(m.w)}; }

// A spline run's duration (when the tip comes near the goal for good, against the reference's,
// whose spline has the handout's duration) and its RMS distance from the handout's spline (the
// reference run's desired path), appended to `line`; whether both are within their tolerances.
bool trackTimeAndPath(const Motion& mine, const Motion& ref, const Vector3d& b, double ref_p,
                      std::string& line) {
    bool ok = true;
    // the duration, as the plant shows it: when the tip comes near the goal for good (1
    // mm, or 1.5 x the reference's final distance), against the reference's, whose
    // spline has the handout's duration
    const double near = std::max(1.0, 1.5 * ref_p) / 1000;  // m
    const double tm = timeToGoal(mine, b, near), tr = timeToGoal(ref, b, near);
    const bool timed = tm >= 0 && tr >= 0 && std::abs(tm - tr) <= 0.05 + 0.02 * tr;
    ok = ok && timed;
    // the RMS distance from the handout's spline (the reference run's desired path)
    double sm = 0, sr = 0;
    const Eigen::Index rows = std::min(mine.t.size(), ref.t.size());
    for (Eigen::Index k = 0; k < rows; ++k) {
        sm += (mine.p.row(k) - ref.p_d.row(k)).squaredNorm();
        sr += (ref.p.row(k) - ref.p_d.row(k)).squaredNorm();
    }
    const double count = static_cast<double>(rows);
    const double rm = std::sqrt(sm / count) * 1000, rr = std::sqrt(sr / count) * 1000;
    const bool tracked = rm <= 1.25 * rr + 0.5;
    ok = ok && tracked;
    line += "; within " + shown(near * 1000, 3) + " mm of the goal for good after " + shown(tm) +
            " s (the reference " + shown(tr) + " s, tolerance 0.05 s + 2 %)";
    line += "; RMS from the handout's spline " + shown(rm, 3) + " mm (the reference " +
            shown(rr, 3) + " mm; tolerance 1.25 x + 0.5 mm)";
    return ok;
}

// The limits of lab4/settings.osc.
constexpr double kVmax = 0.3, kAmax = 1.0, kWmax = M_PI / 3;

// A pair's run: the motion's own time, then time to settle (the non-dynamic laws, without Λ,
// converge slowly, as the reference's do).
double motionSeconds(const std::string& law, const PosePair& pair) {
    const Vector3d a(pair.from[0], pair.from[1], pair.from[2]);
    const Vector3d b(pair.to[0], pair.to[1], pair.to[2]);
    const double turn =
        angleBetween(Vector4d(pair.from[3], pair.from[4], pair.from[5], pair.from[6]),
                     Vector4d(pair.to[3], pair.to[4], pair.to[5], pair.to[6]));
    const double dist = (b - a).norm();
    return std::max({1.5 * dist / kVmax, std::sqrt(6 * dist / kAmax), 1.5 * turn / kWmax,
                     dist / kVmax + turn / kWmax}) +
           (law[0] == 'n' ? 4.0 : 2.5);
}

// One pair judged: the student's run against the handout's rules and the reference's run.
struct PairVerdict {
    bool ok = false;
    std::string line;
    double final_p = 0, reach_p = 0;  // mm: the distance from the goal at the end, its bound
};

PairVerdict judgePair(const std::string& law, const PosePair& pair, const Motion& mine,
                      const Motion& ref) {
    const bool track = law == "track" || law == "ntrack";
    const Vector3d a(pair.from[0], pair.from[1], pair.from[2]);
    const Vector3d b(pair.to[0], pair.to[1], pair.to[2]);
    const Vector4d goal_q(pair.to[3], pair.to[4], pair.to[5], pair.to[6]);
    const Peaks pm = peaksOf(mine), pr = peaksOf(ref);
    // A limit holds when the peak is under it, or under the reference's own peak on the same
    // plant (the handout's rules overshoot a little where the tracking lags): 1 %.
    const auto within = [](double peak, double limit, double ref_peak) {
        return peak <= std::max(limit, ref_peak) * (1 + kLimitSlack);
    };
    PairVerdict v;
    const Eigen::Index last = mine.t.size() - 1;
    v.final_p = (mine.p.row(last).transpose() - b).norm() * 1000;
    const double final_r = angleBetween(mine.quat.row(last), goal_q);
    // The goal reached: within 1 mm and 0.01 rad, or as near as the reference comes on the same
    // plant in the same time (the non-dynamic laws converge slowly) and 10 % more.
    const Eigen::Index rl = ref.t.size() - 1;
    const double ref_p = ref.error.empty() ? (ref.p.row(rl).transpose() - b).norm() * 1000 : 0;
    const double ref_r = ref.error.empty() ? angleBetween(ref.quat.row(rl), goal_q) : 0;
    v.reach_p = std::max(1.0, 1.1 * ref_p + 0.1);
    const double reach_r = std::max(0.01, 1.1 * ref_r + 0.001);
    v.ok = within(pm.v, kVmax, pr.v) && within(pm.w, kWmax, pr.w) && v.final_p <= v.reach_p &&
           final_r <= reach_r;
    v.line = pair.name + ": peak v " + shown(pm.v) + " m/s (vmax " + shown(kVmax) +
             ", the reference " + shown(pr.v) + "), peak w " + shown(pm.w) + " rad/s (wmax " +
             shown(kWmax) + ", the reference " + shown(pr.w) + ")";
    if (track) {
        v.ok = v.ok && within(pm.a, kAmax, pr.a);
        v.line += ", peak a " + shown(pm.a) + " m/s^2 (amax " + shown(kAmax) + ", the reference " +
                  shown(pr.a) + ")";
    }
    v.line += "; at the end " + shown(v.final_p, 3) + " mm, " + shown(final_r, 3) +
              " rad from the goal (within " + shown(v.reach_p, 3) + " mm and " + shown(reach_r, 3) +
              " rad: 1 mm and 0.01 rad, or the reference's " + shown(ref_p, 3) + " mm + 10 %)";
    double deviation = 0;
    for (Eigen::Index k = 0; k <= last; ++k)
        deviation = std::max(deviation, segmentDistance(mine.p.row(k).transpose(), a, b));
    deviation *= 1000;
    if (law == "goto") {
        v.ok = v.ok && deviation <= 1.0;
        v.line += "; off the straight line by up to " + shown(deviation, 3) + " mm (1 mm)";
    } else if (law == "ngoto") {
        v.line += "; off the straight line by up to " + shown(deviation, 3) +
                  " mm (reported: the handout expects ngoto to stray)";
    }
    if (track) v.ok = trackTimeAndPath(mine, ref, b, ref_p, v.line) && v.ok;
    v.line += v.ok ? ": pass" : ": FAIL";
    return v;
}

// goto, ngoto, track, ntrack on every pair.
ItemResult motionItem(const std::string& law, const ItemContext& c) {
    ItemResult r;
    const RobotModel model = loadModelFile(defaultModelPath());
    std::vector<PosePair> pairs = motionPairs(model, c);
    if (law == "track" || law == "ntrack") {  // a short move, where amax sets the duration
        PosePair p = pairs.front();
        p.name = "short (amax binds)";
        p.to = kPoseA;
        p.to[0] += 0.04;
        p.to[1] -= 0.03;
        p.to[2] += 0.02;
        pairs.insert(pairs.begin() + 1, p);
    }
    r.unit = "mm";
    bool all = true;
    double worst_final = 0, worst_reach = 1;  // the pair nearest its bound on the goal
    for (const PosePair& pair : pairs) {
        RunSpec spec;
        spec.setup = startAt(pair);
        spec.command = law + " " + poseText(pair.to);
        spec.seconds = motionSeconds(law, pair);
        const Motion mine = runMotion(model, c.server, spec, c.out);
        const Motion ref = runMotion(model, nullptr, spec, c.out);
        if (!mine.error.empty()) {
            all = false;
            worst_final = INFINITY;
            r.lines.push_back(pair.name + ": the run ended: " + mine.error);
            continue;
        }
        const PairVerdict v = judgePair(law, pair, mine, ref);
        if (v.final_p / v.reach_p >= worst_final / worst_reach) {
            worst_final = v.final_p;
            worst_reach = v.reach_p;
        }
        all = all && v.ok;
        r.lines.push_back(v.line);
    }
    r.measured = worst_final;
    r.tolerance = worst_reach;
    r.passed = all;
    r.detail = std::to_string(pairs.size()) + " pose pairs (seed " + std::to_string(c.seed) +
               "): " + (all ? "every requirement met" : "a requirement failed (below)") +
               "; the final distance from the goal nearest its bound " + shown(worst_final, 3) +
               " mm (bound " + shown(worst_reach, 3) + " mm)";
    return r;
}

// track with q_f . q_i < 0: the handout's B with its quaternion negated (the same rotation).
ItemResult quaternionItem(const ItemContext& c) {
    ItemResult r;
    const RobotModel model = loadModelFile(defaultModelPath());
    std::vector<double> to = kPoseB;
    for (int i = 3; i < 7; ++i) to[static_cast<std::size_t>(i)] = -to[static_cast<std::size_t>(i)];
    RunSpec spec;
    spec.setup = startAt({"", kSetq1, kPoseA, to});
    spec.command = "track " + poseText(to);
    spec.seconds = 7.5;
    const Motion mine = runMotion(model, c.server, spec, c.out);
    r.unit = "rad";
    const double geodesic = angleBetween(Vector4d(kPoseA[3], kPoseA[4], kPoseA[5], kPoseA[6]),
                                         Vector4d(to[3], to[4], to[5], to[6]));
    r.tolerance = geodesic * 1.05 + 0.02;
    if (!mine.error.empty()) {
        r.measured = INFINITY;
        r.detail = "the run ended: " + mine.error;
        return r;
    }
    double turned = 0;  // ∫|ω| dt
    for (Eigen::Index k = 1; k < mine.t.size(); ++k)
        turned +=
            0.5 * (mine.w.row(k).norm() + mine.w.row(k - 1).norm()) * (mine.t[k] - mine.t[k - 1]);
    const Eigen::Index last = mine.t.size() - 1;
    const double final_r = angleBetween(mine.quat.row(last), Vector4d(to[3], to[4], to[5], to[6]));
    r.measured = turned;
    r.passed = turned <= r.tolerance && final_r < 0.01;
    r.detail = "to B with q_f negated (q_f . q_i = " +
               shown(Vector4d(kPoseA[3], kPoseA[4], kPoseA[5], kPoseA[6])
                         .dot(Vector4d(to[3], to[4], to[5], to[6])),
                     3) +
               "): the tip turned " + shown(turned) + " rad in all, the short way is " +
               shown(geodesic) + " rad; at the end " + shown(final_r, 3) + " rad from the goal";
    return r;
}

// Experiment 2's Euler case: the angles along the straight line from the start's to the goal's.
ItemResult eulerItem(const ItemContext& c) {
    ItemResult r;
    const RobotModel model = loadModelFile(defaultModelPath());
    RunSpec spec;
    spec.setup = {"orientation euler-zyz", "setq 0 0 0 0 90 0", "setx .58 .1501 .43 0 90 0"};
    spec.command = "track .41 -.02 .43 -90 90 -180";
    spec.seconds = 7;
    const Motion mine = runMotion(model, c.server, spec, c.out);
    r.unit = "rad";
    r.tolerance = 0.02;
    if (!mine.error.empty()) {
        r.measured = INFINITY;
        r.detail = "the run ended: " + mine.error;
        return r;
    }
    const double d = M_PI / 180;
    const Vector3d th0(0, 90 * d, 0), thf(-90 * d, 90 * d, -180 * d);
    double worst = 0;
    OrientationParams previous = th0;
    for (Eigen::Index k = 0; k < mine.t.size(); ++k) {
        const OrientationParams th =
            toParameters(Representation::EulerZYZ, rotationOf(mine.quat.row(k)), &previous);
        previous = th;
        worst = std::max(worst, segmentDistance(th, th0, thf));
    }
    const Eigen::Index last = mine.t.size() - 1;
    const double final_p =
        (mine.p.row(last).transpose() - Vector3d(0.41, -0.02, 0.43)).norm() * 1000;
    r.measured = worst;
    r.passed = worst <= r.tolerance && final_p < 1.0;
    r.detail =
        "Z-Y-Z angles from (0, 90, 0) to (-90, 90, -180) deg: off the straight line in the "
        "angles by up to " +
        shown(worst, 3) + " rad; at the end " + shown(final_p, 3) + " mm from the goal";
    return r;
}

}  // namespace

const std::vector<ItemInfo>& checkItems() { return kItems; }

ItemResult runItem(const std::string& item, const ItemContext& context) {
    const auto it = std::find_if(kItems.begin(), kItems.end(),
                                 [&](const ItemInfo& i) { return item == i.name; });
    if (it == kItems.end()) throw std::invalid_argument("no check item '" + item + "'");
    ItemResult r;
    try {
        ItemContext c = context;
        const fs::path dir = fs::path(c.out) / "kit";
        KitServer server(c.program, c.kit, dir.string(), c.readable, c.limits);
        c.server = &server;
        if (item.rfind("opdynamics.", 0) == 0)
            r = opDynamicsItem(item.substr(11), c);
        else if (item == "hold" || item == "nhold")
            r = holdItem(item == "hold", c);
        else if (item == "track.quaternion")
            r = quaternionItem(c);
        else if (item == "track.euler")
            r = eulerItem(c);
        else
            r = motionItem(item, c);
    } catch (const std::exception& e) {
        r = ItemResult{};
        r.measured = INFINITY;
        r.detail = io::printable(e.what());
    }
    r.item = item;
    r.requirement = it->requirement;
    return r;
}

std::string itemJson(const ItemResult& r) {
    nlohmann::ordered_json j;
    j["item"] = r.item;
    j["requirement"] = r.requirement;
    j["passed"] = r.passed;
    j["reported_only"] = r.reported_only;
    j["measured"] = std::isfinite(r.measured) ? nlohmann::ordered_json(r.measured)
                                              : nlohmann::ordered_json(nullptr);
    j["tolerance"] = r.tolerance;
    j["unit"] = r.unit;
    j["detail"] = r.detail;
    j["lines"] = r.lines;
    return j.dump(2) + "\n";
}

ItemResult itemFromJson(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text);
    ItemResult r;
    r.item = j.at("item").get<std::string>();
    r.requirement = j.at("requirement").get<std::string>();
    r.passed = j.at("passed").get<bool>();
    r.reported_only = j.at("reported_only").get<bool>();
    r.measured = j.at("measured").is_null() ? INFINITY : j.at("measured").get<double>();
    r.tolerance = j.at("tolerance").get<double>();
    r.unit = j.at("unit").get<std::string>();
    r.detail = j.at("detail").get<std::string>();
    r.lines = j.at("lines").get<std::vector<std::string>>();
    return r;
}

}  // namespace osclab::lab4
