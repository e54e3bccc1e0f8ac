"""The ArmPlant arm built in Pinocchio, shared by the reference scripts.

Standard DH (design brief, section 2): joint i+1 sits at Tz(d) Tx(a) Rx(alpha)
of joint i. Link i's centre of mass and diagonal inertia are given in DH frame
i (the distal end of link i), so each body is appended to its joint with the
placement Tz(d_i) Tx(a_i) Rx(alpha_i) of DH frame i in the joint frame.
"""

import numpy as np
import pinocchio as pin


def dh_placement(d, a, alpha):
    """Tz(d) Tx(a) Rx(alpha) as an SE3."""
    c, s = np.cos(alpha), np.sin(alpha)
    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return pin.SE3(rot, np.array([a, 0.0, d]))


def build_arm(links, g):
    """Returns (model, ee_frame_id) for the link parameters `links`
    (keys d1, a2, a3, m, lc, ixx, iyy, izz as in afsmc's LinkParams)."""
    d1, a2, a3 = links["d1"], links["a2"], links["a3"]
    dh = [(d1, 0.0, np.pi / 2), (0.0, a2, 0.0), (0.0, a3, 0.0)]
    model = pin.Model()
    model.gravity.linear = np.array([0.0, 0.0, -g])
    parent = 0
    joint_placement = pin.SE3.Identity()
    for i, (d, a, alpha) in enumerate(dh):
        jid = model.addJoint(parent, pin.JointModelRZ(), joint_placement, f"joint{i + 1}")
        frame_i = dh_placement(d, a, alpha)
        lc = links["lc"][i]
        if i == 0:
            com = np.array([0.0, -(d1 - lc), 0.0])
        else:
            com = np.array([-(a - lc), 0.0, 0.0])
        inertia = np.diag([links["ixx"][i], links["iyy"][i], links["izz"][i]])
        model.appendBodyToJoint(jid, pin.Inertia(links["m"][i], com, inertia), frame_i)
        parent = jid
        joint_placement = frame_i
    ee = model.addFrame(pin.Frame("ee", parent, joint_placement, pin.FrameType.OP_FRAME))
    return model, ee
