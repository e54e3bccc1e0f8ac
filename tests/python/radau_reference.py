"""Stiff reference solution of the ArmPlant equations (scipy Radau).

The same model as afsmc::physics::plant, written again from the design brief:
Pinocchio for the mechanics (aba, with the reflected rotor inertia Jm/r^2 as
the model's armature), the motor equations, the regularised
friction (same model and v_eps as the plant, so that a comparison isolates
integration error) and the built-in disturbance profiles.

Reads JSON on stdin:
  {"arm": {"links": {...}, "motors": {...}, "friction": {...}, "g", "u_max"},
   "actuation": 1 | 2 | 3 | 4 (the FMU's codes: voltage, ideal torque,
   current-controlled drive, open-loop voltage drive),
   "drive": {"bandwidth": [3], "resistance": [3], "inductance": [3]},
   "profile": 0 | 1 | 2, "dist_peak": [3],
   "t0": s, "initial": {"q", "qd", "i"}, "rtol", "atol",
   "segments": [{"t1": s, "u": [3], "d": [3]}, ...]}
Each segment holds its input (u: volts or torque command, d: the external
disturbance d_u or d_tau) from the previous segment's end to t1; the solver
restarts at every segment boundary because the input jumps there. Writes
{"t": [...], "q": [[3]...], "qd": [...], "i": [...], "nfev": n} at each t1.
In torque mode the current reported is r sat(tau) / Km, as in the plant.

The drives (DESIGN section 4.1), written from the brief: mode 3 adds the
PI integrators xi (12 states), I_ref = r tau / Km, Kp = 2 pi f L_drive,
Ki = 2 pi f R_drive, u_drv = Kp (I_ref - I) + xi + Kb qd / r, u = sat(u_drv)
+ d, xi' = Ki (I_ref - I) + 2 pi f (sat(u_drv) - u_drv) (back-calculation
anti-windup); mode 4: u = sat(R_drive I_ref + Kb qd / r) + d. Both act on the
voltage equation of mode 1; xi starts at R_drive I0.
"""

import json
import sys

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

from arm_model import build_arm


def disturbance_shape(profile, t):
    """Unit-peak built-in disturbance (afsmc DisturbanceProfile::shape)."""
    out = np.zeros(3)
    if profile == 1:  # SmoothPulses
        for i in range(3):
            first = 3.0 + i
            if t < first - 0.5:
                continue
            k = np.round((t - first) / 4.0)
            tau = t - (first + 4.0 * k)
            if abs(tau) >= 0.5:
                continue
            sign = 1.0 if int(k) % 2 == 0 else -1.0
            out[i] = sign * 0.5 * (1.0 + np.cos(2.0 * np.pi * tau))
    elif profile == 2:  # Sinusoid
        out = np.sin(np.pi * t + 2.0 * np.pi * np.arange(3) / 3.0)
    return out


def main():
    req = json.load(sys.stdin)
    arm = req["arm"]
    model, _ = build_arm(arm["links"], arm["g"])
    mot = {k: np.array(v, dtype=float) for k, v in arm["motors"].items()}
    fr = arm["friction"]
    fv, fc, v_eps = np.array(fr["fv"]), np.array(fr["fc"]), fr["v_eps"]
    model_kind = fr["model"]
    r = mot["gear"]
    # aba (and crba) include model.armature on the diagonal of the mass
    # matrix: that is the reflected rotor inertia.
    model.armature = mot["jm"] / r**2
    data = model.createData()
    b_refl = mot["bm"] / r**2
    k_tau = mot["km"] / r
    k_emf = mot["kb"] / r
    u_max = arm["u_max"]
    tau_max = k_tau * u_max / mot["resistance"]
    mode = int(req["actuation"])
    voltage = mode != 2  # the electrical equation is integrated
    profile = req["profile"]
    peak = np.array(req["dist_peak"], dtype=float)
    drive = {k: np.array(v, dtype=float) for k, v in req["drive"].items()}
    wc = 2.0 * np.pi * drive["bandwidth"]
    kp, ki = wc * drive["inductance"], wc * drive["resistance"]

    def friction(qd):
        x = qd / v_eps
        sgn = np.tanh(x) if model_kind == "Tanh" else np.clip(x, -1.0, 1.0)
        return fv * qd + fc * sgn

    def rhs(t, z, cmd, dist):
        q, qd, cur = z[:3], z[3:6], z[6:9]
        dxi = []
        if mode == 3:
            xi = z[9:12]
            err = cmd / k_tau - cur
            u_drv = kp * err + xi + k_emf * qd
            terminal = np.clip(u_drv, -u_max, u_max)
            dxi = ki * err + wc * (terminal - u_drv)
        elif mode == 4:
            terminal = np.clip(drive["resistance"] * cmd / k_tau + k_emf * qd, -u_max, u_max)
        else:
            terminal = cmd
        applied = terminal + dist + peak * disturbance_shape(profile, t)
        torque = k_tau * cur if voltage else applied
        qdd = pin.aba(model, data, q, qd, torque - friction(qd) - b_refl * qd)
        di = (applied - mot["resistance"] * cur - k_emf * qd) / mot["inductance"] if voltage else np.zeros(3)
        return np.concatenate([qd, qdd, di, dxi])

    init = req["initial"]
    z = np.concatenate([init["q"], init["qd"], init["i"]]).astype(float)
    if mode == 3:
        z = np.concatenate([z, drive["resistance"] * np.array(init["i"], dtype=float)])
    t = req["t0"]
    out = {"t": [], "q": [], "qd": [], "i": [], "nfev": 0}
    first_step = None
    for seg in req["segments"]:
        t1 = seg["t1"]
        cmd = np.array(seg["u"], dtype=float)
        # The command's own limit: the supply (mode 1) or the ideal drive's
        # (mode 2); the drives saturate their voltage inside the RHS.
        if mode == 1:
            cmd = np.clip(cmd, -u_max, u_max)
        elif mode == 2:
            cmd = np.clip(cmd, -tau_max, tau_max)
        dist = np.array(seg["d"], dtype=float)
        # Restarting from scipy's own initial-step guess costs thousands of
        # evaluations per segment; start from the last accepted step instead
        # (the error control still rejects it if it is too long).
        sol = solve_ivp(
            rhs, (t, t1), z, method="Radau", rtol=req["rtol"], atol=req["atol"], args=(cmd, dist), first_step=first_step
        )
        if not sol.success:
            sys.exit(f"Radau failed on [{t}, {t1}]: {sol.message}")
        if len(sol.t) > 2:
            first_step = sol.t[-2] - sol.t[-3]
        out["nfev"] += int(sol.nfev)
        z = sol.y[:, -1]
        t = t1
        cur = z[6:9] if voltage else cmd / k_tau
        out["t"].append(t)
        out["q"].append(z[:3].tolist())
        out["qd"].append(z[3:6].tolist())
        out["i"].append(cur.tolist())
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
