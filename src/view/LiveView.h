#pragma once
// The live 3-D view (`osclab shell --viz`, `osclab run SCRIPT --viz`): Simbody's Visualizer
// showing the arm as the shell runs it, with the desired tip frame as a ghost, the tip's trail,
// and the time, mode and singularity fallback on screen. The arm is drawn from the model
// (ArmView.h's skeleton: link lengths and joint axes), not from a picture of the PUMA.
//
// It watches, never steers: its own Simbody system (ground only) carries the display time, and
// every frame's arm comes from the shell's q through the model's kinematics. The simulation's
// system and state are never touched, so a run gathers the same bytes with and without it.

#include <memory>
#include <string>

#include "shell/Shell.h"
#include "view/ViewerPage.h"

namespace osclab::view {

class LiveView : public ShellWatcher {
  public:
    /// Opens the Visualizer's window for `model`. Throws ViewError, one line, when there is no
    /// display (DISPLAY unset or not answering) or Simbody's visualizer program cannot be found
    /// or started (where it is looked for: visualizerSearchPath()).
    explicit LiveView(const RobotModel& model);
    /// Shows the frames still buffered, then closes the window and waits until the Visualizer's
    /// threads are done with it.
    ~LiveView() override;
    LiveView(const LiveView&) = delete;
    LiveView& operator=(const LiveView&) = delete;

    /// One frame, paced to real time (the Visualizer's RealTime mode, 30 frames per second).
    void frame(const ShellFrame& f) override;

    /// The folders searched for Simbody's visualizer program, in order: $OSCLAB_VISUALIZER_DIR,
    /// then the build's libexec/simbody (where CMake links Debian's simbody-visualizer under the
    /// name this Simbody asks for, simbody-visualizer_d), relative to the executable and absolute.
    static std::vector<std::string> visualizerSearchPath();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace osclab::view
