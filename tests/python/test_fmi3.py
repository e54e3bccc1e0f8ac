"""The FMI 3.0 model descriptions (issue 15) through fmpy's validators.

- each committed modelDescription/fmi3/<Name>/modelDescription.xml, the one
  the FMI 3.0 FMU will carry (tests/model_descriptions.rs checks that it is
  the generated one), passes fmpy's XML schema check of FMI 3.0 and its
  semantic checks (fmpy.validation.validate_model_description);
- its arrays are the FMI 2.0 vectors: every FMI 2.0 variable `base[k]` has
  an FMI 3.0 array `base` of dimension 3 with the same causality,
  variability and unit, and the start values in element order.
"""

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMUS = sorted(p.parent.name for p in (ROOT / "modelDescription" / "fmi3").glob("*/modelDescription.xml"))


def test_every_fmu_has_an_fmi3_description():
    fmi2 = sorted(p.parent.name for p in (ROOT / "modelDescription").glob("*/modelDescription.xml"))
    assert FMUS == fmi2


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_model_description_is_valid(name):
    from fmpy.model_description import read_model_description
    from fmpy.validation import validate_model_description

    md = read_model_description(str(ROOT / "modelDescription" / "fmi3" / name / "modelDescription.xml"), validate=True)
    md2 = read_model_description(str(ROOT / "modelDescription" / name / "modelDescription.xml"))
    assert md.fmiVersion == "3.0"
    # Co-Simulation always; Model Exchange as in the FMI 2.0 archive (the plant).
    assert md.coSimulation is not None
    assert (md.modelExchange is None) == (md2.modelExchange is None)
    if md.modelExchange is not None:
        assert md.numberOfContinuousStates == md2.numberOfContinuousStates == 12
        assert md.numberOfEventIndicators == md2.numberOfEventIndicators == 12
    assert validate_model_description(md) == []


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_arrays_are_the_fmi2_vectors(name):
    from fmpy.model_description import read_model_description

    md2 = read_model_description(str(ROOT / "modelDescription" / name / "modelDescription.xml"))
    md3 = read_model_description(str(ROOT / "modelDescription" / "fmi3" / name / "modelDescription.xml"))
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name["time"].causality == "independent"
    kinds = {"Real": "Float64", "Integer": "Int32"}
    seen = set()
    for v in md2.modelVariables:
        # der(q[2]) is element 2 of the FMI 3.0 array der(q).
        name = v.name
        if name.startswith("der(") and name.endswith("])"):
            inner = name[4:-1]
            base_inner, _, k_inner = inner.partition("[")
            name = f"der({base_inner})[{k_inner}"
        base, _, k = name.partition("[")
        w = by_name[base]
        assert (w.causality, w.variability, w.unit) == (v.causality, v.variability, v.unit), v.name
        assert w.type == kinds[v.type], v.name
        if k:
            assert [int(d.start) for d in w.dimensions] == [3], v.name
            if v.start is not None:
                assert float(str(w.start).split()[int(k[:-1]) - 1]) == float(v.start), v.name
        else:
            assert not w.dimensions and str(w.start) == str(v.start), v.name
        seen.add(base)
    assert seen | {"time"} == set(by_name)


# --- The FMI 3.0 FMUs (build/fmi3/<Name>.fmu, written by `afsmc package`) ---

import contextlib  # noqa: E402
import os  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(ROOT / "examples"))
BUILD3 = ROOT / "build" / "fmi3"
BIN = pathlib.Path(sys.executable).parent


