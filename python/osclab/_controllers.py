"""Controllers of one's own in Python (docs/controllers.md): the base class, and where a
controller's code is (what the sidecar records of it)."""
import hashlib
import inspect
import json


class Controller:
    """A controller of one's own. Subclass it and define torques(input), which returns the n
    joint torques (N m) at each servo tick, or (tau, fallback). Optional:

    - start(start): called when its command starts it, with start.now (the input then),
      start.parameters, start.goal / start.q_goal / start.numbers (the command's arguments),
      start.x_start and start.spline() (the lab's operational spline to the goal);
    - desired(t): None, or {'x': [p; theta], 'twist': [v; w], 'end_time': s} (or
      {'q': ..., 'dq': ...}) for the gather file's desired columns and `settle`;
    - null_space_torque(input): the part of tau below the task, for the null-space columns.

    Class attributes: `arguments` ('none', 'pose', 'joints' or 'numbers'), `numbers` (a list of
    {'name', 'unit', 'low', 'high', 'to_si'}) and `help` (one line). The constructor's arguments
    are recorded (the sidecar's, as JSON), so a controller takes JSON-able ones to rerun.

    Register it with session.add_controller(NAME, MyController(...)); then `NAME ARGS..` in a
    script or session.start_controller(NAME, ...) starts it.
    """

    arguments = "none"
    numbers = None
    help = None

    def __new__(cls, *args, **kwargs):
        self = super().__new__(cls)
        self._osclab_arguments = {"args": list(args), "kwargs": dict(kwargs)}
        return self

    def start(self, start):
        """Called at each start of its command (start: osclab.ControllerStart)."""

    def torques(self, input):
        """The n joint torques (N m) at this tick from input (osclab.ControllerInput), or
        (tau, fallback). Every subclass defines it."""
        raise NotImplementedError(type(self).__name__ + " defines no torques(input)")

    def desired(self, t):
        """The desired motion at t (s) for the gather file and `settle`: None (the default),
        {'x', 'twist', 'end_time'} or {'q', 'dq', 'end_time'}."""
        return None


def source_of(controller):
    """{'file', 'sha256', 'class', 'arguments'}: the module file of the controller's class, the
    SHA-256 of its bytes, module.Class and the constructor's arguments as JSON ('null' when
    they are not JSON or were not recorded)."""
    cls = type(controller)
    try:
        path = inspect.getsourcefile(cls) or inspect.getfile(cls)
    except (TypeError, OSError):
        path = ""
    digest = ""
    if path:
        try:
            with open(path, "rb") as f:
                digest = hashlib.sha256(f.read()).hexdigest()
        except OSError:
            digest = ""
    recorded = getattr(controller, "_osclab_arguments", None)
    try:
        arguments = json.dumps(recorded, sort_keys=True) if recorded is not None else "null"
    except (TypeError, ValueError):
        arguments = "null"
    return {
        "file": path or "(no file: defined interactively)",
        "sha256": digest,
        "class": cls.__module__ + "." + cls.__qualname__,
        "arguments": arguments,
    }
