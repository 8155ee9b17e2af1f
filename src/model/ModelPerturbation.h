#pragma once
// The true arm beside the controller's model: a copy of a model with an unmodelled payload at the
// tool, or with one link's mass, centre of mass or rotational inertia scaled. What the
// operational-space controller computes (Λ, μ, p, J̄) then comes from the unperturbed model
// while the plant simulates the perturbed one. Pure: no Simbody (the plant realizes the result).

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "model/RobotModel.h"

namespace osclab {

/// What a perturbation of a link scales (docs/plant.md, "The controller's model is not the plant"):
enum class LinkProperty {
    Mass,     ///< the mass and the inertia about the centre of mass together (a denser link)
    Com,      ///< the centre of mass's position in the link frame (the vector scaled)
    Inertia,  ///< the rotational inertia about the centre of mass alone
};
std::string linkPropertyName(LinkProperty p);  ///< "mass", "com", "inertia"
/// Throws std::invalid_argument naming the three.
LinkProperty parseLinkProperty(const std::string& name);

/// `model` with a point mass `mass` (kg, ≥ 0) at `com` in the tool frame (m) rigidly added to the
/// tool body (made when the model has none). Throws std::invalid_argument for a negative or
/// non-finite mass or position.
RobotModel withPayload(const RobotModel& model, double mass, const Eigen::Vector3d& com);

/// `model` with link `joint` (0-based) scaled by `factor` (> 0) in `property`. Throws
/// std::invalid_argument for a joint out of range or a factor that is not positive and finite.
RobotModel withPerturbedLink(const RobotModel& model, int joint, LinkProperty property,
                             double factor);

/// The joint (0-based) a user names by its number (1..n) or its name; -1 when none is.
int jointIndex(const RobotModel& model, const std::string& name_or_number);

}  // namespace osclab
