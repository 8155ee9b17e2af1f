#include "view/LiveView.h"

#include <X11/Xlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "model/Kinematics.h"
#include "model/Simbody.h"
#include "view/ArmView.h"

namespace osclab::view {

namespace {

using SimTK::Vec3;

constexpr double kTrail = 5.0;              // s of the tip's path drawn behind it
constexpr double kFrameRate = 30.0;         // frames per second on screen
constexpr double kTrailSpacing = 1 / 60.0;  // s between the trail's points

Vec3 toVec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

SimTK::Transform toTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
    SimTK::Mat33 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
    return {SimTK::Rotation(m, true), toVec3(p)};
}

// A cylinder from a to b (Simbody's cylinders lie along their y axis).
SimTK::DecorativeCylinder between(const Vec3& a, const Vec3& b, double radius, const Vec3& color) {
    const Vec3 d = b - a;
    SimTK::DecorativeCylinder c(radius, d.norm() / 2);
    c.setTransform(SimTK::Transform(SimTK::Rotation(SimTK::UnitVec3(d), SimTK::YAxis), a + d / 2));
    c.setColor(color);
    return c;
}

// One frame as the draw thread needs it: the shell's frame, the arm drawn, and the display time.
struct Entry {
    double display_t = 0;
    ShellFrame frame;
    ArmPose arm;
};

// The frames between the shell's thread (which adds them) and the Visualizer's draw thread
// (which draws the one matching a buffered state's time, with the trail up to it).
class History {
  public:
    void add(Entry e) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (trail_.empty() || e.display_t - trail_.back().first >= kTrailSpacing)
            trail_.emplace_back(e.display_t, toVec3(e.arm.p_WO));
        entries_.push_back(std::move(e));
        const double keep_after = entries_.back().display_t - kTrail - 2.0;
        while (entries_.size() > 1 && entries_.front().display_t < keep_after) entries_.pop_front();
        while (!trail_.empty() && trail_.front().first < keep_after) trail_.pop_front();
    }
    // The last entry at or before display time t, and the trail's points within kTrail of it.
    bool at(double t, Entry& e, std::vector<Vec3>& trail) const {
        std::lock_guard<std::mutex> lock(mutex_);
        const Entry* found = nullptr;
        for (const Entry& x : entries_)
            if (x.display_t <= t + 1e-12) found = &x;
        if (found == nullptr) return false;
        e = *found;
        trail.clear();
        for (const auto& [time, p] : trail_)
            if (time <= t + 1e-12 && time >= t - kTrail) trail.push_back(p);
        return true;
    }

  private:
    mutable std::mutex mutex_;
    std::deque<Entry> entries_;
    std::deque<std::pair<double, Vec3>> trail_;
};

