// Controllers of one's own in Python (docs/controllers.md, "In Python"): an object with
// torques(input), registered with Session.add_controller and started as its command. The input's
// model quantities are read-only numpy views on osclab's own arrays (no copy), valid during the
// call; the GIL is taken at each tick. An exception the controller raises stops the run and is
// raised again from the call that ran it (Session.run, ...), with a note naming the controller
// and the tick; a wrong shape, NaN or inf is osclab's one line.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "Bindings.h"
#include "control/OperationalLaws.h"
#include "control/UserController.h"
#include "session/Session.h"
#include "shell/Rerun.h"
#include "simulation/SimulationErrors.h"
#include "trajectory/Orientation.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using Eigen::VectorXd;

namespace osclab::python {

namespace {

// ---- the pending exception: raised by a controller, raised again when the run's call ends ----

struct Pending {
    PyObject* type = nullptr;
    PyObject* value = nullptr;
    PyObject* trace = nullptr;
    std::string said;  // its one line, which the run's ControllerError carries
};
thread_local Pending g_pending;

void clearPending() {
    Py_XDECREF(g_pending.type);
    Py_XDECREF(g_pending.value);
    Py_XDECREF(g_pending.trace);
    g_pending = Pending{};
}

// Keeps the Python error now set (the GIL held); its one line for osclab's message.
std::string keepPending() {
    clearPending();
    PyErr_Fetch(&g_pending.type, &g_pending.value, &g_pending.trace);
    PyErr_NormalizeException(&g_pending.type, &g_pending.value, &g_pending.trace);
    if (g_pending.trace != nullptr && g_pending.value != nullptr)
        PyException_SetTraceback(g_pending.value, g_pending.trace);
    std::string said = "raised ";
    try {
        const py::handle type(g_pending.type);
        said += py::str(type.attr("__name__")).cast<std::string>();
        if (g_pending.value != nullptr) {
            const std::string text = py::str(py::handle(g_pending.value)).cast<std::string>();
            if (!text.empty()) said += ": " + text;
        }
    } catch (const py::error_already_set&) {
        PyErr_Clear();
    }
    for (char& c : said)
        if (c == '\n' || c == '\r') c = ' ';
    g_pending.said = said;
    return said;
}

// ---- the input, as Python sees it ----

// Valid during the call it is handed to: afterwards every property raises osclab.Error (a
// view taken during the call keeps osclab's array, which the next tick overwrites).
struct PyInput {
    const ControllerInput* in = nullptr;
    const ControllerInput& get() const {
        if (in == nullptr) {
            raiseError(
                "the controller input is valid only during the call it was given to (copy "
                "what you keep: numpy.array(input.J))");
        }
        return *in;
    }
};

struct PyStart {
    const ControllerStart* start = nullptr;
    py::object now;  // its PyInput
    const ControllerStart& get() const {
        if (start == nullptr) raiseError("the controller start is valid only during start()");
        return *start;
    }
};

// A PyInput owned by Python (a controller may keep the object: it then refuses to be read), its
// validity ended when the call returns or raises.
struct InputObject {
    py::object object;
    PyInput* input;
    explicit InputObject(const ControllerInput& in)
        : object(py::cast(PyInput{&in})), input(object.cast<PyInput*>()) {}
    ~InputObject() { input->in = nullptr; }
};

std::atomic<bool> g_in_controller{false};

// The calls into Python under way whose session is known, by Python thread: a ControllerWatch
// raises KeyboardInterrupt in one whose session's interrupt flag is raised (Ctrl-C, a sweep case
// past its timeout), which then ends as the controller's exception. Entered and left with the
// GIL held, so a watch that holds the GIL sees a call either wholly in Python or not at all.
struct Call {
    std::atomic<bool>* flag;
    std::uint64_t serial;
    bool told;
};
std::mutex g_calls_mutex;
std::map<unsigned long, Call> g_calls;
std::uint64_t g_serial = 0;

// The call into Python: Ctrl-C during it raises KeyboardInterrupt in the controller.
struct InController {
    unsigned long ident = 0;
    explicit InController(Session* session = nullptr) {
        g_in_controller.store(true);
        if (session == nullptr) return;
        ident = PyThread_get_thread_ident();
        const std::lock_guard<std::mutex> lock(g_calls_mutex);
        g_calls[ident] = Call{&session->interruptFlag(), ++g_serial, false};
    }
    ~InController() {
        g_in_controller.store(false);
        if (ident == 0) return;
        const std::lock_guard<std::mutex> lock(g_calls_mutex);
        g_calls.erase(ident);
    }
    InController(const InController&) = delete;
    InController& operator=(const InController&) = delete;
};

VectorXd vectorOf(const py::handle& value, const char* what, Eigen::Index size = -1) {
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
        a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    } catch (const py::error_already_set&) {
        PyErr_Clear();
    }
    if (!a) {
        PyErr_Clear();
        throw std::runtime_error(std::string(what) + " is not an array of numbers (a " +
                                 py::str(value.get_type().attr("__name__")).cast<std::string>() +
                                 ")");
    }
    if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
        std::string shape = "(";
        for (py::ssize_t i = 0; i < a.ndim(); ++i)
            shape += (i ? ", " : "") + std::to_string(a.shape(i));
        shape += a.ndim() == 1 ? ",)" : ")";
        throw std::runtime_error(std::string(what) + " has the shape " + shape +
                                 (size >= 0 ? ", expected (" + std::to_string(size) + ",)"
                                            : std::string(", expected one dimension")));
    }
    return Eigen::Map<const VectorXd>(a.data(), a.shape(0));
}

