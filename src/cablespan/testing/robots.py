"""Random cable robots of every motion kind, at any scale, and random poses for them.

The generators are deterministic functions of a :class:`numpy.random.Generator`, so that a test,
a benchmark and a script that pass the same seed see the same robots and poses::

    rng = np.random.default_rng(0)
    robot = random_robot(rng, "spatial", 8, scale=1e-3, platform=1e-2)
    X, R = random_poses(rng, robot, 1000)
    tiny = scaled(robot, 1e-3)          # the same robot in other units: same labels, same poses × s

Geometry. Anchors lie on the boundary of the box ``[-scale, scale]^d`` (a random face each, a
uniform point on it), so that the anchors' convex hull is large and a good share of the poses
inside it are wrench-closure. Attachments of rigid platforms have norms between ``platform/2`` and
``platform`` times ``scale``; a planar one points roughly towards its anchor, a spatial one
towards the anchor mirrored through the vertical axis (crossed cables, as on IPAnema-like robots,
which close more poses), each with a random component so that the cables do not all meet one
point.
"""

from __future__ import annotations

import numpy as np

from ..model.requirements import FORCE_MOMENT, Requirements
from ..model.robot import MOTIONS, CableRobot, PlatformInertia

__all__ = ["random_poses", "random_robot", "scaled"]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_robot(
    rng: np.random.Generator,
    motion: str,
    m: int,
    *,
    scale: float = 1.0,
    platform: float = 0.1,
    name: str | None = None,
) -> CableRobot:
    """A random cable robot.

    Parameters
    ----------
    rng : numpy.random.Generator
        The only source of randomness.
    motion : {"planar-point", "planar", "spatial-point", "spatial"}
    m : int
        Number of cables (≥ 1; at least n + 1 for any pose to be closed).
    scale : float
        Half-width of the anchors' box ``[-scale, scale]^d`` (metres).
    platform : float
        Attachment radius relative to ``scale``: ``|b_i|`` is drawn in
        ``[platform/2, platform] · scale``. Ignored by point masses.
    name : str, optional
        Default ``"random-<motion>-<m>"``.

    Returns
    -------
    CableRobot
        Built with :meth:`CableRobot.from_arrays`; anchors (m, d) and attachments (m, d), d = 2
        for planar motions and 3 for spatial ones.
    """
    if motion not in MOTIONS:
        raise ValueError(f"motion: expected one of {', '.join(MOTIONS)}, got {motion!r}")
    if not (scale > 0 and platform > 0):
        raise ValueError(f"scale, platform: expected positive numbers, got {scale}, {platform}")
    _, d, rigid = MOTIONS[motion]
    A = rng.uniform(-1.0, 1.0, (m, d))
    face = rng.integers(0, d, m)
    A[np.arange(m), face] = rng.choice([-1.0, 1.0], m)  # a point on a random face of the box
    B = None
    if rigid:
        toward = _unit(A)
        if d == 3:  # crossed in the horizontal plane, which closes more poses of a spatial robot
            toward = toward * np.array([-1.0, -1.0, 1.0])
        direction = _unit(toward + 0.5 * _unit(rng.standard_normal((m, d))))
        B = direction * rng.uniform(0.5, 1.0, (m, 1)) * platform * scale
    return CableRobot.from_arrays(motion, A * scale, B, name=name or f"random-{motion}-{m}")


def random_poses(
    rng: np.random.Generator,
    robot: CableRobot,
    N: int,
    *,
    inside: bool = True,
    max_angle: float = 0.3,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Random poses of ``robot``, in the format of :func:`cablespan.wrench_closure`.

    Parameters
    ----------
    rng : numpy.random.Generator
    robot : CableRobot
    N : int
        Number of poses.
    inside : bool
        True: positions uniform in the anchors' bounding box shrunk to half its size about its
        centre (mostly inside the anchors' hull, so that many poses are closed). False: the box
        grown by 50 %, so that a good share of the poses are outside.
    max_angle : float
        Largest rotation from the identity, radians: planar θ uniform in ``[-max_angle,
        max_angle]``; spatial rotations about a uniform random axis by an angle uniform in
        ``[0, max_angle]``.

    Returns
    -------
    positions : ndarray, shape (N, d)
        d = 2 for planar motions, 3 for spatial ones.
    orientations : ndarray or None
        θ (N,) for ``"planar"``, rotation matrices (N, 3, 3) for ``"spatial"``, None for point
        masses.
    """
    _, d, _ = MOTIONS[robot.motion]
    A = robot.anchors[:, :d]
    lo, hi = A.min(axis=0), A.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    half = half * (0.5 if inside else 1.5)
    X = centre + half * rng.uniform(-1.0, 1.0, (N, d))
    if robot.motion == "planar":
        return X, rng.uniform(-max_angle, max_angle, N)
    if robot.motion == "spatial":
        return X, _axis_angle(_unit(rng.standard_normal((N, 3))), rng.uniform(0, max_angle, N))
    return X, None


def _axis_angle(k: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) about unit axes k (N, 3) by ``angle`` (N,), Rodrigues."""
    K = np.zeros((k.shape[0], 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K = K - K.transpose(0, 2, 1)
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    R = np.eye(3) + s * K + (1 - c) * (K @ K)
    u, _, vt = np.linalg.svd(R)  # re-orthonormalise to working precision
    return u @ vt


def scaled(robot: CableRobot, s: float) -> CableRobot:
    """The same robot with every coordinate (anchors and attachments) multiplied by ``s``.

    Parameters
    ----------
    robot : CableRobot
    s : float
        Positive factor, e.g. ``1e-3`` to turn a metre-sized robot into a millimetre-sized one.

    Returns
    -------
    CableRobot
        Same motion, cable names, tension limits, mass and gravity; name ``"<name>×<s>"``. The
        centre of mass is scaled by ``s``, the inertia by ``s²``, and the required moments (a
        length times a force) by ``s``; forces are kept. Poses map by scaling the positions by
        ``s`` and keeping the orientations.
    """
    if not s > 0:
        raise ValueError(f"s: expected a positive factor, got {s}")
    _, d, rigid = MOTIONS[robot.motion]
    p = robot.platform
    if p is not None:
        p = PlatformInertia(
            mass=p.mass,
            com=None if p.com is None else tuple(float(c) * s for c in p.com),
            inertia=None
            if p.inertia is None
            else tuple(tuple(float(v) * s * s for v in row) for row in p.inertia),
        )
    req = robot.requirements
    nf, _ = FORCE_MOMENT[robot.motion]
    req = Requirements(
        force=req.force,
        moment=tuple(float(v) * s for v in req.moment),
        wrenches=tuple(
            tuple(float(v) * (s if j >= nf else 1.0) for j, v in enumerate(w)) for w in req.wrenches
        ),
    )
    return CableRobot.from_arrays(
        robot.motion,
        robot.anchors[:, :d] * s,
        robot.attachments[:, :d] * s if rigid else None,
        name=f"{robot.name}×{s:g}",
        cable_names=robot.cable_names,
        tension_limits=robot.tension_limits,
        platform=p,
        gravity=robot.gravity,
        requirements=req,
    )
