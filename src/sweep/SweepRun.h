#pragma once
// Running a sweep's cases (docs/sweeps.md): each case is one run of the base script on a fresh
// shell, on a thread of its own, the spec's settings and the case's lines first; its metrics,
// computed from the gather file the script wrote, are one row in DIR/cases/ID.csv (written whole,
// then renamed, so a row on disk is always complete). A failed case is a row with its error; a
// failure of the machine (a disk that takes no more) is no row at all and stops the sweep. Rows
// hold no wall time (that goes to ID.wall), so the merged table of a sweep run in shards, by any
// number of jobs, is byte-identical to the table of the sweep run whole.
//
// A case is claimed before it runs (an advisory lock on DIR/cases/ID.lock, held by the sweep's
// own process): sweeps of one spec may share a folder at the same time, and each case runs once,
// in the sweep that claims it first. Nothing forks: the cases are threads of the sweep's process
// (their sessions independent, each with its own interrupt flag), so a killed sweep leaves
// nothing writing behind it and its claims are released by the kernel.

#include <iosfwd>
#include <string>
#include <vector>

#include "session/Gather.h"
#include "sweep/SweepSpec.h"

namespace osclab::sweep {

/// The metrics of a case's gather file (pure).
struct CaseMetrics {
    double rms_error = 0, final_error = 0;  ///< m, ‖p − p_d‖ over the run and at its end
    double time_to_goal = -1;  ///< s from the first row until within 1 mm of the final p_d for good
    double peak_speed = 0;     ///< m/s, ‖v‖
    double peak_torque_ratio = 0;  ///< max |Γ_i| / limit_i
    double fallback_time = 0;      ///< s with the fallback or damping active
    double net_work = 0;           ///< J, W(end) − W(0)
    double energy_residual = 0;    ///< J, the largest |energy-balance residual|
};
CaseMetrics caseMetrics(const GatherFile& g, const std::vector<double>& torque_limits);

/// The header of the table: case, seed, the parameters, status, the metrics, error.
std::string tableHeader(const Spec& spec);

struct SweepOptions {
    std::string out_dir;
    int shard = 0, shards = 1;  ///< this process runs the cases with index % shards == shard
    int jobs = 1;               ///< cases at a time (threads)
    bool resume = false;        ///< skip cases whose row exists (and parses)
    bool retry_errors = false;  ///< with resume: run again the cases whose row is an error
    /// s of wall time a case may take before it is ended as an error row; 0: the spec's
    /// case_timeout.
    double case_timeout = 0;
};

struct RunSummary {
    long total = 0;    ///< cases in this shard
    long skipped = 0;  ///< already done (--resume), or run by a sweep sharing the folder
    long failed = 0;   ///< rows with an error, of those in this shard
};

/// A failure of the sweep itself, not of a case: a row or file that cannot be written, a case
/// that cannot start, an interrupt. The rows on disk are whole; `--resume` continues.
class SweepFailure : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Whether `text` is a whole row file of a sweep with table header `header`: the header line and
/// one row of as many fields, ending in a newline, its status ok or error.
bool isWholeRow(const std::string& text, const std::string& header);

/// What DIR/sweep.json records of a spec: its path, case count, table header, and the texts of
/// the spec and its script. Directories of different identities never mix (runSweep, merge).
std::string sweepIdentity(const Spec& spec);

/// Runs the shard's cases, `jobs` at a time on threads, with progress on `progress` (cases done
/// of total, rate, time left). Writes DIR/sweep.json and, when the whole sweep is done in this
/// directory, DIR/table.csv. Throws ModelError for the spec's model, SpecError when DIR holds
/// another spec's sweep (before anything is written), and SweepFailure when a file cannot be
/// written or the sweep is interrupted (SIGINT, SIGTERM).
RunSummary runSweep(const Spec& spec, const SweepOptions& options, std::ostream& progress);

/// A sweep table read back (as runSweep and merge write it): the header and each row's fields,
/// a quoted error text unquoted.
struct SweepTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    /// The index of a column. Throws std::runtime_error naming a column the table lacks.
    std::size_t column(const std::string& name) const;
};
/// Throws std::runtime_error for an empty table, or a row whose fields are not the header's.
SweepTable parseTable(const std::string& csv);

/// The cases' wall times (s) in `dirs`, as CSV (case, wall_s) in case order: apart from the
/// table, which stays the same on every machine. Empty where a row has no wall file.
std::string mergeWalls(const std::vector<std::string>& dirs);

/// The table of the sweeps in `dirs` (shards of one spec): header and rows in case order.
/// Throws std::runtime_error naming the missing cases or the directory of another spec.
std::string mergeTables(const std::vector<std::string>& dirs);

}  // namespace osclab::sweep