// ---- the controller ----

// Python objects released under the GIL, whichever thread drops the last reference.
struct Held {
    py::object object;
    ~Held() {
        py::gil_scoped_acquire gil;
        object = py::object();
    }
};

class PyController : public UserController {
  public:
    PyController(std::shared_ptr<Held> held, int n, Session* session)
        : held_(std::move(held)),
          n_(n),
          session_(session),
          torques_(std::make_shared<Held>()),
          desired_(std::make_shared<Held>()),
          null_(std::make_shared<Held>()) {
        const py::object& o = held_->object;
        torques_->object = o.attr("torques");
        if (py::hasattr(o, "desired")) desired_->object = o.attr("desired");
        if (py::hasattr(o, "null_space_torque")) null_->object = o.attr("null_space_torque");
    }

    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        py::gil_scoped_acquire gil;
        const InputObject view(in);
        py::object result;
        try {
            const InController calling(session_);
            result = torques_->object(view.object);
        } catch (py::error_already_set& e) {
            raised(e, in.t(), "torques(input)");
        }
        py::handle tau = result;
        if (py::isinstance<py::tuple>(result) && py::len(result) == 2) {
            const py::tuple pair = result;
            tau = pair[0];
            out.fallback = py::bool_(pair[1]);
        }
        if (tau.is_none())
            throw std::runtime_error("torques(input) returned None, expected " +
                                     std::to_string(n_) + " torques (N m)");
        out.tau = vectorOf(tau, "torques(input)'s result", n_);
    }

    bool desired(double t, DesiredMotion& d) const override {
        if (!desired_->object) return false;
        py::gil_scoped_acquire gil;
        py::object r;
        try {
            const InController calling(session_);
            r = desired_->object(t);
        } catch (py::error_already_set& e) {
            raised(e, t, "desired(t)");
        }
        if (r.is_none()) return false;
        if (!py::isinstance<py::dict>(r))
            throw std::runtime_error("desired(t) returned neither None nor a dict");
        const py::dict m = r;
        if (m.contains("x")) {
            const VectorXd x = vectorOf(m["x"], "desired(t)['x']");
            if (x.size() < 3 || x.size() > 12)
                throw std::runtime_error("desired(t)['x'] has " + std::to_string(x.size()) +
                                         " values, expected [p; theta] (3 to 12)");
            d.operational = true;
            d.x = x;
            if (m.contains("twist")) d.twist = vectorOf(m["twist"], "desired(t)['twist']", 6);
        } else if (m.contains("q")) {
            d.operational = false;
            d.q = vectorOf(m["q"], "desired(t)['q']", n_);
            d.dq =
                m.contains("dq") ? vectorOf(m["dq"], "desired(t)['dq']", n_) : VectorXd::Zero(n_);
        } else {
            throw std::runtime_error("desired(t)'s dict has neither 'x' nor 'q'");
        }
        if (m.contains("end_time")) d.end_time = m["end_time"].cast<double>();
        return true;
    }

    VectorXd nullSpaceTorque(const ControllerInput& in) const override {
        if (!null_->object) return {};
        py::gil_scoped_acquire gil;
        const InputObject view(in);
        py::object r;
        try {
            const InController calling(session_);
            r = null_->object(view.object);
        } catch (py::error_already_set& e) {
            raised(e, in.t(), "null_space_torque(input)");
        }
        if (r.is_none()) return {};
        return vectorOf(r, "null_space_torque(input)'s result", n_);
    }

  private:
    // What the Python error ends: the run as interrupted, when it is the KeyboardInterrupt that
    // a ControllerWatch raised for its session's raised interrupt flag (as a built-in run's
    // Ctrl-C, "interrupted at t = ..."); else the run, with the controller's own error.
    [[noreturn]] void raised(py::error_already_set& e, double t, const char* call) const {
        if (e.matches(PyExc_KeyboardInterrupt) && session_ != nullptr &&
            session_->interruptFlag().load()) {
            std::ostringstream msg;
            msg << "interrupted at t = " << t << " s, in the controller's " << call;
            throw SimulationInterrupted(msg.str());
        }
        e.restore();
        throw std::runtime_error(std::string(call) + " " + keepPending());
    }

    std::shared_ptr<Held> held_;
    int n_;
    Session* session_;  // whose interrupt flag ends a call that never returns (its owner)
    std::shared_ptr<Held> torques_, desired_, null_;
};

