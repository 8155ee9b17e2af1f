// Contact and force (docs/control.md, "Motion and force"): the scene, the force task's
// parameters, the wrist sensor, the release and the contact readings, as the shell's f*
// commands (docs/python.md lists each).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <string>

#include "Bindings.h"
#include "session/Session.h"

namespace py = pybind11;

namespace osclab::python {

namespace {

ForceLaw lawNamed(const std::string& name) {
    try {
        return parseForceLaw(name);
    } catch (const std::invalid_argument& e) {
        throw SessionError(e.what());
    }
}

py::dict contactDict(const ContactReading& c) {
    py::dict d;
    d["contacts"] = c.contacts;
    d["wrench"] = Eigen::Matrix<double, 6, 1>(c.wrench_T);
    d["wrench_sensor_frame"] = Eigen::Matrix<double, 6, 1>(c.wrench_S);
    d["depth"] = c.depth;
    d["point"] = Eigen::Vector3d(c.point);
    d["normal"] = Eigen::Vector3d(c.normal);
    d["slip"] = c.slip;
    d["power"] = c.power;
    return d;
}

// The rest of the force task's settings, its parameters and the contact's readings.
void bindForceTask(py::class_<Session>& s) {
    s.def("set_approach", &Session::setApproach, py::arg("speed"), py::arg("detect"),
          "fapproach: the approach speed (m/s) and the contact threshold (N).");
    s.def("set_lift", &Session::setLift, py::arg("height"), "flift: the release's lift (m).");
    s.def("set_force_limit", &Session::setForceLimit, py::arg("newtons"),
          "fmax: the force command's saturation (N).");
    s.def("set_force_bound", &Session::setForceBound, py::arg("newtons"),
          "fbound: a sensed force above it stops the run (osclab.SimulationError).");
    s.def("set_impedance", &Session::setImpedance, py::arg("stiffness"), py::arg("damping"),
          py::arg("mass") = std::nullopt,
          "impedance K D [M]: N/m, N s/m and the shaped law's target mass (kg).");
    s.def(
        "set_sensor",
        [](Session& x, double noise_force, double noise_moment, const Eigen::Vector3d& bias,
           double lowpass, unsigned seed) {
            x.setSensor(SensorModel{noise_force, noise_moment, bias, lowpass, seed});
        },
        py::arg("noise_force") = 0.0, py::arg("noise_moment") = 0.0,
        py::arg("bias") = Eigen::Vector3d::Zero(), py::arg("lowpass") = 0.0, py::arg("seed") = 1u,
        "fsensor: the wrist sensor's noise (N, N m), force bias (N, sensor frame), low-pass "
        "cut-off (Hz, 0: none) and seed; all defaults: ideal.");
    s.def("release", &Session::release, "release: the force task lifts off by flift.");
    s.def_property_readonly(
        "force_task",
        [](const Session& x) {
            const ForceTask& f = x.forceTask();
            py::dict d;
            d["law"] = forceLawName(f.law);
            d["direction"] = f.direction;
            d["force"] = f.force;
            d["profile"] = f.profile;
            d["gains"] = py::make_tuple(f.gains().kfp, f.gains().kfi, f.gains().kvf);
            d["gains_unified"] = py::make_tuple(f.unified.kfp, f.unified.kfi, f.unified.kvf);
            d["gains_direct"] = py::make_tuple(f.direct.kfp, f.direct.kfi, f.direct.kvf);
            d["approach"] = py::make_tuple(f.approach_speed, f.detect);
            d["lift"] = f.lift;
            d["fmax"] = f.fmax;
            d["impedance"] = py::make_tuple(f.stiffness, f.damping, f.mass);
            d["moment_gains"] = py::make_tuple(f.moment.kfp, f.moment.kfi, f.moment.kvf);
            if (f.axes.on) {
                py::dict a;
                a["frame"] = forceFrameName(f.axes.frame);
                a["force"] = f.axes.force;
                a["moment"] = f.axes.moment;
                a["forces"] = Eigen::Vector3d(f.axes.force_other);
                d["axes"] = a;
            } else {
                d["axes"] = py::none();
            }
            return d;
        },
        "The force task's parameters (SI).");
    s.def_property_readonly("sensed_wrench", &Session::sensedWrench,
                            "The sensor's reading: [f (N); m (N m) at the tip], base frame.");
    s.def_property_readonly("desired_force", &Session::desiredForce,
                            "The force task's desired force now (N, zero outside contact).");
    s.def_property_readonly("contact_phase", &Session::contactPhase,
                            "none, approach, contact or release.");
    s.def(
        "contact", [](const Session& x) { return contactDict(x.contact()); },
        "The true contact now: contacts, wrench, depth, point, normal, slip, power.");
}

}  // namespace

void bindForce(py::class_<Session>& s) {
    s.def("set_scene", &Session::setScene, py::arg("file"),
          "scene FILE|none: the surfaces the tool can touch ('' : none); the plant is rebuilt "
          "with the arm at rest where it is, time at 0 (docs/contact.md).");
    s.def_property_readonly(
        "scene", [](const Session& x) { return x.scene().empty() ? "" : x.scene().name; },
        "The scene's name ('' without one).");
    s.def("set_force_control", &Session::setForceControl, py::arg("on"),
          "fcontrol on|off: the operational modes started from now on take the force task.");
    s.def_property_readonly("force_control", &Session::forceControl,
                            "Whether the operational modes take the force task.");
    s.def(
        "set_force_law", [](Session& x, const std::string& law) { x.setForceLaw(lawNamed(law)); },
        py::arg("law"),
        "flaw unified|direct|direct-projected|impedance|impedance-shaped (unified: Khatib's, "
        "the default); live during a task.");
    s.def("set_force_direction", &Session::setForceDirection, py::arg("direction"),
          "fdir: the direction the tool presses along (base frame; normalized).");
    s.def("set_desired_force", &Session::setDesiredForce, py::arg("newtons"),
          "fdes N (live during a task; a profile ends).");
    s.def("set_force_ramp", &Session::setForceRamp, py::arg("newtons"), py::arg("seconds"),
          "fdes ramp N T: from F_d now to N in T s, linearly, then held.");
    s.def("set_force_profile", &Session::setForceProfile, py::arg("points"),
          "fprofile: F_d through [(t, F), ...], t in s from now (non-decreasing, from 0).");
    s.def("set_force_gains", &Session::setForceGains, py::arg("kfp"), py::arg("kfi"),
          py::arg("kvf"),
          "fgains: the force loop's gains of the law now: unified (Khatib's) 1/kg, 1/(kg s), "
          "1/s; direct: -, 1/s, N s/m.");
    s.def("set_moment_gains", &Session::setMomentGains, py::arg("kmp"), py::arg("kmi"),
          py::arg("kmv"),
          "fgains moment: Khatib's moment gains of faxes's moment axes, through Lambda: "
          "1/(kg m^2), 1/(kg m^2 s), 1/s.");
    s.def(
        "set_force_axes",
        [](Session& x, const std::optional<std::string>& frame, const std::array<bool, 3>& force,
           const std::array<bool, 3>& moment, const Eigen::Vector3d& forces) {
            ForceAxes axes;
            if (frame) {
                if (*frame == "base") {
                    axes.frame = ForceFrame::Base;
                } else if (*frame == "tool") {
                    axes.frame = ForceFrame::Tool;
                } else if (*frame == "surface") {
                    axes.frame = ForceFrame::Surface;
                } else {
                    throw SessionError("faxes: expected base, tool, surface or None, got '" +
                                       *frame + "'");
                }
                axes.on = true;
                axes.force = force;
                axes.moment = moment;
                axes.force_other = forces;
            }
            x.setForceAxes(axes);
        },
        py::arg("frame"), py::arg("force") = std::array<bool, 3>{false, false, true},
        py::arg("moment") = std::array<bool, 3>{false, false, false},
        py::arg("forces") = Eigen::Vector3d::Zero(),
        "faxes: several force and moment axes of the 'base', 'tool' or 'surface' frame under "
        "Khatib's law (force and moment: three bools each; forces: N on the force axes other "
        "than d's); None: fdir alone.");
    bindForceTask(s);
}

}  // namespace osclab::python
