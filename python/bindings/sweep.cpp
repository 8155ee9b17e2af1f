// Parameter sweeps (docs/sweeps.md): a spec from a file (or, in osclab/__init__.py, a dict
// written as the JSON form of the spec's YAML), run with jobs on threads, the table read back.
#include <pybind11/stl.h>

#include <fstream>
#include <sstream>

#include "Bindings.h"
#include "io/Files.h"
#include "sweep/SweepRun.h"
#include "sweep/SweepSpec.h"

namespace py = pybind11;

namespace osclab::python {

void bindSweep(py::module_& m) {
    using namespace osclab::sweep;
    py::class_<Spec>(m, "SweepSpec",
                     "A sweep's spec, read and checked (osclab.load_spec): its base script, "
                     "parameters, settings and line templates (docs/sweeps.md).")
        .def_readonly("path", &Spec::path, "The spec file.")
        .def_readonly("script", &Spec::script, "The base script, resolved.")
        .def_property_readonly(
            "parameters",
            [](const Spec& s) {
                std::vector<std::string> names;
                for (const Parameter& p : s.parameters) names.push_back(p.name);
                return names;
            },
            "The parameters' names, in the spec's order.")
        .def_property_readonly(
            "case_count", [](const Spec& s) { return caseCount(s); },
            "How many cases the spec has.")
        .def_property_readonly(
            "header",
            [](const Spec& s) {
                std::vector<std::string> names;
                std::string header = tableHeader(s);
                while (!header.empty() && header.back() == '\n') header.pop_back();
                std::stringstream in(header);
                for (std::string name; std::getline(in, name, ',');) names.push_back(name);
                return names;
            },
            "The table's columns: case, seed, the parameters, status, the metrics, error.");

    m.def(
        "load_spec", [](const std::string& path) { return loadSpec(path); }, py::arg("path"),
        "Reads and checks a sweep spec (YAML); osclab.Error names the file, key and problem.");
    m.def(
        "run_sweep",
        [](const Spec& spec, const std::string& out_dir, int jobs, bool resume, double case_timeout,
           bool quiet) {
            SweepOptions o;
            o.out_dir = out_dir;
            o.jobs = jobs;
            o.resume = resume;
            o.case_timeout = case_timeout;
            std::ostringstream silent;
            RunSummary r;
            {
                py::gil_scoped_release release;
                const ControllerWatch watch;  // a Python controller past a case's timeout
                r = runSweep(spec, o, quiet ? static_cast<std::ostream&>(silent) : std::cerr);
            }
            py::dict d;
            d["total"] = r.total;
            d["skipped"] = r.skipped;
            d["failed"] = r.failed;
            d["table"] = out_dir + "/table.csv";
            return d;
        },
        py::arg("spec"), py::arg("out_dir"), py::arg("jobs") = 1, py::arg("resume") = false,
        py::arg("case_timeout") = 0.0, py::arg("quiet") = false,
        "Runs the spec's cases into out_dir, `jobs` at a time on threads (progress on stderr "
        "unless quiet), as `osclab sweep` does: out_dir/table.csv when all are done. Returns "
        "{'total', 'skipped', 'failed', 'table'}. Ctrl-C ends it between cases (the rows on "
        "disk whole; resume=True continues).");
    m.def(
        "read_table",
        [](const std::string& path) {
            std::string text;
            try {
                text = io::readInput(path, "sweep table", io::kMaxGatherBytes);
            } catch (const std::runtime_error& e) {
                raiseError(std::string("read_table: ") + e.what());
            }
            const SweepTable t = parseTable(text);
            py::dict columns;
            for (std::size_t c = 0; c < t.header.size(); ++c) {
                std::vector<std::string> values;
                for (const auto& row : t.rows) values.push_back(row[c]);
                columns[py::str(t.header[c])] = values;
            }
            return columns;
        },
        py::arg("path"),
        "A sweep table (table.csv) as {column: [text, ...]} in case order (osclab.sweep_array "
        "makes it a numpy structured array).");
}

}  // namespace osclab::python
