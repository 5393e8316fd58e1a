"""Cable robots: :class:`CableRobot` (its geometry and its pinocchio model), the motion table.

A robot comes from its file (:func:`cablespan.model.config.load_robot`, whose module docstring is
the file's schema) or from arrays (:meth:`CableRobot.from_arrays`). Frames (docs/criteria.md,
"Wrench closure"): anchors ``a_i`` are in the world frame W, attachments ``b_i`` in the platform
frame P, a pose is ``world_T_platform``.

Internal representation: ``anchors`` and ``attachments`` are always arrays of shape (m, 3); planar
robots store z = 0 (the planar motion is in the world xy plane, θ about z). Point masses have zero
attachments. ``tension_limits`` is an (m, 2) array; a cable without limits gets ``[0, inf]``.
"""

from __future__ import annotations

import functools
import hashlib
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ConfigError
from ..poses import MAX_LENGTH, PositionGrid, grid_counts
from .orientation import OrientationSet
from .requirements import Requirements, default_gravity

if TYPE_CHECKING:
    import pinocchio as pin

__all__ = ["MOTIONS", "CableRobot", "DefaultSweep", "PlatformInertia", "check_finite_limits"]

#: motion class -> (wrench dimension n, position dimension d, rigid platform?)
MOTIONS: dict[str, tuple[int, int, bool]] = {
    "planar-point": (2, 2, False),
    "planar": (3, 2, True),
    "spatial-point": (3, 3, False),
    "spatial": (6, 3, True),
}


# --------------------------------------------------------------------------------------------------
# Public frozen records
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DefaultSweep:
    """The default sweep of a robot: a position grid times an orientation set.

    Attributes
    ----------
    axes : tuple of str
        ``("x", "y")`` for planar motions, ``("x", "y", "z")`` for spatial ones.
    bounds : tuple of (min, max)
        Bounds per axis, metres, in the order of ``axes``.
    resolution : float
        Grid step in metres (the same on every axis).
    orientations : OrientationSet
        Orientation(s) at every position (radians inside).
    criterion : str or None
        The criterion of ``cablespan sweep FILE`` (``[sweep] criterion``; None: closure).
    """

    axes: tuple[str, ...]
    bounds: tuple[tuple[float, float], ...]
    resolution: float
    orientations: OrientationSet = field(default_factory=OrientationSet)
    criterion: str | None = None

    def axis_counts(self) -> list[int]:
        """Grid points per axis (arithmetic only: nothing is allocated, whatever the size)."""
        return grid_counts(self.bounds, self.resolution)

    def grid(self) -> PositionGrid:
        """The position grid (:meth:`cablespan.poses.PositionGrid.from_step`)."""
        return PositionGrid.from_step(self.bounds, self.resolution)

    def positions(self) -> np.ndarray:
        """All grid positions, shape (P, len(axes)), the last axis varying fastest."""
        grid = self.grid()
        return grid.block(tuple(slice(None) for _ in grid.axes))

    @property
    def n_positions(self) -> int:
        return math.prod(self.axis_counts())

    @property
    def n_poses(self) -> int:
        return self.n_positions * len(self.orientations)


@dataclass(frozen=True)
class PlatformInertia:
    """Mass (kg), centre of mass (P, m) and inertia about the com (P, kg m²) of the platform."""

    mass: float | None = None
    com: tuple[float, float, float] | None = None
    inertia: tuple[tuple[float, ...], ...] | None = None


