#include "trajectory/Orientation.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <sstream>

namespace osclab {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Below this |det E⁺| an Euler sequence is treated as singular when converting from R (its first
// and last angles are then not separable), and E does not exist.
constexpr double kEulerSplitEps = 1e-12;
constexpr double kSingularEps = 1e-9;

Matrix3d skew(const Vector3d& v) {
    Matrix3d S;
    S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return S;
}

double wrapPi(double angle) {
    const double a = std::remainder(angle, kTwoPi);  // in [−π, π]
    return a <= -M_PI ? a + kTwoPi : a;
}

// The equivalent angle + 2πk closest to `reference`: the difference from the reference is
// brought into (−π, π], so an exact half-turn ties to +π whatever the reference's own 2πk (the
// rule does not depend on how the reference is written: docs/orientation.md, "Ties").
double wrapNear(double angle, double reference) { return reference + wrapPi(angle - reference); }

// ---- Euler sequences: R = Rot(a1, t1) Rot(a2, t2) Rot(a3, t3), intrinsic ------------------------

struct Sequence {
    int a1, a2, a3;
    bool reversed;  // parameters are (t3, t2, t1) (roll-pitch-yaw)
    bool proper() const { return a1 == a3; }
};

Sequence sequenceOf(Representation rep) {
    switch (rep) {
        case Representation::EulerZYZ:
            return {2, 1, 2, false};
        case Representation::EulerZXZ:
            return {2, 0, 2, false};
        case Representation::RollPitchYaw:
            return {2, 1, 0, true};  // Rz(yaw) Ry(pitch) Rx(roll)
        default:
            assert(!"eulerAxes: not an Euler sequence");  // callers pass Euler representations
            return {2, 1, 2, false};
    }
}

Vector3d sequenceAngles(const Sequence& s, const OrientationParams& theta) {
    return s.reversed ? Vector3d(theta[2], theta[1], theta[0])
                      : Vector3d(theta[0], theta[1], theta[2]);
}

OrientationParams sequenceParams(const Sequence& s, const Vector3d& t) {
    OrientationParams out(3);
    if (s.reversed) {
        out << t[2], t[1], t[0];
    } else {
        out << t[0], t[1], t[2];
    }
    return out;
}

Matrix3d axisRotation(int axis, double angle) {
    return AngleAxisd(angle, Vector3d::Unit(axis)).toRotationMatrix();
}

// ω = t1' a1 + t2' R1 a2 + t3' R1 R2 a3: the columns of E⁺ in sequence order.
Matrix3d sequenceEplus(const Sequence& s, const Vector3d& t) {
    const Matrix3d R1 = axisRotation(s.a1, t[0]);
    const Matrix3d R12 = R1 * axisRotation(s.a2, t[1]);
    Matrix3d C;
    C.col(0) = Vector3d::Unit(s.a1);
    C.col(1) = R1 * Vector3d::Unit(s.a2);
    C.col(2) = R12 * Vector3d::Unit(s.a3);
    return C;
}

// The rotation angle of A about coordinate axis i, for A a rotation about that axis.
double angleAbout(int i, const Matrix3d& A) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    return std::atan2(A(k, j), A(j, j));
}

// The two solution branches of R, each in (−π, π], and whether R is at the sequence's singularity
// (then the branches share t2 and the split of t1/t3 is taken from `t3_free`).
Vector3d eulerFromRotation(const Sequence& s, const Matrix3d& R, double t3_free, bool& singular,
                           Vector3d& other) {
    Vector3d t = R.eulerAngles(s.a1, s.a2, s.a3);
    const double det = std::abs(sequenceEplus(s, t).determinant());
    singular = det < kEulerSplitEps;
    if (singular) {
        // t2 is 0 or π (proper) / ±π/2 (Tait-Bryan); only t1 ± t3 is determined.
        t[2] = t3_free;
        const Matrix3d A =
            R * axisRotation(s.a3, t[2]).transpose() * axisRotation(s.a2, t[1]).transpose();
        t[0] = angleAbout(s.a1, A);
        other = t;
        return t;
    }
    t = Vector3d(wrapPi(t[0]), wrapPi(t[1]), wrapPi(t[2]));
    other = s.proper() ? Vector3d(t[0] + M_PI, -t[1], t[2] + M_PI)
                       : Vector3d(t[0] + M_PI, M_PI - t[1], t[2] + M_PI);
    other = Vector3d(wrapPi(other[0]), wrapPi(other[1]), wrapPi(other[2]));
    return t;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

void checkSize(Representation rep, const OrientationParams& theta, const char* who) {
    if (theta.size() != parameterCount(rep)) {
        std::ostringstream msg;
        msg << who << ": " << representationName(rep) << " has " << parameterCount(rep)
            << " parameters, got " << theta.size();
        throw std::invalid_argument(msg.str());
    }
}

Eigen::Quaterniond quaternionOf(const OrientationParams& theta) {
    const Eigen::Vector4d q(theta[0], theta[1], theta[2], theta[3]);
    const double n = q.norm();
    if (!(n > 1e-12)) throw std::invalid_argument("quaternion has zero length");
    return Eigen::Quaterniond(q[0] / n, q[1] / n, q[2] / n, q[3] / n);
}

}  // namespace

std::string representationName(Representation rep) {
    switch (rep) {
        case Representation::Quaternion:
            return "quaternion";
        case Representation::EulerZYZ:
            return "euler-zyz";
        case Representation::EulerZXZ:
            return "euler-zxz";
        case Representation::RollPitchYaw:
            return "rpy";
        case Representation::RotationVector:
            return "rotvec";
        case Representation::DirectionCosines:
            return "dcm";
        case Representation::AxisAngle:
            return "axis-angle";
    }
    return "?";
}

Representation parseRepresentation(const std::string& name) {
    const std::string n = lower(name);
    if (n == "quaternion" || n == "quat") return Representation::Quaternion;
    if (n == "euler-zyz" || n == "zyz" || n == "euler-y" || n == "euler") {
        return Representation::EulerZYZ;
    }
    if (n == "euler-zxz" || n == "zxz") return Representation::EulerZXZ;
    if (n == "rpy" || n == "roll-pitch-yaw" || n == "xyz") return Representation::RollPitchYaw;
    if (n == "rotvec" || n == "rotation-vector") return Representation::RotationVector;
    if (n == "dcm" || n == "matrix" || n == "direction-cosines") {
        return Representation::DirectionCosines;
    }
    if (n == "axis-angle") return Representation::AxisAngle;
    throw std::invalid_argument("unknown orientation representation '" + name +
                                "' (expected quaternion, euler-zyz, euler-zxz, rpy, rotvec, dcm "
                                "or axis-angle)");
}

int parameterCount(Representation rep) {
    switch (rep) {
        case Representation::Quaternion:
        case Representation::AxisAngle:
            return 4;
        case Representation::DirectionCosines:
            return 9;
        default:
            return 3;
    }
}

bool hasAngles(Representation rep) {
    return rep != Representation::Quaternion && rep != Representation::DirectionCosines;
}

Matrix3d toRotation(Representation rep, const OrientationParams& theta) {
    checkSize(rep, theta, "toRotation");
    switch (rep) {
        case Representation::Quaternion:
            return quaternionOf(theta).toRotationMatrix();
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw: {
            const Sequence s = sequenceOf(rep);
            const Vector3d t = sequenceAngles(s, theta);
            return axisRotation(s.a1, t[0]) * axisRotation(s.a2, t[1]) * axisRotation(s.a3, t[2]);
        }
        case Representation::RotationVector:
            return expRotation(Vector3d(theta[0], theta[1], theta[2]));
        case Representation::DirectionCosines: {
            Matrix3d M;
            M << theta[0], theta[1], theta[2], theta[3], theta[4], theta[5], theta[6], theta[7],
                theta[8];
            return orthonormalize(M);
        }
        case Representation::AxisAngle: {
            const Vector3d u(theta[0], theta[1], theta[2]);
            if (!(u.norm() > 1e-12)) throw std::invalid_argument("axis-angle: the axis is zero");
            return AngleAxisd(theta[3], u.normalized()).toRotationMatrix();
        }
    }
    assert(!"toRotation: unknown representation");  // every enumerator is handled above
    return Matrix3d::Identity();
}

OrientationParams toParameters(Representation rep, const Matrix3d& R,
                               const OrientationParams* reference) {
    if (reference != nullptr) checkSize(rep, *reference, "toParameters reference");
    OrientationParams out(parameterCount(rep));
    switch (rep) {
        case Representation::Quaternion: {
            Eigen::Quaterniond q(R);
            out << q.w(), q.x(), q.y(), q.z();
            const bool flip = reference ? out.dot(*reference) < 0 : q.w() < 0;
            if (flip) out = -out;
            return out;
        }
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw: {
            const Sequence s = sequenceOf(rep);
            const Vector3d ref_t = reference ? sequenceAngles(s, *reference) : Vector3d::Zero();
            bool singular = false;
            Vector3d other;
            Vector3d t = eulerFromRotation(s, R, ref_t[2], singular, other);
            if (reference == nullptr) {
                // Canonical branch: middle angle in [0, π] (proper) or [−π/2, π/2] (Tait-Bryan).
                const bool t_ok = s.proper() ? t[1] >= 0 : std::abs(t[1]) <= M_PI / 2;
                return sequenceParams(s, t_ok ? t : other);
            }
            return alias(rep, sequenceParams(s, t), *reference);
        }
        case Representation::RotationVector: {
            const Vector3d r = logRotation(R);
            out << r.x(), r.y(), r.z();
            return reference ? alias(rep, out, *reference) : out;
        }
        case Representation::DirectionCosines:
            out << R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2);
            return out;
        case Representation::AxisAngle: {
            const AngleAxisd aa(R);
            out << aa.axis().x(), aa.axis().y(), aa.axis().z(), aa.angle();
            return out;
        }
    }
    assert(!"toParameters: unknown representation");  // every enumerator is handled above
    return OrientationParams();
}

