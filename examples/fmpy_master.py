"""The closed loop in a hand-written master over fmpy's FMU2Slave and
FMU3Slave: each component in FMI 2.0 (the SSP's archive) or FMI 3.0 (the
same model's build/fmi3/<Id>.fmu), mixed versions included.

Gauss-Seidel (default): at each t the controller reads the plant's outputs
at t and steps, then the plant steps with the fresh command: no delay, the
order of the Rust master's default. Jacobi: both step from the outputs at
t, so the plant uses the command of one step earlier (libcosim's order).

The loop (components, connections, parameters) is read from the FMI 2.0
SSP. Connections and parameters keep the FMI 2.0 element names (`X[2]`):
for an FMI 3.0 component, element k of the array `X` is read from one
fmi3GetFloat64 of `X`, and written by setting the whole array with that
element changed (FMI 3.0 sets arrays whole). The calls and their order are
otherwise the same in both versions, so a loop in FMI 2.0, FMI 3.0 or mixed
sees the same values at every doStep.

    python examples/fmpy_master.py [build/AfsmcLoop.ssp] [--jacobi] [--plant 2|3] [--controller 2|3]
"""
import os
import re
import shutil
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from cosim_common import BUILD, OUT, VOLTAGE_SSP, read_loop, write_csv

ELEMENT = re.compile(r"^(.*)\[(\d+)\]$")


class Port:
    """A component of the loop, variables by their FMI 2.0 names."""

    def exit_initialization(self):
        self.slave.exitInitializationMode()

    def do_step(self, t, h):
        self.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


class Fmi2Port(Port):
    """An FMI 2.0 component: the SSP's archive."""

    def __init__(self, component, stop):
        self.dir = extract(component.fmu)
        self.vars = component.variables
        self.slave = FMU2Slave(guid=component.guid, unzipDirectory=self.dir,
                               modelIdentifier=component.model_identifier, instanceName=component.name)
        self.slave.instantiate()
        self.stop = stop

    def get(self, name):
        return self.slave.getReal([self.vars[name].valueReference])[0]

    def set(self, name, value):
        v = self.vars[name]
        {"Real": self.slave.setReal, "Integer": self.slave.setInteger, "Enumeration": self.slave.setInteger,
         "Boolean": self.slave.setBoolean}[v.type]([v.valueReference], [value])

    def enter_initialization(self):
        self.slave.setupExperiment(startTime=0.0, stopTime=self.stop)
        self.slave.enterInitializationMode()


class Fmi3Port(Port):
    """An FMI 3.0 component: build/fmi3/<Id>.fmu of the SSP archive's model."""

    def __init__(self, component, stop):
        path = os.path.join(BUILD, "fmi3", component.model_identifier + ".fmu")
        md = read_model_description(path)
        assert md.fmiVersion == "3.0", path
        self.dir = extract(path)
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU3Slave(guid=md.guid, unzipDirectory=self.dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=component.name)
        self.slave.instantiate()
        self.arrays = {}  # base name -> the array's current values (inputs, parameters)
        self.stop = stop

    def _where(self, name):
        m = ELEMENT.match(name)
        base, k = (m.group(1), int(m.group(2)) - 1) if m else (name, None)
        return self.vars[base], k

    def get(self, name):
        v, k = self._where(name)
        values = self.slave.getFloat64([v.valueReference], nValues=1 if k is None else 3)
        return values[k or 0]

    def set(self, name, value):
        v, k = self._where(name)
        if k is None:
            {"Float64": self.slave.setFloat64, "Int32": self.slave.setInt32}[v.type]([v.valueReference], [value])
            return
        if v.name not in self.arrays:
            self.arrays[v.name] = list(self.slave.getFloat64([v.valueReference], nValues=3))
        self.arrays[v.name][k] = value
        self.slave.setFloat64([v.valueReference], self.arrays[v.name])

    def enter_initialization(self):
        self.slave.enterInitializationMode(startTime=0.0, stopTime=self.stop)


def run(ssp_path=VOLTAGE_SSP, versions=None, stop=10.0, step=1e-3, order="gauss-seidel", params=None, record=None):
    """`versions`: {instance name: 2 or 3}; FMI 2.0 for every component not named."""
    system = read_loop(ssp_path, params)
    ports = {}
    for c in system.components:
        version = (versions or {}).get(c.name, 2)
        ports[c.name] = (Fmi3Port if version == 3 else Fmi2Port)(c, stop)
        for (comp, name), value in system.parameters.items():
            if comp == c.name:
                ports[c.name].set(name, value)
        ports[c.name].enter_initialization()
    links = system.connections
    outputs = {}

    def read(comp):
        for src, name, _, _ in links:
            if src == comp:
                outputs[(src, name)] = ports[comp].get(name)

    def write(comp):
        for src, name, dst, dst_name in links:
            if dst == comp:
                ports[comp].set(dst_name, outputs[(src, name)])

    names = [c.name for c in system.components]
    for n in names:
        read(n)
    for n in names:
        write(n)
        read(n)
    for n in names:
        ports[n].exit_initialization()
    record = record or [f"plant.X[{i}]" for i in (1, 2, 3)]
    rec = [r.split(".", 1) for r in record]
    steps = int(round(stop / step))
    rows = np.empty((steps + 1, len(record)))

    def sample(k):
        rows[k] = [ports[c].get(v) for c, v in rec]

    sample(0)
    for k in range(steps):
        t = k * step
        if order == "gauss-seidel":
            for n in names:
                write(n)
                ports[n].do_step(t, step)
                read(n)
        else:
            for n in names:
                write(n)
            for n in names:
                ports[n].do_step(t, step)
            for n in names:
                read(n)
        sample(k + 1)
    for p in ports.values():
        p.close()
    system.close()
    time = np.arange(steps + 1) * step
    return time, {name: rows[:, j] for j, name in enumerate(record)}



if __name__ == "__main__":
    argv = sys.argv[1:]
    versions = {}
    for comp in ("plant", "controller"):
        if f"--{comp}" in argv:
            i = argv.index(f"--{comp}")
            versions[comp] = int(argv[i + 1])
            del argv[i:i + 2]
    args = [a for a in argv if not a.startswith("--")]
    order = "jacobi" if "--jacobi" in argv else "gauss-seidel"
    t, cols = run(args[0] if args else VOLTAGE_SSP, versions=versions, order=order)
    write_csv(os.path.join(OUT, "fmpy_master.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"fmpy master ({order}, FMI versions {versions or 'all 2.0'}): X(10 s) = {x}; wrote out/fmpy_master.csv")