ControllerArguments argumentsOf(const std::string& name, const std::string& controller) {
    if (name == "none") return ControllerArguments::None;
    if (name == "pose") return ControllerArguments::Pose;
    if (name == "joints") return ControllerArguments::Joints;
    if (name == "numbers") return ControllerArguments::Numbers;
    raiseError("add_controller: " + controller +
               ": arguments must be 'none', 'pose', 'joints' or 'numbers', got '" + name + "'");
}

NumberArgument numberArgument(const py::handle& h, const std::string& controller) {
    NumberArgument a;
    try {
        const py::dict d = py::reinterpret_borrow<py::dict>(h);
        a.name = d["name"].cast<std::string>();
        if (d.contains("unit")) a.unit = d["unit"].cast<std::string>();
        if (d.contains("low")) a.low = d["low"].cast<double>();
        if (d.contains("high")) a.high = d["high"].cast<double>();
        if (d.contains("to_si")) a.to_si = d["to_si"].cast<double>();
    } catch (const std::exception&) {
        raiseError("add_controller: " + controller +
                   ": each of numbers is a dict {'name', 'unit', 'low', 'high', 'to_si'}");
    }
    return a;
}

// Where the controller's class is: its module file, the file's SHA-256, module.Class and the
// constructor's arguments (osclab.Controller records them) as JSON.
ControllerSource sourceOf(const py::object& controller) {
    ControllerSource s;
    s.kind = "python";
    const py::module_ helpers = py::module_::import("osclab._controllers");
    const py::dict info = helpers.attr("source_of")(controller);
    s.file = info["file"].cast<std::string>();
    s.sha256 = info["sha256"].cast<std::string>();
    s.class_name = info["class"].cast<std::string>();
    s.arguments = info["arguments"].cast<std::string>();
    return s;
}

// The declaration of `controller` as the command `name` in `session` (its factory calls the
// object's start and wraps it; the session owns what it makes).
ControllerDeclaration declarationOf(Session& session, const std::string& name,
                                    const py::object& controller,
                                    const std::optional<std::string>& arguments,
                                    const std::optional<std::string>& help,
                                    const std::optional<py::list>& numbers) {
    if (!py::hasattr(controller, "torques") || !PyCallable_Check(controller.attr("torques").ptr()))
        raiseError("add_controller: " + name + ": the controller has no torques(input) method");
    ControllerDeclaration d;
    d.name = name;
    const std::string kind =
        arguments
            ? *arguments
            : py::str(py::getattr(controller, "arguments", py::str("none"))).cast<std::string>();
    d.arguments = argumentsOf(kind, name);
    py::object given_numbers =
        numbers ? py::object(*numbers) : py::getattr(controller, "numbers", py::none());
    if (!given_numbers.is_none()) {
        for (const py::handle h : given_numbers) d.numbers.push_back(numberArgument(h, name));
    }
    d.source = sourceOf(controller);
    d.origin = "Python " + d.source.class_name + " (" + d.source.file + ")";
    d.help = help ? *help
                  : py::str(py::getattr(controller, "help", py::str("a controller in Python")))
                        .cast<std::string>();
    auto held = std::make_shared<Held>();
    held->object = controller;
    const int n = session.dof();
    Session* owner = &session;
    d.make = [held, n, owner](const ControllerStart& start) -> std::unique_ptr<UserController> {
        py::gil_scoped_acquire gil;
        const py::object& o = held->object;
        if (py::hasattr(o, "start")) {
            const InputObject now(start.now);
            py::object so = py::cast(PyStart{&start, now.object});
            struct End {
                PyStart* s;
                ~End() { s->start = nullptr; }
            } end{so.cast<PyStart*>()};
            try {
                const InController calling(owner);
                o.attr("start")(so);
            } catch (py::error_already_set& e) {
                e.restore();
                const std::string said = keepPending();
                clearPending();  // a start refused is osclab.Error with its line, not a run's end
                throw std::invalid_argument("start(start) " + said);
            }
        }
        return std::make_unique<PyController>(held, n, owner);
    };
    return d;
}

void addController(Session& session, const std::string& name, const py::object& controller,
                   const std::optional<std::string>& arguments,
                   const std::optional<std::string>& help, const std::optional<py::list>& numbers,
                   bool replace) {
    session.addController(declarationOf(session, name, controller, arguments, help, numbers),
                          replace);
}

// ---- controller modules: `--controllers mine.py` (Session::setControllerModuleLoader) ----

// The modules this process imported, by canonical path (under the GIL): imported once, as a
// plugin library is loaded once; a file changed since is refused.
struct ImportedModule {
    std::string sha256;
    py::object module;
};
std::map<std::string, ImportedModule>& importedModules() {
    static auto* modules = new std::map<std::string, ImportedModule>;  // never destroyed
    return *modules;
}

