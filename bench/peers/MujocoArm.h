#pragma once
// MuJoCo 2.2.2 on the same arm: an MJCF generated from the model (one body per link placed by its
// DH row, a hinge per joint with armature = reflected motor inertia, explicit inertials, the tool
// as a child body, a site at the operational point). MuJoCo refuses the kit's non-realizable
// inertias when it compiles the XML, so valid placeholders are compiled and the compiled model's
// body_mass, body_ipos, body_iquat and body_inertia are overwritten with the model's own values
// (principal axes of its tensor), then mj_setConst. Computation: mj_jacSite, mj_fullM, mj_solveM,
// qfrc_bias by mj_rne; J̇q̇ from cdof_dot and qvel (2.2.2 has no mj_jacDot).

#include <string>

#include "peers/OpSpaceSet.h"

struct mjModel_;
struct mjData_;

namespace osclab::peers {

class MujocoArm {
  public:
    /// Throws std::runtime_error with MuJoCo's message when the generated model does not load.
    explicit MujocoArm(const RobotModel& model);
    /// MuJoCo's own import of the URDF file `urdf_path` (mj_loadXML), the file `model` was read
    /// from: its joints found by name, in the model's order; the model's reflected motor inertia
    /// as each dof's armature, the model's gravity; the operational point taken on the last
    /// moving body at the model's tool offset (mj_jac), as URDF has no site. MuJoCo's compiler
    /// diagonalizes each inertia with an eigensolver good to about 1e-7 relative (fr3_link7's
    /// ixx: 2.10924033e-4 compiled, 2.10923892e-4 in the file); with `exact_inertia` each moving
    /// body's principal moments and axes are set again from the file's tensor (as read into
    /// `model`), everything else staying MuJoCo's; the compiler then balances the inertias it
    /// would refuse (balanceinertia, on a copy of the file), as they are replaced.
    MujocoArm(const std::string& urdf_path, const RobotModel& model, bool exact_inertia = false);
    ~MujocoArm();
    MujocoArm(const MujocoArm&) = delete;
    MujocoArm& operator=(const MujocoArm&) = delete;
    int dof() const { return n_; }

    void poseAndJacobian(const Eigen::VectorXd& q, OpSpaceSet& out);
    void massMatrix(const Eigen::VectorXd& q, OpSpaceSet& out);
    void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, OpSpaceSet& out);

    /// The MJCF it compiled (before the inertias were overwritten).
    const std::string& mjcf() const { return xml_; }
    mjModel_* model() { return m_; }
    mjData_* data() { return d_; }
    /// The full set at the state already in data() (after mj_forward or mj_step): for a
    /// controller running inside a MuJoCo simulation.
    void computeAtCurrentState(OpSpaceSet& out);
    /// The full set when mjData already holds the position stage (kinematics, com, M factored)
    /// and qvel, as after mj_forward.
    void computeAfterPositionStage(OpSpaceSet& out) {
        readPoseAndJacobian(out);
        readRest(out);
    }

  private:
    void positionStage(const Eigen::VectorXd& q);
    void readPoseAndJacobian(OpSpaceSet& out);
    void readRest(OpSpaceSet& out);

    mjModel_* m_ = nullptr;
    mjData_* d_ = nullptr;
    void allocate();
    int n_ = 0, site_ = -1;  // the operational site (the generated MJCF), or -1 (URDF)
    int tool_body_ = 0;      // the body the operational point is fixed to
    Eigen::Vector3d p_local_ = Eigen::Vector3d::Zero();      // the point in that body (URDF)
    Eigen::Matrix3d R_local_ = Eigen::Matrix3d::Identity();  // the tool axes in it (URDF)
    std::string xml_;
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp_, jacr_;
    Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> rows_, solved_;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Mfull_;
    Eigen::VectorXd bias_, zero_;
    std::vector<int> site_dofs_;  // dofs that move the site's body
};

}  // namespace osclab::peers
