// Models (YAML or URDF), their joints and limits, the URDF export, and the quantities
// `osclab inspect --json` prints, under the same names.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "Bindings.h"
#include "PyModel.h"
#include "model/Inspection.h"
#include "model/ModelFile.h"
#include "model/UrdfExport.h"
#include "trajectory/Orientation.h"

namespace py = pybind11;
using Eigen::VectorXd;

namespace osclab::python {

const Plant& PyModel::plant() const {
    if (!plant_) plant_ = std::make_shared<const Plant>(model);
    return *plant_;
}

namespace {

// q, q̇ or q̈ as given (None: zeros): n finite values.
VectorXd jointVector(const std::optional<VectorXd>& v, int n, const char* name) {
    if (!v) return VectorXd::Zero(n);
    if (v->size() != n) {
        raiseError(std::string("quantities: ") + name + ": expected " + std::to_string(n) +
                   " values (one per joint), got " + std::to_string(v->size()));
    }
    for (Eigen::Index i = 0; i < n; ++i) {
        if (!std::isfinite((*v)[i])) {
            raiseError(std::string("quantities: ") + name + "[" + std::to_string(i) +
                       "] is not finite");
        }
    }
    return *v;
}

py::dict quantities(const PyModel& m, const VectorXd& q, const std::optional<VectorXd>& dq,
                    const std::optional<VectorXd>& ddq, double sbound,
                    const std::optional<std::string>& orientation) {
    const int n = m.model.dof();
    if (!std::isfinite(sbound) || sbound < 0)
        raiseError("quantities: sbound must be a finite number >= 0");
    const VectorXd q_ = jointVector(q, n, "q"), dq_ = jointVector(dq, n, "dq"),
                   ddq_ = jointVector(ddq, n, "ddq");
    std::optional<Representation> rep;
    if (orientation) rep = parseRepresentation(*orientation);
    const Plant& plant = m.plant();  // built under the GIL, on first use
    Inspection d;
    {
        py::gil_scoped_release release;
        d = inspect(plant, q_, dq_, ddq_, sbound);
    }
    py::dict r;
    r["q"] = q_;
    r["dq"] = dq_;
    r["ddq"] = ddq_;
    r["position"] = d.position;
    r["rotation"] = d.rotation;
    r["quaternion"] = d.quaternion;
    r["J"] = Eigen::MatrixXd(d.J);
    r["Jdot_qdot"] = d.Jdot_qdot;
    r["M"] = d.M;
    r["G"] = d.G;
    r["b"] = d.b;
    r["tau"] = d.tau;
    r["friction"] = d.friction;
    r["Lambda"] = d.Lambda;
    r["mu"] = d.mu;
    r["p"] = d.p;
    const auto finite = [](double v) -> py::object {
        return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    };
    r["sigma_min"] = finite(d.singularity.sigma_min);
    r["condition"] = finite(d.singularity.condition);
    r["singularities"] = d.singularity.names();
    r["singular"] = d.singularity.singular();
    if (rep) {
        const OrientationReport o = orientationReport(*rep, d.rotation);
        r["orientation"] = representationName(*rep);
        r["theta"] = VectorXd(o.theta);
        r["E"] = o.E_singular.empty() ? py::object(py::cast(Eigen::MatrixXd(o.E))) : py::none();
        r["Eplus"] = Eigen::MatrixXd(o.Eplus);
    }
    return r;
}

// One value of every joint (base to tip).
VectorXd jointValues(const PyModel& p, double Joint::*field) {
    VectorXd v(p.model.dof());
    for (int i = 0; i < p.model.dof(); ++i) v[i] = p.model.joints[i].*field;
    return v;
}

}  // namespace

void bindModel(py::module_& m) {
    py::class_<PyModel, std::shared_ptr<PyModel>>(
        m, "Model",
        "A robot arm: its joints, limits, mass properties, tool and operational point (load "
        "one with osclab.load_model).")
        .def_property_readonly(
            "name", [](const PyModel& p) { return p.model.name; }, "The model's name.")
        .def_property_readonly(
            "source_file", [](const PyModel& p) { return p.model.source_file; },
            "The file it was loaded from.")
        .def_property_readonly(
            "dof", [](const PyModel& p) { return p.model.dof(); }, "The number of joints.")
        .def_property_readonly(
            "joint_names",
            [](const PyModel& p) {
                std::vector<std::string> names;
                for (const auto& j : p.model.joints) names.push_back(j.name);
                return names;
            },
            "The joints' names, base to tip.")
        .def_property_readonly(
            "q_min", [](const PyModel& p) { return jointValues(p, &Joint::q_min); },
            "Lower joint limits (rad; m for a prismatic joint; -inf: none).")
        .def_property_readonly(
            "q_max", [](const PyModel& p) { return jointValues(p, &Joint::q_max); },
            "Upper joint limits (rad; m for a prismatic joint; inf: none).")
        .def_property_readonly(
            "torque_limits", [](const PyModel& p) { return jointValues(p, &Joint::torque_limit); },
            "|tau_i| <= limit (N m; inf: none).")
        .def_property_readonly(
            "warnings", [](const PyModel& p) { return p.model.warnings; },
            "What the loader accepted but a user should know.")
        .def(
            "export_urdf",
            [](const PyModel& p, const std::string& urdf_file_name) {
                const UrdfExport e = exportUrdf(p.model, urdf_file_name);
                py::dict r;
                r["urdf"] = e.urdf;
                r["overlay"] = e.overlay;
                return r;
            },
            py::arg("urdf_file_name") = "model.urdf",
            "The model as URDF text and the YAML overlay naming `urdf_file_name` (what URDF "
            "does not carry: motor inertia, friction, the tool): {'urdf': ..., 'overlay': ...}. "
            "Loading the overlay gives back the model.")
        .def("__repr__", [](const PyModel& p) {
            return "<osclab.Model '" + p.model.name + "', " + std::to_string(p.model.dof()) +
                   " joints>";
        });

    m.def(
        "load_model",
        [](const std::string& path, const std::string& base, const std::string& tip) {
            auto p = std::make_shared<PyModel>();
            p->model = loadModelFile(path, UrdfChain{base, tip});
            return p;
        },
        py::arg("path"), py::arg("base") = "", py::arg("tip") = "",
        "Loads a model file: YAML (data/models/*.yaml) or URDF, the chain from link `base` to "
        "link `tip` (empty: the URDF's root and its single leaf). Raises osclab.Error naming the "
        "file and what is wrong.");
    m.def("data_directory", &dataDirectory,
          "Where osclab's models and experiment scripts are (share/osclab, or $OSCLAB_DATA).");
    m.def("default_model_path", &defaultModelPath, "The kit PUMA 560's model file.");
    m.def("quantities", &quantities, py::arg("model"), py::arg("q"), py::arg("dq") = py::none(),
          py::arg("ddq") = py::none(), py::arg("sbound") = kDefaultSbound,
          py::arg("orientation") = py::none(),
          "What `osclab inspect --json` prints at q (rad), dq (rad/s), ddq (rad/s^2) (None: "
          "zeros), as numpy arrays under the same names: position (m), rotation, quaternion (w, "
          "x, y, z), J (6 x n), Jdot_qdot, M (kg m^2), G, b, tau = M ddq + b + G, friction "
          "(N m), Lambda, mu, p, sigma_min, condition (None when infinite), singularities, "
          "singular; with `orientation` (a representation's name, e.g. 'euler-zyz'): theta, E "
          "(None at the representation's singularity) and Eplus.");
}

}  // namespace osclab::python