def fmu3(name):
    path = BUILD3 / f"{name}.fmu"
    assert path.is_file(), f"{path} is missing: run `afsmc package` (scripts/test.sh does)"
    return str(path)


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_fmu_passes_fmpy_validate(name):
    from fmpy.validation import validate_fmu

    assert validate_fmu(fmu3(name)) == []


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_archive_carries_the_fmi3_platforms(name):
    """The binaries sit under FMI 3.0's platform tuples (3.0.2, 2_5), which
    fmpy reads: `fmpy info` reports them by its own names, linux64 and
    win64 (fmpy 0.3.32 does not report aarch64-linux)."""
    import zipfile

    with zipfile.ZipFile(fmu3(name)) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
    assert binaries == [f"binaries/aarch64-linux/{name}.so", f"binaries/x86_64-linux/{name}.so",
                        f"binaries/x86_64-windows/{name}.dll"]
    proc = subprocess.run([str(BIN / "fmpy"), "info", fmu3(name)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "FMI Version        3.0" in proc.stdout, proc.stdout
    line = next((l for l in proc.stdout.splitlines() if l.strip().startswith("Platforms")), "")
    assert "linux64" in line and "win64" in line, proc.stdout


def _as_fmi2_columns(result3):
    """fmpy's FMI 3.0 result (array columns) as FMI 2.0 element columns."""
    cols = {}
    for name in result3.dtype.names:
        a = np.asarray(result3[name])
        if a.ndim == 2:
            for k in range(a.shape[1]):
                cols[f"{name}[{k + 1}]"] = a[:, k]
        else:
            cols[name] = a
    return cols


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_fmu_alone_in_simulate_fmu_equals_fmi2(name):
    """Each FMU on its own (fmpy.simulate_fmu, default inputs, 0.5 s at the
    default step): every output of the FMI 3.0 FMU equals the FMI 2.0 FMU's,
    bit for bit (the models are the same code)."""
    from fmpy import simulate_fmu

    r3 = simulate_fmu(fmu3(name), stop_time=0.5)
    r2 = simulate_fmu(str(ROOT / "build" / f"{name}.fmu"), stop_time=0.5)
    cols3 = _as_fmi2_columns(r3)
    assert set(cols3) == set(r2.dtype.names)
    assert len(r3) == len(r2) > 100
    for col in r2.dtype.names:
        assert np.array_equal(cols3[col], r2[col]), f"{name}.{col}"
    assert np.all(np.isfinite(np.asarray(r3["time"])))


import cosim_common  # noqa: E402
import fmpy_master  # noqa: E402

LOOPS = {
    "voltage": cosim_common.VOLTAGE_SSP,
    "torque": cosim_common.TORQUE_SSP,
    "joint_pid": cosim_common.JOINT_PID_SSP,
    "computed_torque": cosim_common.COMPUTED_TORQUE_SSP,
}
STOP = 2.0
# The controller's reference Xd(t) is computed from the time the FMU was
# given, so it checks each FMU's time points (the master's own time vector
# would compare with itself).
RECORD = ([f"plant.X[{i}]" for i in (1, 2, 3)] + [f"plant.q[{i}]" for i in (1, 2, 3)]
          + [f"controller.Xd[{i}]" for i in (1, 2, 3)])
ALL3 = {"plant": 3, "controller": 3}


@pytest.mark.parametrize("order", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("loop", list(LOOPS))
def test_fmu3slave_loop_equals_the_fmi2_loop(loop, order):
    """The closed loop of FMI 3.0 FMUs in fmpy's FMU3Slave equals the same
    loop of FMI 2.0 FMUs in FMU2Slave (examples/fmpy_master.py runs both;
    tests/python/test_cosim.py gates its FMI 2.0 loops against the Rust
    master) bit for bit."""
    t2, c2 = fmpy_master.run(LOOPS[loop], stop=STOP, order=order, record=RECORD)
    t3, c3 = fmpy_master.run(LOOPS[loop], versions=ALL3, stop=STOP, order=order, record=RECORD)
    assert len(t2) == len(t3) == round(STOP / 1e-3) + 1
    for r in RECORD:
        assert np.array_equal(c2[r], c3[r]), r
    assert np.ptp(c3["plant.X[1]"]) > 1e-3  # the arm moved
    assert np.ptp(c3["controller.Xd[1]"]) > 1e-3  # the reference moved with the FMU's time


@pytest.mark.parametrize("versions", [{"plant": 2, "controller": 3}, {"plant": 3, "controller": 2}],
                         ids=["fmi3_controller_on_fmi2_plant", "fmi2_controller_on_fmi3_plant"])
@pytest.mark.parametrize("loop", ["voltage", "torque"])
def test_mixed_version_loop_equals_the_fmi2_loop(loop, versions):
    t2, c2 = fmpy_master.run(LOOPS[loop], stop=STOP, record=RECORD)
    t3, c3 = fmpy_master.run(LOOPS[loop], versions=versions, stop=STOP, record=RECORD)
    assert len(t2) == len(t3) == round(STOP / 1e-3) + 1
    for r in RECORD:
        assert np.array_equal(c2[r], c3[r]), r


def test_fmi3_refusals_reach_the_importer_with_the_fmi3_names():
    """A refused parameter, an unknown value reference and a call in the
    wrong state: each answers its status and logs a message that names the
    FMI 3.0 function and the variable (fmpy FMU3Slave with a logMessage
    callback). fmi3Error leaves the instance in Terminated (2_3)."""

    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi3 import FMU3Slave

    path = fmu3("ArmPlant")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    def log(env, status, category, message):
        messages.append(message.decode())

    def status_of(call):
        try:
            call()
        except FMICallException as e:
            return e.status
        return 0

    d = extract(path)
    s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="ArmPlant", instanceName="plant")
    try:
        s.instantiate(loggingOn=True, logMessage=log)
        before = list(s.getFloat64([vr["m"]], nValues=3))
        assert status_of(lambda: s.setFloat64([vr["m"]], [2.0, 0.0, 1.0])) == 2  # fmi3Discard
        assert any(m.startswith("fmi3SetFloat64: m[2] = 0") for m in messages), messages
        # Nothing stored: not m[1] = 2 either, which comes before the refused m[2].
        assert before[0] != 2.0, before
        assert list(s.getFloat64([vr["m"]], nValues=3)) == before
        assert status_of(lambda: s.getFloat64([9999], nValues=1)) == 3  # fmi3Error
        assert "fmi3GetFloat64: unknown value reference 9999" in messages, messages
        assert status_of(lambda: s.doStep(0.0, 1e-3)) == 3
        assert "fmi3DoStep is not allowed in state Terminated (FMI 3.0, 2_3 state machine)" in messages, messages
        s.reset()  # Terminated -> Instantiated
        s.enterInitializationMode(startTime=0.0, stopTime=1.0)
        s.exitInitializationMode()
        s.doStep(0.0, 1e-3)
    finally:
        s.freeInstance()
        shutil.rmtree(d, ignore_errors=True)


@contextlib.contextmanager
def pair(name):
    """The FMI 2.0 and the FMI 3.0 FMU `name` of this build, instantiated in
    fmpy: (FMU2Slave, its model description, FMU3Slave, its description)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    p2, p3 = str(ROOT / "build" / f"{name}.fmu"), fmu3(name)
    md2, md3 = read_model_description(p2), read_model_description(p3)
    d2, d3 = extract(p2), extract(p3)
    s2 = FMU2Slave(guid=md2.guid, unzipDirectory=d2, modelIdentifier=name, instanceName="fmi2")
    s3 = FMU3Slave(guid=md3.guid, unzipDirectory=d3, modelIdentifier=name, instanceName="fmi3")
    s2.instantiate()
    s3.instantiate()
    try:
        yield s2, md2, s3, md3
    finally:
        s3.freeInstance()
        s2.freeInstance()
        shutil.rmtree(d2, ignore_errors=True)
        shutil.rmtree(d3, ignore_errors=True)


def arm_plants():
    return pair("ArmPlant")


def real_outputs(s2, md2, s3, md3):
    """Every Real output of both instances, the FMI 3.0 arrays' elements in
    order, which is the order of the FMI 2.0 scalars `name[k]`."""
    outs3 = [v for v in md3.modelVariables if v.causality == "output" and v.type == "Float64"]
    got3 = []
    for v in outs3:
        n = int(np.prod([int(d.start) for d in v.dimensions])) if v.dimensions else 1
        got3 += list(s3.getFloat64([v.valueReference], nValues=n))
    vrs2 = [v.valueReference for v in md2.modelVariables if v.causality == "output" and v.type == "Real"]
    return list(s2.getReal(vrs2)), got3


def vr_of(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


@pytest.mark.parametrize("name", FMUS)
def test_a_serialized_state_moves_between_the_fmi3_and_the_fmi2_fmu(name):
    """Both versions serialize the FMI 2.0 instance's state with the model
    identifier and the build's GUID (docs/fmi3.md): a state serialized by
    the FMI 3.0 FMU mid-run restores into the FMI 2.0 FMU of the same
    build, and both continue bit for bit alike: every Real output after
    every step, for every FMU (inputs at their start values)."""
    with pair(name) as (s2, md2, s3, md3):
        for s in (s2, s3):
            if s is s2:
                s.setupExperiment(startTime=0.0, stopTime=1.0)
                s.enterInitializationMode()
            else:
                s.enterInitializationMode(startTime=0.0, stopTime=1.0)
            s.exitInitializationMode()
        h = 1e-3
        for k in range(200):
            s3.doStep(k * h, h)
        blob = s3.serializeFMUState(s3.getFMUState())
        s2.setFMUstate(s2.deSerializeFMUstate(blob))
        a, b = real_outputs(s2, md2, s3, md3)
        assert len(a) == len(b) > 0 and a == b, (a, b)
        for k in range(200, 400):
            s3.doStep(k * h, h)
            s2.doStep(k * h, h)
            a, b = real_outputs(s2, md2, s3, md3)
            assert a == b, (k, a, b)
        if name == "ArmPlant":
            q = list(s3.getFloat64([vr_of(md3, "q")], nValues=3))
            assert q != [0.0, 0.0, 0.0], q  # the arm moved


def test_inputs_can_be_set_in_instantiated_in_fmi3_only():
    """FMI 3.0 lets inputs be set in Instantiated (3.0.2, 2_3: "Inputs u,
    parameters p ... are included here"); FMI 2.0 from Initialization Mode
    on (4_2). The same model follows each version's rule, and the input set
    before initialization is the one initialization starts from."""
    from fmpy.fmi1 import FMICallException

    with arm_plants() as (s2, md2, s3, md3):
        s3.setFloat64([vr_of(md3, "u")], [3.0, -2.0, 1.0])
        s3.enterInitializationMode(startTime=0.0)
        assert list(s3.getFloat64([vr_of(md3, "u")], nValues=3)) == [3.0, -2.0, 1.0]
        with pytest.raises(FMICallException):
            s2.setReal([vr_of(md2, "u[1]")], [3.0])
