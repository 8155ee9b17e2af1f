"""osclab: operational-space control (Khatib) of robot arms on Simbody.

    import osclab
    arm = osclab.Session(osclab.load_model(osclab.data_directory() + "/models/fr3.urdf"))
    rows = osclab.Recorder(arm, 200)        # in memory, 200 Hz
    arm.attach(rows)
    arm.hold(); arm.run(0.5)
    t, q1 = rows.column("t"), rows.column("q1")
    table = osclab.gather_array(rows)       # a numpy structured array, the gather file's names

SI units and radians throughout; bad input raises osclab.Error (a ValueError) with the line the
shell prints. docs/python.md is the guide.
"""
from ._osclab import *  # noqa: F401,F403
from ._osclab import (DivergenceError, Error, Failure, Model, Pose, Recorder, Session,  # noqa: F401
                      SimulationError, Spline, SweepSpec, View, load_model, load_spec, quantities,
                      read_table, rerun, run_sweep)
from ._controllers import Controller  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]


_gather_table = None


def _gather_table_type():
    """numpy's structured array whose unknown column names are a KeyError listing the valid
    ones (numpy's own says only "no field of name p_x")."""
    global _gather_table
    if _gather_table is None:
        import numpy as np

        class GatherTable(np.ndarray):
            """A gather table: one field per gather column (docs/shell.md)."""

            def __getitem__(self, key):
                names = self.dtype.names
                if isinstance(key, str) and names is not None and key not in names:
                    raise KeyError(f"no column {key!r} (the columns: {' '.join(names)})")
                return super().__getitem__(key)

        _gather_table = GatherTable
    return _gather_table


def gather_array(recorder):
    """The recorder's memory rows as a numpy structured array: one field per gather column
    (recorder.columns), float64, 'mode' NaN. An unknown column name raises a KeyError that
    lists the valid ones."""
    import numpy as np

    rows = recorder.rows()
    names = list(recorder.columns)
    dtype = np.dtype([(name, np.float64) for name in names])
    out = np.empty(rows.shape[0], dtype=dtype)
    for i, name in enumerate(names):
        out[name] = rows[:, i]
    return out.view(_gather_table_type())


def gather_frame(recorder):
    """The rows as a pandas DataFrame (pandas must be installed: Debian's python3-pandas)."""
    import pandas as pd

    return pd.DataFrame(recorder.rows(), columns=list(recorder.columns))


def spec_from_dict(spec, path):
    """A sweep spec from a dict with the YAML file's keys (docs/sweeps.md), checked as a file is:
    written to `path` (a .yaml file, as JSON, which is YAML) and read back. Its script and model
    paths resolve against path's folder; the sweep records the file as its spec (its text decides
    whether a resumed sweep is the same sweep)."""
    import json
    import os

    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with open(path, "w") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")
    return load_spec(path)


def sweep_array(table):
    """A sweep table (read_table's dict, or a table.csv path) as a numpy structured array: numbers
    as float64 (empty: NaN), 'case', 'status' and 'error' as text."""
    import numpy as np

    if isinstance(table, str):
        table = read_table(table)
    text = {"case", "status", "error"}
    n = len(next(iter(table.values()))) if table else 0
    fields = [(name, object if name in text else np.float64) for name in table]
    out = np.empty(n, dtype=fields)
    for name, values in table.items():
        out[name] = values if name in text else [float(v) if v != "" else np.nan for v in values]
    return out
