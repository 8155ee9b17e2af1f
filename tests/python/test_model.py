"""Models and the quantities: Python against `osclab inspect --json`, bit for bit."""
import json
import subprocess

import numpy as np
import pytest

import osclab


def inspect_json(binary, q, dq, orientation=None, model=None):
    args = [binary, "inspect", "--json", "--q", *map(repr, q), "--dq", *map(repr, dq)]
    if orientation:
        args += ["--orientation", orientation]
    if model:
        args += ["--model", model]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


@pytest.mark.parametrize("orientation", [None, "quaternion", "euler-zyz", "rpy"])
def test_quantities_equal_inspect_json_exactly(osclab_binary, puma, orientation):
    rng = np.random.default_rng(7)
    for _ in range(3):
        q = rng.uniform(-1.5, 1.5, 6)
        dq = rng.uniform(-2, 2, 6)
        cli = inspect_json(osclab_binary, q, dq, orientation)
        py = osclab.quantities(puma, q, dq, orientation=orientation)
        for name, value in cli.items():
            if name in ("q", "dq", "ddq"):
                continue
            if isinstance(value, list) and value and not isinstance(value[0], str):
                np.testing.assert_array_equal(np.asarray(py[name], dtype=float), np.array(value),
                                              err_msg=name)
            else:
                assert py[name] == value, name


def test_fr3_from_urdf_equals_inspect_json(osclab_binary):
    path = osclab.data_directory() + "/models/fr3.urdf"
    fr3 = osclab.load_model(path)
    assert fr3.dof == 7
    q = np.array([0.1, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7])
    cli = inspect_json(osclab_binary, q, np.zeros(7), model=path)
    py = osclab.quantities(fr3, q)
    for name in ("J", "M", "G", "Lambda", "mu", "p", "Jdot_qdot"):
        np.testing.assert_array_equal(py[name], np.array(cli[name]), err_msg=name)


def test_the_quantities_are_consistent(puma):
    # Two computations: tau from the dict against M ddq + b + G, and Lambda against (J M^-1 J^T)^-1.
    q = np.array([0.2, -0.6, 0.4, 0.1, 0.8, -0.3])
    ddq = np.linspace(-1, 1, 6)
    d = osclab.quantities(puma, q, np.ones(6), ddq)
    np.testing.assert_allclose(d["tau"], d["M"] @ ddq + d["b"] + d["G"], rtol=1e-12, atol=1e-12)
    lam = np.linalg.inv(d["J"] @ np.linalg.solve(d["M"], d["J"].T))
    np.testing.assert_allclose(d["Lambda"], lam, rtol=1e-8, atol=1e-8)


def test_model_properties_and_export(puma):
    assert puma.joint_names == ["waist", "shoulder", "elbow", "wrist1", "wrist2", "wrist3"]
    assert np.all(puma.q_min < puma.q_max)
    e = puma.export_urdf("puma.urdf")
    assert e["urdf"].lstrip().startswith("<") and "puma.urdf" in e["overlay"]


@pytest.mark.parametrize("call, message", [
    (lambda m: osclab.quantities(m, np.zeros(5)), "quantities: q: expected 6 values"),
    (lambda m: osclab.quantities(m, np.array([0, 0, np.nan, 0, 0, 0])), "q[2] is not finite"),
    (lambda m: osclab.quantities(m, np.zeros(6), orientation="eulr"), "eulr"),
    (lambda m: osclab.load_model("/nonexistent.yaml"), "/nonexistent.yaml"),
])
def test_bad_input_raises_one_line(puma, call, message):
    with pytest.raises(osclab.Error) as e:
        call(puma)
    assert isinstance(e.value, ValueError)
    assert message in str(e.value) and "\n" not in str(e.value).strip()


def described(obj):
    """Whether obj's docstring says something beyond pybind11's signature lines."""
    import re
    text = getattr(obj, "__doc__", None) or ""
    name = getattr(obj, "__name__", "")
    lines = [l.strip() for l in text.splitlines()]
    sig = re.compile(r"^(\d+\. )?" + re.escape(name) + r"\(")
    rest = [l for l in lines if l and not sig.match(l) and l != "Overloaded function."]
    return bool(rest)


def test_every_function_and_property_has_a_docstring():
    missing = []
    for name in osclab.__all__:
        obj = getattr(osclab, name)
        if callable(obj) and not described(obj):
            missing.append(name)
        if isinstance(obj, type) and obj.__module__.startswith("osclab"):
            for attr, member in vars(obj).items():
                if attr.startswith("_"):
                    continue
                if isinstance(member, property):
                    if not (member.__doc__ or "").strip():
                        missing.append(name + "." + attr)
                elif callable(member) and not described(member):
                    missing.append(name + "." + attr)
    assert not missing, missing
