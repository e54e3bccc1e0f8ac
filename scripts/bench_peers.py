"""Whole-run timings of the closed loop and of the physics, each as a ratio
against a peer measured in the same run (issue 6, docs/performance.md).

Run through scripts/bench_peers.sh (it builds what is needed). Writes one
JSON object to stdout (and to target/bench_peers.json). Sections:

- master: the 10 s closed loop (1 ms step, voltage AFSMC + ArmPlant) from
  the same FMU libraries, driven by the Rust master (examples/fmu_loop.rs,
  C ABI), by an fmpy Python master (Gauss-Seidel, like the Rust one) and by
  libcosim through libcosimpy (its fixed-step algorithm);
- physics: 10 s of the arm's rigid-body dynamics at 1 ms, ours (ArmPlant's
  torque mode as a library call: examples/kernel_counts) against MuJoCo's
  mj_step (an MJCF of the same links, masses, inertias, reflected rotor
  inertia as armature and viscous damping) and, per forward-dynamics
  evaluation, against Pinocchio's aba through its Python binding;
- accuracy: the Rust closed loop at the default integrator (Tsit5 tol
  1e-8) against the tightest setting (Tsit5 tol 1e-12) and the benchmark
  setting (tol 1e-6);
- scaling: wall time against simulated time, communication step and the
  number of closed loops run in parallel on the machine's cores.

Every timing is the best of `REPEAT` runs (wall clock); the load average is
recorded with them because the machine may be shared.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
REL = ROOT / "target" / "release"
BUILD = ROOT / "build"
REPEAT = int(os.environ.get("BENCH_REPEAT", "5"))
T_END = 10.0
STEP = 1e-3

sys.path.insert(0, str(ROOT / "tests" / "python"))


def loadavg():
    return os.getloadavg()


def rust_loop(*args):
    out = subprocess.run(
        [str(REL / "examples" / "fmu_loop"), "--repeat", str(REPEAT), *map(str, args)],
        check=True,
        capture_output=True,
        text=True,
        cwd=ROOT,
    ).stdout
    return json.loads(out)


def master_loop(*args):
    """The same loop through the project's master (src/master, the fmi
    crate importing build/AfsmcLoop.ssp): examples/master_loop.rs."""
    out = subprocess.run(
        [str(REL / "examples" / "master_loop"), "--repeat", str(REPEAT), *map(str, args)],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def kernel(name, n, code=2, tol=1e-8):
    out = subprocess.run(
        [str(REL / "examples" / "kernel_counts"), name, str(n), str(code), str(tol)],
        check=True,
        capture_output=True,
        text=True,
        env={**os.environ, "AFSMC_TIME": "1"},
    ).stdout
    return json.loads(out)


# Value references (committed modelDescription.xml files).
PLANT_X, PLANT_Q, PLANT_I, PLANT_U = [12, 13, 14], [15, 16, 17], [21, 22, 23], [0, 1, 2]
CTRL_X, CTRL_Q, CTRL_I, CTRL_U = [0, 1, 2], [3, 4, 5], [6, 7, 8], [15, 16, 17]


def fmpy_loop():
    """The Gauss-Seidel loop of examples/fmu_loop.rs, in Python over fmpy."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    def open_fmu(name):
        path = str(BUILD / f"{name}.fmu")
        md = read_model_description(path)
        d = extract(path)
        return md, d

    plant_md, plant_dir = open_fmu("ArmPlant")
    ctrl_md, ctrl_dir = open_fmu("AfsmcController")
    best = float("inf")
    max_e = 0.0
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        p = FMU2Slave(guid=plant_md.guid, unzipDirectory=plant_dir,
                      modelIdentifier="ArmPlant", instanceName="plant")
        k = FMU2Slave(guid=ctrl_md.guid, unzipDirectory=ctrl_dir,
                      modelIdentifier="AfsmcController", instanceName="ctrl")
        for f in (p, k):
            f.instantiate()
            f.setupExperiment(startTime=0.0, stopTime=T_END)
            f.enterInitializationMode()
            f.exitInitializationMode()
        n = int(round(T_END / STEP))
        max_e = 0.0
        xin = CTRL_X + CTRL_Q + CTRL_I
        pout = PLANT_X + PLANT_Q + PLANT_I
        for i in range(n):
            t = i * STEP
            k.setReal(xin, p.getReal(pout))
            k.doStep(t, STEP)
            p.setReal(PLANT_U, k.getReal(CTRL_U))
            p.doStep(t, STEP)
            if t >= 2.0:
                max_e = max(max_e, max(abs(v) for v in k.getReal([21, 22, 23])))
        for f in (p, k):
            f.terminate()
            f.freeInstance()
        best = min(best, time.perf_counter() - t0)
    return {"best_s": best, "realtime_factor": T_END / best, "max_abs_e_m": max_e}


