"""The closed loop in libcosim with the slaves connected by hand: the same
FMUs as the SSP, wired with `connect_real_variables`, parameters set with
`*_initial_value`. Jacobi order, like every libcosim fixed-step run.

    python examples/libcosim_manual.py [--torque]
"""
import os
import sys

import numpy as np
from fmpy import read_model_description
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from cosim_common import BUILD, OUT, write_csv

log_output_level(CosimLogLevel.WARNING)

# (plant outputs read by the controller, controller output driving the plant)
WIRING = {"voltage": (["X", "q", "I"], "u", "AfsmcController.fmu", 1),
          "torque": (["q", "qd"], "tau", "TorqueAfsmcController.fmu", 2)}


def run(kind="voltage", stop=10.0, step=1e-3, params=None, record=None, build=BUILD):
    feedback, command, controller_fmu, actuation = WIRING[kind]
    fmus = {"controller": os.path.join(build, controller_fmu), "plant": os.path.join(build, "ArmPlant.fmu")}
    vrs = {n: {v.name: v for v in read_model_description(p).modelVariables} for n, p in fmus.items()}
    execution = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
    index = {n: execution.add_local_slave(CosimLocalSlave(fmu_path=p, instance_name=n)) for n, p in fmus.items()}
    for name in feedback:
        for i in (1, 2, 3):
            v = f"{name}[{i}]"
            execution.connect_real_variables(index["plant"], vrs["plant"][v].valueReference,
                                             index["controller"], vrs["controller"][v].valueReference)
    for i in (1, 2, 3):
        v = f"{command}[{i}]"
        execution.connect_real_variables(index["controller"], vrs["controller"][v].valueReference,
                                         index["plant"], vrs["plant"][v].valueReference)
    settings = {"plant.actuation": actuation, **(params or {})}
    for key, value in settings.items():
        comp, name = key.split(".", 1)
        var = vrs[comp][name]
        if var.type == "Real":
            ok = execution.real_initial_value(index[comp], var.valueReference, float(value))
        else:
            ok = execution.integer_initial_value(index[comp], var.valueReference, int(float(value)))
        assert ok, key
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    record = record or [f"plant.X[{i}]" for i in (1, 2, 3)]
    refs = [(index[c], vrs[c][n].valueReference) for c, n in (r.split(".", 1) for r in record)]
    steps = int(round(stop / step))
    rows = np.empty((steps, len(record)))
    for k in range(steps):
        assert execution.step(1), f"libcosim step {k + 1} failed"
        rows[k] = [observer.last_real_values(i, [vr])[0] for i, vr in refs]
    time = (np.arange(steps) + 1) * step  # first sample after the first step
    return time, {name: rows[:, j] for j, name in enumerate(record)}


if __name__ == "__main__":
    kind = "torque" if "--torque" in sys.argv else "voltage"
    t, cols = run(kind)
    write_csv(os.path.join(OUT, f"libcosim_manual_{kind}.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"libcosim, slaves connected by hand ({kind} loop, Jacobi): X(10 s) = {x}")