OrientationParams alias(Representation rep, const OrientationParams& theta,
                        const OrientationParams& reference) {
    checkSize(rep, theta, "alias");
    checkSize(rep, reference, "alias reference");
    switch (rep) {
        case Representation::Quaternion:
            return theta.dot(reference) < 0 ? OrientationParams(-theta) : theta;
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw: {
            // Both branches, each angle moved by 2πk towards the reference; the closer wins.
            const Sequence s = sequenceOf(rep);
            const Vector3d t = sequenceAngles(s, theta);
            const Vector3d ref = sequenceAngles(s, reference);
            const Vector3d other = s.proper() ? Vector3d(t[0] + M_PI, -t[1], t[2] + M_PI)
                                              : Vector3d(t[0] + M_PI, M_PI - t[1], t[2] + M_PI);
            Vector3d best;
            double best_d = 1e300;
            for (const Vector3d& c : {t, other}) {
                const Vector3d w(wrapNear(c[0], ref[0]), wrapNear(c[1], ref[1]),
                                 wrapNear(c[2], ref[2]));
                const double d = (w - ref).squaredNorm();
                if (d < best_d) best_d = d, best = w;
            }
            return sequenceParams(s, best);
        }
        case Representation::RotationVector: {
            // The same rotation: (φ + 2πk)·u for every integer k (u flips sign through 0).
            const Vector3d r(theta[0], theta[1], theta[2]);
            const Vector3d ref(reference[0], reference[1], reference[2]);
            const double phi = r.norm();
            const Vector3d u =
                phi > 1e-12 ? Vector3d(r / phi)
                            : (ref.norm() > 1e-12 ? Vector3d(ref.normalized()) : Vector3d::UnitZ());
            Vector3d best = r;
            double best_d = (r - ref).squaredNorm();
            const int k0 = static_cast<int>(std::round((ref.dot(u) - phi) / kTwoPi));
            for (int k = k0 - 2; k <= k0 + 2; ++k) {
                const Vector3d c = (phi + kTwoPi * k) * u;
                const double d = (c - ref).squaredNorm();
                if (d < best_d) best_d = d, best = c;
            }
            OrientationParams out(3);
            out << best.x(), best.y(), best.z();
            return out;
        }
        case Representation::DirectionCosines:
        case Representation::AxisAngle:
            return theta;
    }
    assert(!"alias: unknown representation");  // every enumerator is handled above
    return theta;
}

