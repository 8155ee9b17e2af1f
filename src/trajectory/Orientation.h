#pragma once
// Orientation representations, their E and E⁺ matrices, aliasing, and orientation errors.
// Pure math (Eigen only). Formulas: docs/orientation.md.
//
// For a representation with parameters θ (k of them) and the angular velocity ω of the frame,
// expressed in the base frame:   θ̇ = E_o(θ) ω,   ω = E⁺_o(θ) θ̇   (E_o is k×3, E⁺_o is 3×k).
// The operational-space vector is x = [p; θ] and, as in the lab, E = diag(1₃, E_o) ((3+k)×6),
// E⁺ = diag(1₃, E⁺_o) (6×(3+k)), so that ẋ = E [v; ω] and [v; ω] = E⁺ ẋ.

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace osclab {

enum class Representation {
    Quaternion,  ///< (λ0, λ1, λ2, λ3) = (w, x, y, z), unit norm
    EulerZYZ,  ///< (φ, θ, ψ): R = Rz(φ) Ry(θ) Rz(ψ) — the lab's "Euler angles y-convention"
    EulerZXZ,  ///< (φ, θ, ψ): R = Rz(φ) Rx(θ) Rz(ψ)
    RollPitchYaw,      ///< (roll, pitch, yaw) about fixed X, Y, Z: R = Rz(yaw) Ry(pitch) Rx(roll)
    RotationVector,    ///< r = φ·u (3-parameter axis-angle): R = exp([r]×)
    DirectionCosines,  ///< the 9 entries of R, row by row
    AxisAngle,         ///< (ux, uy, uz, φ): input only, converted to another representation
};

/// Up to 9 orientation parameters, up to 12 entries of x, without heap allocation.
using OrientationParams = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 9, 1>;
using OperationalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;
using OrientationE = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 9, 3>;       ///< k×3
using OrientationEplus = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 9>;   ///< 3×k
using OperationalE = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 12, 6>;      ///< (3+k)×6
using OperationalEplus = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 12>;  ///< 6×(3+k)

/// E(θ) does not exist: the representation is singular at θ (Euler angles whose middle angle
/// makes the first and last axes line up, a rotation vector of length 2πk, k ≥ 1). what() says
/// which representation and where.
class RepresentationSingular : public std::domain_error {
  public:
    using std::domain_error::domain_error;
};

/// Canonical name ("quaternion", "euler-zyz", "euler-zxz", "rpy", "rotvec", "dcm",
/// "axis-angle").
std::string representationName(Representation rep);

/// Parses a name or alias (case-insensitive): quaternion|quat, euler-zyz|zyz|euler-y|euler,
/// euler-zxz|zxz, rpy|roll-pitch-yaw|xyz, rotvec|rotation-vector, dcm|matrix|direction-cosines,
/// axis-angle. Throws std::invalid_argument listing the accepted names.
Representation parseRepresentation(const std::string& name);

/// Number of orientation parameters k: 4, 3, 3, 3, 3, 9, 4.
int parameterCount(Representation rep);

/// Whether the parameters are angles (typed in degrees by people): Euler angles, roll-pitch-yaw,
/// the rotation vector, and the angle of axis-angle (its last entry only).
bool hasAngles(Representation rep);

/// The rotation matrix of parameters θ (size k). Quaternions and axes are normalized; throws
/// std::invalid_argument on a wrong size, a zero quaternion or a zero axis.
Eigen::Matrix3d toRotation(Representation rep, const OrientationParams& theta);

/// Parameters of R. With `reference` (size k), the equivalent closest to it: Euler angles and
/// rotation vectors moved by multiples of 2π (and to the other Euler branch when closer), the
/// quaternion sign with q·q_ref ≥ 0; at an Euler singularity the free angle is taken from the
/// reference. Without, quaternions have w ≥ 0 and angles lie in (−π, π]. Axis-angle: the axis is
/// returned with the angle in [0, π].
OrientationParams toParameters(Representation rep, const Eigen::Matrix3d& R,
                               const OrientationParams* reference = nullptr);

/// The equivalent of θ closest to `reference` (same rotation).
OrientationParams alias(Representation rep, const OrientationParams& theta,
                        const OrientationParams& reference);

/// E⁺_o(θ), 3×k: ω = E⁺_o θ̇. Always defined. Throws std::logic_error for AxisAngle.
OrientationEplus orientationEplus(Representation rep, const OrientationParams& theta);

/// E_o(θ), k×3: θ̇ = E_o ω. Throws RepresentationSingular at a singularity and
/// std::logic_error for AxisAngle.
OrientationE orientationE(Representation rep, const OrientationParams& theta);

/// |det E⁺_o| for 3-parameter representations (|sin θ| for proper Euler angles, |cos pitch| for
/// roll-pitch-yaw, and for the rotation vector 2(1 − cos φ)/φ²); 1 for the others.
double singularityMeasure(Representation rep, const OrientationParams& theta);

/// θ of R in `rep`, E_o (θ̇ = E_o ω, k×3) and E⁺_o (ω = E⁺_o θ̇, 3×k): what `osclab inspect
/// --orientation` and Python's `osclab.quantities` report (the lab's g_E, g_Einverse).
struct OrientationReport {
    OrientationParams theta;
    OrientationE E;  ///< empty when E_o does not exist at θ
    OrientationEplus Eplus;
    std::string E_singular;  ///< why E_o does not exist here ("" when it does)
};
OrientationReport orientationReport(Representation rep, const Eigen::Matrix3d& R);

/// x = [p; θ] helpers and the full E, E⁺ with the identity block for the linear part.
OperationalE operationalE(Representation rep, const OperationalVector& x);
OperationalEplus operationalEplus(Representation rep, const OperationalVector& x);

/// The lab's orientation error E⁺_o(θ)(θ − θ_d), 3-vector (θ_d aliased to θ first).
Eigen::Vector3d labOrientationError(Representation rep, const OrientationParams& theta,
                                    const OrientationParams& theta_d);

/// The exact orientation error: the rotation vector e (base frame) with R = exp([e]×) R_d,
/// e = log(R R_dᵀ) = R_d log(R_dᵀ R); |e| is the angle between the two orientations, in [0, π].
Eigen::Vector3d rotationError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_d);

/// exp([r]×) and log for rotation vectors (log returns |r| ∈ [0, π]).
Eigen::Matrix3d expRotation(const Eigen::Vector3d& r);
Eigen::Vector3d logRotation(const Eigen::Matrix3d& R);

/// The rotation matrix closest to M in the Frobenius norm (SVD, det = +1).
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M);

}  // namespace osclab
