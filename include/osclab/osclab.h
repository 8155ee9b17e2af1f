#pragma once
// osclab's public API in one include: #include <osclab/osclab.h>, link osclab::osclab.
//
// A Session runs an arm under the lab's control modes (session/Session.h), a Recorder records
// its rows to a gather file or to memory (session/Recorder.h), poses are typed values
// (session/Pose.h), models come from YAML or URDF files (model/ModelFile.h). None of these
// headers includes Simbody: a program built with -DNDEBUG, -O3 or C++20 compiles against them.
// docs/api.md: the first ten minutes, and where each shell command lives in the API.

#include "Version.h"
#include "control/ForceLaws.h"
#include "control/JointLaws.h"
#include "control/PoseLaws.h"
#include "control/UserController.h"
#include "model/ModelFile.h"
#include "model/RobotModel.h"
#include "session/Pose.h"
#include "session/Recorder.h"
#include "session/Session.h"
