// The 3-D view of recorded runs (docs/view.md): the browser viewer's page as an HTML string or a
// file, and in Jupyter an inline display (_repr_html_: the view's element and the viewer's
// scripts, three.js from Debian's libjs-three inlined, so an exported notebook draws offline).
#include <pybind11/stl.h>

#include <fstream>

#include "Bindings.h"
#include "PyModel.h"
#include "io/Files.h"
#include "session/Gather.h"
#include "view/ViewerPage.h"

namespace py = pybind11;

namespace osclab::python {

namespace {

struct PyView {
    view::View view;
};

PyView makeView(const PyModel& model, const std::vector<std::pair<std::string, std::string>>& runs,
                const std::string& title, const std::string& layout, const std::string& id) {
    if (runs.empty()) raiseError("View: no runs (give [(label, gather_file), ...])");
    PyView v;
    v.view.id = id;
    v.view.title = title;
    if (layout == "side-by-side") {
        v.view.layout = view::Layout::SideBySide;
    } else if (layout == "overlay") {
        v.view.layout = view::Layout::Overlay;
    } else {
        raiseError("View: layout must be 'side-by-side' or 'overlay', got '" + layout + "'");
    }
    for (const auto& [label, path] : runs) {
        try {
            v.view.runs.push_back(view::viewRun(model.model, GatherFile(path), label));
        } catch (const std::exception& e) {
            raiseError(std::string("View: ") + e.what());
        }
    }
    return v;
}

std::string inlineHtml(const PyView& v) { return view::viewHtml(v.view) + view::viewerScripts(); }

}  // namespace

void bindView(py::module_& m) {
    py::class_<PyView>(m, "View",
                       "An animated 3-D view of recorded runs of one model: View(model, "
                       "[(label, gather_file), ...], title, layout='side-by-side' | 'overlay'). "
                       "In Jupyter it displays inline; html() is a standalone page.")
        .def(py::init(&makeView), py::arg("model"), py::arg("runs"), py::arg("title") = "",
             py::arg("layout") = "side-by-side", py::arg("id") = "view")
        .def(
            "html", [](const PyView& v) { return view::viewerPage(v.view.title, {v.view}); },
            "The standalone page (three.js and the viewer inlined; it works offline).")
        .def(
            "save",
            [](const PyView& v, const std::string& path) {
                io::writeWhole(path, view::viewerPage(v.view.title, {v.view}));
            },
            py::arg("path"), "Writes html() to `path` (whole, or not at all).")
        .def("_repr_html_", &inlineHtml,
             "The view's element and the viewer's scripts, for Jupyter's inline display.")
        .def_property_readonly(
            "frames",
            [](const PyView& v) {
                std::vector<std::size_t> n;
                for (const auto& r : v.view.runs) n.push_back(r.frames());
                return n;
            },
            "How many frames each run is drawn with.");
}

}  // namespace osclab::python