# --------------------------------------------------------------------------------------------------
# The robot
# --------------------------------------------------------------------------------------------------
class CableRobot:
    """A cable-driven parallel robot: its geometry and its pinocchio model.

    Build one with :func:`~cablespan.model.config.load_robot` (from a TOML file) or
    :meth:`from_arrays`.

    Attributes
    ----------
    name, description : str
    motion : str
        ``"planar-point"``, ``"planar"``, ``"spatial-point"`` or ``"spatial"``.
    n : int
        Wrench-space dimension (2, 3, 3, 6).
    m : int
        Number of cables.
    anchors : ndarray, shape (m, 3)
        ``a_i`` in W (planar robots: z = 0).
    attachments : ndarray, shape (m, 3)
        ``b_i`` in P (point masses: zeros; planar robots: z = 0).
    cable_names : tuple of str
    tension_limits : ndarray, shape (m, 2)
        ``[min, max]`` per cable in N; ``[0, inf]`` where the config gives none.
    platform : PlatformInertia or None
    gravity : tuple of 3 float or None
        Gravity (m/s², W; planar robots: z = 0); None: no gravity. A file without ``gravity``
        gets (0, 0, −9.81) for spatial motions and None for planar ones, as does
        :meth:`from_arrays`.
    requirements : Requirements
        The required external wrench set (``[requirements]``); empty: only balancing gravity.
    default_sweep : DefaultSweep or None
    source : dict
        The ``[source]`` table (repository, commit, file, cable_set, notes), possibly empty.
    path : Path or None
        The config file (None for :meth:`from_arrays`).
    source_hash : str
        sha256 hex digest of the file's bytes, and of the mesh files its ``[geometry]`` names
        (:func:`identity_hash`); for :meth:`from_arrays`, of the motion and arrays.
    warnings : tuple of str
        Non-fatal findings (e.g. fewer than n + 1 cables).
    scale : float
        Length scale of the geometry (largest of the anchors' bounding-box diagonal and the
        attachments' norms); the zero-length-cable tolerance is relative to it.
    moment_length : float
        The characteristic length L of the platform, in m: the largest attachment radius about
        the attachments' centroid c̄, ``max |b_i − c̄|``, for a rigid body (``scale`` if every
        ``b_i`` is c̄, and for point masses, which have no moment rows). The closure test takes
        moments about c̄ and divides them by L, which changes no label and makes labels
        independent of the unit of length and of where the platform frame is (see
        :mod:`cablespan.model.structure` and :func:`cablespan.cone.columns.attachment_centroid`);
        distances are measured in that normalised wrench space.
    model : pin.Model
        The platform joint (free-flyer / planar / translation / two prismatic joints) with one
        frame per attachment, named after the cable.
    frame_ids : tuple of int
        Frame index of each attachment in ``model``.
    geometry : Geometry or None
        Cable radii and shapes for the interference criterion (:mod:`cablespan.model.shapes`);
        None: cables are lines, no shapes.
    design : DesignTable or None
        The ``[design]`` table, what ``cablespan design`` may change
        (:mod:`cablespan.model.design_table`); None without one.
    """

    geometry = None
    design = None  # the [design] table (cablespan.model.design_table.DesignTable), if any

    def __init__(
        self,
        *,
        motion: str,
        anchors: np.ndarray,
        attachments: np.ndarray,
        cable_names: tuple[str, ...],
        tension_limits: np.ndarray | None = None,
        name: str = "robot",
        description: str = "",
        platform: PlatformInertia | None = None,
        gravity: Any = "default",
        requirements: Requirements | None = None,
        default_sweep: DefaultSweep | None = None,
        source: dict | None = None,
        path: Path | None = None,
        source_hash: str = "",
    ):
        if motion not in MOTIONS:
            raise ValueError(f"motion: expected one of {', '.join(MOTIONS)}, got {motion!r}")
        self.motion = motion
        self.n, self._d, self.rigid = MOTIONS[motion]
        self.anchors = np.array(anchors, dtype=float)
        self.attachments = np.array(attachments, dtype=float)
        self.anchors.setflags(write=False)
        self.attachments.setflags(write=False)
        self.m = self.anchors.shape[0]
        self.cable_names = tuple(cable_names)
        limits = np.tile([0.0, np.inf], (self.m, 1)) if tension_limits is None else tension_limits
        self.tension_limits = np.array(limits, dtype=float)
        self.tension_limits.setflags(write=False)
        self.name = name
        self.description = description
        self.platform = platform
        if isinstance(gravity, str) and gravity == "default":
            gravity = default_gravity(motion)
        self.gravity = None if gravity is None else _gravity3(gravity, self._d)
        self.requirements = Requirements() if requirements is None else requirements
        self.default_sweep = default_sweep
        self.source = dict(source or {})
        self.path = path
        self.source_hash = source_hash
        spread = float(np.linalg.norm(np.ptp(self.anchors, axis=0))) if self.m else 0.0
        reach = float(np.max(np.linalg.norm(self.attachments, axis=1))) if self.m else 0.0
        self.scale = max(spread, reach) or 1.0
        # about the attachments' centroid, where the closure test takes moments (cone.kernel)
        centred = self.attachments - self.attachments.mean(axis=0) if self.m else self.attachments
        spread_b = float(np.max(np.linalg.norm(centred, axis=1))) if self.m else 0.0
        self.moment_length = spread_b if self.rigid and spread_b > 0.0 else self.scale
        found = []
        if self.m < self.n + 1:
            found.append(
                f"{self.m} cables < n + 1 = {self.n + 1} (motion {motion!r}): "
                "no pose can be wrench-closure"
            )
        self.warnings = tuple(found)

    # -- construction ------------------------------------------------------------------------------
    @classmethod
    def from_arrays(
        cls,
        motion: str,
        anchors: Any,
        attachments: Any = None,
        name: str | None = None,
        *,
        cable_names: Any = None,
        tension_limits: Any = None,
        platform: PlatformInertia | None = None,
        gravity: Any = "default",
        requirements: Requirements | None = None,
    ) -> CableRobot:
        """A robot from arrays.

        Parameters
        ----------
        motion : {"planar-point", "planar", "spatial-point", "spatial"}
        anchors : array_like, shape (m, 2) or (m, 3)
            In W. Planar robots take (m, 2), or (m, 3) with z = 0.
        attachments : array_like, shape (m, 2) or (m, 3), optional
            In P; required for rigid platforms, zero (or omitted) for point masses.
        name : str, optional
        cable_names : sequence of str, optional (default ``c1 … cm``)
        tension_limits : array_like, shape (m, 2), optional
        platform : PlatformInertia, optional
            Mass, centre of mass and inertia (the static / wrench-feasible criteria).
        gravity : array_like, shape (d,) or (3,), or None, optional
            m/s² in W; default (0, 0, −9.81) for spatial motions, none for planar ones.
        requirements : Requirements, optional
            The required external wrench set (default: none beyond gravity).

        Raises
        ------
        ValueError
            Bad shapes or values, or a cable given twice (the same anchor and attachment as an
            earlier row), which the TOML loader refuses too.
        """
        if motion not in MOTIONS:
            raise ValueError(f"motion: expected one of {', '.join(MOTIONS)}, got {motion!r}")
        _, d, rigid = MOTIONS[motion]
        A = _as_points(anchors, d, "anchors")
        m = A.shape[0]
        if attachments is None:
            if rigid:
                raise ValueError(f"attachments: required for motion {motion!r}")
            B = np.zeros((m, 3))
        else:
            B = _as_points(attachments, d, "attachments")
            if B.shape[0] != m:
                raise ValueError(f"attachments: expected {m} rows (one per anchor), got {B.shape}")
            if not rigid and np.any(B != 0):
                raise ValueError(f"attachments: expected zeros for a point mass ({motion!r})")
        for i in range(m):  # the TOML loader's rule (_check_cables): no cable given twice
            for j in range(i):
                if np.array_equal(A[i], A[j]) and np.array_equal(B[i], B[j]):
                    raise ValueError(
                        f"anchors/attachments: row {i} repeats row {j} (same anchor and "
                        "attachment): expected distinct cables"
                    )
        names = tuple(f"c{i + 1}" for i in range(m)) if cable_names is None else tuple(cable_names)
        if len(names) != m or len(set(names)) != m:
            raise ValueError(f"cable_names: expected {m} distinct names, got {names}")
        limits = None
        if tension_limits is not None:
            limits = np.asarray(tension_limits, dtype=float)
            if limits.shape != (m, 2) or np.any(np.isnan(limits)):
                raise ValueError(f"tension_limits: expected shape ({m}, 2), got {limits.shape}")
        digest = hashlib.sha256(motion.encode())
        for arr in (A, B):
            digest.update(np.ascontiguousarray(arr, dtype="<f8").tobytes())
        # what the feasibility criteria read, when given (a robot without them keeps its hash)
        for key, value in (
            ("tension_limits", limits),
            ("platform", platform),
            ("gravity", None if isinstance(gravity, str) else gravity),
            ("requirements", requirements),
        ):
            if value is not None:
                digest.update(f"{key}={np.asarray(value, dtype=object).tolist()!r}".encode())
        # a default sweep over the anchors' bounding box: ~50 steps per axis planar, ~20 spatial
        lo, hi = A[:, :d].min(axis=0), A[:, :d].max(axis=0)
        step = float(np.max(hi - lo)) / (50 if d == 2 else 20) or 0.1
        sweep = DefaultSweep(
            axes=("x", "y", "z")[:d],
            bounds=tuple((float(a), float(b)) for a, b in zip(lo, hi, strict=True)),
            resolution=step,
        )
        robot = cls(
            motion=motion,
            anchors=A,
            attachments=B,
            cable_names=names,
            tension_limits=limits,
            name=name or "robot",
            platform=platform,
            gravity=gravity,
            requirements=requirements,
            default_sweep=sweep,
            source_hash=digest.hexdigest(),
        )
        for w in robot.warnings:
            warnings.warn(f"{robot.name}: {w}", stacklevel=2)
        return robot

    @functools.cached_property
    def _pinocchio(self) -> tuple[pin.Model, tuple[int, ...]]:
        return self._build_model()

    @property
    def model(self) -> pin.Model:
        """The pinocchio model (built on first use: loading a robot does not import pinocchio)."""
        return self._pinocchio[0]

    @property
    def frame_ids(self) -> tuple[int, ...]:
        """Frame index of each attachment in :attr:`model`."""
        return self._pinocchio[1]

    def _build_model(self) -> tuple[pin.Model, tuple[int, ...]]:
        import pinocchio as pin

        model = pin.Model()
        model.name = self.name
        root = pin.SE3.Identity()
        if self.motion == "spatial":
            joint = model.addJoint(0, pin.JointModelFreeFlyer(), root, "platform")
        elif self.motion == "planar":
            joint = model.addJoint(0, pin.JointModelPlanar(), root, "platform")
        elif self.motion == "spatial-point":
            joint = model.addJoint(0, pin.JointModelTranslation(), root, "platform")
        else:  # planar point: x then y prismatic joints
            jx = model.addJoint(0, pin.JointModelPX(), root, "platform_x")
            joint = model.addJoint(jx, pin.JointModelPY(), root, "platform")
        if self.platform is not None and self.platform.mass is not None:
            com = np.zeros(3) if self.platform.com is None else np.array(self.platform.com)
            inertia = np.zeros((3, 3)) if self.platform.inertia is None else self.platform.inertia
            model.appendBodyToJoint(
                joint, pin.Inertia(self.platform.mass, com, np.array(inertia)), root
            )
        body = model.addJointFrame(joint, -1)
        ids = []
        for name, b in zip(self.cable_names, self.attachments, strict=True):
            frame = pin.Frame(name, joint, body, pin.SE3(np.eye(3), b), pin.FrameType.OP_FRAME)
            ids.append(model.addFrame(frame))
        return model, tuple(ids)

    # -- poses -------------------------------------------------------------------------------------
    def pose(self, position: Any, orientation: Any = None) -> pin.SE3:
        """``world_T_platform`` from a position ((2,) or (3,)) and a rotation matrix / θ (rad)."""
        import pinocchio as pin

        from .orientation import from_matrix, from_theta

        p = np.zeros(3)
        v = np.asarray(position, dtype=float).reshape(-1)
        if v.shape[0] not in (self._d, 3) or not np.all(np.isfinite(v)):
            raise ValueError(f"position: expected {self._d} finite numbers, got {v.tolist()}")
        p[: v.shape[0]] = v
        if orientation is None:
            R = np.eye(3)
        elif self.motion in ("planar", "planar-point"):
            R = from_theta(float(orientation))
        else:
            R = from_matrix(orientation)
        return pin.SE3(R, p)

    def configuration(self, pose: pin.SE3) -> np.ndarray:
        """The pinocchio configuration q of ``pose`` (planar robots: the in-plane part of it)."""
        import pinocchio as pin

        p = np.asarray(pose.translation)
        if self.motion == "spatial":
            return pin.SE3ToXYZQUAT(pose)
        if self.motion == "spatial-point":
            return p.copy()
        if self.motion == "planar-point":
            return p[:2].copy()
        R = np.asarray(pose.rotation)
        theta = math.atan2(R[1, 0], R[0, 0])
        return np.array([p[0], p[1], math.cos(theta), math.sin(theta)])

    def attachment_points(self, pose: pin.SE3) -> np.ndarray:
        """Attachment points ``p + R b_i`` in W, shape (m, 3), by pinocchio forward kinematics."""
        import pinocchio as pin

        data = self.model.createData()
        pin.forwardKinematics(self.model, data, self.configuration(pose))
        pin.updateFramePlacements(self.model, data)
        return np.array([data.oMf[f].translation for f in self.frame_ids]).reshape(-1, 3)

    def __repr__(self) -> str:
        where = f", path={str(self.path)!r}" if self.path else ""
        return f"CableRobot(name={self.name!r}, motion={self.motion!r}, m={self.m}{where})"


