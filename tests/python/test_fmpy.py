"""External validators and fmpy runs of the packaged FMUs (issue 4).

- `fmpy validate` (fmpy.validation.validate_fmu) and
  `fmutool -input X.fmu -check` (fmu-manipulation-toolbox) on each FMU;
- fmpy simulates each FMU on its own and the result is compared with the
  Rust model run directly (examples/standalone_reference.rs, which prints
  the inputs it used and the outputs it got);
- a call-level check through fmpy.fmi2.FMU2Slave that log messages reach
  the master's logger with the instance name and a standard category.

The FMUs are build/<Name>.fmu; run scripts/package.sh first.
"""

import csv
import io
import os
import pathlib
import subprocess
import sys
from ctypes import byref

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = ROOT / "build"
# Every FMU of the one list (afsmc_fmus::for_each_fmu!): each has its
# generated modelDescription/<Name>/modelDescription.xml, checked against the
# list by tests/model_descriptions.rs.
FMUS = sorted(p.parent.name for p in (ROOT / "modelDescription").glob("*/modelDescription.xml"))
BIN = pathlib.Path(sys.executable).parent


def fmu_path(name):
    path = BUILD / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: package the FMUs first with scripts/package.sh")
    return path


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validate(name):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(fmu_path(name)))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_info_lists_the_platforms(name):
    # fmpy names linux64 and win64; it does not look for aarch64-linux
    # (tests/cross_platform.rs checks that binary).
    proc = subprocess.run(
        [str(BIN / "fmpy"), "info", str(fmu_path(name))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    line = next((l for l in proc.stdout.splitlines() if l.strip().startswith("Platforms")), "")
    assert "linux64" in line and "win64" in line, proc.stdout


@pytest.mark.parametrize("name", FMUS)
def test_fmutool_check(name):
    proc = subprocess.run(
        [str(BIN / "fmutool"), "-input", str(fmu_path(name)), "-check"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text
    errors = [line for line in text.splitlines() if "ERROR" in line]
    assert errors == [], text
    assert "compliant with FMI-2.0" in text, text


def rust_reference(*args):
    """Runs the crate's example and returns (header, rows) of its CSV."""
    proc = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--example", "standalone_reference", "--", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert proc.returncode == 0, proc.stderr
    reader = csv.reader(io.StringIO(proc.stdout))
    header = next(reader)
    rows = np.array([[float(x) for x in r] for r in reader])
    return header, rows


def input_table(header, rows, names):
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]
    table = np.zeros(len(rows), dtype=dtype)
    table["time"] = rows[:, 0]
    for n in names:
        table[n] = rows[:, header.index(n)]
    return table


def compare(result, header, rows, outputs, rtol, atol):
    """Max deviation of fmpy's outputs from the Rust reference, row by row
    at the same times."""
    assert len(result) == len(rows), (len(result), len(rows))
    np.testing.assert_allclose(result["time"], rows[:, 0], rtol=0, atol=1e-12)
    worst = 0.0
    for n in outputs:
        want = rows[:, header.index(n)]
        got = result[n]
        assert np.all(np.isfinite(got)), n
        np.testing.assert_allclose(got, want, rtol=rtol, atol=atol, err_msg=n)
        worst = max(worst, float(np.max(np.abs(got - want))))
    return worst


def test_plant_under_voltage_table_matches_rust_model():
    """The plant's FMU, driven by fmpy's simulate_fmu with the reference's
    voltage table, reproduces the plant model run directly. Both run the
    same Rust code on the same held inputs, but fmpy passes the step size
    as the difference of consecutive communication points,
    (k + 1) h - k h, which differs from h in the last bits (0.003 - 0.002 =
    0.0009999999999999998): the adaptive integrator then lands ulps apart.
    1e-12 admits that and nothing else; the call-level test below, with
    exact step sizes, demands bit identity."""
    from fmpy import simulate_fmu

    h, n = 1e-3, 3000
    header, rows = rust_reference("plant", repr(h), str(n))
    inputs = ["u[1]", "u[2]", "u[3]"]
    outputs = [f"{v}[{i}]" for v in ["X", "q", "qd", "I"] for i in (1, 2, 3)]
    # The reference is the physics crate's default plant (PlantConfig::
    # default) without the built-in disturbance; the FMU's documented
    # defaults differ in the initial state, which is taken from row 0.
    start_values = {"dist_profile": 0}
    for v, p in [("q", "q0"), ("qd", "qd0"), ("I", "I0")]:
        for i in (1, 2, 3):
            start_values[f"{p}[{i}]"] = rows[0, header.index(f"{v}[{i}]")]
    result = simulate_fmu(
        str(fmu_path("ArmPlant")),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=n * h,
        step_size=h,
        output_interval=h,
        input=input_table(header, rows, inputs),
        output=outputs,
        start_values=start_values,
    )
    worst = compare(result, header, rows, outputs, rtol=1e-12, atol=1e-12)
    # The run is not trivial: the arm moves and the currents flow.
    q = rows[:, [header.index(f"q[{i}]") for i in (1, 2, 3)]]
    assert np.ptp(q, axis=0).min() > 1e-3
    print(f"ArmPlant: fmpy vs Rust model, {n} steps of {h} s: max |diff| = {worst:.3e}")


def plant_slave(name, rows, header):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = fmu_path("ArmPlant")
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate()
    fmu.setInteger([vr["dist_profile"]], [0])
    for v, p in [("q", "q0"), ("qd", "qd0"), ("I", "I0")]:
        for i in (1, 2, 3):
            fmu.setReal([vr[f"{p}[{i}]"]], [rows[0, header.index(f"{v}[{i}]")]])
    return fmu, vr


def test_plant_call_level_is_bit_identical_to_rust_model():
    """fmpy's FMU2Slave with the exact held inputs and doStep(k h, h):
    every output after every step equals the Rust model's bit for bit."""
    h, n = 1e-3, 3000
    header, rows = rust_reference("plant", repr(h), str(n))
    fmu, vr = plant_slave("exact", rows, header)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    outputs = [f"{v}[{i}]" for v in ["X", "q", "qd", "I"] for i in (1, 2, 3)]
    ovr = [vr[o] for o in outputs]
    cols = [header.index(o) for o in outputs]
    uvr = [vr[f"u[{i}]"] for i in (1, 2, 3)]
    ucols = [header.index(f"u[{i}]") for i in (1, 2, 3)]
    mismatches = []
    for k in range(n):
        fmu.setReal(uvr, list(rows[k, ucols]))
        fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        got = np.array(fmu.getReal(ovr))
        if not np.array_equal(got, rows[k + 1, cols]):
            mismatches.append((k, float(np.max(np.abs(got - rows[k + 1, cols])))))
    fmu.terminate()
    fmu.freeInstance()
    assert mismatches == [], mismatches[:5]


def test_log_messages_reach_the_master_with_name_and_category():
    """A refused NaN input (fmi2Discard) is logged through the master's
    logger with the instance name it was given and a standard category."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import (
        FMU2Slave,
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import calloc, free
    from fmpy.logging import addLoggerProxy

    path = fmu_path("ArmPlant")
    md = read_model_description(str(path))
    unzipdir = extract(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    seen = []

    def logger(env, name, status, category, message):
        seen.append((name.decode(), status, category.decode(), message.decode()))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="plant%s#1",
    )
    fmu.instantiate(callbacks=callbacks, loggingOn=True)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    # fmpy raises on any status worse than fmi2Warning: expect fmi2Discard.
    with pytest.raises(FMICallException, match=r"status 2 \(discard\)"):
        fmu.setReal([vr["u[1]"]], [float("nan")])
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    fmu.terminate()
    fmu.freeInstance()
    hits = [s for s in seen if "u[1]" in s[3]]
    assert hits, seen
    name, st, category, message = hits[0]
    assert name == "plant%s#1", seen
    assert st == 2, seen
    assert category == "logStatusDiscard", seen
    # Every category used is one the model description declares.
    declared = {c.name for c in md.logCategories}
    assert {s[2] for s in seen} <= declared, (seen, declared)


CONTROLLERS = {
    # FMU: (example model, recorded inputs, outputs compared)
    "AfsmcController": ("afsmc", ["X", "q", "I"], ["u", "Xd", "e", "S", "P"]),
    "TorqueAfsmcController": ("torque", ["q", "qd"], ["tau", "Xd", "q_d", "s"]),
}


def expand(groups):
    return [f"{g}[{i}]" for g in groups for i in (1, 2, 3)]


@pytest.mark.parametrize("name", list(CONTROLLERS))
def test_controller_under_recorded_inputs_matches_rust_model(name):
    """fmpy's simulate_fmu replays the inputs recorded in a closed loop of
    the Rust models to the controller FMU alone. After doStep(t_k, h) the
    FMU publishes the command for [t_k, t_k + h] (DESIGN section 7), so its
    row k + 1 equals the reference's row k; its row 0 (Initialization Mode,
    the command from the initial inputs) equals row 0 too. Tolerance as for
    the plant: fmpy's step sizes are ulps off h, nothing else differs."""
    from fmpy import simulate_fmu

    model, ins, outs = CONTROLLERS[name]
    h, n = 1e-3, 2000
    header, rows = rust_reference(model, repr(h), str(n))
    inputs, outputs = expand(ins), expand(outs)
    result = simulate_fmu(
        str(fmu_path(name)),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=(n - 1) * h,
        step_size=h,
        output_interval=h,
        input=input_table(header, rows, inputs),
        output=outputs,
    )
    assert len(result) == n, len(result)
    worst = 0.0
    for o in outputs:
        want = rows[:, header.index(o)]
        got = result[o]
        np.testing.assert_allclose(got[0], want[0], rtol=1e-12, atol=1e-12, err_msg=f"{o} at t = 0")
        np.testing.assert_allclose(got[1:], want[:-1], rtol=1e-12, atol=1e-12, err_msg=o)
        worst = max(worst, float(np.max(np.abs(got[1:] - want[:-1]))))
    # The replay is not trivial: the command moves.
    cmd = rows[:, [header.index(o) for o in expand(outs[:1])]]
    assert np.ptp(cmd, axis=0).min() > 1e-3
    print(f"{name}: fmpy vs Rust model, {n} steps of {h} s: max |diff| = {worst:.3e}")


@pytest.mark.parametrize("name", list(CONTROLLERS))
def test_controller_call_level_is_bit_identical_to_rust_model(name):
    """FMU2Slave with the recorded inputs and exact doStep(k h, h): every
    command equals the Rust controller's bit for bit."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    model, ins, outs = CONTROLLERS[name]
    h, n = 1e-3, 2000
    header, rows = rust_reference(model, repr(h), str(n))
    path = fmu_path(name)
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="exact",
    )
    fmu.instantiate()
    inputs, outputs = expand(ins), expand(outs)
    ivr, icol = [vr[i] for i in inputs], [header.index(i) for i in inputs]
    ovr, ocol = [vr[o] for o in outputs], [header.index(o) for o in outputs]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal(ivr, list(rows[0, icol]))
    mismatches = []
    if not np.array_equal(fmu.getReal(ovr), rows[0, ocol]):
        mismatches.append(("init", fmu.getReal(ovr)))
    fmu.exitInitializationMode()
    for k in range(n):
        fmu.setReal(ivr, list(rows[k, icol]))
        fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        got = np.array(fmu.getReal(ovr))
        if not np.array_equal(got, rows[k, ocol]):
            mismatches.append((k, float(np.max(np.abs(got - rows[k, ocol])))))
    fmu.terminate()
    fmu.freeInstance()
    assert mismatches == [], mismatches[:5]
