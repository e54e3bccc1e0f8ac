"""Pinocchio reference for afsmc's rigid-body terms and kinematics.

Reads JSON on stdin: {"cases": [{"links": {...}, "g": g, "states": [{"q", "qd",
"qdd"}, ...]}, ...]} and writes JSON on stdout with, per state, M (crba,
symmetrised), C (computeCoriolisMatrix), G (computeGeneralizedGravity), tau
(rnea), the end-effector position and its translational Jacobian in the base
frame (LOCAL_WORLD_ALIGNED) and its classical acceleration J qdd + Jdot qd.
Matrices are lists of rows.
"""

import json
import sys

import numpy as np
import pinocchio as pin

from arm_model import build_arm


def main():
    request = json.load(sys.stdin)
    out = []
    for case in request["cases"]:
        model, ee = build_arm(case["links"], case["g"])
        data = model.createData()
        results = []
        for st in case["states"]:
            q, qd, qdd = (np.array(st[k], dtype=float) for k in ("q", "qd", "qdd"))
            m = pin.crba(model, data, q).copy()
            m = np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle only
            c = pin.computeCoriolisMatrix(model, data, q, qd).copy()
            g = pin.computeGeneralizedGravity(model, data, q).copy()
            tau = pin.rnea(model, data, q, qd, qdd).copy()
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            x = data.oMf[ee].translation.copy()
            pin.computeJointJacobians(model, data, q)
            jac = pin.getFrameJacobian(model, data, ee, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, :]
            # Classical (LOCAL_WORLD_ALIGNED) acceleration of the end
            # effector: J qdd + Jdot qd.
            pin.forwardKinematics(model, data, q, qd, qdd)
            xdd = pin.getFrameClassicalAcceleration(model, data, ee, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear.copy()
            results.append(
                {
                    "M": m.tolist(),
                    "C": c.tolist(),
                    "G": g.tolist(),
                    "tau": tau.tolist(),
                    "x": x.tolist(),
                    "J": jac.tolist(),
                    "xdd": xdd.tolist(),
                }
            )
        out.append(results)
    json.dump({"pinocchio": pin.__version__, "cases": out}, sys.stdout)


if __name__ == "__main__":
    main()
