#include "contact/PlantContact.h"

#include <algorithm>
#include <cmath>

#include "contact/ContactLaw.h"
#include "model/RobotModel.h"

namespace osclab {

using namespace SimTK;

namespace {

Vec3 vec3(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

SimTK::ContactMaterial simbody(const osclab::ContactMaterial& m) {
    return SimTK::ContactMaterial(m.stiffness, m.dissipation, m.mu_static, m.mu_dynamic,
                                  m.mu_viscous);
}

// A box (ContactGeometry::Brick, surface 1) against a sphere (surface 2), which Simbody does not
// track: Simbody's CircularPointContact for the point of the box nearest the sphere's centre C,
// the normal from the box towards C, so that the HertzCircular generator computes the force as it
// does for a half-space. A centre inside the box is pushed out through the nearest face.
class SphereBoxTracker : public ContactTracker {
  public:
    SphereBoxTracker()
        : ContactTracker(ContactGeometry::Brick::classTypeId(),
                         ContactGeometry::Sphere::classTypeId()) {}

    bool trackContact(const Contact& prior, const Transform& X_GB, const ContactGeometry& box,
                      const Transform& X_GS, const ContactGeometry& sphere, Real cutoff,
                      Contact& current) const override {
        const Vec3& h = ContactGeometry::Brick::getAs(box).getHalfLengths();
        const Real r = ContactGeometry::Sphere::getAs(sphere).getRadius();
        const Vec3 p_BC = ~X_GB * X_GS.p();  // the sphere's centre in the box's frame
        Vec3 q;                              // the nearest point of the box's surface
        Vec3 n;                              // outward normal there
        bool inside = true;
        for (int i = 0; i < 3; ++i) {
            q[i] = std::clamp(p_BC[i], -h[i], h[i]);
            inside = inside && std::abs(p_BC[i]) < h[i];
        }
        Real distance;  // of C from the surface, negative inside
        if (!inside) {
            const Vec3 d = p_BC - q;
            distance = d.norm();
            if (distance < SignificantReal) return false;  // on an edge: no normal yet
            n = d / distance;
        } else {
            int face = 0;
            Real least = Infinity;
            for (int i = 0; i < 3; ++i) {
                if (h[i] - std::abs(p_BC[i]) < least) {
                    least = h[i] - std::abs(p_BC[i]);
                    face = i;
                }
            }
            n = Vec3(0);
            n[face] = p_BC[face] >= 0 ? 1 : -1;
            q[face] = n[face] * h[face];
            distance = -least;
        }
        const Real depth = r - distance;
        if (depth <= -cutoff) {
            current.clear();
            return true;
        }
        const Transform X_BS(~X_GB.R() * X_GS.R(), p_BC);
        current = CircularPointContact(prior.getSurface1(), Infinity, prior.getSurface2(), r, X_BS,
                                       r, depth, q - n * (depth / 2), UnitVec3(n, true));
        return true;
    }
};

}  // namespace

PlantContact::PlantContact(MultibodySystem& system, SimbodyMatterSubsystem& matter,
                           const MobilizedBody& tool_body, const Transform& X_BT,
                           const Transform& X_BS, Scene scene)
    : system_(system), tool_body_(tool_body), X_BT_(X_BT), X_BS_(X_BS), scene_(std::move(scene)) {
    tracker_ = std::make_unique<ContactTrackerSubsystem>(system);
    tracker_->adoptContactTracker(new SphereBoxTracker);  // the subsystem takes ownership
    contact_ = std::make_unique<CompliantContactSubsystem>(system, *tracker_);
    contact_->setTrackDissipatedEnergy(true);
    contact_->setTransitionVelocity(scene_.transition_velocity);

    // The surfaces in one clique: Ground's surfaces never touch each other.
    const ContactCliqueId ground = ContactSurface::createNewContactClique();
    Body& g = matter.updGround().updBody();
    for (const Surface& s : scene_.surfaces) {
        const SimTK::ContactMaterial m = simbody(s.material);
        if (s.kind == SurfaceKind::Box) {
            const Eigen::Matrix3d& R = s.rotation;
            Mat33 R_GB;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) R_GB(i, j) = R(i, j);
            g.addContactSurface(
                Transform(Rotation(R_GB, true), vec3(s.center)),
                ContactSurface(ContactGeometry::Brick(vec3(s.half)), m).joinClique(ground));
        } else {
            // Simbody's half-space is x > 0 in its frame: its x axis points into the solid.
            const Rotation R_GH(UnitVec3(vec3(-s.halfSpaceNormal())), XAxis);
            g.addContactSurface(Transform(R_GH, vec3(s.halfSpacePoint())),
                                ContactSurface(ContactGeometry::HalfSpace(), m).joinClique(ground));
        }
    }
    // The tool's spheres: one at `offset` on its z axis, or a ring of them (one clique: a
    // tool's spheres never touch each other).
    const ToolContact& tool = scene_.tool;
    const ContactCliqueId spheres = ContactSurface::createNewContactClique();
    const int n = tool.ring > 0 ? tool.count : 1;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * Pi * k / n;
        tool_body_.updBody().addContactSurface(
            X_BT_ * Transform(Vec3(tool.ring * std::cos(a), tool.ring * std::sin(a), tool.offset)),
            ContactSurface(ContactGeometry::Sphere(tool.radius), simbody(toolMaterial(scene_)))
                .joinClique(spheres));
    }
}