// The Python error now set as one line (its type and message), cleared.
std::string errorLine() {
    std::string said = keepPending();
    clearPending();
    return said;
}

py::object importModule(const std::string& path, const std::string& sha256) {
    auto& modules = importedModules();
    const auto it = modules.find(path);
    if (it != modules.end()) {
        if (it->second.sha256 != sha256) {
            throw SessionError("--controllers " + path +
                               ": the file changed since this process imported it (sha256 " +
                               sha256.substr(0, 12) + ", imported " +
                               it->second.sha256.substr(0, 12) +
                               "): start a new process to import the new one");
        }
        return it->second.module;
    }
    // Under its file's name (mine.py: module mine, classes mine.Class in status and sidecars)
    // unless a module of that name is imported already.
    const py::module_ sys = py::module_::import("sys");
    const py::dict loaded = sys.attr("modules");
    std::string name = fs::path(path).stem().string();
    bool valid = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (const char c : name)
        valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid || loaded.contains(name)) name = "osclab_controllers_" + sha256.substr(0, 12);
    try {
        const py::module_ util = py::module_::import("importlib.util");
        const py::object spec = util.attr("spec_from_file_location")(name, path);
        const py::object module = util.attr("module_from_spec")(spec);
        loaded[py::str(name)] = module;
        try {
            spec.attr("loader").attr("exec_module")(module);
        } catch (py::error_already_set&) {
            if (loaded.contains(name)) PyDict_DelItemString(loaded.ptr(), name.c_str());
            throw;
        }
        modules[path] = ImportedModule{sha256, module};
        return module;
    } catch (py::error_already_set& e) {
        e.restore();
        throw SessionError("--controllers " + path + ": importing it " + errorLine());
    }
}

// The module's controllers, fresh for this session: osclab_controllers() returns
// {name: controller}; each registered as add_controller registers it.
std::vector<ControllerDeclaration> moduleDeclarations(const std::string& path,
                                                      const std::string& sha256, Session& session) {
    const py::gil_scoped_acquire gil;
    const py::object module = importModule(path, sha256);
    const py::object make = py::getattr(module, "osclab_controllers", py::none());
    if (make.is_none() || !PyCallable_Check(make.ptr())) {
        throw SessionError("--controllers " + path +
                           ": defines no osclab_controllers() (a function returning {name: "
                           "controller}, docs/controllers.md)");
    }
    py::object made;
    try {
        made = make();
    } catch (py::error_already_set& e) {
        e.restore();
        throw SessionError("--controllers " + path + ": osclab_controllers() " + errorLine());
    }
    if (!py::isinstance<py::dict>(made)) {
        throw SessionError("--controllers " + path + ": osclab_controllers() returned a " +
                           py::str(made.get_type().attr("__name__")).cast<std::string>() +
                           ", expected a dict {name: controller}");
    }
    std::vector<ControllerDeclaration> declared;
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(made)) {
        if (!py::isinstance<py::str>(key)) {
            throw SessionError("--controllers " + path +
                               ": osclab_controllers()'s keys are the commands' names (text)");
        }
        const std::string name = key.cast<std::string>();
        try {
            declared.push_back(declarationOf(session, name,
                                             py::reinterpret_borrow<py::object>(value),
                                             std::nullopt, std::nullopt, std::nullopt));
        } catch (const SessionError& e) {
            std::string why = e.what();
            if (why.rfind("add_controller: ", 0) == 0) why = why.substr(16);
            throw SessionError("--controllers " + path + ": " + why);
        } catch (py::error_already_set& e) {
            e.restore();
            throw SessionError("--controllers " + path + ": " + name + ": " + errorLine());
        }
    }
    return declared;
}

constexpr auto kView = py::return_value_policy::reference_internal;

// osclab.rerun's hook: the Python controller the sidecar records, found among those given (by
// name in a dict, else by class), its source checked against the run's SHA-256 and its
// constructor's arguments against the run's, then registered as the run had it.
void registerRecorded(Session& session, const RecordedController& rc, const py::object& given) {
    py::object found;
    if (py::isinstance<py::dict>(given)) {
        const py::dict d = given;
        if (d.contains(rc.name)) found = d[py::str(rc.name)];
    } else {
        for (const py::handle h : given) {
            if (py::isinstance<py::str>(h)) continue;
            if (sourceOf(py::reinterpret_borrow<py::object>(h)).class_name == rc.class_name)
                found = py::reinterpret_borrow<py::object>(h);
        }
    }
    if (!found) {
        throw RerunError("the run used the Python controller " + rc.name + " (" + rc.class_name +
                         " in " + rc.file +
                         "): give an instance with controllers=[...] (a sidecar loads no code "
                         "by itself)");
    }
    const ControllerSource now = sourceOf(found);
    if (now.sha256 != rc.sha256) {
        throw RerunError("the Python controller " + rc.name + " given (" + now.class_name + " in " +
                         now.file + ", sha256 " + now.sha256.substr(0, 12) +
                         ") is not the one the run used (sha256 " + rc.sha256.substr(0, 12) +
                         "): refused, nothing run");
    }
    if (!rc.arguments.empty() && rc.arguments != "null" && now.arguments != rc.arguments) {
        throw RerunError("the Python controller " + rc.name + " given was constructed with " +
                         now.arguments + ", the run's with " + rc.arguments +
                         ": refused, nothing run");
    }
    addController(session, rc.name, found, std::nullopt, std::nullopt, std::nullopt, rc.replaces);
}

}  // namespace

