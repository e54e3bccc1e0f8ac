"""The closed loop as ONE FMU: fmu-manipulation-toolbox's `fmucontainer`
packs the controller and the plant FMUs with their links into a container
FMU, which fmpy then simulates like any co-simulation FMU.

The container is described by the toolbox's CSV format, generated here from
the SSP (its own SSP reader is alpha and skips the parameter bindings): FMU
lines, a LINK per connection, a START per parameter binding, an OUTPUT per
recorded variable, named `<instance>.<variable>`.

Order: the container steps its FMUs in parallel from the values of the
previous communication point (Jacobi, one step of loop delay, as libcosim).
Initialization: the toolbox propagates links in Initialization Mode in
topological order and cuts a loop before the first FMU listed, which is
then initialized without its inputs (it logs a warning). Listed controller
first (the SSP's order), the controller would see its link buffers, 0, as
q: a singular arm, and it refuses to leave Initialization Mode. So the
plant is listed first.

After fmi2ExitInitializationMode the container sets the plant's inputs
and then gets its outputs without a doStep in between. FMI 2.0 (4.2.4)
calls that "not allowed" in slaveInitialized; the FMUs answer it on purpose
with the unchanged outputs (no direct feed-through; docs/fmi.md), so the
container runs, and it reproduces the Rust Jacobi master exactly.

    python examples/fmucontainer_loop.py [build/AfsmcLoop.ssp]
"""
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from fmpy import simulate_fmu

from cosim_common import OUT, VOLTAGE_SSP, read_loop, write_csv


def build_container(ssp_path, workdir, step=1e-3, params=None, record=None):
    """Writes <workdir>/loop.fmu and returns its path."""
    system = read_loop(ssp_path, params)
    fmu_of = {}
    for c in system.components:
        fmu_of[c.name] = os.path.basename(c.fmu)
        shutil.copy(c.fmu, os.path.join(workdir, fmu_of[c.name]))
    lines = ["rule;from_fmu;from_port;to_fmu;to_port"]
    # Plant first: the toolbox cuts a loop before the first FMU listed and
    # initializes that one without the loop's values. Cut before the plant
    # (whose outputs need no input), the controller is initialized from the
    # plant's initial outputs.
    lines += [f"FMU;{fmu_of[n]};;;" for n in ("plant", "controller")]
    lines += [f"LINK;{fmu_of[a]};{b};{fmu_of[c]};{d}" for a, b, c, d in system.connections]
    for (comp, name), value in system.parameters.items():
        lines.append(f"START;{fmu_of[comp]};{name};{value};")
    for r in record:
        comp, name = r.split(".", 1)
        lines.append(f"OUTPUT;{fmu_of[comp]};{name};;{r}")
    system.close()
    with open(os.path.join(workdir, "loop.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    tool = os.path.join(os.path.dirname(sys.executable), "fmucontainer")
    cmd = [tool, "-container", f"loop.csv:{step}", "-fmu-directory", workdir]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return os.path.join(workdir, "loop.fmu")


def run(ssp_path=VOLTAGE_SSP, stop=10.0, step=1e-3, params=None, record=None):
    record = record or [f"plant.X[{i}]" for i in (1, 2, 3)]
    workdir = tempfile.mkdtemp(prefix="afsmc-container-")
    try:
        fmu = build_container(ssp_path, workdir, step, params, record)
        res = simulate_fmu(fmu, stop_time=stop, step_size=step, output_interval=step, output=record)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    return res["time"], {n: np.asarray(res[n]) for n in record}


if __name__ == "__main__":
    t, cols = run(sys.argv[1] if len(sys.argv) > 1 else VOLTAGE_SSP)
    write_csv(os.path.join(OUT, "fmucontainer.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"fmucontainer + fmpy (parallel: Jacobi): X(10 s) = {x}; wrote out/fmucontainer.csv")