PlantContact::~PlantContact() = default;

ContactReading PlantContact::read(const State& state) const {
    system_.realize(state, Stage::Velocity);
    ContactReading out;
    const Transform X_GT = tool_body_.getBodyTransform(state) * X_BT_;
    const Transform X_GS = tool_body_.getBodyTransform(state) * X_BS_;
    const Vec3 v_T = tool_body_.findStationVelocityInGround(state, X_BT_.p());
    const Vec3 w = tool_body_.getBodyAngularVelocity(state);
    Vec3 f(0), m_T(0);
    const int n = contact_->getNumContactForces(state);
    double deepest = -Infinity;
    for (int i = 0; i < n; ++i) {
        const ContactForce& c = contact_->getContactForce(state, i);
        // The force on surface 2, the tool's sphere (surface 1 is always a scene surface: Ground's
        // surfaces come first in the tracker's ordering and both trackers put the sphere second).
        const SpatialVec& F = c.getForceOnSurface2();
        const Vec3 p_C = c.getContactPoint();
        f += F[1];
        m_T += (p_C - X_GT.p()) % F[1];
        ++out.contacts;
        const Contact& geometry =
            contact_->getContactTrackerSubsystem().getActiveContacts(state).getContactById(
                c.getContactId());
        const CircularPointContact& point = CircularPointContact::getAs(geometry);
        if (point.getDepth() > deepest) {
            deepest = point.getDepth();
            out.depth = point.getDepth();
            out.point = eigen(p_C);
        }
    }
    if (out.contacts > 0) {
        // The normal of the surface nearest the tool sphere's centre, from the scene's geometry.
        const Eigen::Vector3d p_T = eigen(X_GT * Vec3(0, 0, scene_.tool.offset));
        const Surface* nearest = &scene_.surfaces.front();
        for (const Surface& s : scene_.surfaces) {
            if (s.signedDistance(p_T) < nearest->signedDistance(p_T)) nearest = &s;
        }
        out.normal = nearest->outwardNormal(p_T);
        const Vec3 normal = vec3(out.normal);
        const Vec3 v_C = v_T + w % (vec3(out.point) - X_GT.p());
        out.slip = (v_C - dot(v_C, normal) * normal).norm();
    }
    for (int i = 0; i < 3; ++i) {
        out.wrench_T[i] = f[i];
        out.wrench_T[3 + i] = m_T[i];
    }
    // About S, in S's axes: m_S = m_T + (p_T − p_S) × f.
    const Vec3 m_S = m_T + (X_GT.p() - X_GS.p()) % f;
    const Vec3 f_in_S = ~X_GS.R() * f, m_in_S = ~X_GS.R() * m_S;
    for (int i = 0; i < 3; ++i) {
        out.wrench_S[i] = f_in_S[i];
        out.wrench_S[3 + i] = m_in_S[i];
    }
    out.power = dot(f, v_T) + dot(m_T, w);
    return out;
}

double PlantContact::dissipatedEnergy(const State& state) const {
    return contact_->getDissipatedEnergy(state);
}

}  // namespace osclab