def _as_points(values: Any, d: int, what: str) -> np.ndarray:
    try:
        X = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}: expected a numeric array (m, {d}), got {exc}") from None
    if X.ndim != 2 or X.shape[1] not in (2, 3) or X.shape[0] < 1 or (d == 3 and X.shape[1] != 3):
        raise ValueError(f"{what}: expected an array of shape (m, {d}) or (m, 3), got {X.shape}")
    if not np.all(np.isfinite(X)):
        raise ValueError(f"{what}: expected finite numbers, got NaN or infinity")
    if np.any(np.abs(X) > MAX_LENGTH):
        raise ValueError(f"{what}: expected coordinates within ±{MAX_LENGTH:g} m")
    if d == 2 and X.shape[1] == 3 and np.any(X[:, 2] != 0):
        raise ValueError(f"{what}: a planar robot lies in z = 0, got nonzero z")
    out = np.zeros((X.shape[0], 3))
    out[:, : X.shape[1]] = X
    return out


def _gravity3(g: Any, d: int) -> tuple[float, float, float]:
    v = np.asarray(g, dtype=float).ravel()
    if (
        v.shape not in ((d,), (3,))
        or not np.all(np.isfinite(v))
        or (d == 2 and v.size == 3 and v[2] != 0)
    ):
        raise ValueError(f"gravity: expected {d} finite numbers (m/s², world frame), got {g!r}")
    out = np.zeros(3)
    out[: v.size] = v
    return (float(out[0]), float(out[1]), float(out[2]))


def check_finite_limits(robot: Any, what: str = "wrench feasibility") -> None:
    """Raise a one-line :class:`~cablespan.errors.ConfigError` naming the file's field if some
    cable has no finite tension limits [min, max], which ``what`` (a criterion, the tension
    distribution) needs."""
    lim = np.asarray(robot.tension_limits, dtype=float)
    bad = np.flatnonzero(~np.isfinite(lim).all(axis=1))
    if bad.size:
        i = int(bad[0])
        raise ConfigError(
            getattr(robot, "path", None),
            f"cables[{i}] ({robot.cable_names[i]!r}).tension",
            f"{what} needs finite tension limits [min, max] (N) on every cable, "
            f"got [{lim[i, 0]:g}, {lim[i, 1]:g}]",
        )
