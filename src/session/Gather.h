#pragma once
// Gather files: the shell's record of a run (startgather / stopgather), one CSV row per sample
// with a JSON sidecar FILE.json, and the reader the studies analyse them with. One typed row
// serves both, so the layout (docs/shell.md) is written down once: gatherColumns().

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/Files.h"
#include "model/UrdfModel.h"

namespace osclab {

/// One sample of a run. Base frame W, SI units, angles in rad; n = the model's joints.
struct GatherRow {
    double t = 0;                                    ///< s
    Eigen::VectorXd q, dq, tau;                      ///< n each: rad, rad/s, applied N·m
    Eigen::Vector3d p = Eigen::Vector3d::Zero();     ///< tip position p_WT (x y z)
    Eigen::Vector4d quat = Eigen::Vector4d::Zero();  ///< tip orientation (w x y z), w ≥ 0
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();  ///< [v; ω]
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();   ///< tip linear acceleration
    Eigen::Vector3d p_d = Eigen::Vector3d::Zero();     ///< desired position
    Eigen::Vector4d quat_d = Eigen::Vector4d::Zero();  ///< desired orientation (w x y z)
    Eigen::Matrix<double, 6, 1> twist_d = Eigen::Matrix<double, 6, 1>::Zero();  ///< desired [v; ω]
    std::string mode;            ///< the shell command of the controller
    bool singular = false;       ///< the lab's singularity flag
    double ke = 0, pe = 0;       ///< kinetic and potential energy, J
    double sigma_min = 0;        ///< σ_min(J)
    double cond_lambda = 0;      ///< cond(Λ) (∞ at a singular J)
    bool fallback = false;       ///< the command came from the singularity fallback or damping
    double work = 0, fwork = 0;  ///< actuator and friction work since the start, J
    double ebal = 0;  ///< E − E₀ − (W − W₀) − (W_f − W_f0) since the gather began, J
    double qerr = 0, uerr = 0;  ///< largest constraint errors
    /// A redundant arm's null space under an operational mode (control/NullSpace.h), else 0:
    /// ‖NᵀΓ₀‖ (N·m), ‖q − q_p‖ (rad) and the self-motion ‖N q̇‖ (rad/s).
    double null_tau = 0, posture_err = 0, self_motion = 0;
    double null_power = 0;  ///< W, (NᵀΓ₀)·q̇: the power of the null-space torque

    /// With a scene (contact/Scene.h) the row also holds the contact, in columns of its own
    /// after the others; without one a gather file is as it was.
    bool has_contact = false;
    /// The wrist sensor's reading and the true contact wrench on the tool, [f; m about the
    /// operational point] in the base frame (N, N·m).
    Eigen::Matrix<double, 6, 1> wrench_sensed = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> wrench_true = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Vector3d force_d = Eigen::Vector3d::Zero();        ///< the force task's desired force, N
    double depth = 0;                                         ///< the deepest contact's depth, m
    Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< its point p_WC, m
    double slip = 0;    ///< the tool's tangential speed there, m/s
    double cpower = 0;  ///< the contact wrench's power on the tool, W
    double ediss = 0;   ///< energy the contact dissipated since the gather began, J
    int phase = 0;      ///< the force task's phase: 0 none, 1 approach, 2 contact, 3 release
};

/// The CSV header for an n-joint arm: t, q1..qn, dq1..dqn, tau1..taun, then the tip, desired
/// and diagnostic columns in GatherRow's order; with `contact`, then the contact's columns.
std::vector<std::string> gatherColumns(int joints, bool contact = false);

/// A row's values in the order of gatherColumns (the mode column, text, as NaN).
std::vector<double> gatherValues(const GatherRow& row);

/// Writes a gather file: the header and the sidecar at once, then one row per write(), each
/// reaching the OS at once, so a file cut short by an error or a signal is complete up to its
/// last row. A row the disk cannot take is cut off again: the file on disk always ends with a
/// whole row.
class GatherWriter {
  public:
    /// Opens `path` (refusing an existing file unless `overwrite`; creating its folder), writes
    /// the header and FILE.json with `sidecar_json`. Throws io::FileError when a file cannot be
    /// written, std::runtime_error naming the file for an existing one.
    GatherWriter(const std::string& path, int joints, double rate, bool overwrite,
                 const std::string& sidecar_json, bool contact = false);
    /// One row (its vectors of size `joints`). Throws io::FileError (the row not written).
    void write(const GatherRow& row);
    /// Replaces FILE.json with `sidecar_json`, whole: written beside it, then renamed over it.
    /// Throws io::FileError naming the file when it cannot be written.
    void writeSidecar(const std::string& sidecar_json) const;
    /// Closes the file, checked. Throws io::FileError.
    void close() { out_.close(); }
    double rate() const { return rate_; }
    const std::string& path() const { return path_; }
    long rows() const { return rows_; }  ///< written so far

  private:
    std::string path_;
    int joints_;
    double rate_;
    bool contact_;
    long rows_ = 0;
    io::LineFile out_;
    std::string line_;  // reused: no allocation per row once grown
};

/// A gather file read back (pure: the same rows from the same file).
class GatherFile {
  public:
    /// Throws std::runtime_error naming the file and line when it cannot be read, its header is
    /// not a gather header, or a row has the wrong number of cells or a malformed number.
    explicit GatherFile(const std::string& path);
    const std::string& path() const { return path_; }
    int joints() const { return joints_; }
    bool hasContact() const { return contact_; }  ///< the file has the contact's columns
    std::size_t size() const { return rows_.size(); }
    const GatherRow& operator[](std::size_t i) const { return rows_[i]; }
    const std::vector<GatherRow>& rows() const { return rows_; }

  private:
    std::string path_;
    int joints_ = 0;
    bool contact_ = false;
    std::vector<GatherRow> rows_;
};

/// The model a gather file's sidecar (FILE.json) names: its "model" file and, for a URDF model,
/// the chain's "base" and "tip" links.
struct SidecarModel {
    std::string path;  ///< empty when there is no sidecar, it is not JSON or it names none
    UrdfChain chain;
};
SidecarModel sidecarModel(const std::string& gather_path);

}  // namespace osclab
