#pragma once
// A model as Python holds it: the RobotModel, and its Simbody plant built on first use (the
// quantities of many states share it).
#include <memory>

#include "model/Plant.h"
#include "model/RobotModel.h"

namespace osclab::python {

struct PyModel {
    RobotModel model;
    const Plant& plant() const;

  private:
    mutable std::shared_ptr<const Plant> plant_;
};

}  // namespace osclab::python
