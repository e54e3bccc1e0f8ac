"""Shared bits of the Python co-simulation examples: read a loop's SSP (the
same file the Rust master runs) and write results as CSV.

Every example records like the Rust master: one row at t0 after
initialization, then one after each communication step, columns
`<instance>.<variable>` after `time`.
"""
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field

import numpy as np
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(REPO, "build")
VOLTAGE_SSP = os.path.join(BUILD, "AfsmcLoop.ssp")
TORQUE_SSP = os.path.join(BUILD, "TorqueLoop.ssp")
JOINT_PID_SSP = os.path.join(BUILD, "JointPidLoop.ssp")
COMPUTED_TORQUE_SSP = os.path.join(BUILD, "ComputedTorqueLoop.ssp")
OUT = os.path.join(REPO, "out")


@dataclass
class Component:
    name: str
    fmu: str  # path of the FMU unpacked from the SSP
    variables: dict  # name -> fmpy ScalarVariable
    model_identifier: str
    guid: str


@dataclass
class LoopSystem:
    components: list  # in the SSP's order: controller, then plant
    connections: list  # (start element, start connector, end element, end connector)
    parameters: dict = field(default_factory=dict)  # (component, name) -> value
    tmpdir: str = ""

    def component(self, name):
        return next(c for c in self.components if c.name == name)

    def close(self):
        shutil.rmtree(self.tmpdir, ignore_errors=True)


def convert(variable, text):
    """An SSP/CLI value as the Python type the FMU variable needs."""
    if variable.type == "Real":
        return float(text)
    if variable.type in ("Integer", "Enumeration"):
        return int(float(text))
    if variable.type == "Boolean":
        return str(text).lower() in ("true", "1")
    raise ValueError(f"cannot set {variable.name} of type {variable.type}")


def read_loop(ssp_path, extra=None):
    """Components, connections and parameter bindings of an SSP (validated
    against the SSP 1.0 schema by fmpy), plus `extra` {"comp.var": value}."""
    ssd = read_ssd(ssp_path)
    tmp = tempfile.mkdtemp(prefix="afsmc-ssp-")
    with zipfile.ZipFile(ssp_path) as z:
        z.extractall(tmp)
    comps, params = [], {}
    for e in ssd.system.elements:
        fmu = os.path.join(tmp, e.source)
        md = read_model_description(fmu)
        variables = {v.name: v for v in md.modelVariables}
        comps.append(Component(e.name, fmu, variables, md.coSimulation.modelIdentifier, md.guid))
        for binding in e.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    params[(e.name, p.name)] = convert(variables[p.name], p.value)
    conns = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in ssd.system.connections]
    system = LoopSystem(comps, conns, params, tmp)
    for key, value in (extra or {}).items():
        comp, var = key.split(".", 1)
        params[(comp, var)] = convert(system.component(comp).variables[var], value)
    return system


def write_csv(path, time, columns):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    names = list(columns)
    data = np.column_stack([time] + [columns[n] for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(["time"] + names), comments="", fmt="%.17e")


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], {n: data[:, j] for j, n in enumerate(names) if j > 0}
