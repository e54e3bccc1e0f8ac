"""The closed loop in a hand-written master over fmpy's FMU2Slave.

Gauss-Seidel (default): at each t the controller reads the plant's outputs
at t and steps, then the plant steps with the fresh command: no delay, the
order of the Rust master's default. Jacobi: both step from the outputs at
t, so the plant uses the command of one step earlier (libcosim's order).

    python examples/fmpy_master.py [build/AfsmcLoop.ssp] [--jacobi]
"""
import os
import shutil
import sys

import numpy as np
from fmpy import extract
from fmpy.fmi2 import FMU2Slave

from cosim_common import OUT, VOLTAGE_SSP, read_loop, write_csv


def _set(fmu, var, value):
    vr = [var.valueReference]
    {"Real": fmu.setReal, "Integer": fmu.setInteger, "Enumeration": fmu.setInteger,
     "Boolean": fmu.setBoolean}[var.type](vr, [value])


def run(ssp_path=VOLTAGE_SSP, stop=10.0, step=1e-3, order="gauss-seidel", params=None, record=None):
    system = read_loop(ssp_path, params)
    slaves, unzipped = {}, []
    for c in system.components:
        unzipped.append(extract(c.fmu))
        s = FMU2Slave(guid=c.guid, unzipDirectory=unzipped[-1], modelIdentifier=c.model_identifier,
                      instanceName=c.name)
        s.instantiate()
        for (comp, name), value in system.parameters.items():
            if comp == c.name:
                _set(s, c.variables[name], value)
        s.setupExperiment(startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
        slaves[c.name] = s
    vr = lambda comp, name: system.component(comp).variables[name].valueReference  # noqa: E731
    links = [(vr(a, b), a, vr(c, d), c) for a, b, c, d in system.connections]
    outputs = {}  # (comp, vr) -> latest value

    def read(comp):
        for src_vr, src, _, _ in links:
            if src == comp:
                outputs[(comp, src_vr)] = slaves[comp].getReal([src_vr])[0]

    def write(comp):
        for src_vr, src, dst_vr, dst in links:
            if dst == comp:
                slaves[comp].setReal([dst_vr], [outputs[(src, src_vr)]])

    order_names = [c.name for c in system.components]
    # Initialization Mode: propagate once in the SSP's order.
    for n in order_names:
        read(n)
    for n in order_names:
        write(n)
        read(n)
    for n in order_names:
        slaves[n].exitInitializationMode()
    record = record or [f"plant.X[{i}]" for i in (1, 2, 3)]
    rec_vrs = [(r.split(".", 1)[0], vr(*r.split(".", 1))) for r in record]
    steps = int(round(stop / step))
    rows = np.empty((steps + 1, len(record)))

    def sample(k):
        rows[k] = [slaves[c].getReal([v])[0] for c, v in rec_vrs]

    sample(0)
    for k in range(steps):
        t = k * step
        if order == "gauss-seidel":
            for n in order_names:
                write(n)
                slaves[n].doStep(currentCommunicationPoint=t, communicationStepSize=step)
                read(n)
        else:
            for n in order_names:
                write(n)
            for n in order_names:
                slaves[n].doStep(currentCommunicationPoint=t, communicationStepSize=step)
            for n in order_names:
                read(n)
        sample(k + 1)
    for s in slaves.values():
        s.terminate()
        s.freeInstance()
    for d in unzipped:
        shutil.rmtree(d, ignore_errors=True)
    system.close()
    time = np.arange(steps + 1) * step
    return time, {name: rows[:, j] for j, name in enumerate(record)}


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    order = "jacobi" if "--jacobi" in sys.argv else "gauss-seidel"
    t, cols = run(args[0] if args else VOLTAGE_SSP, order=order)
    write_csv(os.path.join(OUT, "fmpy_master.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"fmpy FMU2Slave master ({order}): X(10 s) = {x}; wrote out/fmpy_master.csv")