def libcosim_loop():
    from libcosimpy.CosimLogging import CosimLogLevel
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import log_output_level

    log_output_level(CosimLogLevel.ERROR)
    from libcosimpy.CosimSlave import CosimLocalSlave

    best = float("inf")
    best_sim = float("inf")
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        ex = CosimExecution.from_step_size(step_size=int(STEP * 1e9))
        ip = ex.add_local_slave(CosimLocalSlave(fmu_path=str(BUILD / "ArmPlant.fmu"), instance_name="plant"))
        ik = ex.add_local_slave(CosimLocalSlave(fmu_path=str(BUILD / "AfsmcController.fmu"), instance_name="ctrl"))
        for a, b in zip(PLANT_X + PLANT_Q + PLANT_I, CTRL_X + CTRL_Q + CTRL_I):
            ex.connect_real_variables(ip, a, ik, b)
        for a, b in zip(CTRL_U, PLANT_U):
            ex.connect_real_variables(ik, a, ip, b)
        t1 = time.perf_counter()
        assert ex.simulate_until(target_time=int(T_END * 1e9))
        best_sim = min(best_sim, time.perf_counter() - t1)
        del ex
        best = min(best, time.perf_counter() - t0)
    # best_s includes unpacking and loading the FMUs (per run) and the
    # release; best_simulate_s is simulate_until alone.
    return {"best_s": best, "best_simulate_s": best_sim, "realtime_factor": T_END / best,
            "note": "libcosim fixed_step_algorithm (Jacobi: both step on the previous step's values)"}


def mjcf():
    """The arm as MJCF, derived from the Pinocchio model of
    tests/python/arm_model.py (joint placements, and each body's inertia in
    its joint frame), with the reflected rotor inertia as armature and the
    viscous part of the joint damping. Coulomb friction is left out (it
    would engage MuJoCo's constraint solver)."""
    import pinocchio as pin
    from arm_model import build_arm

    links = dict(d1=0.5, a2=0.5, a3=0.5, m=[3.0, 3.0, 2.0], lc=[0.25, 0.25, 0.25],
                 ixx=[0.064375, 0.00375, 0.0025], iyy=[0.00375, 0.064375, 0.0429167],
                 izz=[0.064375, 0.064375, 0.0429167])
    model, _ = build_arm(links, 9.81)
    armature = 6e-5 / 0.05**2
    damping = [0.002 / 0.05**2 + fv for fv in (2.0, 4.0, 4.0)]

    def r(x):
        return repr(float(x))

    def quat(rot):
        w = np.sqrt(max(0.0, 1.0 + np.trace(rot))) / 2.0
        x = (rot[2, 1] - rot[1, 2]) / (4 * w)
        y = (rot[0, 2] - rot[2, 0]) / (4 * w)
        z = (rot[1, 0] - rot[0, 1]) / (4 * w)
        return f"{r(w)} {r(x)} {r(y)} {r(z)}"

    body = ""
    for j in range(3, 0, -1):
        pl = model.jointPlacements[j]
        inert = model.inertias[j]
        c = inert.lever
        i_c = inert.inertia
        full = " ".join(r(i_c[a, b]) for a, b in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))
        body = (
            f'<body name="link{j}" pos="{r(pl.translation[0])} {r(pl.translation[1])} {r(pl.translation[2])}" quat="{quat(pl.rotation)}">'
            f'<joint name="j{j}" type="hinge" axis="0 0 1" armature="{r(armature)}" damping="{r(damping[j - 1])}"/>'
            f'<inertial pos="{r(c[0])} {r(c[1])} {r(c[2])}" mass="{r(inert.mass)}" fullinertia="{full}"/>'
            f"{body}</body>"
        )
    return model, (
        '<mujoco model="afsmc_arm"><compiler angle="radian"/>'
        '<option timestep="0.001" gravity="0 0 -9.81" integrator="{integrator}"><flag contact="disable"/></option>'
        f"<worldbody>{body}</worldbody></mujoco>"
    )


def mujoco_physics():
    import mujoco
    import pinocchio as pin

    pin_model, xml = mjcf()
    q = np.array([0.05, 0.4271, -1.4608])
    qd = np.array([0.3, -0.2, 0.5])
    tau = np.array([5.0, 30.0, 2.0])
    n = int(round(T_END / STEP))
    out = {"version": mujoco.__version__}
    for integ in ("Euler", "RK4", "implicitfast"):
        m = mujoco.MjModel.from_xml_string(xml.replace("{integrator}", integ))
        d = mujoco.MjData(m)
        # Same mass matrix as Pinocchio's (plus armature) at the state:
        # checks the MJCF is the same arm.
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        full = np.zeros((3, 3))
        mujoco.mj_fullM(m, d, full)
        pdata = pin_model.createData()
        mp = pin.crba(pin_model, pdata, q)
        mp = np.triu(mp) + np.triu(mp, 1).T + np.eye(3) * (6e-5 / 0.05**2)
        best = float("inf")
        for _ in range(REPEAT):
            mujoco.mj_resetData(m, d)
            d.qpos[:] = q
            d.qvel[:] = qd
            d.qfrc_applied[:] = tau
            t0 = time.perf_counter()
            mujoco.mj_step(m, d, nstep=n)  # the loop runs in C
            best = min(best, time.perf_counter() - t0)
        out[integ] = {"best_s": best, "ns_per_step": best / n * 1e9,
                      "mass_matrix_max_abs_diff_vs_pinocchio": float(np.abs(full - mp).max())}
    return out


