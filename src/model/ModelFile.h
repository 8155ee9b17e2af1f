#pragma once
// Reading a RobotModel from a YAML model file (format: docs/model-format.md).

#include <stdexcept>
#include <string>

#include "model/RobotModel.h"
#include "model/UrdfModel.h"

namespace osclab {

/// A model file that cannot be used. what() is one line: "FILE:LINE: KEY: what is wrong".
class ModelError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Loads and checks a model file. The result is complete or not returned at all: any problem
/// throws ModelError naming the file, the line, the key or row, and what is wrong. Accepted
/// oddities (a non-realizable inertia that is handled exactly) land in RobotModel::warnings.
/// `chain` (the command line's --base and --tip) chooses the chain of a URDF model, over the
/// file's `base:` and `tip:`; a DH model refuses it.
RobotModel loadModelFile(const std::string& path, const UrdfChain& chain = {});

/// As loadModelFile, from text; `origin` names the text in messages.
RobotModel parseModelText(const std::string& yaml_text, const std::string& origin,
                          const UrdfChain& chain = {});

/// The folder holding models/ and experiments/: $OSCLAB_DATA if set; else the installed data
/// (share/osclab beside the lib folder that holds libosclab_data.so, when it is there); else
/// the source tree's data/ (a build tree). model/DataDirectory.cpp.
std::string dataDirectory();

/// The folder holding osclab's Python package (osclab/__init__.py): the installed one (the
/// prefix's lib/python3/dist-packages, beside the lib folder) when it is there; else the build
/// tree's python/ when it was built; else "" (the interpreter's own path then decides).
std::string pythonDirectory();

/// The folder holding osclabConfig.cmake, for `-Dosclab_DIR=`: the installed package's
/// (lib/cmake/osclab) when it is there; else the build tree's (build/package).
std::string packageDirectory();

/// data/models/puma560.yaml, the course kit model.
std::string defaultModelPath();

}  // namespace osclab
