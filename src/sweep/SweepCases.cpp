// A sweep's cases: their rows, and running them on threads (sweep/SweepCases.h).
#include "sweep/SweepCases.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>

#include "io/Files.h"
#include "session/Gather.h"
#include "shell/RunScript.h"

namespace osclab::sweep::detail {

std::string quoted(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// A case that failed (the disk full, a file it could not write) leaves no row and no run
// files: what it wrote is removed, as far as the file system lets (removing needs no space).
void discardRun(const fs::path& run_dir) {
    std::error_code ignored;
    fs::remove_all(run_dir, ignored);
}

// The case's row: case, seed, values, status, metrics, error. Throws CaseFailure, its run
// files removed.
std::string runCase(const Spec& spec, const RobotModel& model, const Case& c, const fs::path& dir,
                    double& wall, std::atomic<bool>* interrupt) {
    const fs::path run_dir = dir / "runs" / c.id;
    const auto start = std::chrono::steady_clock::now();
    std::string row = c.id + "," + std::to_string(c.seed);
    for (double v : c.values) row += "," + formatValue(v);
    std::string metrics, error;
    try {
        fs::remove_all(run_dir);
        fs::create_directories(run_dir);
        ::osclab::RunOptions opt;
        opt.out_dir = run_dir.string();
        opt.settings = spec.settings;
        opt.settings.insert(opt.settings.end(), c.lines.begin(), c.lines.end());
        opt.interrupt = interrupt;
        opt.controllers = spec.controllers;
        opt.replace = spec.replace;
        const RunOutcome r = runScript(model, spec.script, opt);
        if (r.failure) throw CaseFailure(r.describe());
        if (!r.ok()) throw std::runtime_error(r.describe());
        std::vector<fs::path> gathers;
        for (const auto& e : fs::directory_iterator(run_dir))
            if (e.path().extension() == ".csv") gathers.push_back(e.path());
        if (gathers.empty()) throw std::runtime_error("the script wrote no gather file");
        std::sort(gathers.begin(), gathers.end());
        std::vector<double> limits;
        for (const Joint& j : model.joints) limits.push_back(j.torque_limit);
        const CaseMetrics m = caseMetrics(GatherFile(gathers.front().string()), limits);
        const IntegratorStatistics st = r.shell->simulation().integratorStatistics();
        for (double v : {m.rms_error, m.final_error, m.time_to_goal, m.peak_speed,
                         m.peak_torque_ratio, m.fallback_time, m.net_work, m.energy_residual})
            metrics += "," + formatValue(v);
        metrics += "," + std::to_string(st.steps) + "," + std::to_string(st.evaluations);
    } catch (const CaseFailure&) {
        discardRun(run_dir);
        throw;
    } catch (const fs::filesystem_error& e) {
        discardRun(run_dir);
        throw CaseFailure(e.what());
    } catch (const io::FileError& e) {
        discardRun(run_dir);
        throw CaseFailure(e.what());
    } catch (const std::exception& e) {
        error = e.what();
        metrics = std::string(std::size(kMetricColumns), ',');
    }
    try {
        if (!spec.keep_gather) fs::remove_all(run_dir);
    } catch (const fs::filesystem_error& e) {
        throw CaseFailure(e.what());
    }
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row + (error.empty() ? ",ok" : ",error") + metrics + "," +
           (error.empty() ? "" : quoted(error)) + "\n";
}

// ---- the cases, on threads ----------------------------------------------------------------------
// Each case runs on a thread of its own, its shell reading the case's own interrupt flag
// (Session::useInterruptFlag): a case past its timeout, or the sweep stopped by a signal, raises
// it and the case ends between two integrator steps. Nothing forks: sessions are independent, so
// the library runs cases side by side in one process (docs/sweeps.md, "Cases on threads").

// What a case's thread leaves: its report, "R" row "\x1f" wall, or "F" failure.
struct CaseSlot {
    std::atomic<bool> interrupt{false};
    std::atomic<bool> done{false};
    std::string report;  // written before done is set
};

// Shared by the runner and its threads (a thread that outlives the runner, see kGrace, keeps it).
struct CaseSignal {
    std::mutex mutex;
    std::condition_variable ended;
};

// How long a case whose flag was raised may take to notice it (it is read between integrator
// steps) before the sweep stops waiting for it: its row is then the timeout's, and its thread is
// left to end by itself.
constexpr std::chrono::seconds kGrace{20};

// On a case's thread: runs the case and leaves its report in `slot`.
void caseThread(const std::shared_ptr<const Spec>& spec,
                const std::shared_ptr<const RobotModel>& model, long index, const fs::path& dir,
                const std::shared_ptr<CaseSlot>& slot, const std::shared_ptr<CaseSignal>& signal) {
    std::string report;
    try {
        double wall = 0;
        const std::string row =
            runCase(*spec, *model, makeCase(*spec, index), dir, wall, &slot->interrupt);
        report = "R" + row + "\x1f" + formatValue(wall);
    } catch (const std::exception& e) {
        report = std::string("F") + e.what();
    } catch (...) {
        report = "Fan unknown failure in the case";
    }
    {
        const std::lock_guard<std::mutex> lock(signal->mutex);
        slot->report = std::move(report);
        slot->done = true;
    }
    signal->ended.notify_all();
}

struct CaseRunner::Impl {
    Impl(const Spec& spec, const RobotModel& model, const fs::path& dir, double timeout)
        : spec_(std::make_shared<const Spec>(spec)),
          model_(std::make_shared<const RobotModel>(model)),
          dir_(dir),
          timeout_(timeout) {}
    ~Impl() { killAll(); }

    std::size_t running() const { return running_.size(); }

    void start(long index, Claim claim) {
        Running r;
        r.index = index;
        r.slot = std::make_shared<CaseSlot>();
        r.start = std::chrono::steady_clock::now();
        r.claim = std::move(claim);
        try {
            r.thread = std::thread(caseThread, spec_, model_, index, dir_, r.slot, signal_);
        } catch (const std::system_error& e) {
            throw SweepFailure(std::string("cannot start a case: ") + e.what());
        }
        running_.push_back(std::move(r));
    }

    // Waits up to `ms` for a case to end; returns the ended ones. Interrupts cases past the
    // timeout (and gives up on one that has not noticed within kGrace).
    std::vector<Running> wait(int ms) {
        {
            std::unique_lock<std::mutex> lock(signal_->mutex);
            signal_->ended.wait_for(lock, std::chrono::milliseconds(ms), [&] {
                return std::any_of(running_.begin(), running_.end(),
                                   [](const Running& r) { return r.slot->done.load(); });
            });
        }
        const auto now = std::chrono::steady_clock::now();
        std::vector<Running> ended;
        for (std::size_t k = 0; k < running_.size();) {
            Running& r = running_[k];
            if (!r.timed_out && std::chrono::duration<double>(now - r.start).count() > timeout_) {
                r.timed_out = true;
                r.interrupted = now;
                r.slot->interrupt = true;
            }
            const bool done = r.slot->done.load();
            if (!done && !(r.timed_out && now - r.interrupted > kGrace)) {
                ++k;
                continue;
            }
            if (done) {
                r.thread.join();
                const std::lock_guard<std::mutex> lock(signal_->mutex);
                r.report = r.slot->report;
            } else {
                r.thread.detach();  // it ends by itself; its slot and inputs are its own
            }
            ended.push_back(std::move(r));
            running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
        }
        return ended;
    }

    // Interrupts every running case and waits for each (up to kGrace): their reports are
    // dropped (no rows).
    void killAll() {
        for (Running& r : running_) r.slot->interrupt = true;
        const auto give_up = std::chrono::steady_clock::now() + kGrace;
        for (Running& r : running_) {
            std::unique_lock<std::mutex> lock(signal_->mutex);
            signal_->ended.wait_until(lock, give_up, [&] { return r.slot->done.load(); });
            lock.unlock();
            if (r.slot->done) {
                r.thread.join();
            } else {
                r.thread.detach();
            }
        }
        running_.clear();
    }

    std::shared_ptr<const Spec> spec_;
    std::shared_ptr<const RobotModel> model_;
    fs::path dir_;
    double timeout_;
    std::shared_ptr<CaseSignal> signal_ = std::make_shared<CaseSignal>();
    std::vector<Running> running_;
};

CaseRunner::CaseRunner(const Spec& spec, const RobotModel& model, const fs::path& dir,
                       double timeout)
    : m_(std::make_unique<Impl>(spec, model, dir, timeout)) {}
CaseRunner::~CaseRunner() = default;
std::size_t CaseRunner::running() const { return m_->running(); }
void CaseRunner::start(long index, Claim claim) { m_->start(index, std::move(claim)); }
std::vector<Running> CaseRunner::wait(int ms) { return m_->wait(ms); }
void CaseRunner::killAll() { m_->killAll(); }

}  // namespace osclab::sweep::detail
