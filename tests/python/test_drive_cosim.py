"""The torque baseline through the plant's drives (actuation 3, the PI
current drive, and 4, the open-loop voltage drive), from their SSPs
(build/TorqueCurrentDriveLoop.ssp, build/TorqueVoltageDriveLoop.ssp) in the
Rust master, fmpy and libcosim, with the tolerances of test_cosim.py: the
fmpy FMU2Slave master equals the Rust master in the same order exactly,
libcosim the Rust Jacobi master to rounding (1e-10 m).

Needs build/*.fmu and build/*.ssp and the `afsmc` binary (scripts/test.sh
packages them before running pytest).
"""
import os
import sys
import zipfile

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "examples"))

import cosim_common  # noqa: E402
import fmpy_master  # noqa: E402
import libcosim_ssp  # noqa: E402
from test_cosim import STOP, X, gap, rust  # noqa: E402

DRIVES = {
    "3": os.path.join(cosim_common.BUILD, "TorqueCurrentDriveLoop.ssp"),
    "4": os.path.join(cosim_common.BUILD, "TorqueVoltageDriveLoop.ssp"),
}
U_MOTOR = [f"plant.u_motor[{i}]" for i in (1, 2, 3)]


@pytest.mark.parametrize("actuation", sorted(DRIVES), ids=["current_drive", "voltage_drive"])
def test_drive_ssp_binds_its_actuation_and_is_valid_ssp(actuation):
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(DRIVES[actuation], validate=True)
    assert [e.name for e in ssd.system.elements] == ["controller", "plant"]
    plant = next(e for e in ssd.system.elements if e.name == "plant")
    bound = {q.name: q.value for b in plant.parameterBindings for s in b.parameterValues for q in s.parameters}
    assert bound["actuation"] == actuation
    with zipfile.ZipFile(DRIVES[actuation]) as z:
        assert "resources/TorqueAfsmcController.fmu" in z.namelist()


@pytest.mark.parametrize("actuation", sorted(DRIVES), ids=["current_drive", "voltage_drive"])
@pytest.mark.parametrize("order", ["gauss-seidel", "jacobi"])
def test_fmpy_master_equals_the_rust_master_through_the_drive(actuation, order, tmp_path):
    record = X + U_MOTOR
    t_r, r = rust(DRIVES[actuation], order, tmp_path, record=record)
    t_f, f = fmpy_master.run(DRIVES[actuation], stop=STOP, order=order, record=record)
    assert np.array_equal(t_r, t_f)
    assert gap(r, f, names=record) == 0.0
    # The drive is on: the terminal voltage moves, and stays within the
    # supply plus the plant's default disturbance (pulses of 10 V).
    assert np.max(np.abs(r["plant.u_motor[2]"])) > 1.0
    assert np.max(np.abs(np.column_stack([r[n] for n in U_MOTOR]))) <= 50.0 + 1e-9


@pytest.mark.parametrize("actuation", sorted(DRIVES), ids=["current_drive", "voltage_drive"])
def test_libcosim_equals_the_rust_jacobi_master_through_the_drive(actuation, tmp_path):
    """libcosim's communication points differ from k h by rounding. On the
    drive loops that flips an occasional accept/reject decision of the
    plant's error-controlled integrator, so at the plant's default
    tolerance (1e-8) the runs differ at the tolerance's level (measured
    1.1e-9 m, current drive; 1.1e-8 m, voltage drive), not at rounding's as
    the other loops do (1e-13 m); the gap falls with the tolerance (1e-10:
    8.4e-12, 1.6e-10 m; 1e-12: 9.0e-13, 3.7e-13 m). So: rounding's bound
    (1e-10 m) at rtol = atol = 1e-12, the tolerance's (1e-7 m) at the
    default."""
    ssp = DRIVES[actuation]
    tight = {"plant.rtol": 1e-12, "plant.atol": 1e-12}
    for params, bound in ((tight, 1e-10), ({}, 1e-7)):
        t_r, r = rust(ssp, "jacobi", tmp_path, params=params)
        t_l, lc = libcosim_ssp.run(ssp, stop=STOP, params=params)
        np.testing.assert_allclose(t_l, t_r[1:], rtol=0, atol=1e-12)
        d = gap({n: r[n][1:] for n in X}, lc)
        print(f"{os.path.basename(ssp)} {params}: max |X_rust_jacobi - X_libcosim| = {d:.3e} m")
        assert d <= bound
    # The binding reached the plant: the same loop on the ideal drive differs.
    _, ideal = libcosim_ssp.run(cosim_common.TORQUE_SSP, stop=STOP)
    assert gap(lc, ideal) > 1e-7
