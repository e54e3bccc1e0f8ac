"""The same closed loops, from the same SSP files and FMUs, in the Rust
master, libcosim (libcosimpy), fmpy and an fmucontainer FMU (issue 5).

Needs build/*.fmu and build/*.ssp and the `afsmc` binary: scripts/test.sh
packages them before running pytest (`afsmc package`).

Tolerances follow from the masters' orders (all runs 3 s of both loops,
except where a test says otherwise):
- Same order and same initialization => the same FMI calls with the same
  arguments: the Rust Gauss-Seidel master and the fmpy FMU2Slave master
  (both orders), and the fmucontainer (parallel = Jacobi) against the Rust
  Jacobi master, must agree exactly: the same time points and X bit for
  bit (np.array_equal).
- libcosim is a Jacobi master too, but keeps time in integer nanoseconds:
  the communication points it passes may differ from k*h by rounding
  (presumed, not traced: the times it reports equal k*h), so the
  trajectories agree to rounding, not exactly. Bound 1e-10 m; measured
  2.9e-15 m (voltage) and 1.3e-13 m (torque), printed by the test.
- fmpy.ssp.simulate_ssp differs at t = 0 by construction (its connectors
  start at 0.0; see examples/fmpy_ssp.py), so it is compared after the
  transient, with a measured bound (0.56 mm over the whole run and
  0.012 mm for t >= 2 s measured, 1 mm allowed after 2 s).
"""
import os
import subprocess
import sys

import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "examples"))

import cosim_common  # noqa: E402
import fmpy_master  # noqa: E402
import fmpy_ssp  # noqa: E402
import fmucontainer_loop  # noqa: E402
import libcosim_manual  # noqa: E402
import libcosim_ssp  # noqa: E402

VOLTAGE, TORQUE = cosim_common.VOLTAGE_SSP, cosim_common.TORQUE_SSP
JOINT_PID = cosim_common.JOINT_PID_SSP
COMPUTED_TORQUE = cosim_common.COMPUTED_TORQUE_SSP
# The loops every master runs alike: the paper's two, the joint PID and
# computed torque (through the plant's PI current drive).
LOOPS = [VOLTAGE, TORQUE, JOINT_PID, COMPUTED_TORQUE]
LOOP_IDS = ["voltage", "torque", "joint_pid", "computed_torque"]
X = [f"plant.X[{i}]" for i in (1, 2, 3)]
STOP = 3.0


def afsmc(*args):
    exe = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target")), "release", "afsmc")
    cmd = [exe] if os.path.exists(exe) else ["cargo", "run", "--release", "--quiet", "--bin", "afsmc", "--"]
    subprocess.run(cmd + list(args), check=True, cwd=REPO, capture_output=True)


def rust(ssp, order, tmp_path, stop=STOP, params=None, record=X):
    out = tmp_path / f"rust_{order}.csv"
    args = ["simulate", ssp, "--order", order, "--stop", str(stop), "-o", str(out)]
    for k, v in (params or {}).items():
        args += ["-p", f"{k}={v}"]
    for r in record:
        args += ["--record", r]
    afsmc(*args)
    return cosim_common.read_csv(out)


def gap(a, b, names=X, rows=slice(None)):
    return max(float(np.max(np.abs(a[n][rows] - b[n][rows]))) for n in names)


def identical(a, b, names=X):
    """Every column equal value for value (NaN never equals)."""
    return all(np.array_equal(a[n], b[n]) for n in names)


@pytest.fixture(scope="module", autouse=True)
def fmus_exist():
    for p in LOOPS:
        assert os.path.isfile(p), f"{p} is missing: run scripts/package.sh"


def test_ssps_are_valid_ssp_1_0_with_end_elements():
    import zipfile
    from fmpy.ssp.ssd import read_ssd

    for p in LOOPS:
        ssd = read_ssd(p, validate=True)  # SSP 1.0 XSD
        assert [e.name for e in ssd.system.elements] == ["controller", "plant"]
        with zipfile.ZipFile(p) as z:
            xml = z.read("SystemStructure.ssd").decode()
            names = set(z.namelist())
        assert {"resources/ArmPlant.fmu"} <= names
        n = len(ssd.system.connections)
        assert n in (9, 12) and xml.count("endElement=") == n
        plant = next(e for e in ssd.system.elements if e.name == "plant")
        bound = {q.name: q.value for b in plant.parameterBindings for s in b.parameterValues for q in s.parameters}
        assert bound["actuation"] == {TORQUE: "2", COMPUTED_TORQUE: "3"}.get(p, "1")