bool restorePendingControllerError(const std::string& what) {
    if (g_pending.type == nullptr) return false;
    if (what.find(g_pending.said) == std::string::npos) {  // another run's, stale
        clearPending();
        return false;
    }
    Pending p = g_pending;
    g_pending = Pending{};
    if (p.value != nullptr) {
        const std::string note = "osclab: " + what + "; the run stopped there, its recording whole";
        PyObject* r = PyObject_CallMethod(p.value, "add_note", "s", note.c_str());
        if (r == nullptr) PyErr_Clear();
        Py_XDECREF(r);
    }
    PyErr_Restore(p.type, p.value, p.trace);
    return true;
}

void installControllerModuleLoader() { Session::setControllerModuleLoader(moduleDeclarations); }

ControllerWatch::ControllerWatch() : thread_([this] { watch(); }) {}

ControllerWatch::~ControllerWatch() {
    stop_.store(true);
    thread_.join();
}

void ControllerWatch::watch() {
    while (!stop_.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        bool any = false;
        {
            const std::lock_guard<std::mutex> lock(g_calls_mutex);
            for (const auto& [ident, call] : g_calls)
                any = any || (!call.told && call.flag->load());
        }
        if (!any || !Py_IsInitialized()) continue;
        const py::gil_scoped_acquire gil;  // the calls registered now are in their Python code
        const std::lock_guard<std::mutex> lock(g_calls_mutex);
        for (auto& [ident, call] : g_calls) {
            if (call.told || !call.flag->load()) continue;
            call.told = true;
            PyThreadState_SetAsyncExc(ident, PyExc_KeyboardInterrupt);
        }
    }
}

bool interruptsController() {
    if (!g_in_controller.load()) return false;
    PyErr_SetInterrupt();  // async-signal-safe: KeyboardInterrupt in the controller's code
    return true;
}

// x (or x_d) as the representation's operational vector: 3 + k finite values.
static OperationalVector operationalOf(Representation r, const VectorXd& x, const char* what) {
    const Eigen::Index size = 3 + parameterCount(r);
    if (x.size() != size)
        raiseError(std::string(what) + ": expected " + std::to_string(size) +
                   " values [p; theta] in " + representationName(r) + ", got " +
                   std::to_string(x.size()));
    if (!x.allFinite()) raiseError(std::string(what) + ": not finite");
    return x;
}

static void bindLaws(py::module_& m) {
    m.def(
        "pose_error",
        [](const std::string& rep, const VectorXd& x, const VectorXd& x_d) {
            const Representation r = parseRepresentation(rep);
            return Vector6d(
                poseError(r, operationalOf(r, x, "pose_error: x"), operationalOf(r, x_d, "x_d")));
        },
        py::arg("representation"), py::arg("x"), py::arg("x_d"),
        "The lab's E+(x - x_d): [p - p_d; E+_o(theta)(theta - theta_d)], theta_d aliased to "
        "theta.");
    m.def(
        "pd_force",
        [](const std::string& rep, const VectorXd& x, const Vector6d& twist, const VectorXd& x_d,
           const Vector6d& twist_d, const Vector6d& accel_ff, double kp, double kv) {
            const Representation r = parseRepresentation(rep);
            return Vector6d(pdForce(r, operationalOf(r, x, "pd_force: x"), twist,
                                    operationalOf(r, x_d, "pd_force: x_d"), twist_d, accel_ff,
                                    Gains{kp, kv}));
        },
        py::arg("representation"), py::arg("x"), py::arg("twist"), py::arg("x_d"),
        py::arg("twist_d"), py::arg("accel_ff"), py::arg("kp"), py::arg("kv"),
        "The lab's PD law F = -kp E+(x - x_d) - kv (v - v_d) + a_ff (per unit mass: m/s^2, "
        "rad/s^2), the C++ one (control/OperationalLaws.h).");
    m.def(
        "velocity_saturation",
        [](const std::string& rep, const VectorXd& x, const Vector6d& twist, const VectorXd& x_d,
           double kp, double kv, double vmax, double wmax) {
            const Representation r = parseRepresentation(rep);
            const SaturatedGoto g = velocitySaturation(
                r, operationalOf(r, x, "velocity_saturation: x"), twist,
                operationalOf(r, x_d, "velocity_saturation: x_d"), Gains{kp, kv}, vmax, wmax);
            py::dict d;
            d["F"] = g.force;
            d["twist_d"] = g.twist_d;
            d["linear_saturated"] = g.linear_saturated;
            d["angular_saturated"] = g.angular_saturated;
            return d;
        },
        py::arg("representation"), py::arg("x"), py::arg("twist"), py::arg("x_d"), py::arg("kp"),
        py::arg("kv"), py::arg("vmax"), py::arg("wmax"),
        "goto's velocity saturation: {'F', 'twist_d', 'linear_saturated', "
        "'angular_saturated'}.");
}

