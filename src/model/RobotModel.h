#pragma once
// The description of a serial arm: geometry (DH rows or general joint frames), mass properties,
// motors, friction, limits, tool and gravity. Pure data, no Simbody: a RobotModel is what a model
// file says, checked, in SI units and link-side quantities. The Simbody plant (Plant.h) is built
// from it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

namespace osclab {

/// Which Denavit–Hartenberg convention the rows use.
///  - Modified (Craig 1989): row i holds α(i−1), a(i−1), d(i), θ-offset(i); joint i rotates about
///    z(i); ᵢ₋₁Tᵢ = RotX(α) TransX(a) RotZ(θ) TransZ(d).
///  - Standard: row i holds d(i), a(i), α(i), θ-offset(i); joint i rotates about z(i−1);
///    ᵢ₋₁Tᵢ = RotZ(θ) TransZ(d) TransX(a) RotX(α).
enum class DhConvention { Modified, Standard };

/// One DH row. θ = q + theta_offset. Lengths in m, angles in rad.
struct DhRow {
    double alpha = 0.0;
    double a = 0.0;
    double d = 0.0;
    double theta_offset = 0.0;
};

/// Mass properties of a rigid body: mass (kg), centre of mass (m) and inertia about the centre
/// of mass (kg·m²), both expressed in the body's own frame.
struct MassProperties {
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();
};

/// Link-side joint friction: τ_f(q̇) = viscous·q̇ + [Tc + (Ts − Tc)·exp(−(q̇/v_s)²)]·tanh(q̇/v_ε),
/// with Tc = coulomb_pos for q̇ > 0 and coulomb_neg for q̇ < 0 (both stored as magnitudes ≥ 0) and
/// Ts the static (breakaway) level (0 means "same as Tc": no Stribeck bump).
struct Friction {
    double viscous = 0.0;       // N·m·s/rad
    double coulomb_pos = 0.0;   // N·m
    double coulomb_neg = 0.0;   // N·m, magnitude
    double static_level = 0.0;  // N·m
};

/// How a joint moves: about its axis (q in rad) or along it (q in m).
enum class JointType { Revolute, Prismatic };

/// A joint's place in the chain, in general form (URDF's): link frame i = link frame i−1 · X_PJ ·
/// motion(q) · X_ML, where motion(q) is the rotation by q about `axis` (revolute) or the
/// translation q·axis (prismatic). X_PJ places the joint frame J in the parent link frame at
/// q = 0, `axis` is a unit vector in J, and X_ML places the link frame in the moved joint frame
/// (identity for URDF and modified DH; the a, d, α offsets for standard DH, whose motion comes
/// first). jointFrame() (Kinematics.h) gives every joint's, whatever the model's geometry.
struct JointFrame {
    JointType type = JointType::Revolute;
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d X_ML = Eigen::Isometry3d::Identity();
};

/// How a model gives its joints' places: DH rows (`dh`, with the model's convention) or general
/// joint frames (`frame`, from URDF).
enum class Geometry { Dh, JointFrames };

/// One joint with the link it moves.
struct Joint {
    std::string name;
    DhRow dh;                    ///< the joint's place when the model's geometry is Dh
    JointFrame frame;            ///< the joint's place when the model's geometry is JointFrames
    MassProperties link;         // in link frame i (the frame the DH convention attaches to link i)
    double motor_inertia = 0.0;  // reflected to the link side, kg·m² (adds to diag of M)
    Friction friction;           // link side
    double q_min = -std::numeric_limits<double>::infinity();
    double q_max = std::numeric_limits<double>::infinity();
    double torque_limit = std::numeric_limits<double>::infinity();    // N·m, |Γ| ≤ limit
    double velocity_limit = std::numeric_limits<double>::infinity();  // rad/s (m/s), |q̇| ≤ limit
};

/// An end-effector body rigidly fixed to the last link, and the operational point.
struct Tool {
    bool has_body = false;
    Eigen::Matrix4d T_last_tool = Eigen::Matrix4d::Identity();  // tool frame in last link frame
    MassProperties body;                                        // in the tool frame
    Eigen::Vector3d p_tool_op = Eigen::Vector3d::Zero();  // operational point in tool frame, m
};

/// Smoothing of the friction model (numerical, not physical; see Friction).
struct FrictionSmoothing {
    double coulomb_velocity = 1e-3;   // v_ε, rad/s: tanh width of the Coulomb step
    double stribeck_velocity = 0.05;  // v_s, rad/s: decay of the static level
};

/// Stiffness of the joint-limit stops (a spring-damper engaging past q_min / q_max).
struct JointStops {
    double stiffness = 1e4;    // N·m/rad
    double dissipation = 1.0;  // Hunt–Crossley style, s/rad
};

/// The model's mass properties as bodies Simbody accepts plus one constant joint-space inertia,
/// with the joint-space dynamics M(q), b(q, q̇), G(q) unchanged (how: RealizedInertia.h).
struct RealizedInertias {
    std::vector<MassProperties> link;  ///< realizable mass properties, one per joint (link frame)
    Eigen::MatrixXd M_add;             ///< n×n constant joint-space inertia, symmetric PSD
    std::vector<std::string> notes;    ///< one line per link whose inertia was split
};

/// A serial revolute arm. Every quantity is SI and link-side; angles in radians.
struct RobotModel {
    std::string name;
    std::string source_file;            // where it was loaded from, for messages
    std::string chain_base, chain_tip;  ///< a URDF model's chain: the links it runs between
    Geometry geometry = Geometry::Dh;
    DhConvention convention = DhConvention::Modified;  ///< of the DH rows (Geometry::Dh)
    std::vector<Joint> joints;
    Tool tool;
    Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // in the base frame, m/s²
    FrictionSmoothing friction_smoothing;
    JointStops joint_stops;
    std::vector<std::string> warnings;  // things the loader accepted but a user should know
    /// The realization of the mass properties above, computed once by the model loader and
    /// handed to the plant. Empty for a model built in code (the plant realizes it then); code
    /// that edits a loaded model's mass properties or motor inertias must reset it (`= {}`).
    RealizedInertias realized;

    int dof() const { return static_cast<int>(joints.size()); }
};

}  // namespace osclab
