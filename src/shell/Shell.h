#pragma once
// The lab's command shell (shared/reference/lab-shell.md) over a Simulation: one command per
// line, degrees for angles typed by a person, SI units in files. A bad line throws ShellError
// with one line naming the command and what is wrong, and changes nothing.

#include <array>
#include <atomic>
#include <fstream>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/PumaInverseKinematics.h"
#include "simulation/Simulation.h"

namespace osclab {

class ShellError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Records the run to CSV (header in Gather::columns()) with a JSON sidecar FILE.json.
class Gather {
  public:
    /// Opens `path` (refusing an existing file unless `overwrite`), writes the header and the
    /// sidecar. Throws ShellError.
    Gather(const std::string& path, double rate, bool overwrite, const std::string& sidecar_json);
    static const std::vector<std::string>& columns();
    void write(const std::vector<std::string>& cells);  ///< one row, flushed
    double rate() const { return rate_; }
    const std::string& path() const { return path_; }

  private:
    std::string path_;
    double rate_;
    std::ofstream out_;
};

class Shell {
  public:
    /// `out` receives query results and messages; relative gather and load paths are taken in
    /// `out_dir` (and load paths also relative to the current script).
    Shell(RobotModel model, std::ostream& out, std::string out_dir = ".");
    ~Shell();

    /// Executes one line (comments and blank lines do nothing). Returns false after quit/exit.
    /// Throws ShellError for bad input and SimulationError when the integrator fails.
    bool execute(const std::string& line);

    /// Runs a script: each line through execute(). Errors are reported as
    /// "FILE:LINE: message" on `err`; the script stops at the first unless keep_going. Returns
    /// the number of failed lines; -1 if the file cannot be read.
    int runScript(const std::string& path, std::ostream& err, bool keep_going);

    const Simulation& simulation() const { return *sim_; }
    /// For a study that sets a run up with commands and then drives the simulation itself.
    Simulation& simulation() { return *sim_; }
    /// Set by a SIGINT handler: long commands (wait, settle) stop at the next chunk.
    static std::atomic<bool>& interrupted();

  private:
    void resetSimulation();
    void advance(double duration);
    void gatherRow();
    std::string sidecar() const;
    std::vector<double> numbers(const std::vector<std::string>& args, std::size_t from,
                                const std::string& cmd) const;
    void command(const std::string& cmd, const std::vector<std::string>& args);

    RobotModel model_;
    std::ostream& out_;
    std::string out_dir_;
    std::unique_ptr<Simulation> sim_;
    std::unique_ptr<PumaInverseKinematics> ik_;  // null when the model is not a kit PUMA
    ControlParameters params_;
    Representation typed_rep_ = Representation::Quaternion;
    std::unique_ptr<Gather> gather_;
    double next_gather_ = 0.0;
    std::array<double, 3> gather_energy_{};  // E, W, W_f when the gather started
    std::string integrator_ = "rkm";
    double accuracy_ = 1e-6;
    double servo_ = 1000.0;
    std::vector<std::string> script_dirs_;
};

}  // namespace osclab