namespace {

// osclab.ControllerParameters: the parameters a controller started with.
void bindParameters(py::module_& m) {
    py::class_<ControllerParameters>(
        m, "ControllerParameters",
        "The parameters in force when a controller started (the shell's kp, kv, vmax, ...), SI.")
        .def_property_readonly(
            "kp", [](const ControllerParameters& p) { return p.operational.kp; },
            "kp of the operational modes (1/s^2).")
        .def_property_readonly(
            "kv", [](const ControllerParameters& p) { return p.operational.kv; },
            "kv of the operational modes (1/s).")
        .def_property_readonly(
            "joint_kp", [](const ControllerParameters& p) { return p.joint.kp; },
            "kp of the joint modes (1/s^2).")
        .def_property_readonly(
            "joint_kv", [](const ControllerParameters& p) { return p.joint.kv; },
            "kv of the joint modes (1/s).")
        .def_property_readonly(
            "vmax", [](const ControllerParameters& p) { return p.limits.vmax; },
            "m/s (the kit's g_dxmax).")
        .def_property_readonly(
            "amax", [](const ControllerParameters& p) { return p.limits.amax; }, "m/s^2.")
        .def_property_readonly(
            "wmax", [](const ControllerParameters& p) { return p.limits.wmax; },
            "rad/s (the kit's g_wmax).")
        .def_readonly("dqmax", &ControllerParameters::dqmax, "rad/s.")
        .def_readonly("ddqmax", &ControllerParameters::ddqmax, "rad/s^2.")
        .def_readonly("sbound", &ControllerParameters::sbound, "The singularity threshold.")
        .def_property_readonly(
            "representation",
            [](const ControllerParameters& p) { return representationName(p.representation); },
            "The session's orientation representation ('quaternion', 'euler-zyz', ...).");
}

// osclab.ControllerInput: one tick, its arrays read-only views on osclab's own.
// The input's methods: pose(reference) and op_dynamics(F).
void bindInputMethods(py::class_<PyInput>& input) {
    input
        .def(
            "pose",
            [](const PyInput& i, const std::optional<VectorXd>& reference) {
                const ControllerInput& in = i.get();
                if (!reference) return VectorXd(in.pose());
                const int k = parameterCount(in.parameters().representation);
                if (reference->size() != k)
                    raiseError("pose: reference: expected " + std::to_string(k) +
                               " orientation parameters, got " + std::to_string(reference->size()));
                const OrientationParams ref = *reference;
                return VectorXd(in.pose(&ref));
            },
            py::arg("reference") = py::none(),
            "x = [p; theta] in the session's representation, theta aliased to `reference` (its "
            "orientation parameters) when given.")
        .def(
            "op_dynamics",
            [](const PyInput& i, const Vector6d& F) {
                VectorXd tau;
                const bool fallback = i.get().opDynamics(F, tau);
                return py::make_tuple(tau, fallback);
            },
            py::arg("F"),
            "OpDynamics(F) under the session's policy (the lab's: Gamma = J^T(Lambda F + mu + "
            "p), J^T F + G when g_singularities is set): (tau, fallback).");
}

void bindInput(py::module_& m) {
    py::class_<PyInput> input(
        m, "ControllerInput",
        "One servo tick as a controller sees it: t, q, dq and the controller model's quantities "
        "in Khatib's names, base frame, rows [linear; angular]. The arrays are read-only views on "
        "osclab's own (no copy), valid during the call only: copy what you keep.");
    bindInputMethods(input);
    input
        .def_property_readonly(
            "t", [](const PyInput& i) { return i.get().t(); }, "s.")
        .def_property_readonly(
            "dof", [](const PyInput& i) { return i.get().dof(); }, "n.")
        .def_property_readonly(
            "q", [](const PyInput& i) -> const VectorXd& { return i.get().q(); }, kView, "rad.")
        .def_property_readonly(
            "dq", [](const PyInput& i) -> const VectorXd& { return i.get().dq(); }, kView, "rad/s.")
        .def_property_readonly(
            "position",
            [](const PyInput& i) -> const Eigen::Vector3d& { return i.get().position(); }, kView,
            "The tip's position p (m).")
        .def_property_readonly(
            "rotation",
            [](const PyInput& i) -> const Eigen::Matrix3d& { return i.get().rotation(); }, kView,
            "The tip's rotation R.")
        .def_property_readonly(
            "twist", [](const PyInput& i) { return Vector6d(i.get().twist()); },
            "[v; w] = J dq (m/s, rad/s).")
        .def_property_readonly(
            "J", [](const PyInput& i) -> const Matrix6Xd& { return i.get().J(); }, kView, "6 x n.")
        .def_property_readonly(
            "Jdot_qdot", [](const PyInput& i) -> const Vector6d& { return i.get().JdotQdot(); },
            kView, "J' dq.")
        .def_property_readonly(
            "M", [](const PyInput& i) -> const Eigen::MatrixXd& { return i.get().M(); }, kView,
            "n x n (kg m^2).")
        .def_property_readonly(
            "b", [](const PyInput& i) -> const VectorXd& { return i.get().b(); }, kView,
            "Coriolis and centrifugal torques (N m).")
        .def_property_readonly(
            "G", [](const PyInput& i) -> const VectorXd& { return i.get().G(); }, kView,
            "Gravity torques (N m).")
        .def_property_readonly(
            "Lambda", [](const PyInput& i) -> const Matrix6d& { return i.get().Lambda(); }, kView,
            "(J M^-1 J^T)^-1.")
        .def_property_readonly(
            "mu", [](const PyInput& i) -> const Vector6d& { return i.get().mu(); }, kView,
            "Jbar^T b - Lambda J' dq.")
        .def_property_readonly(
            "p", [](const PyInput& i) -> const Vector6d& { return i.get().p(); }, kView,
            "Jbar^T G.")
        .def_property_readonly(
            "Jbar", [](const PyInput& i) -> const Eigen::MatrixXd& { return i.get().Jbar(); },
            kView, "n x 6, M^-1 J^T Lambda.")
        .def_property_readonly(
            "N", [](const PyInput& i) { return Eigen::MatrixXd(i.get().N()); },
            "The dynamically consistent null-space projector I - Jbar J (n x n).")
        .def_property_readonly(
            "sigma_min", [](const PyInput& i) { return i.get().sigmaMin(); }, "sigma_min(J).")
        .def_property_readonly(
            "singular",
            [](const PyInput& i) {
                const SingularityFlags& f = i.get().singular();
                py::dict d;
                d["any"] = f.any;
                d["wrist"] = f.wrist;
                d["elbow"] = f.elbow;
                d["head"] = f.head;
                d["named"] = f.named;
                return d;
            },
            "The kit's g_singularities: {'any', 'wrist', 'elbow', 'head', 'named'}.")
        .def_property_readonly(
            "parameters", [](const PyInput& i) { return i.get().parameters(); },
            "The parameters in force (ControllerParameters).")
        .def_property_readonly(
            "sensed_wrench", [](const PyInput& i) { return Vector6d(i.get().sensedWrench()); },
            "The wrist sensor's wrench on the tool [f; m] (N, N m); zero in free space.");
}

// osclab.ControllerStart: what start(start) is given.
void bindStart(py::module_& m) {
    py::class_<PyStart>(m, "ControllerStart",
                        "What a controller's start(start) is given: valid during that call.")
        .def_property_readonly(
            "now",
            [](const PyStart& st) {
                st.get();  // refused after start()
                return st.now;
            },
            "The input at the start (ControllerInput).")
        .def_property_readonly(
            "parameters", [](const PyStart& st) { return st.get().parameters; },
            "The parameters in force.")
        .def_property_readonly(
            "goal",
            [](const PyStart& st) -> py::object {
                if (st.get().goal.size() == 0) return py::none();
                return py::cast(VectorXd(st.get().goal));
            },
            "A pose command's x_f = [p; theta] in the session's representation (None: none).")
        .def_property_readonly(
            "q_goal",
            [](const PyStart& st) -> py::object {
                if (st.get().q_goal.size() == 0) return py::none();
                return py::cast(st.get().q_goal);
            },
            "A joint command's goal (rad; None: none).")
        .def_property_readonly(
            "numbers", [](const PyStart& st) { return st.get().numbers; },
            "A number command's values (SI).")
        .def_property_readonly(
            "x_start",
            [](const PyStart& st) -> py::object {
                if (st.get().x_start.size() == 0) return py::none();
                return py::cast(VectorXd(st.get().x_start));
            },
            "The tip pose at the start, principal values (pose commands).")
        .def(
            "spline", [](const PyStart& st) { return st.get().spline(); },
            "The lab's operational spline from x_start to goal under the session's limits and "
            "rules, starting now (osclab.Spline; what track follows).");
}

// The Session's add_controller, start_controller, load_controllers and step.
void bindSessionControllers(py::class_<Session>& s) {
    s.def(
        "add_controller",
        [](Session& x, const std::string& name, const py::object& controller,
           const std::optional<std::string>& arguments, const std::optional<std::string>& help,
           const std::optional<py::list>& numbers,
           bool replace) { addController(x, name, controller, arguments, help, numbers, replace); },
        py::arg("name"), py::arg("controller"), py::arg("arguments") = py::none(),
        py::arg("help") = py::none(), py::arg("numbers") = py::none(), py::arg("replace") = false,
        "Registers `controller` (an osclab.Controller, or any object with torques(input)) as the "
        "command `name`: arguments 'none', 'pose', 'joints' or 'numbers' (default its "
        "`arguments` attribute), numbers a list of {'name', 'unit', 'low', 'high', 'to_si'}; "
        "replace=True lets it take a built-in law's name (ngoto, track, ...). docs/"
        "controllers.md.");
    s.def(
        "start_controller",
        [](Session& x, const std::string& name, const py::args& args) {
            const ControllerDeclaration& d = x.controllerDeclaration(name);
            Session::ControllerCall call;
            switch (d.arguments) {
                case ControllerArguments::Pose:
                    if (args.size() != 1 || !py::isinstance<Pose>(args[0]))
                        raiseError(name + ": expected one osclab.Pose");
                    call.pose = args[0].cast<Pose>();
                    break;
                case ControllerArguments::Joints:
                    if (args.size() != 1) raiseError(name + ": expected the joint angles (rad)");
                    call.q = args[0].cast<VectorXd>();
                    break;
                case ControllerArguments::Numbers:
                    for (const py::handle h : args) call.numbers.push_back(h.cast<double>());
                    break;
                case ControllerArguments::None:
                    if (args.size() != 0) raiseError(name + ": takes no arguments");
                    break;
            }
            x.startController(name, call);
        },
        py::arg("name"),
        "Starts the registered controller `name` now, as its shell line does: "
        "start_controller('mine'), start_controller('mytrack', pose), "
        "start_controller('myjoint', q), start_controller('gains', 400, 40).");
    s.def(
        "load_controllers",
        [](Session& x, const std::string& library, bool replace) {
            return x.loadControllers(library, replace);
        },
        py::arg("library"), py::arg("replace") = false,
        "Loads a C++ controller plugin (the shell's --controllers LIB.so) or a Python controller "
        "module (MODULE.py: its osclab_controllers() returns {name: controller}, fresh ones at "
        "each call); returns their names.");
    s.def_property_readonly("controller_names", &Session::controllerNames,
                            "The controllers of one's own registered.");
    s.def_property_readonly("controller_origin", &Session::controllerOrigin,
                            "Whose law runs now ('built-in', a plugin's path, a Python class).");
    s.def(
        "step",
        [](Session& x, const VectorXd& tau) {
            const Session::JointState st = x.step(tau);
            py::dict d;
            d["t"] = st.t;
            d["q"] = st.q;
            d["dq"] = st.dq;
            return d;
        },
        py::arg("tau"),
        "Holds the torques tau (N m) for one servo period (the shell's `step`): the plant "
        "directly, with the recording and the divergence guard. Returns {'t', 'q', 'dq'}.");
}

// osclab.rerun: a sidecar run again, with the plugins and Python controllers it names.
void bindRerun(py::module_& m) {
    m.def(
        "rerun",
        [](const std::string& sidecar, const std::string& out, bool overwrite,
           const py::object& controllers) {
            std::vector<std::string> libraries;
            const py::object given = controllers.is_none() ? py::list() : controllers;
            if (!py::isinstance<py::dict>(given)) {
                for (const py::handle h : given)
                    if (py::isinstance<py::str>(h)) libraries.push_back(h.cast<std::string>());
            }
            std::ostringstream notes;
            const RerunResult r = rerunGather(sidecar, out, notes, overwrite, libraries,
                                              [&](Session& session, const RecordedController& rc) {
                                                  registerRecorded(session, rc, given);
                                              });
            py::dict d;
            d["written"] = r.written;
            d["commands"] = r.commands;
            d["compared"] = r.compared;
            d["identical"] = r.identical;
            d["difference"] = r.difference;
            d["notes"] = notes.str();
            return d;
        },
        py::arg("sidecar"), py::arg("out") = "rerun", py::arg("overwrite") = false,
        py::arg("controllers") = py::none(),
        "osclab rerun from Python: runs FILE.csv.json's commands again into out/ and compares "
        "the gather file with the original: {'written', 'commands', 'compared', 'identical', "
        "'difference', 'notes'}. controllers: the plugin libraries (paths) and Python "
        "controllers (instances, or a dict name -> instance) the run used, each checked "
        "against the SHA-256 its sidecar records (a sidecar never loads code by itself).");
}

}  // namespace

void bindController(py::module_& m, py::class_<Session>& s) {
    installControllerModuleLoader();
    bindLaws(m);
    bindParameters(m);
    bindInput(m);
    bindStart(m);
    bindSessionControllers(s);
    bindRerun(m);
}

}  // namespace osclab::python