@pytest.mark.parametrize("ssp", LOOPS, ids=LOOP_IDS)
@pytest.mark.parametrize("order", ["gauss-seidel", "jacobi"])
def test_fmpy_fmu2slave_master_equals_the_rust_master(order, ssp, tmp_path):
    t_r, r = rust(ssp, order, tmp_path)
    t_f, f = fmpy_master.run(ssp, stop=STOP, order=order)
    assert np.array_equal(t_r, t_f)
    assert identical(r, f), f"max |X_rust - X_fmpy| = {gap(r, f):.3e} m"


@pytest.mark.parametrize("ssp", LOOPS, ids=LOOP_IDS)
def test_libcosim_from_ssp_equals_the_rust_jacobi_master(ssp, tmp_path):
    t_r, r = rust(ssp, "jacobi", tmp_path)
    t_l, lc = libcosim_ssp.run(ssp, stop=STOP)
    # libcosim observes from t = h on; the Rust rows start at t0.
    np.testing.assert_allclose(t_l, t_r[1:], rtol=0, atol=1e-12)
    d = gap({n: r[n][1:] for n in X}, lc)
    print(f"{os.path.basename(ssp)}: max |X_rust_jacobi - X_libcosim| = {d:.3e} m")
    assert d <= 1e-10
    # The loop tracks (the SSP's actuation binding reached the plant: the
    # torque loop in voltage mode would not).
    assert np.all(np.isfinite(lc["plant.X[1]"]))


def test_libcosim_by_hand_equals_libcosim_from_ssp():
    for kind, ssp in (("voltage", VOLTAGE), ("torque", TORQUE)):
        _, a = libcosim_ssp.run(ssp, stop=1.0)
        _, b = libcosim_manual.run(kind, stop=1.0)
        assert identical(a, b), kind


def test_controller_parameters_reach_libcosim_and_the_rust_master_alike(tmp_path):
    params = {f"controller.alpha[{i}]": 12.5 for i in (1, 2, 3)}
    _, r = rust(VOLTAGE, "jacobi", tmp_path, params=params)
    _, lc = libcosim_ssp.run(VOLTAGE, stop=STOP, params=params)
    _, default = libcosim_ssp.run(VOLTAGE, stop=STOP)
    assert gap({n: r[n][1:] for n in X}, lc) <= 1e-10
    assert gap(lc, default) > 1e-6  # the parameter changed the loop


@pytest.mark.parametrize("ssp", LOOPS, ids=LOOP_IDS)
def test_fmucontainer_fmu_equals_the_rust_jacobi_master(ssp, tmp_path):
    t_r, r = rust(ssp, "jacobi", tmp_path)
    t_c, c = fmucontainer_loop.run(ssp, stop=STOP)
    assert np.array_equal(t_c, t_r)
    d = gap(r, c)
    print(f"{os.path.basename(ssp)}: max |X_rust_jacobi - X_container| = {d:.3e} m")
    assert identical(r, c)


def test_fmpy_simulate_ssp_tracks_like_the_jacobi_master_after_its_start_up(tmp_path):
    t_r, r = rust(VOLTAGE, "jacobi", tmp_path, stop=10.0)
    t_f, f = fmpy_ssp.run(VOLTAGE, stop=10.0)
    # fmpy's rows start at t = h (and its time accumulates rounding).
    np.testing.assert_allclose(t_f, t_r[1:], rtol=0, atol=1e-9)
    window = t_f >= 2.0
    d_all = gap({n: r[n][1:] for n in X}, f)
    d_win = gap({n: r[n][1:] for n in X}, f, rows=window)
    print(f"max |X_rust_jacobi - X_simulate_ssp| = {d_all:.3e} m (all), {d_win:.3e} m (t >= 2 s)")
    assert d_all > 0.0  # the start-up differs by construction
    assert d_win <= 1e-3
