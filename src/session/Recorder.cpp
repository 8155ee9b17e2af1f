// Gather rows of a session's run, to a file or to memory (session/Recorder.h).
#include "session/Recorder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "model/Kinematics.h"
#include "session/SessionImpl.h"

namespace osclab {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// Unit quaternion (w, x, y, z) of R with w ≥ 0.
Eigen::Vector4d quaternionOf(const Eigen::Matrix3d& R) {
    Eigen::Quaterniond q(R);
    if (q.w() < 0) q.coeffs() *= -1;
    return {q.w(), q.x(), q.y(), q.z()};
}

json commandJson(const LoggedCommand& c) {
    json j;
    j["t"] = c.t;
    j["line"] = c.line;
    if (!c.planned.empty()) j["planned"] = json::parse(c.planned);
    if (!c.error.empty()) {
        j["t_end"] = c.t_end;
        j["error"] = c.error;
        if (c.interrupted) j["interrupted"] = true;
    }
    return j;
}

std::string dump(const json& j) {
    // Invalid UTF-8 in a name (a model file's bytes) is replaced, not thrown.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The commands that set the controller (their first word): the control modes, and setq, setx
// and the true arm's, which leave the arm under float.
bool isModeCommand(const std::string& word) {
    return std::find(sessionModeCommands().begin(), sessionModeCommands().end(), word) !=
           sessionModeCommands().end();
}

}  // namespace

const std::vector<std::string>& sessionModeCommands() {
    static const std::vector<std::string> names = {
        "float", "njhold", "jhold", "njgoto", "jgoto", "njtrack", "jtrack", "nhold",
        "hold",  "ngoto",  "goto",  "ntrack", "track", "nxtrack", "xtrack"};
    return names;
}

// The rate a recorder takes (Hz): 0 for the servo's, else startgather's RATE range; NaN, a
// negative rate or one past 1e5 rows/s is refused in the shell's line.
double Recorder::checkedRate(const Session& session, double rate) {
    if (rate == 0) return session.simulation().options().servo_rate;
    if (!valueRange("startgather", "RATE").contains(rate)) {
        char shown[32];
        std::snprintf(shown, sizeof shown, "%g", rate);
        throw SessionError(outOfRange("startgather", "RATE", shown) + " (0: the servo rate)");
    }
    return rate;
}

Recorder::Recorder(const Session& session, double rate)
    : session_(&session),
      rate_(checkedRate(session, rate)),
      contact_(!session.scene().empty()),
      columns_(gatherColumns(session.dof(), contact_)) {}

Recorder::Recorder(const Session& session, const std::string& path, double rate, bool overwrite)
    : Recorder(session, rate) {
    path_ = path;
    markStart();  // for the sidecar written as the file opens; again at attach
    try {
        writer_ = std::make_unique<GatherWriter>(path, session.dof(), rate_, overwrite,
                                                 sidecar("", false), contact_);
    } catch (const io::FileError& e) {
        throw SessionFailure(std::string("startgather: ") + e.what());
    } catch (const std::runtime_error& e) {
        throw SessionError(std::string("startgather: ") + e.what());
    }
}

// Destroyed while attached: detached first, so that the session never reads a dead recorder.
Recorder::~Recorder() {
    if (attached_ == nullptr) return;
    try {
        attached_->detach(*this);
    } catch (const std::exception& e) {
        attached_->notes() << "warning: " << e.what() << "\n";
    }
}

// The sidecar's record of the recording's start: the settings, its time, the mode, and the place
// in the log of the command that starts it (pushed when that command returns).
void Recorder::markStart() {
    settings_ = session_->settingsJson();
    t0_ = session_->time();
    command_ = session_->commandLog().size();
    mode_at_start_ = session_->modeName();
}

void Recorder::start() {
    const Simulation& s = session_->simulation();
    if (writer_) markStart();  // a recorder may be made before it is attached
    energy0_[0] = s.kineticEnergy() + s.potentialEnergy();
    energy0_[1] = s.actuatorWork();
    energy0_[2] = s.frictionWork();
    energy0_[3] = s.contactDissipation();
    // Rows on integer counts of the period from the first: row k at t_first + k / rate, so that
    // a recording started at 8 s ends on the same row count as one started at 0.
    t_first_ = s.time();
    sampled_ = 0;
    next_ = t_first_;
    sample();
}

// One row from the current state: the model computed once for the whole row.
GatherRow Recorder::row() const {
    const Simulation& s = session_->simulation();
    const ControlParameters& params = session_->parameters();
    const SimTK::State& st = s.state();
    const OpSpaceData& d = s.model();
    // The servo's report (the pose policy's), and the active task's measures for the columns.
    const SingularityReport sr = computeSingularities(d, params.sbound);
    const TaskJacobian task = taskJacobian(params);
    const SingularityReport shown =
        task == TaskJacobian::Pose ? sr : computeSingularities(d, params.sbound, task);
    s.plant().system().realize(st, SimTK::Stage::Acceleration);
    const int n = s.plant().dof();
    Eigen::VectorXd ddq(n);
    for (int i = 0; i < n; ++i) ddq[i] = st.getUDot()[i];

    GatherRow r;
    r.t = s.time();
    r.q = s.plant().q(st);
    r.dq = d.dq;
    r.tau = s.appliedTorque();
    r.p = d.p_WT;
    r.quat = quaternionOf(d.R_WT);
    r.twist = d.J * d.dq;
    r.accel = (d.J * ddq + d.Jdot_qdot).head<3>();
    // Desired pose and twist: the controller's, in the base frame (the tip's own without one).
    Eigen::Matrix3d R_d = d.R_WT;
    r.p_d = d.p_WT;
    session_->desiredTip(r.p_d, R_d, &r.twist_d);
    r.quat_d = quaternionOf(R_d);
    r.mode = s.controller().name();
    r.singular = shown.singular();
    r.ke = s.kineticEnergy();
    r.pe = s.potentialEnergy();
    r.sigma_min = shown.sigma_min;
    r.cond_lambda = lambdaCondition(d);
    r.fallback = s.usedFallback();
    r.work = s.actuatorWork();
    r.fwork = s.frictionWork();
    // Energy balance since the recording started: zero up to integration error.
    r.ebal = (r.ke + r.pe - energy0_[0]) - (r.work - energy0_[1]) - (r.fwork - energy0_[2]);
    if (contact_) {
        // The contact's elastic energy is in pe; what it dissipated closes the balance.
        r.has_contact = true;
        r.ediss = s.contactDissipation() - energy0_[3];
        r.ebal += r.ediss;
        const ContactReading c = s.contact();
        r.wrench_sensed = s.sensedWrench();
        r.wrench_true = c.wrench_T;
        r.force_d = s.desiredForce();
        r.depth = c.depth;
        r.contact_point = c.point;
        r.slip = c.slip;
        r.cpower = c.power;
        r.phase = static_cast<int>(s.controllerMemory().phase);
    }
    const ConstraintErrors ce = s.plant().constraintErrors(st);
    r.qerr = ce.position;
    r.uerr = ce.velocity;
    if (isOperational(s.controller().mode()) || s.controller().mode() == ControlMode::User) {
        // What the command does below the task, evaluated by the controller at this row's state.
        // (With a controller model that is not the plant, the controller's own quantities.)
        const OpSpaceData& cm = s.controllerModel();
        const SingularityReport csr =
            s.hasControllerModel() ? computeSingularities(cm, params.sbound) : sr;
        const NullSpaceTerms t = s.controller().nullSpaceTerms(ControlInput{r.t, cm, r.q, csr});
        r.null_tau = t.torque_norm;
        r.posture_err = t.posture_error;
        r.self_motion = t.self_motion;
        r.null_power = t.power;
    }
    return r;
}

void Recorder::sample() {
    if (finished_) return;
    const GatherRow r = row();
    if (writer_) {
        try {
            writer_->write(r);
        } catch (const io::FileError& e) {
            // The recording ends where the disk stopped taking rows; the run stops with it.
            failed_ = finished_ = true;
            const std::string why = e.what();
            try {
                writer_->close();
                writer_->writeSidecar(sidecar(why, false));
            } catch (const io::FileError&) {
                // The disk takes nothing more: the sidecar stays the one written after the
                // last command, and the rows are whole.
            }
            throw SessionFailure(why +
                                 " (the gather stopped at t = " + detail::num(session_->time()) +
                                 " s; its " + std::to_string(writer_->rows()) + " rows are whole)");
        }
    } else {
        const std::vector<double> v = gatherValues(r);
        memory_.insert(memory_.end(), v.begin(), v.end());
    }
    ++rows_;
    ++sampled_;
    next_ = t_first_ + static_cast<double>(sampled_) / rate_;
    if (on_row_) on_row_(r);
}

// Runs `read` while no other thread runs the session this recorder is attached to (its rows
// grow during a run): refused like any session call made meanwhile (Session::exclusive).
void Recorder::readExclusively(const char* call, const std::function<void()>& read) const {
    if (attached_) {
        attached_->exclusive(call, read);
    } else {
        read();
    }
}

Eigen::MatrixXd Recorder::rows() const {
    Eigen::MatrixXd m;
    readExclusively("Recorder.rows", [&] {
        const auto cols = static_cast<Eigen::Index>(columns_.size());
        m.resize(static_cast<Eigen::Index>(memory_.size()) / std::max<Eigen::Index>(cols, 1), cols);
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            for (Eigen::Index j = 0; j < cols; ++j)
                m(i, j) = memory_[static_cast<std::size_t>(i * cols + j)];
    });
    return m;
}

Eigen::VectorXd Recorder::column(const std::string& name) const {
    const auto it = std::find(columns_.begin(), columns_.end(), name);
    if (it == columns_.end()) {
        std::string names;
        for (const std::string& c : columns_) names += (names.empty() ? "" : " ") + c;
        throw SessionError("recorder: no column '" + name + "' (the columns: " + names + ")");
    }
    const std::size_t j = static_cast<std::size_t>(it - columns_.begin()), cols = columns_.size();
    Eigen::VectorXd v;
    readExclusively("Recorder.column", [&] {
        v.resize(static_cast<Eigen::Index>(memory_.size() / cols));
        for (Eigen::Index i = 0; i < v.size(); ++i)
            v[i] = memory_[static_cast<std::size_t>(i) * cols + j];
    });
    return v;
}

std::string Recorder::sidecar(const std::string& stopped, bool complete) const {
    json j = json::parse(settings_);
    const std::vector<LoggedCommand>& log = session_->commandLog();
    json gather;
    gather["file"] = fs::path(path_).filename().string();
    gather["rate"] = rate_;
    gather["t_start"] = t0_;
    gather["t_end"] = session_->time();
    gather["rows"] = writer_ ? writer_->rows() : 0;
    gather["complete"] = complete;
    if (!stopped.empty()) gather["stopped"] = stopped;
    gather["command"] = command_;  // commands[command] is the command that started it
    j["gather"] = gather;
    // The controllers of one's own registered by now (one registered after the file started
    // may run in it): the settings' list as it stands.
    const std::string controllers = session_->controllersJson();
    if (!controllers.empty()) j["controllers"] = json::parse(controllers);
    j["mode_at_start"] = mode_at_start_;
    // What the session's runs warned of (a joint past its velocity limit); none: no key.
    if (!session_->warnings().empty()) j["warnings"] = session_->warnings();
    // The controllers the file ran under: the one at its start and every mode command after.
    json modes = json::array();
    auto word = [&](std::size_t i) { return log[i].line.substr(0, log[i].line.find(' ')); };
    std::size_t first = command_;  // the mode command the file started under, if any
    for (std::size_t i = std::min(command_, log.size()); i-- > 0;) {
        const std::string w = word(i);
        if (isModeCommand(w) || session_->hasController(w) || w == "step" || w == "setq" ||
            w == "setx" || w == "plant" || w == "payload" ||
            w == "perturb") {  // the last that set the controller (setq, setx: float)
            first = i;
            break;
        }
    }
    for (std::size_t i = first; i < log.size(); ++i) {
        const std::string w = word(i);
        if (isModeCommand(w) || session_->hasController(w) || w == "step" ||
            (i == first && i < command_))
            modes.push_back({{"t", log[i].t}, {"command", log[i].line}});
    }
    j["modes"] = modes;
    json commands = json::array();
    for (const LoggedCommand& c : log) commands.push_back(commandJson(c));
    j["commands"] = commands;
    return dump(j);
}

void Recorder::writeSidecar() const {
    if (!writer_ || finished_) return;
    // At most every kSidecarInterval of wall time: the sidecar holds every command, so writing
    // it at each of 4000 commands would cost their square. A command within the interval of
    // the last write leaves it pending, written by the run's next chunk or the next command
    // after the interval, and by finish() in any case.
    const auto now = std::chrono::steady_clock::now();
    if (sidecar_written_ && now - last_sidecar_ < kSidecarInterval) {
        sidecar_pending_ = true;
        return;
    }
    try {
        writer_->writeSidecar(sidecar("", false));
    } catch (const io::FileError& e) {
        throw SessionFailure(e.what());
    }
    sidecar_written_ = true;
    sidecar_pending_ = false;
    last_sidecar_ = now;
}

void Recorder::flushSidecar() const {
    if (sidecar_pending_) writeSidecar();
}

void Recorder::finish() {
    if (finished_) return;
    finished_ = true;
    if (!writer_) return;
    try {
        writer_->close();
        writer_->writeSidecar(sidecar("", true));
    } catch (const io::FileError& e) {
        throw SessionFailure(e.what());
    }
}

}  // namespace osclab
