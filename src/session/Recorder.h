#pragma once
// A Recorder: gather rows of a Session's run at a rate, to a gather file (CSV with its JSON
// sidecar, the shell's startgather) or to memory (rows as an Eigen matrix with named columns).
// Attached to the session (Session::attach), it takes its first row at once and one row every
// 1/rate s of simulated time while the session runs; detached, a file's sidecar is final.
//
// The layout is the gather file's (session/Gather.h, docs/shell.md): t, q1..qn, dq1..dqn,
// tau1..taun, the tip, the desired tip and the diagnostics, SI units and rad. A file recording
// the disk does not take stops with SessionFailure; the file is whole up to its last row and its
// sidecar says why it stopped.

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "session/Gather.h"

namespace osclab {

class Session;

class Recorder {
  public:
    /// Rows in memory at `rate` Hz (0: the session's servo rate; else startgather's RATE range,
    /// [0.01, 1e5] Hz, or SessionError).
    explicit Recorder(const Session& session, double rate = 0);
    /// Rows to the gather file `path` (its folder created) at `rate` Hz (0: the servo rate), the
    /// sidecar PATH.json beside it. An existing file is refused unless `overwrite`. Opens the
    /// file at once: throws SessionError for an existing file, SessionFailure when it cannot be
    /// written.
    Recorder(const Session& session, const std::string& path, double rate, bool overwrite = false);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    double rate() const { return rate_; }              ///< Hz
    const std::string& path() const { return path_; }  ///< empty in memory
    bool toFile() const { return writer_ != nullptr; }
    long rowCount() const { return rows_; }
    /// The column names (gatherColumns); `mode` is text in the file and NaN in memory.
    const std::vector<std::string>& columns() const { return columns_; }
    /// The rows recorded in memory, one per row, columns() wide (empty for a file recording).
    Eigen::MatrixXd rows() const;
    /// The values of `column` over the memory rows. Throws SessionError for an unknown name
    /// (naming the valid ones). rows() and column() are refused like a session call while
    /// another thread runs the session (Session.h, "one call at a time").
    Eigen::VectorXd column(const std::string& name) const;
    /// Called with every row as it is recorded (the live plot); null: none.
    void onRow(std::function<void(const GatherRow&)> callback) { on_row_ = std::move(callback); }
    /// True once the disk refused a row: the recording ended there.
    bool failed() const { return failed_; }
    /// True once the recording ended (detached, failed, or its session destroyed). Destroying an
    /// attached recorder detaches it; a recorder outlives its session safely (inert after it).
    bool finished() const { return finished_; }

    // ---- driven by the Session ----
    void start();                              ///< the first row, now
    double nextTime() const { return next_; }  ///< when the next row is due (s)
    void sample();                             ///< a row now; the next due 1/rate later
    /// The sidecar rewritten (whole) with the session's commands so far (a file recording):
    /// at once when the last write is kSidecarInterval of wall time ago, else left pending.
    void writeSidecar() const;
    /// A pending sidecar written, if the interval has passed (the session's run calls it).
    void flushSidecar() const;
    static constexpr std::chrono::milliseconds kSidecarInterval{250};
    /// The recording ends: a file's final sidecar ("complete": true).
    void finish();

  private:
    static double checkedRate(const Session& session, double rate);
    void readExclusively(const char* call, const std::function<void()>& read) const;
    GatherRow row() const;
    void markStart();
    std::string sidecar(const std::string& stopped, bool complete) const;

    friend class Session;  // attach and detach keep attached_
    const Session* session_;
    Session* attached_ = nullptr;  // the session recording through it now
    std::string path_;
    double rate_;
    bool contact_ = false;  // the session has a scene: the contact's columns
    std::vector<std::string> columns_;
    std::unique_ptr<GatherWriter> writer_;
    std::vector<double> memory_;  // rows × columns, row-major
    long rows_ = 0;
    double next_ = 0;
    double t_first_ = 0;  // the first row's time (s)
    long sampled_ = 0;    // rows due so far: the next is due at t_first_ + sampled_ / rate_
    double energy0_[4] = {0, 0, 0, 0};  // E, W, W_f, E_diss when the recording started
    // The sidecar's record: the settings when it started, its first row's time, the index in
    // the command log of the command that started it, and the mode it started under.
    std::string settings_;
    double t0_ = 0;
    std::size_t command_ = 0;
    std::string mode_at_start_;
    std::function<void(const GatherRow&)> on_row_;
    mutable bool sidecar_written_ = false, sidecar_pending_ = false;
    mutable std::chrono::steady_clock::time_point last_sidecar_;
    bool failed_ = false, finished_ = false;
};

}  // namespace osclab