// Draws the arm of the frame at a state's time: links, joints, tool frame, tip, the desired
// frame as a ghost, the trail and the status line. Owned by the Visualizer.
class ArmDecorations : public SimTK::DecorationGenerator {
  public:
    explicit ArmDecorations(const History& history) : history_(history) {}
    void generateDecorations(const SimTK::State& state,
                             SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override {
        Entry e;
        std::vector<Vec3> trail;
        if (!history_.at(state.getTime(), e, trail)) return;
        const ArmPose& a = e.arm;
        for (std::size_t i = 1; i < a.links.size(); ++i)
            geometry.push_back(
                between(toVec3(a.links[i - 1]), toVec3(a.links[i]), 0.018, Vec3(0.15, 0.75, 0.3)));
        for (std::size_t i = 0; i < a.joint_origin.size(); ++i) {
            const Vec3 o = toVec3(a.joint_origin[i]), u = toVec3(a.joint_axis[i]);
            geometry.push_back(between(o - 0.045 * u, o + 0.045 * u, 0.032, Vec3(0.3, 0.3, 0.35)));
        }
        SimTK::DecorativeFrame tool(0.12);
        tool.setTransform(toTransform(a.X_WT.linear(), a.X_WT.translation()));
        geometry.push_back(tool);
        SimTK::DecorativeSphere tip(0.014);
        tip.setTransform(toVec3(a.p_WO));
        tip.setColor(Vec3(1, 0, 1));
        geometry.push_back(tip);
        if (e.frame.has_desired) {
            SimTK::DecorativeSphere ghost(0.025);
            ghost.setTransform(toVec3(e.frame.p_WD));
            ghost.setColor(Vec3(0.2, 0.45, 0.95));
            ghost.setOpacity(0.35);
            geometry.push_back(ghost);
            SimTK::DecorativeFrame desired(0.09);
            desired.setTransform(toTransform(e.frame.R_WD, e.frame.p_WD));
            desired.setOpacity(0.4);
            geometry.push_back(desired);
        }
        for (std::size_t i = 1; i < trail.size(); ++i) {
            SimTK::DecorativeLine l(trail[i - 1], trail[i]);
            l.setColor(Vec3(0.1, 0.4, 0.8));
            l.setLineThickness(2);
            geometry.push_back(l);
        }
        char status[160];
        std::snprintf(status, sizeof status, "t = %.3f s   %s%s", e.frame.t, e.frame.mode.c_str(),
                      e.frame.fallback ? "   SINGULARITY FALLBACK ACTIVE" : "");
        SimTK::DecorativeText text(status);
        text.setIsScreenText(true);
        text.setColor(e.frame.fallback ? Vec3(0.9, 0, 0) : Vec3(0, 0, 0));
        geometry.push_back(text);
    }

  private:
    const History& history_;
};

// Whether `dir` holds an executable named `name`.
bool holdsProgram(const std::string& dir, const std::string& name) {
    namespace fs = std::filesystem;
    std::string d = dir;
    if (d.rfind("@/", 0) == 0) {  // relative to the executable, as Simbody's Pathname reads it
        std::error_code ec;
        d = fs::read_symlink("/proc/self/exe", ec).parent_path().string() + d.substr(1);
    }
    return access((fs::path(d) / name).c_str(), X_OK) == 0;
}

// Throws ViewError unless the display answers and the visualizer program is found.
void requireDisplayAndProgram() {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') throw ViewError("no display (DISPLAY is not set)");
    Display* d = XOpenDisplay(nullptr);
    if (d == nullptr) throw ViewError(std::string("the display ") + display + " does not answer");
    XCloseDisplay(d);
    const char* name_env = std::getenv("SIMBODY_VISUALIZER_NAME");
    const std::string name = name_env && *name_env ? name_env : "simbody-visualizer_d";
    std::vector<std::string> dirs = LiveView::visualizerSearchPath();
    for (const char* home : {"SIMBODY_HOME", "SimTK_INSTALL_DIR"})
        if (const char* h = std::getenv(home)) dirs.push_back(std::string(h) + "/libexec/simbody");
    std::string tried;
    for (const std::string& dir : dirs) {
        if (holdsProgram(dir, name)) return;
        tried += (tried.empty() ? "" : ", ") + dir;
    }
    throw ViewError("Simbody's visualizer program " + name + " is not in " + tried +
                    " (build osclab with CMake, which links Debian's simbody-visualizer there, "
                    "or set OSCLAB_VISUALIZER_DIR)");
}

// The visualizer processes this process started (Simbody spawns them as its children).
std::vector<pid_t> visualizerChildren() {
    std::vector<pid_t> pids;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream stat(entry.path() / "stat");
        std::string line;
        if (!std::getline(stat, line)) continue;
        // pid (comm) state ppid ...: comm may hold spaces, so read after its closing ')'.
        const std::size_t open = line.find('('), close = line.rfind(')');
        if (open == std::string::npos || close == std::string::npos) continue;
        std::istringstream rest(line.substr(close + 2));
        char state = 0;
        pid_t ppid = 0;
        rest >> state >> ppid;
        if (ppid == getpid() && line.compare(open + 1, 14, "simbody-visual") == 0)
            pids.push_back(static_cast<pid_t>(std::stol(name)));
    }
    return pids;
}

// Waits up to `seconds` for each child to exit, then ends it (SIGTERM) and reaps it.
void endChildren(const std::vector<pid_t>& pids, double seconds) {
    for (pid_t pid : pids) {
        int status = 0;
        for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
            if (waitpid(pid, &status, WNOHANG) != 0) break;
            usleep(10000);
        }
        if (waitpid(pid, &status, WNOHANG) == 0) {
            kill(pid, SIGTERM);
            waitpid(pid, &status, 0);
        }
    }
}

}  // namespace

struct LiveView::Impl {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    History history;  // before the Visualizer, whose draw thread reads it: destroyed after
    std::unique_ptr<SimTK::Visualizer> viz;
    SimTK::State state;
    double display_t = 0, last_t = std::nan("");
};