OrientationEplus orientationEplus(Representation rep, const OrientationParams& theta) {
    checkSize(rep, theta, "orientationEplus");
    OrientationEplus Ep(3, parameterCount(rep));
    switch (rep) {
        case Representation::Quaternion: {
            const double l0 = theta[0], l1 = theta[1], l2 = theta[2], l3 = theta[3];
            Ep << -l1, l0, -l3, l2,  //
                -l2, l3, l0, -l1,    //
                -l3, -l2, l1, l0;
            Ep *= 2.0;
            return Ep;
        }
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw: {
            const Sequence s = sequenceOf(rep);
            const Matrix3d C = sequenceEplus(s, sequenceAngles(s, theta));
            if (s.reversed) {
                Ep << C.col(2), C.col(1), C.col(0);
            } else {
                Ep = C;
            }
            return Ep;
        }
        case Representation::RotationVector: {
            // Left Jacobian of SO(3): J_l = 1 + (1 − cos φ)/φ² [r] + (φ − sin φ)/φ³ [r]².
            const Vector3d r(theta[0], theta[1], theta[2]);
            const double phi = r.norm();
            double a, b;
            if (phi < 1e-4) {
                a = 0.5 - phi * phi / 24.0;
                b = 1.0 / 6.0 - phi * phi / 120.0;
            } else {
                a = (1.0 - std::cos(phi)) / (phi * phi);
                b = (phi - std::sin(phi)) / (phi * phi * phi);
            }
            const Matrix3d S = skew(r);
            Ep = Matrix3d::Identity() + a * S + b * S * S;
            return Ep;
        }
        case Representation::DirectionCosines: {
            // Ṙ = [ω]× R; columns of E are vec([e_k]× R), mutually orthogonal with |·|² = 2.
            Ep = 0.5 * orientationE(rep, theta).transpose();
            return Ep;
        }
        case Representation::AxisAngle:
            break;
    }
    throw std::logic_error(
        "axis-angle is an input form only: convert it to another representation");
}

