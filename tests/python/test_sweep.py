"""Sweeps from Python: a spec from a dict, run on threads, the same table as `osclab sweep`."""
import subprocess

import numpy as np
import pytest

import osclab

SCRIPT = """\
setq 10.8 -32.2 23.5 -10.5 82.3 -1.6
hold
startgather hold.csv 100
wait 0.4
stopgather
"""


def spec_dict():
    return {
        "script": "hold.osc",
        "settings": ["torqlim off"],
        "parameters": [{"name": "payload", "values": [0, 1.5]},
                       {"name": "kp", "values": [100, 400]},
                       {"name": "kv", "expr": "2*sqrt(kp)"}],
        "lines": ["payload {payload}", "kp {kp} op", "kv {kv} op"],
    }


def test_a_dict_spec_gives_the_clis_table(osclab_binary, tmp_path):
    (tmp_path / "hold.osc").write_text(SCRIPT)
    spec = osclab.spec_from_dict(spec_dict(), str(tmp_path / "spec.yaml"))
    assert spec.case_count == 4 and spec.parameters == ["payload", "kp", "kv"]
    summary = osclab.run_sweep(spec, str(tmp_path / "py"), jobs=2, quiet=True)
    assert summary["total"] == 4 and summary["failed"] == 0
    subprocess.run([osclab_binary, "sweep", str(tmp_path / "spec.yaml"), "--out",
                    str(tmp_path / "cli")], check=True, capture_output=True)
    py_table = (tmp_path / "py" / "table.csv").read_bytes()
    assert py_table == (tmp_path / "cli" / "table.csv").read_bytes()
    table = osclab.sweep_array(summary["table"])
    assert list(table.dtype.names) == spec.header
    np.testing.assert_array_equal(table["payload"], [0, 0, 1.5, 1.5])
    assert set(table["status"]) == {"ok"}
    np.testing.assert_allclose(table["kv"], 2 * np.sqrt(table["kp"]))


def test_a_bad_spec_is_one_line(tmp_path):
    (tmp_path / "hold.osc").write_text(SCRIPT)
    bad = spec_dict()
    bad["parameters"][0]["values"] = "many"
    with pytest.raises(osclab.Error) as e:
        osclab.spec_from_dict(bad, str(tmp_path / "bad.yaml"))
    assert "values" in str(e.value) and "bad.yaml" in str(e.value)