std::vector<std::string> LiveView::visualizerSearchPath() {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("OSCLAB_VISUALIZER_DIR"); env && *env) dirs.emplace_back(env);
    dirs.emplace_back("@/../libexec/simbody");
#ifdef OSCLAB_BUILD_VISUALIZER_DIR
    dirs.emplace_back(OSCLAB_BUILD_VISUALIZER_DIR);
#endif
    return dirs;
}

LiveView::LiveView(const RobotModel& model) : impl_(std::make_unique<Impl>()) {
    requireDisplayAndProgram();
    Impl& m = *impl_;
    m.system.setUpDirection(SimTK::ZAxis);
    m.system.realizeTopology();
    m.state = m.system.getDefaultState();
    SimTK::Array_<SimTK::String> search;
    for (const std::string& d : visualizerSearchPath()) search.push_back(d + "/");
    try {
        m.viz = std::make_unique<SimTK::Visualizer>(m.system, search);
    } catch (const std::exception& e) {
        const std::string what = e.what();
        throw ViewError("Simbody's Visualizer did not start: " + what.substr(0, what.find('\n')));
    }
    SimTK::Visualizer& viz = *m.viz;
    viz.setShutdownWhenDestructed(true);
    viz.setMode(SimTK::Visualizer::RealTime);
    viz.setDesiredFrameRate(kFrameRate);
    viz.setWindowTitle("osclab: " + model.name);
    viz.setShowSimTime(false);
    viz.setShowFrameRate(false);
    // The floor: a URDF arm stands on it (its root); a DH arm's base frame is at its shoulder,
    // half its reach above the floor, with a post up to it.
    const double reach = std::min(chainReach(model), 3.0);  // a sliding joint without a limit
    const double floor = model.geometry == Geometry::JointFrames ? 0.0 : -std::ceil(reach * 5) / 10;
    viz.setGroundHeight(floor);
    viz.setBackgroundType(SimTK::Visualizer::GroundAndSky);
    if (floor < 0)
        viz.addDecoration(SimTK::MobilizedBodyIndex(0), SimTK::Transform(),
                          between(Vec3(0, 0, floor), Vec3(0, 0, 0), 0.05, Vec3(0.6, 0.62, 0.66)));
    viz.addDecorationGenerator(new ArmDecorations(m.history));  // the Visualizer owns it
    // The camera: from the front right, above the base, looking at the workspace's middle.
    const Eigen::Vector3d target(0.3 * reach, 0, 0.1 * reach),
        eye(1.15 * reach, -1.15 * reach, 0.65 * reach);
    const Eigen::Vector3d back = (eye - target).normalized();
    const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(back).normalized();
    Eigen::Matrix3d R;
    R << right, back.cross(right), back;
    viz.setCameraTransform(toTransform(R, eye));
}

LiveView::~LiveView() {
    // The frames still buffered are drawn first: the draw thread is idle when flushFrames
    // returns, so destroying the Visualizer cannot race a draw (RealTime mode aborts in
    // drawFrameNow otherwise). Debian's visualizer program outlives shutdown(), which it does
    // not act on: it is given a moment, then ended and reaped, so no window stays behind.
    try {
        impl_->viz->flushFrames();
        impl_->viz->shutdown();
    } catch (...) {  // the window was closed by the user: nothing left to shut down
    }
    const std::vector<pid_t> children = visualizerChildren();
    impl_->viz.reset();
    endChildren(children, 0.5);
}

void LiveView::frame(const ShellFrame& f) {
    Impl& m = *impl_;
    // The display clock runs with the simulation's, and on by one frame when the arm changed
    // without time passing (setq) or time went back (reset): such a frame is drawn too.
    m.display_t += std::isnan(m.last_t) ? 0.0 : f.t > m.last_t ? f.t - m.last_t : 1.0 / kFrameRate;
    m.last_t = f.t;
    Entry e;
    e.display_t = m.display_t;
    e.frame = f;
    e.arm = armPose(*f.model, f.q);
    e.frame.model = nullptr;  // the draw thread uses the arm drawn here, not the shell's model
    m.history.add(std::move(e));
    m.state.setTime(m.display_t);
    m.system.realize(m.state, SimTK::Stage::Position);
    m.viz->report(m.state);
}

}  // namespace osclab::view
