#pragma once
// The digest of what a model is, not how its file is written: a sidecar records it, and `osclab
// rerun` refuses a model that is no longer the one the run used.

#include <string>

#include "model/RobotModel.h"

namespace osclab {

/// FNV-1a (64 bits) over the model's export as URDF plus overlay (every joint frame, mass
/// property, limit, motor, friction law, tool and gravity; model/UrdfExport.h), "fnv1a64:" and
/// 16 hex digits. A model URDF cannot express is digested from its file's bytes
/// ("fnv1a64-file:").
std::string modelDigest(const RobotModel& model);

}  // namespace osclab
