"""The FMI 3.0 loops' SSPs (build/fmi3/<Loop>.ssp, issue 15) through fmpy's SSP reader.

- each SystemStructure.ssd is valid SSP 1.0 (fmpy's read_ssd against the
  SSP 1.0 XSD), with the components and the order of the FMI 2.0 loop;
- every connector names a variable of the embedded FMI 3.0 FMU (read by
  fmpy) with the connector's causality: the arrays `q`, `u`, ... of
  dimension 3, connected array to array.

- the Rust master running an FMI 3.0 SSP (`afsmc simulate
  build/fmi3/<Loop>.ssp`) equals fmpy's FMU3Slave stepping the same FMI 3.0
  FMUs (examples/fmpy_master.py), both orders, bit for bit: the same FMI
  calls on the same numbers.

fmpy's simulate_ssp runs FMI 1.0 and 2.0 FMUs only (it opens every other
FMU as an FMU2Slave), so these SSPs are run by the Rust master
(tests/cosim_fmi3.rs), not by fmpy's SSP runner.
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = ROOT / "build"
LOOPS = ["AfsmcLoop", "AfsmcFeedForwardLoop", "TorqueLoop", "TorqueCurrentDriveLoop",
         "TorqueVoltageDriveLoop", "JointPidLoop", "ComputedTorqueLoop"]


@pytest.mark.parametrize("name", LOOPS)
def test_fmi3_ssp_is_valid_ssp_1_0_and_names_fmi3_arrays(name):
    from fmpy.model_description import read_model_description
    from fmpy.ssp.ssd import read_ssd

    p = BUILD / "fmi3" / f"{name}.ssp"
    assert p.is_file(), f"{p} is missing: run scripts/package.sh"
    fmi2 = read_ssd(str(BUILD / f"{name}.ssp"), validate=True)
    ssd = read_ssd(str(p), validate=True)  # SSP 1.0 XSD
    assert [e.name for e in ssd.system.elements] == [e.name for e in fmi2.system.elements] == ["controller", "plant"]
    # One connection per array, three per FMI 2.0 port.
    assert 3 * len(ssd.system.connections) == len(fmi2.system.connections)
    with tempfile.TemporaryDirectory() as d, zipfile.ZipFile(p) as z:
        z.extractall(d)
        for e in ssd.system.elements:
            md = read_model_description(os.path.join(d, e.source))
            assert md.fmiVersion == "3.0"
            variables = {v.name: v for v in md.modelVariables}
            for c in e.connectors:
                v = variables[c.name]
                assert v.causality == c.kind, (e.name, c.name)
                assert v.type == "Float64" and [dim.start for dim in v.dimensions] == [3], (e.name, c.name)


sys.path.insert(0, str(ROOT / "examples"))
import cosim_common  # noqa: E402
import fmpy_master  # noqa: E402

RECORD = [f"plant.X[{i}]" for i in (1, 2, 3)] + [f"plant.q[{i}]" for i in (1, 2, 3)]
STOP = 2.0


def rust(ssp, order, out):
    exe = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "afsmc"
    cmd = [str(exe)] if exe.exists() else ["cargo", "run", "--release", "--quiet", "--bin", "afsmc", "--"]
    args = ["simulate", str(ssp), "--order", order, "--stop", str(STOP), "-o", str(out)]
    for r in RECORD:
        args += ["--record", r]
    subprocess.run(cmd + args, check=True, cwd=ROOT, capture_output=True)
    return cosim_common.read_csv(str(out))


@pytest.mark.parametrize("order", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("name", ["AfsmcLoop", "TorqueLoop", "JointPidLoop", "ComputedTorqueLoop"])
def test_rust_master_on_the_fmi3_ssp_equals_fmpy_fmu3slave(name, order, tmp_path):
    t_r, r = rust(BUILD / "fmi3" / f"{name}.ssp", order, tmp_path / "rust.csv")
    # fmpy_master reads the loop from the FMI 2.0 SSP and runs each
    # component as the FMI 3.0 FMU of the same model (build/fmi3/<Id>.fmu).
    t_f, f = fmpy_master.run(str(BUILD / f"{name}.ssp"), versions={"plant": 3, "controller": 3},
                             stop=STOP, order=order, record=RECORD)
    assert np.array_equal(t_r, t_f)
    for c in RECORD:
        assert np.array_equal(r[c], f[c]), c
    assert np.ptp(f["plant.X[1]"]) > 1e-3  # the arm moved
