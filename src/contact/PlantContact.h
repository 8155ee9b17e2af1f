#pragma once
// A scene in a plant's Simbody system (Plant.h): the surfaces on Ground, the tool's sphere at the
// operational point, a ContactTrackerSubsystem and a CompliantContactSubsystem with Hertz contact,
// Hunt–Crossley dissipation and friction (ContactLaw.h), tracking the energy it dissipates.
//
// Simbody tracks a sphere against a half-space itself; against a box it has no tracker, so
// SphereBoxTracker (PlantContact.cpp) adds one that produces Simbody's own CircularPointContact:
// the same HertzCircular force then acts on every surface. Its edges and corners are taken as
// flat (the sphere's radius alone), which is exact on the box's faces.

#include <Eigen/Core>
#include <memory>

#include "contact/ContactReading.h"
#include "contact/Scene.h"
#include "model/Simbody.h"

namespace osclab {

class PlantContact {
  public:
    /// Adds the scene to `system` (before its topology is realized): the surfaces on Ground and
    /// the tool sphere on `tool_body` at X_BT. `X_BS` places the wrist sensor in the same body.
    PlantContact(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
                 const SimTK::MobilizedBody& tool_body, const SimTK::Transform& X_BT,
                 const SimTK::Transform& X_BS, Scene scene);
    ~PlantContact();

    const Scene& scene() const { return scene_; }
    const SimTK::CompliantContactSubsystem& forces() const { return *contact_; }

    /// The reading at `state`, realized to Velocity here.
    ContactReading read(const SimTK::State& state) const;
    /// The energy the contact has dissipated (Hunt–Crossley and friction) since the state began, J.
    double dissipatedEnergy(const SimTK::State& state) const;

  private:
    const SimTK::MultibodySystem& system_;
    SimTK::MobilizedBody tool_body_;
    SimTK::Transform X_BT_, X_BS_;
    Scene scene_;
    std::unique_ptr<SimTK::ContactTrackerSubsystem> tracker_;
    std::unique_ptr<SimTK::CompliantContactSubsystem> contact_;
};

}  // namespace osclab
