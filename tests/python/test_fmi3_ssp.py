"""The FMI 3.0 loops' SSPs (build/fmi3/<Loop>.ssp, issue 15) through fmpy's SSP reader.

- each SystemStructure.ssd is valid SSP 1.0 (fmpy's read_ssd against the
  SSP 1.0 XSD), with the components and the order of the FMI 2.0 loop;
- every connector names a variable of the embedded FMI 3.0 FMU (read by
  fmpy) with the connector's causality: the arrays `q`, `u`, ... of
  dimension 3, connected array to array.

fmpy's simulate_ssp runs FMI 1.0 and 2.0 FMUs only (it opens every other
FMU as an FMU2Slave), so these SSPs are run by the Rust master
(tests/cosim_fmi3.rs), not by fmpy.
"""

import os
import pathlib
import tempfile
import zipfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = ROOT / "build"
LOOPS = ["AfsmcLoop", "TorqueLoop", "TorqueCurrentDriveLoop", "TorqueVoltageDriveLoop", "JointPidLoop"]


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
