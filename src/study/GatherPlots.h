#pragma once
// The Lab 4 study's figures for any gather files a user wrote with the shell (`osclab plot`):
// tip path (and the desired path against it), speed, acceleration, angular speed, the tracking
// error, the torques against the actuators' limits, and the energy flow, each run from its own
// start (or in the session's time).

#include <filesystem>
#include <string>
#include <vector>

#include "model/RobotModel.h"

namespace osclab {

/// What plotGatherFiles wrote: the figures (PNG and SVG) and the data files they plot.
struct GatherPlotFiles {
    std::vector<std::string> figures, data;
    std::size_t count() const { return figures.size() + data.size(); }
};

/// How plotGatherFiles draws time.
struct GatherPlotOptions {
    /// false (the default): each file's time from its own first row, so runs gathered one after
    /// another in a session start together at 0; true: the session's clock, as the file has it.
    bool absolute_time = false;
};

/// Reads each gather file (named in the figures by its file name without .csv), writes the plot
/// data and the figures into `out`. `models[i]` is the arm of file i (its torque limits);
/// each file's curves have one colour and each curve of a figure its own dash pattern. Throws
/// std::runtime_error naming the file when a gather file cannot be read or its joints are not
/// its model's, or gnuplot fails.
GatherPlotFiles plotGatherFiles(const std::vector<std::string>& gather_files,
                                const std::vector<RobotModel>& models,
                                const std::filesystem::path& out,
                                const GatherPlotOptions& options = {});

}  // namespace osclab
