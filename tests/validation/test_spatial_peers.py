"""A spatial arm's dynamics against two libraries none of us wrote (issue 26, item 3).

* roboticstoolbox-python 1.5 (P. Corke and J. Haviland, ICRA 2021): ``DHRobot.rne``
  (recursive Newton–Euler in C), ``inertia``, ``gravload``, ``fkine``, on standard-DH
  ``RevoluteDH`` links built from the same numbers (its modified-DH ``rne`` has had bugs:
  ``shared/PEER_LIBRARIES.md``), with friction off;
* Pinocchio 4.1 (J. Carpentier et al., SII 2019): ``rnea``, ``crba``,
  ``computeGeneralizedGravity`` and ``aba`` (the articulated-body algorithm, a forward
  dynamics independent of ours, which solves with the mass matrix), on a model assembled
  joint by joint from the DH rows.

Random arms of 2 to 6 joints, with rotor inertias, under a tilted gravity; and the Puma 560's
published dynamic parameters (Corke & Armstrong-Hélouvry 1994, the toolbox's
``models/DH/Puma560.py``), its motors' inertias reflected through their gears (G² J_m).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from roboticstoolbox import DHRobot, RevoluteDH
from roboticstoolbox.models.DH import Puma560

from crosslink import spatial as sp

#: Three exact formulations of the same equations agree to round-off (asked by issue 26:
#: 1e-9; measured 1e-16 to 1e-15).
REL = 1e-12
#: Forward dynamics solves a linear system whose condition grows with the arm [rad/s²].
ACCEL_REL = 1e-10


def random_link(rng: np.random.Generator) -> sp.DHLink:
    moments = np.sort(rng.uniform(0.01, 1.0, 3))
    moments[2] = min(moments[2], moments[0] + moments[1])  # a real body's
    turn, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    tensor = turn @ np.diag(moments) @ turn.T
    return sp.DHLink(a=rng.uniform(-0.6, 0.6), alpha=rng.uniform(-math.pi, math.pi),
                     d=rng.uniform(-0.4, 0.4), offset=rng.uniform(-1.0, 1.0),
                     mass=rng.uniform(0.1, 12.0), com=tuple(rng.uniform(-0.2, 0.2, 3)),
                     inertia=tuple(map(tuple, tensor)),
                     armature=rng.uniform(0.0, 0.5))  # fmt: skip


def random_arm(n: int, seed: int) -> sp.SpatialArm:
    rng = np.random.default_rng(seed)
    gravity = (rng.uniform(-2, 2), rng.uniform(-2, 2), -9.81)
    return sp.SpatialArm(tuple(random_link(rng) for _ in range(n)), gravity)


def toolbox_robot(arm: sp.SpatialArm) -> DHRobot:
    """The toolbox's robot of the same numbers (rotor inertia as J_m with G = 1)."""
    return DHRobot([RevoluteDH(a=k.a, alpha=k.alpha, d=k.d, offset=k.offset, m=k.mass,
                               r=list(k.com), I=np.array(k.inertia), Jm=k.armature, G=1.0,
                               B=0.0, Tc=[0.0, 0.0]) for k in arm.links],
                   gravity=list(arm.gravity))  # fmt: skip


def _rz(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def pinocchio_model(arm: sp.SpatialArm) -> pin.Model:
    """Joint j turns about z of link j − 1's frame, rotated by its offset; link j's frame
    and body follow it by T_z(d) T_x(a) R_x(α)."""
    model = pin.Model()
    parent, before = 0, pin.SE3.Identity()
    for j, k in enumerate(arm.links):
        joint = model.addJoint(parent, pin.JointModelRZ(),
                               before * pin.SE3(_rz(k.offset), np.zeros(3)), f"joint{j + 1}")
        after = pin.SE3(_rx(k.alpha), np.array([k.a, 0.0, k.d]))  # Tz Tx then Rx, composed
        body = pin.Inertia(k.mass, np.array(k.com), np.array(k.inertia))
        model.appendBodyToJoint(joint, after.act(body), pin.SE3.Identity())
        parent, before = joint, after
    model.gravity = pin.Motion(np.array(arm.gravity), np.zeros(3))
    model.armature = np.array([k.armature for k in arm.links])
    return model


def puma_560() -> tuple[sp.SpatialArm, DHRobot]:
    """The Puma 560 as crosslink describes it, and the toolbox's own, friction off."""
    robot = Puma560().nofriction(coulomb=True, viscous=True)
    links = tuple(sp.DHLink(a=float(k.a), alpha=float(k.alpha), d=float(k.d),
                            offset=float(k.offset), mass=float(k.m),
                            com=tuple(float(c) for c in k.r),
                            inertia=tuple(map(tuple, np.asarray(k.I, dtype=float))),
                            armature=float(k.G) ** 2 * float(k.Jm))
                  for k in robot.links)  # fmt: skip
    return sp.SpatialArm(links, tuple(float(g) for g in robot.gravity)), robot


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(np.asarray(a) - b).max() / np.abs(b).max())


ARMS = [(n, seed) for n in range(2, 7) for seed in (0, 1)]


@pytest.mark.parametrize(("n", "seed"), ARMS)
def test_a_random_arm_s_dynamics_are_the_toolbox_s_and_pinocchio_s(n, seed):
    arm = random_arm(n, seed)
    p = arm.parameters()
    rng = np.random.default_rng(100 + seed)
    robot, model = toolbox_robot(arm), pinocchio_model(arm)
    data = model.createData()
    for _ in range(3):
        q, qd, qdd = rng.normal(size=(3, n))
        tau = sp.inverse_dynamics(p, q, qd, qdd)
        assert rel(tau, robot.rne(q, qd, qdd)) < REL
        assert rel(tau, pin.rnea(model, data, q, qd, qdd)) < REL
        m = sp.mass_matrix(p, q)
        upper = pin.crba(model, data, q)
        assert rel(m, robot.inertia(q)) < REL
        assert rel(m, np.triu(upper) + np.triu(upper, 1).T) < REL
        g = sp.gravity_torque(p, q)
        assert rel(g, robot.gravload(q)) < REL
        assert rel(g, pin.computeGeneralizedGravity(model, data, q)) < REL
        assert rel(sp.forward_dynamics(p, q, qd, tau), pin.aba(model, data, q, qd, tau)) < ACCEL_REL
        np.testing.assert_allclose(sp.forward_kinematics(p, q), robot.fkine(q).A, rtol=0,
                                   atol=1e-14)  # fmt: skip


def test_the_puma_560_s_published_dynamics():
    """Its rigid bodies and its motors' rotor inertias, at the toolbox's named poses."""
    arm, robot = puma_560()
    p = arm.parameters()
    model = pinocchio_model(arm)
    data = model.createData()
    rng = np.random.default_rng(560)
    for q in (robot.qz, robot.qr, robot.qn, *rng.uniform(-math.pi, math.pi, (3, 6))):
        qd, qdd = rng.normal(size=(2, 6))
        tau = sp.inverse_dynamics(p, q, qd, qdd)
        assert rel(tau, robot.rne(q, qd, qdd)) < REL
        assert rel(tau, pin.rnea(model, data, q, qd, qdd)) < REL
        assert rel(sp.mass_matrix(p, q), robot.inertia(q)) < REL
        if np.abs(robot.gravload(q)).max() > 1e-9:  # at qz the arm is upright: G ≈ 0
            assert rel(sp.gravity_torque(p, q), robot.gravload(q)) < REL
