#pragma once
// The browser's 3-D view (docs/view.md): one self-contained HTML page, or a section of a
// study's report, that animates runs from what ArmView.h computed. three.js comes from Debian's
// libjs-three and is inlined with osclab's viewer script (src/view/viewer.js), so the page works
// offline and from a file.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/Scene.h"
#include "view/ArmView.h"

namespace osclab::view {

/// A view cannot be written: three.js is missing, a view has no runs or a bad id.
class ViewError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// How a view with several runs shows them: one panel each, or all in one scene.
enum class Layout { SideBySide, Overlay };

/// One animated view: its runs share the time axis and the camera.
struct View {
    std::string id;  ///< unique within a page (letters, digits, - and _)
    std::string title;
    std::vector<ViewRun> runs;
    Layout layout = Layout::SideBySide;
    bool tool_axes = true;  ///< also draw the desired frame's axes at the ghost tip
    /// The scene's surfaces, drawn translucent (half-spaces as squares, boxes as boxes); the runs'
    /// contact forces, when their files have them, as arrows at the contact point (1 cm per N).
    std::vector<Surface> surfaces;
};

/// The colours of runs, by their place in a view (a run's own `color` overrides): the studies'
/// 2-D figures draw each run in the same colour as its 3-D view.
const std::vector<std::string>& runColors();

/// The file the page inlines: $OSCLAB_THREE_JS when set, else Debian's
/// /usr/share/javascript/three/three.min.js (package libjs-three).
std::filesystem::path threeJsPath();

/// The scripts every page with views carries once, before the views: an error recorder, three.js
/// and osclab's viewer. Throws ViewError naming the file when three.js cannot be read.
std::string viewerScripts();

/// The JSON a view's element holds (schema: docs/view.md): the tip and desired tip to 1e-5 m,
/// the drawing to 1e-4 m, orientations to 1e-6.
/// Throws ViewError for a view without runs or an id with other characters.
std::string viewJson(const View& view);

/// The element of one view: a <div class="osclab-view"> with the view's JSON (and its title as a
/// heading). The page must carry viewerScripts() after it.
std::string viewHtml(const View& view, bool heading = true);

/// A standalone page of views, with the scripts inlined (one view: its title is the page's).
std::string viewerPage(const std::string& title, const std::vector<View>& views);

}  // namespace osclab::view