OrientationE orientationE(Representation rep, const OrientationParams& theta) {
    checkSize(rep, theta, "orientationE");
    OrientationE E(parameterCount(rep), 3);
    switch (rep) {
        case Representation::Quaternion: {
            const double l0 = theta[0], l1 = theta[1], l2 = theta[2], l3 = theta[3];
            E << -l1, -l2, -l3,  //
                l0, l3, -l2,     //
                -l3, l0, l1,     //
                l2, -l1, l0;
            E *= 0.5;
            return E;
        }
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw: {
            const Matrix3d Ep = orientationEplus(rep, theta);
            const double det = Ep.determinant();
            if (std::abs(det) < kSingularEps) {
                std::ostringstream msg;
                msg << representationName(rep) << " is singular at (" << theta[0] * 180 / M_PI
                    << ", " << theta[1] * 180 / M_PI << ", " << theta[2] * 180 / M_PI
                    << ") deg: its first and third axes line up, so E does not exist";
                throw RepresentationSingular(msg.str());
            }
            E = Ep.inverse();
            return E;
        }
        case Representation::RotationVector: {
            // E = J_l⁻¹ = 1 − ½[r] + (1/φ² − (1 + cos φ)/(2 φ sin φ)) [r]²; singular at φ = 2πk.
            const Vector3d r(theta[0], theta[1], theta[2]);
            const double phi = r.norm();
            const double measure = singularityMeasure(rep, theta);
            if (phi > M_PI && measure < kSingularEps) {
                std::ostringstream msg;
                msg << "rotvec is singular at |r| = " << phi * 180 / M_PI
                    << " deg (a multiple of 360): E does not exist";
                throw RepresentationSingular(msg.str());
            }
            double c;
            if (phi < 1e-4) {
                c = 1.0 / 12.0 + phi * phi / 720.0;
            } else {
                c = 1.0 / (phi * phi) - (1.0 + std::cos(phi)) / (2.0 * phi * std::sin(phi));
            }
            const Matrix3d S = skew(r);
            E = Matrix3d::Identity() - 0.5 * S + c * S * S;
            return E;
        }
        case Representation::DirectionCosines: {
            const Matrix3d R = toRotation(rep, theta);
            for (int k = 0; k < 3; ++k) {
                const Matrix3d D = skew(Vector3d::Unit(k)) * R;
                for (int i = 0; i < 9; ++i) E(i, k) = D(i / 3, i % 3);
            }
            return E;
        }
        case Representation::AxisAngle:
            break;
    }
    throw std::logic_error(
        "axis-angle is an input form only: convert it to another representation");
}

