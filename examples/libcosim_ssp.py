"""The closed loop in libcosim (Open Simulation Platform), loaded from the
SSP with `from_ssp_file`.

libcosim's fixed-step algorithm is a Jacobi master: at each step every
simulator steps from the values transferred at the previous communication
point, so the plant integrates [t, t+h] with the command the controller
computed one step earlier (one step of loop delay); compare it with the
Rust master's `--order jacobi`.

    python examples/libcosim_ssp.py [build/AfsmcLoop.ssp]
"""
import os
import sys

import numpy as np
from libcosimpy.CosimLogging import CosimLogLevel
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import log_output_level
from libcosimpy.CosimObserver import CosimObserver

from cosim_common import OUT, VOLTAGE_SSP, write_csv

log_output_level(CosimLogLevel.WARNING)


def variables(execution, slave):
    return {v.name.decode(): v for v in execution.slave_variables(slave)}


def set_initial(execution, slave, var, value):
    """Start values beyond the SSP's bindings (variable type from libcosim)."""
    vtype = var.type if isinstance(var.type, int) else var.type.value
    if vtype == 0:  # Real
        ok = execution.real_initial_value(slave, var.reference, float(value))
    elif vtype == 1:  # Integer
        ok = execution.integer_initial_value(slave, var.reference, int(float(value)))
    else:
        ok = execution.boolean_initial_value(slave, var.reference, str(value).lower() in ("true", "1"))
    assert ok, f"cannot set {var.name}"


def run(ssp_path=VOLTAGE_SSP, stop=10.0, step=1e-3, params=None, record=None):
    record = record or [f"plant.X[{i}]" for i in (1, 2, 3)]
    execution = CosimExecution.from_ssp_file(ssp_path, step_size=int(round(step * 1e9)))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    for key, value in (params or {}).items():
        comp, name = key.split(".", 1)
        set_initial(execution, index[comp], variables(execution, index[comp])[name], value)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    refs = [(index[c], variables(execution, index[c])[n].reference) for c, n in (r.split(".", 1) for r in record)]
    steps = int(round(stop / step))
    rows = np.empty((steps, len(record)))
    for k in range(steps):
        assert execution.step(1), f"libcosim step {k + 1} failed"
        rows[k] = [observer.last_real_values(i, [vr])[0] for i, vr in refs]
    # libcosim initializes inside the first step() and observes after it, so
    # its first sample is t = h; the row at t0 is not observable here.
    time = (np.arange(steps) + 1) * step
    return time, {name: rows[:, j] for j, name in enumerate(record)}


if __name__ == "__main__":
    t, cols = run(sys.argv[1] if len(sys.argv) > 1 else VOLTAGE_SSP)
    write_csv(os.path.join(OUT, "libcosim_ssp.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"libcosim from_ssp_file (Jacobi): X(10 s) = {x}; wrote out/libcosim_ssp.csv")