def pinocchio_aba():
    import pinocchio as pin

    model, _ = mjcf()
    data = model.createData()
    q = np.array([0.05, 0.4271, -1.4608])
    qd = np.array([0.3, -0.2, 0.5])
    tau = np.array([5.0, 30.0, 2.0])
    n = 20000
    best = float("inf")
    best_noop = float("inf")
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        for _ in range(n):
            pin.aba(model, data, q, qd, tau)
        best = min(best, time.perf_counter() - t0)
        # The binding's per-call floor: a call that does almost nothing.
        t0 = time.perf_counter()
        for _ in range(n):
            pin.neutral(model)
        best_noop = min(best_noop, time.perf_counter() - t0)
    return {"version": pin.__version__, "ns_per_aba_call": best / n * 1e9,
            "ns_per_trivial_call": best_noop / n * 1e9,
            "note": "through the Python binding; aba of the rigid body only (no armature, friction, motors)"}


def main():
    result = {"load_before": loadavg(), "repeat": REPEAT}
    r = {}
    r["rust_c_abi"] = rust_loop()
    # The benchmark setting: the default Tsit5 at tol 1e-6, within 1e-6 rad
    # open loop (tests/radau.rs `tsit5`).
    r["rust_c_abi_tol_1e-6"] = rust_loop("--tol", "1e-6")
    # DOPRI45, the default until session 3, at its default and benchmark
    # tolerances (tests/radau.rs `fast`).
    r["rust_c_abi_dopri45"] = rust_loop("--integrator", 2)
    r["rust_c_abi_dopri45_1e-6"] = rust_loop("--integrator", 2, "--tol", "1e-6")
    # The Rosenbrock-W method at its setting within 1e-6 rad on all five
    # open-loop runs (tests/radau.rs `rosw`, docs/physics.md 5.7).
    r["rust_c_abi_rosw_1e-7"] = rust_loop("--integrator", 4, "--tol", "1e-7")
    r["rust_c_abi_torque_baseline"] = rust_loop("--controller", "torque")
    # The project's own master on the same loop: step loop alone and whole
    # call (FMU import included), recording everything or nothing.
    r["rust_master"] = master_loop("--record", "all")
    r["rust_master_tol_1e-6"] = master_loop(
        "--record", "none", "-p", "plant.rtol=1e-6", "-p", "plant.atol=1e-6")
    r["fmpy"] = fmpy_loop()
    r["libcosimpy"] = libcosim_loop()
    r["fmpy_over_rust"] = r["fmpy"]["best_s"] / r["rust_c_abi"]["best_s"]
    r["libcosim_over_rust"] = r["libcosimpy"]["best_s"] / r["rust_c_abi"]["best_s"]
    result["master"] = r

    phys = {}
    n = int(round(T_END / STEP))
    phys["ours_torque_default"] = kernel("plant_step_torque", n, 5, 1e-8)
    phys["ours_torque_dopri45"] = kernel("plant_step_torque", n, 2, 1e-8)
    phys["ours_torque_rk4x1"] = kernel("plant_step_torque", n, 1)
    phys["ours_rhs"] = kernel("rhs", 100000)
    phys["mujoco"] = mujoco_physics()
    phys["pinocchio"] = pinocchio_aba()
    ours = phys["ours_torque_default"]["ns_per_call"]
    for integ in ("Euler", "RK4", "implicitfast"):
        phys[f"ours_default_over_mujoco_{integ}"] = ours / phys["mujoco"][integ]["ns_per_step"]
    phys["ours_rk4x1_over_mujoco_RK4"] = phys["ours_torque_rk4x1"]["ns_per_call"] / phys["mujoco"]["RK4"]["ns_per_step"]
    phys["ours_rhs_over_pinocchio_aba_call"] = phys["ours_rhs"]["ns_per_call"] / phys["pinocchio"]["ns_per_aba_call"]
    result["physics"] = phys

    acc = {"default": r["rust_c_abi"], "tight": rust_loop("--tol", "1e-12"),
           "fast": r["rust_c_abi_tol_1e-6"]}
    acc["tight_over_default"] = acc["tight"]["best_s"] / acc["default"]["best_s"]
    acc["default_over_fast"] = acc["default"]["best_s"] / acc["fast"]["best_s"]
    result["accuracy"] = acc

    sc = {}
    sc["t_end"] = [rust_loop("--t-end", t) for t in (1, 2, 5, 10, 20)]
    sc["step"] = [rust_loop("--step", h) for h in (0.25e-3, 0.5e-3, 1e-3, 2e-3, 5e-3)]
    sc["instances"] = [rust_loop("--instances", k) for k in (1, 2, 3, 4)]
    result["scaling"] = sc
    result["load_after"] = loadavg()
    text = json.dumps(result, indent=1)
    (ROOT / "target" / "bench_peers.json").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
