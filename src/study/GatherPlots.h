#pragma once
// The Lab 4 study's figures for any gather files a user wrote with the shell (`osclab plot`):
// tip path, speed, acceleration and angular speed, the torques against the actuators' limits,
// and the energy flow.

#include <filesystem>
#include <string>
#include <vector>

#include "model/RobotModel.h"

namespace osclab {

/// Reads each gather file (named in the figures by its file name without .csv), writes the plot
/// data and the figures (PNG and SVG) into `out`, and returns the figure files written. The
/// model gives the torque limits. Throws std::runtime_error naming the file when a gather file
/// cannot be read or its joints are not the model's, or gnuplot fails.
std::vector<std::string> plotGatherFiles(const std::vector<std::string>& gather_files,
                                         const RobotModel& model, const std::filesystem::path& out);

}  // namespace osclab