double singularityMeasure(Representation rep, const OrientationParams& theta) {
    switch (rep) {
        case Representation::EulerZYZ:
        case Representation::EulerZXZ:
        case Representation::RollPitchYaw:
            return std::abs(orientationEplus(rep, theta).determinant());
        case Representation::RotationVector: {
            const double phi = Vector3d(theta[0], theta[1], theta[2]).norm();
            return phi < 1e-4 ? 1.0 - phi * phi / 12.0 : 2.0 * (1.0 - std::cos(phi)) / (phi * phi);
        }
        default:
            return 1.0;
    }
}

OperationalE operationalE(Representation rep, const OperationalVector& x) {
    const int k = parameterCount(rep);
    OperationalE E = OperationalE::Zero(3 + k, 6);
    E.topLeftCorner<3, 3>().setIdentity();
    E.bottomRightCorner(k, 3) = orientationE(rep, x.tail(k));
    return E;
}

OperationalEplus operationalEplus(Representation rep, const OperationalVector& x) {
    const int k = parameterCount(rep);
    OperationalEplus Ep = OperationalEplus::Zero(6, 3 + k);
    Ep.topLeftCorner<3, 3>().setIdentity();
    Ep.bottomRightCorner(3, k) = orientationEplus(rep, x.tail(k));
    return Ep;
}

Vector3d labOrientationError(Representation rep, const OrientationParams& theta,
                             const OrientationParams& theta_d) {
    const OrientationParams d = theta - alias(rep, theta_d, theta);
    return orientationEplus(rep, theta) * d;
}

Vector3d rotationError(const Matrix3d& R, const Matrix3d& R_d) {
    return logRotation(R * R_d.transpose());
}

Matrix3d expRotation(const Vector3d& r) {
    const double phi = r.norm();
    if (phi < 1e-12) return Matrix3d::Identity() + skew(r);
    return AngleAxisd(phi, r / phi).toRotationMatrix();
}

Vector3d logRotation(const Matrix3d& R) {
    const AngleAxisd aa(R);  // Eigen handles angles near 0 and π
    return aa.angle() * aa.axis();
}

Matrix3d orthonormalize(const Matrix3d& M) {
    const Eigen::JacobiSVD<Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix3d D = Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    return svd.matrixU() * D * svd.matrixV().transpose();
}

OrientationReport orientationReport(Representation rep, const Eigen::Matrix3d& R) {
    OrientationReport r;
    r.theta = toParameters(rep, R);
    r.Eplus = orientationEplus(rep, r.theta);
    try {
        r.E = orientationE(rep, r.theta);
    } catch (const RepresentationSingular& e) {
        r.E_singular = e.what();
    }
    return r;
}

}  // namespace osclab
