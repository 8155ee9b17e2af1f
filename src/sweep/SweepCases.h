#pragma once
// Running a sweep's cases (internal to src/sweep, not installed): a case's row (runCase), the
// claim on a case (an advisory lock on DIR/cases/ID.lock), and the cases on threads
// (CaseRunner: each case on a thread of its own, in a session of its own, its interrupt flag
// raised at its time limit or when the sweep stops). SweepRun.cpp drives them.

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "model/RobotModel.h"
#include "sweep/SweepRun.h"
#include "sweep/SweepSpec.h"

namespace osclab::sweep::detail {

namespace fs = std::filesystem;

/// The metrics of a case's row, in the table's order.
inline const char* const kMetricColumns[] = {"rms_error_m",       "final_error_m",
                                             "time_to_goal_s",    "peak_speed_m_s",
                                             "peak_torque_ratio", "fallback_s",
                                             "net_work_J",        "max_energy_residual_J",
                                             "integrator_steps",  "integrator_evaluations"};

/// A CSV field: quoted, its quotes doubled, newlines as spaces.
std::string quoted(std::string s);

// A failure of the machine inside a case (its gather file cannot be written, its folder cannot
// be made): no row, the sweep stops.
struct CaseFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The case's row: case, seed, values, status, metrics, error, and its wall time (s); the run
/// stops between integrator steps when `interrupt` is raised. Throws CaseFailure.
std::string runCase(const Spec& spec, const RobotModel& model, const Case& c, const fs::path& dir,
                    double& wall, std::atomic<bool>* interrupt);

// ---- claims: an advisory lock on cases/ID.lock per running case ---------------------------------

// A claim on one case, or none (another sweep holds it). The lock file is removed on release;
// a claim taken on a file that was removed meanwhile is not a claim, and is taken again.
class Claim {
  public:
    static std::optional<Claim> tryTake(const fs::path& lock_file) {
        for (;;) {
            const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
            if (fd < 0)
                throw SweepFailure("cannot create " + lock_file.string() + ": " +
                                   std::strerror(errno));
            if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
                const int err = errno;
                ::close(fd);
                if (err == EWOULDBLOCK) return std::nullopt;
                throw SweepFailure("cannot lock " + lock_file.string() + ": " + std::strerror(err));
            }
            struct stat held {
            }, now{};
            if (::fstat(fd, &held) == 0 && ::stat(lock_file.c_str(), &now) == 0 &&
                held.st_ino == now.st_ino && held.st_dev == now.st_dev)
                return Claim(fd, lock_file);
            ::close(fd);  // released and removed by its holder between our open and our lock
        }
    }
    Claim() = default;  ///< no claim
    Claim(Claim&& o) noexcept : fd_(std::exchange(o.fd_, -1)), file_(std::move(o.file_)) {}
    Claim& operator=(Claim&& o) noexcept {
        release();
        fd_ = std::exchange(o.fd_, -1);
        file_ = std::move(o.file_);
        return *this;
    }
    ~Claim() { release(); }
    int fd() const { return fd_; }
    void release() {
        if (fd_ < 0) return;
        ::unlink(file_.c_str());
        ::flock(fd_, LOCK_UN);
        ::close(fd_);
        fd_ = -1;
    }

  private:
    Claim(int fd, fs::path file) : fd_(fd), file_(std::move(file)) {}
    int fd_ = -1;
    fs::path file_;
};

struct CaseSlot;  // what a case's thread leaves (SweepCases.cpp)

/// A running case: its index, its thread, its report once it ended ("R" row "\x1f" wall, or "F"
/// failure), when it started, and whether it ran past the time limit.
struct Running {
    long index = 0;
    std::shared_ptr<CaseSlot> slot;
    std::thread thread;
    std::string report;
    std::chrono::steady_clock::time_point start, interrupted;
    bool timed_out = false;
    Claim claim;
};

/// The cases of a sweep on threads, at most as many at a time as the caller starts.
class CaseRunner {
  public:
    CaseRunner(const Spec& spec, const RobotModel& model, const fs::path& dir, double timeout);
    ~CaseRunner();
    CaseRunner(const CaseRunner&) = delete;
    CaseRunner& operator=(const CaseRunner&) = delete;
    std::size_t running() const;
    /// Starts case `index` under its claim. Throws SweepFailure when no thread can start.
    void start(long index, Claim claim);
    /// Waits up to `ms` for a case to end; returns the ended ones. Interrupts cases past the
    /// time limit (and gives up on one that has not noticed within a grace period).
    std::vector<Running> wait(int ms);
    /// Interrupts every running case and waits for each: their reports are dropped (no rows).
    void killAll();

  private:
    struct Impl;
    std::unique_ptr<Impl> m_;
};

}  // namespace osclab::sweep::detail
