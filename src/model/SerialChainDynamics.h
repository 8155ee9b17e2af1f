#pragma once
// Joint-space terms of a serial chain of revolute and prismatic joints from its world-frame
// geometry: pure Eigen,
// no Simbody. The plant's fast path (OperationalSpace.h) feeds it the body poses the plant has
// already realized; the result matches Simbody's own operators (tested).
//
// Inputs, all in the base frame W, for joints i = 0..n−1 and rigid bodies k:
//   z_i, o_i   unit axis and a point on the axis of joint i
//   body k     mass m_k, centre of mass c_k, inertia about the COM I_k; moved by joint joint_k
//              (and by every joint before it)
// Spatial vectors are taken about W's origin: motion (ω, v_O), force (n_O, f).
//   S_i = (z_i, o_i × z_i), or (0, z_i) when it slides          motion subspace of joint i
//   M_ij = S_iᵀ I^c_max(i,j) S_j                              composite rigid bodies
//   b = RNEA(q̈ = 0, g = 0):  V_i = V_{i−1} + S_i q̇_i,  A_i = A_{i−1} + (V_i ×m S_i) q̇_i,
//       F_k = I_k A + V ×f I_k V,  b_i = S_iᵀ Σ_{outboard} F
//   G_i = −z_i · ((h^c_i − m^c_i o_i) × g),   h = m c (first mass moment); −m^c_i z_i · g sliding

#include <Eigen/Core>
#include <vector>

namespace osclab {

struct ChainBody {
    int joint = 0;  ///< the joint that moves this body (bodies welded to a link share its joint)
    double mass = 0.0;
    Eigen::Vector3d com_W = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia_com_W = Eigen::Matrix3d::Zero();
};

/// A body of the given mass, centre of mass and inertia about it (in its own frame), placed at
/// rotation R and origin p in the base frame, moved by `joint`.
inline ChainBody placeBody(int joint, double mass, const Eigen::Vector3d& com,
                           const Eigen::Matrix3d& inertia_com, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& p) {
    ChainBody b;
    b.joint = joint;
    b.mass = mass;
    b.com_W = R * com + p;
    b.inertia_com_W.noalias() = R * inertia_com * R.transpose();
    return b;
}

/// Scratch and results for one chain size (no allocation after construction).
class SerialChainDynamics {
  public:
    SerialChainDynamics(int dof, int bodies);

    /// Geometry of the current configuration (sizes dof, bodies; bodies ordered by joint). The
    /// axes are read here and set through setJointAxis.
    std::vector<Eigen::Vector3d> axis, origin;
    std::vector<ChainBody> body;
    /// Per joint, constant: it slides along its axis, S_i = (0, z_i), instead of turning about it.
    std::vector<char> prismatic;

    /// Joint i's axis z_i through the point o_i (and the moment o_i × z_i every S_i uses).
    void setJointAxis(int i, const Eigen::Vector3d& z, const Eigen::Vector3d& o) {
        axis[i] = z;
        origin[i] = o;
        moment_[i] = o.cross(z);
    }

    /// Column i of the geometric Jacobian of a point p_W moved by joint i and every joint before
    /// it: [z_i × (p_W − o_i); z_i] (revolute), [z_i; 0] (prismatic).
    template <typename Column>
    void jacobianColumn(int i, const Eigen::Vector3d& p_W, Column&& col) const {
        if (prismatic[i]) {
            col.template head<3>() = axis[i];
            col.template tail<3>().setZero();
        } else {
            col.template head<3>() = axis[i].cross(p_W - origin[i]);
            col.template tail<3>() = axis[i];
        }
    }

    /// Spatial and composite inertias from `body`: call after setting the geometry, before the
    /// compute functions.
    void updateInertias();
    /// M_rigid (n×n).
    void computeMassMatrix(Eigen::MatrixXd& M) const;
    /// G (n) for gravity g (m/s², base frame).
    void computeGravity(const Eigen::Vector3d& g, Eigen::VectorXd& G) const;
    /// Spatial velocity V = (ω, v_O) and velocity-product acceleration A(q̈ = 0, g = 0) of every
    /// joint's link at joint velocities dq. Needed by computeBias and tipBiasAcceleration.
    void computeVelocityProducts(const Eigen::VectorXd& dq);
    /// b (n): after computeVelocityProducts.
    void computeBias(Eigen::VectorXd& b);
    /// J̇q̇ of a point p_W fixed to the last link: [classical linear; angular] acceleration at
    /// q̈ = 0, after computeVelocityProducts: a = a_O + α × p + ω × (v_O + ω × p).
    Eigen::Matrix<double, 6, 1> tipBiasAcceleration(const Eigen::Vector3d& p_W) const;

  private:
    // S_i = (w, v): (z_i, o_i × z_i) turning, (0, z_i) sliding.
    void motion(int i, Eigen::Vector3d& w, Eigen::Vector3d& v) const {
        if (prismatic[i]) {
            w.setZero();
            v = axis[i];
        } else {
            w = axis[i];
            v = moment_[i];
        }
    }
    // S_iᵀ (n, f): the generalized force of a spatial force on joint i.
    double project(int i, const Eigen::Vector3d& n, const Eigen::Vector3d& f) const {
        return prismatic[i] ? axis[i].dot(f) : axis[i].dot(n) + moment_[i].dot(f);
    }
    struct Spatial {  // inertia about W's origin
        Eigen::Matrix3d I_O;
        Eigen::Vector3d h;
        double m;
    };
    std::vector<Eigen::Vector3d> moment_;  // o_i × z_i
    std::vector<Spatial> body_inertia_;
    std::vector<Spatial> composite_;  // per joint: all bodies outboard of (and on) it
    std::vector<Eigen::Vector3d> force_n_, force_f_;  // per joint: its bodies' spatial force
    std::vector<Eigen::Vector3d> w_, v_, aw_, av_;    // per joint link: V and A(q̈ = 0)
};

}  // namespace osclab
