"""The closed loop with fmpy's own SSP runner, `fmpy.ssp.simulate_ssp`.

A crude master (DESIGN section 9): it steps the components in the SSP's
order, each reading the connector values of the previous communication
point (Jacobi: one step of loop delay); it does not apply the SSD's
ParameterBindings itself (they are passed as a parameter set here); and it
starts every connector at 0.0. That last point stops this loop: at t = 0 the
controller sees q = 0, a stretched arm with a singular Jacobian, and its
doStep fails ("Jacobian not invertible"). So `seed_connectors` wraps two of
fmpy's functions to start the plant's output connectors (and the inputs
they drive) at the plant's initial outputs. The plant's own first step
still gets u = 0 (the controller's connectors start at 0.0) where the Rust
Jacobi master gives it the controller's initial command: a one-step
difference at t = 0 that then decays.
Its rows are stamped with the time at the start of the step whose end
values they hold; shifted by h here so that row k is the value at t_k.

    python examples/fmpy_ssp.py [build/AfsmcLoop.ssp]
"""
import os
import sys

import numpy as np
import fmpy.ssp.simulation as fmpy_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from cosim_common import OUT, VOLTAGE_SSP, read_loop, write_csv


def seed_connectors():
    """Make simulate_ssp start the plant's outputs at their initial values."""
    captured = []
    get_connections, instantiate = fmpy_ssp.get_connections, fmpy_ssp.instantiate_fmu

    def capturing_get_connections(system):
        captured[:] = get_connections(system)
        return captured

    def seeding_instantiate(component, *args, **kwargs):
        instantiate(component, *args, **kwargs)
        if component.name == "plant":
            for c in component.connectors:
                if c.kind == "output":
                    c.value = fmpy_ssp.get_value(component, c.name)
            for start, end in captured:
                if start.parent is component:
                    end.value = start.value

    fmpy_ssp.get_connections, fmpy_ssp.instantiate_fmu = capturing_get_connections, seeding_instantiate
    return lambda: setattr(fmpy_ssp, "get_connections", get_connections) or setattr(
        fmpy_ssp, "instantiate_fmu", instantiate)


def run(ssp_path=VOLTAGE_SSP, stop=10.0, step=1e-3, params=None):
    system = read_loop(ssp_path, params)
    pset = ParameterSet(name="bindings")
    for (comp, name), value in system.parameters.items():
        p = Parameter(name=f"{comp}.{name}")
        p.value = value
        pset.parameters.append(p)
    system.close()
    undo = seed_connectors()
    try:
        res = fmpy_ssp.simulate_ssp(ssp_path, stop_time=stop, step_size=step, parameter_set=pset)
    finally:
        undo()
    # Row j holds the values after the step that starts at res["time"][j].
    time = res["time"] + step
    keep = time <= stop + step / 2
    return time[keep], {n: np.asarray(res[n])[keep] for n in res.dtype.names if n != "time"}


if __name__ == "__main__":
    t, cols = run(sys.argv[1] if len(sys.argv) > 1 else VOLTAGE_SSP)
    write_csv(os.path.join(OUT, "fmpy_ssp.csv"), t, cols)
    x = [float(cols[f"plant.X[{i}]"][-1]) for i in (1, 2, 3)]
    print(f"fmpy.ssp.simulate_ssp: X(10 s) = {x}; wrote out/fmpy_ssp.csv")
