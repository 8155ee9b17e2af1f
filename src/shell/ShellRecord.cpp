// The shell's record of a session: every setting, the commands run, and each gather file's
// sidecar (FILE.json) built from them, so that `osclab rerun` (shell/Rerun.h) can run the file
// again. Part of the Shell class (shell/Shell.h); the commands are in Shell.cpp.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "Version.h"
#include "shell/Rerun.h"
#include "shell/Shell.h"

namespace osclab {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

std::string absolutePath(const std::string& path) {
    if (path.empty()) return path;
    std::error_code ec;
    const fs::path a = fs::absolute(path, ec);
    return ec ? path : a.lexically_normal().string();
}

std::string shellPolicyName(const OpDynamicsPolicy& p) {
    if (dynamic_cast<const LabFallbackPolicy*>(&p)) return "lab";
    if (dynamic_cast<const NoFallbackPolicy*>(&p)) return "none";
    if (dynamic_cast<const DampedLambdaPolicy*>(&p)) return "damped";
    return p.name();
}

json commandJson(const Shell::LoggedCommand& c) {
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

}  // namespace

// Every setting that changes the physics or the control, SI units and radians.
std::string Shell::settingsJson() const {
    const Simulation& s = *sim_;
    const ControlParameters& p = params_;
    json j;
    j["osclab"] = version();
    j["commit"] = commit();
    j["model"] = absolutePath(model_.source_file);
    j["model_name"] = model_.name;
    j["model_digest"] = model_digest_;
    if (!model_.chain_tip.empty()) {
        j["base"] = model_.chain_base;
        j["tip"] = model_.chain_tip;
    }
    if (true_arm_.same()) {
        j["plant"] = "same";  // the plant is the controller's model
    } else {
        json plant;
        plant["model"] = true_arm_.file.empty() ? absolutePath(model_.source_file)
                                                : absolutePath(true_arm_.file);
        plant["model_digest"] = modelDigest(s.plant().model());
        plant["payload_kg"] = true_arm_.payload_mass;
        plant["payload_com"] = {true_arm_.payload_com.x(), true_arm_.payload_com.y(),
                                true_arm_.payload_com.z()};
        std::vector<std::string> perturbed;
        for (const TrueArm::Perturbation& x : true_arm_.perturbations) {
            char factor[32];
            std::snprintf(factor, sizeof factor, "%.9g", x.factor);
            perturbed.push_back(model_.joints[static_cast<std::size_t>(x.joint)].name + " " +
                                linkPropertyName(x.property) + " x" + factor);
        }
        plant["perturbations"] = perturbed;
        j["plant"] = plant;
    }
    j["representation"] = representationName(typed_rep_);
    j["feedforward"] = p.feedforward;
    j["spline"] = durationRuleName(p.limits.rule);
    j["tie"] = tieRuleName(p.limits.tie);
    j["alias"] = aliasRuleName(p.limits.alias);
    j["nstiffness"] = matched_stiffness_ ? "lambda" : "unit";
    j["joint_kp"] = p.joint_gains.kp;
    j["joint_kv"] = p.joint_gains.kv;
    j["op_kp"] = p.operational_gains.kp;
    j["op_kv"] = p.operational_gains.kv;
    j["vmax"] = p.limits.vmax;
    j["amax"] = p.limits.amax;
    j["wmax"] = p.limits.wmax;
    j["dqmax"] = p.dqmax;
    j["ddqmax"] = p.ddqmax;
    j["sbound"] = p.sbound;
    j["policy"] = shellPolicyName(*s.policy());
    if (const auto* d = dynamic_cast<const DampedLambdaPolicy*>(s.policy().get())) {
        j["policy_sigma0"] = d->sigma0();
        j["policy_eps2max"] = d->epsilon2Max();
    }
    j["integrator"] = s.options().integrator;
    j["accuracy"] = s.options().accuracy;
    j["servo_rate"] = s.options().servo_rate;
    j["sampled"] = s.options().sampled;
    j["friction"] = s.plant().frictionEnabled(s.state());
    j["torqlim"] = s.plant().torqueLimitsEnabled(s.state());
    j["jlimit"] = s.plant().jointLimitsEnabled(s.state());
    if (ik_) {
        if (elbow_) {
            j["elbow"] = (elbow_->shoulder_front ? 0 : 1) + (elbow_->elbow_up ? 0 : 2) +
                         (elbow_->wrist_positive ? 0 : 4);
        } else {
            j["elbow"] = "current";
        }
    }
    j["task"] = taskSpaceName(p.task);
    if (p.task == TaskSpace::Hierarchy) j["hierarchy"] = p.hierarchy;
    j["null_space"] = nullSpacePolicyName(p.null_space);
    j["posture_kp"] = p.posture.gains.kp;
    j["posture_kv"] = p.posture.gains.kv;
    if (!p.posture.posture) {
        j["posture"] = "off";
    } else if (p.posture.q_posture.size() == 0) {
        j["posture"] = "task start";
    } else {
        j["posture"] = std::vector<double>(p.posture.q_posture.data(),
                                           p.posture.q_posture.data() + p.posture.q_posture.size());
    }
    j["limit_avoidance"] = p.posture.limits.on ? p.posture.limits.margin : 0.0;
    j["constraints"] = s.plant().constraintErrors(s.state()).constraints;
    j["units"] = "SI; angles in rad (wmax rad/s, posture and limit_avoidance rad)";
    return dump(j);
}

std::string Shell::settingsText() const { return settingsJson(); }

std::string Shell::sidecar(const GatherRecord& record, const GatherWriter* writer,
                           const std::string& stopped) const {
    json j = json::parse(record.settings);
    json gather;
    gather["file"] = fs::path(record.file).filename().string();
    gather["rate"] = record.rate;
    gather["t_start"] = record.t0;
    gather["t_end"] = sim_->time();
    gather["rows"] = writer ? writer->rows() : 0;
    gather["complete"] = writer == nullptr ? false : writer != gather_.get() && stopped.empty();
    if (!stopped.empty()) gather["stopped"] = stopped;
    gather["command"] = record.command;  // commands[command] is the startgather
    j["gather"] = gather;
    j["mode_at_start"] = record.mode_at_start;
    // The controllers the file ran under: the one at its start and every mode command after.
    json modes = json::array();
    const std::vector<std::string> mode_names = modeCommandNames();
    std::size_t first = record.command;  // the mode command the file started under, if any
    for (std::size_t i = std::min(record.command, log_.size()); i-- > 0;) {
        const std::string word = log_[i].line.substr(0, log_[i].line.find(' '));
        if (std::find(mode_names.begin(), mode_names.end(), word) != mode_names.end() ||
            word == "setq" || word == "setx" || word == "plant" || word == "payload" ||
            word == "perturb") {  // the last that set the controller (setq, setx: float)
            first = i;
            break;
        }
    }
    for (std::size_t i = first; i < log_.size(); ++i) {
        const std::string word = log_[i].line.substr(0, log_[i].line.find(' '));
        if (std::find(mode_names.begin(), mode_names.end(), word) != mode_names.end() ||
            (i == first && i < record.command))
            modes.push_back({{"t", log_[i].t}, {"command", log_[i].line}});
    }
    j["modes"] = modes;
    json commands = json::array();
    for (const LoggedCommand& c : log_) commands.push_back(commandJson(c));
    j["commands"] = commands;
    return dump(j);
}

void Shell::updateSidecar() {
    if (!gather_) return;
    try {
        gather_->writeSidecar(sidecar(gather_record_, gather_.get()));
    } catch (const io::FileError& e) {
        throw ShellFailure(e.what());
    }
}

void Shell::closeGather() {
    if (!gather_) return;
    const std::unique_ptr<GatherWriter> closing = std::move(gather_);
    // gather_ is now null: the sidecar says the file is complete.
    try {
        closing->close();
        closing->writeSidecar(sidecar(gather_record_, closing.get()));
    } catch (const io::FileError& e) {
        throw ShellFailure(e.what());
    }
}

}  // namespace osclab
