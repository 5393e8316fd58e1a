"""Cable and body geometry for the interference criterion: the ``[geometry]`` table of a robot.

Schema
------
::

    [geometry]                               # optional; without it cables are lines (diameter 0)
    cable_diameter = 0.004                   #   m, ≥ 0, every cable (default 0)
    cable_diameters = { c3 = 0.006 }         #   m, ≥ 0, per cable by name (overrides the above)
    attachment_exclusion = 0.005             #   m, > 0: the cable length next to its own
                                             #   attachment (and anchor) not checked against the
                                             #   body it is fixed to (default below)

    [geometry.platform]                      # optional: the platform's shape, in P
    shape = "box"                            #   "box": size = [lx, ly, lz] (> 0), centred at
    size = [0.12, 0.12, 0.02]                #     origin, axes rotated by rpy_deg
    origin = [0.0, 0.0, -0.01]               #   origin, rpy_deg: optional (0), for every shape
    rpy_deg = [0.0, 0.0, 0.0]                #     but "hull"
    # shape = "cylinder": radius, length (> 0); its axis is the shape frame's z, centred at origin
    # shape = "hull":     points = [[x, y, z], ...] (≥ 4, spanning a volume): their convex hull
    # shape = "mesh":     file = "meshes/platform.stl" (STL/OBJ/PLY..., relative to this file,
    #                     read by trimesh; its bytes enter the robot's identity hash),
    #                     scale = 1.0 (optional, > 0)

    [[geometry.obstacles]]                   # optional static obstacles, in W; the same shapes
    name = "beam"                            #   optional, unique (default "obstacle[k]")
    shape = "box"
    size = [4.0, 0.1, 0.1]
    origin = [0.0, 1.6, 2.1]

Every value is checked with the config's usual one-line errors (``file: geometry.platform.size:
expected 3 numbers > 0, got ...``).

**The attachment neighbourhood.** A cable leaves the platform at its attachment point, which lies
on the platform's surface: it always touches the platform there, and with a radius > 0 its
surface overlaps the platform's near that point. That is no collision. The part of cable i within
``attachment_exclusion`` (ε) of its attachment point is therefore not checked against the platform
(nor the part within ε of its anchor against the obstacles, where a frame member may carry the
pulley). Two cables that share an end point (attachments or anchors closer than the sum of their
radii) are compared without the ε next to that shared end, and count in the clearance only where
they collide there (:mod:`cablespan.criteria.interference`). Geometrically: a cable that leaves the
surface at an angle α is flagged when ``ε sin α < r``, i.e. when it leaves at a grazing angle
under ``asin(r/ε)``, or goes back into the body further on. The default ε is 5 % of the robot's
moment length (the largest attachment radius ``max |b_i|``, :attr:`cablespan.model.robot.
CableRobot.moment_length`), so that the labels are the same at every scale. It does not depend on
the platform's shape: a platform that contains another (same attachments, same pose) then has
the same part of each cable checked against it, and collides wherever the smaller one does (a
default that grew with the body, as 5 % of its diagonal once did, left a 30 m box free where the
4 m box inside it collided: the cable's passage through the body lay within the larger ε).

Shapes are stored as what the compiled kernel (:mod:`cablespan.criteria.segments`) takes: a box
as half extents and a frame, every other shape as triangles. A cylinder is the prism on a
regular :data:`CYLINDER_SIDES`-gon *circumscribed* about its circle: it contains the cylinder, so
no collision is missed, and it is at most ``radius (1/cos(π/k) − 1)`` (0.12 % of the radius for
k = 64) outside it.
"""

from __future__ import annotations

import hashlib
import io
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, Field, ValidationError

from ..errors import ConfigError
from .orientation import from_rpy
from .schema import STRICT, Num, pydantic_message

__all__ = [
    "CYLINDER_SIDES",
    "EXCLUSION_REL",
    "Geometry",
    "Shape",
    "default_geometry",
    "geometry_of",
    "load_geometry",
]

#: Sides of the prism that stands for a cylinder (circumscribed: see the module docstring).
CYLINDER_SIDES = 64

#: The default attachment exclusion, relative to the robot's moment length (not the body's size).
EXCLUSION_REL = 0.05

_SHAPES = ("box", "cylinder", "hull", "mesh")


class _Placed(BaseModel):
    model_config = STRICT
    name: str | None = None
    origin: list[Num] = [0.0, 0.0, 0.0]
    rpy_deg: list[Num] = [0.0, 0.0, 0.0]


class _Box(_Placed):
    shape: Literal["box"]
    size: list[Num]


class _Cylinder(_Placed):
    shape: Literal["cylinder"]
    radius: Num
    length: Num


class _Hull(BaseModel):
    model_config = STRICT
    name: str | None = None
    shape: Literal["hull"]
    points: list[list[Num]]


class _Mesh(_Placed):
    shape: Literal["mesh"]
    file: str
    scale: Num = 1.0


_ShapeCfg = Annotated[_Box | _Cylinder | _Hull | _Mesh, Field(discriminator="shape")]


class _Geometry(BaseModel):
    model_config = STRICT
    cable_diameter: Num = 0.0
    cable_diameters: dict[str, Num] = {}
    attachment_exclusion: Num | None = None
    platform: _ShapeCfg | None = None
    obstacles: list[_ShapeCfg] = []


@dataclass(frozen=True)
class Shape:
    """A rigid shape as the clearance kernel takes it.

    Attributes
    ----------
    name : str
    kind : {"box", "cylinder", "hull", "mesh"}
    half : ndarray, shape (3,)
        Box half extents (zeros for the other kinds).
    frame : ndarray, shape (3, 4)
        Box: ``[Rᵀ | −Rᵀ o]``, the box frame's coordinates ``y = Rᵀ (x − o)`` of a point x of the
        parent frame (P for the platform, W for an obstacle).
    triangles : ndarray, shape (T, 3, 3)
        The surface in the parent frame (the box's 12 too, for the coal reference and outputs).
    origin, rotation : ndarray
        The shape's placement in its parent frame (box and cylinder: its centre and axes).
    size : tuple of float
        Box ``(lx, ly, lz)``; cylinder ``(radius, length)``; else empty.
    convex : bool
        The shape is convex (box, cylinder, hull; a mesh when trimesh finds it convex): a cable
        that enters it has a penetration depth (:mod:`cablespan.criteria.segments`).
    digest : str
        A mesh: the sha256 hex digest of its file's bytes (what was read), which enters the
        robot's identity hash (:attr:`cablespan.model.robot.CableRobot.source_hash`); else "".
    """

    name: str
    kind: str
    half: np.ndarray
    frame: np.ndarray
    triangles: np.ndarray
    origin: np.ndarray
    rotation: np.ndarray
    size: tuple[float, ...] = ()
    convex: bool = True
    digest: str = ""

    @property
    def extent(self) -> float:
        """Diagonal of the bounding box of the surface."""
        return float(np.linalg.norm(np.ptp(self.triangles.reshape(-1, 3), axis=0)))

    @cached_property
    def hull_data(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(vertices, normals, edges)`` of the surface: its distinct vertices, the distinct unit
        normals of its triangles and unit directions of their edges (each up to sign), what the
        penetration depth of a convex shape needs (:func:`cablespan.criteria.segments.
        seg_hull_signed`). Duplicates are dropped when they agree to 10⁻¹² (a superset of the
        facet normals and edge directions keeps the depth exact)."""
        tri = self.triangles
        verts = _distinct(tri.reshape(-1, 3), signed=True)
        normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        edges = np.concatenate(
            [tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 1], tri[:, 0] - tri[:, 2]]
        )
        return verts, _distinct(_unit(normals)), _distinct(_unit(edges))


@dataclass(frozen=True)
class Geometry:
    """Cable radii, the attachment exclusion, the platform shape (in P), the obstacles (in W)."""

    radii: np.ndarray
    exclusion: float
    platform: Shape | None = None
    obstacles: tuple[Shape, ...] = ()

    @property
    def shapes(self) -> tuple[Shape, ...]:
        """The platform (if any) then the obstacles: elements m, m + 1, … of the kernel."""
        return ((self.platform,) if self.platform is not None else ()) + self.obstacles


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=1)
    keep = n > 0
    return v[keep] / n[keep, None]


def _distinct(v: np.ndarray, signed: bool = False) -> np.ndarray:
    """Rows of v without repeats (and, unless ``signed``, without a row's negative)."""
    if not signed and len(v):  # one sign: the first non-zero coordinate positive
        lead = np.take_along_axis(v, np.argmax(np.abs(v) > 1e-12, axis=1)[:, None], axis=1)
        v = v * np.where(lead < 0, -1.0, 1.0)
    scale = max(float(np.abs(v).max(initial=0.0)), 1e-300)
    _, first = np.unique(np.round(v / scale, 12), axis=0, return_index=True)
    return np.ascontiguousarray(v[np.sort(first)])


def _fail(path, location, message):
    raise ConfigError(path, location, message)


def _location(loc: tuple) -> str:
    out = "geometry"
    for item in loc:
        if item in _SHAPES:
            continue
        out += f"[{item}]" if isinstance(item, int) else f".{item}"
    return out


def _vector(path, v, n, where, positive=False) -> np.ndarray:
    if len(v) != n:
        _fail(path, where, f"expected {n} numbers, got {len(v)}")
    arr = np.asarray(v, dtype=float)
    if positive and np.any(arr <= 0):
        _fail(path, where, f"expected {n} numbers > 0, got {list(v)}")
    return arr


def _box_triangles(half: np.ndarray) -> np.ndarray:
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    faces = []
    for axis in range(3):
        for side in (-1, 1):
            ids = [i for i in range(8) if np.sign(corners[i, axis]) == side]
            # the 4 corners of this face, in a cycle around it
            a, b = [k for k in range(3) if k != axis]
            quad = sorted(ids, key=lambda i: math.atan2(corners[i, b], corners[i, a]))
            faces += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    return corners[np.array(faces)]


def _cylinder_triangles(radius: float, length: float, sides: int) -> np.ndarray:
    rc = radius / math.cos(math.pi / sides)  # circumscribed polygon: the prism holds the cylinder
    ang = 2 * math.pi * (np.arange(sides) + 0.5) / sides
    ring = np.column_stack([rc * np.cos(ang), rc * np.sin(ang)])
    z0, z1 = -length / 2, length / 2
    tris = []
    for k in range(sides):
        p, q = ring[k], ring[(k + 1) % sides]
        a, b, c, d = [*p, z0], [*q, z0], [*q, z1], [*p, z1]
        tris += [(a, b, c), (a, c, d), ([0, 0, z0], b, a), ([0, 0, z1], d, c)]
    return np.array(tris, dtype=float)


def _hull_triangles(path, points: np.ndarray, where: str) -> np.ndarray:
    trimesh = _trimesh(path, where)
    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception as exc:  # qhull's errors (flat or repeated points) have many types
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        _fail(path, where, f"expected points spanning a volume, got a flat set ({first})")
    if not hull.volume > 0:
        _fail(path, where, "expected points spanning a volume, got a flat set")
    return np.asarray(hull.triangles, dtype=float)


def _trimesh(path, where):
    try:
        import trimesh
    except ImportError:
        _fail(
            path,
            where,
            "hull and mesh shapes need trimesh (and scipy): pip install 'cablespan[geometry]'",
        )
    return trimesh


def _mesh_triangles(path, cfg: _Mesh, where: str) -> tuple[np.ndarray, str, bool]:
    """The mesh's triangles (scaled), the sha256 of the bytes they were read from, and whether
    trimesh finds it convex (a closed surface that is its own convex hull)."""
    trimesh = _trimesh(path, where)
    base = Path(path).parent if path is not None else Path.cwd()
    file = (base / cfg.file).resolve()
    if not file.is_file():
        _fail(path, f"{where}.file", f"expected a mesh file, {file} does not exist")
    try:
        data = file.read_bytes()
    except OSError as exc:
        _fail(path, f"{where}.file", f"cannot read mesh {file}: {exc.strerror or exc}")
    try:  # parsed from the bytes hashed: the identity is that of what was read
        mesh = trimesh.load(
            io.BytesIO(data), file_type=file.suffix.lstrip(".").lower(), force="mesh"
        )
    except Exception as exc:  # the readers raise what their formats raise
        _fail(path, f"{where}.file", f"cannot read mesh {file}: {exc}")
    tris = np.asarray(getattr(mesh, "triangles", np.zeros((0, 3, 3))), dtype=float)
    if tris.size == 0:
        _fail(path, f"{where}.file", f"expected a mesh with triangles, {file} has none")
    if not np.all(np.isfinite(tris)):
        _fail(path, f"{where}.file", f"expected finite vertices, {file} has NaN or infinity")
    convex = bool(getattr(mesh, "is_convex", False))
    return tris * cfg.scale, hashlib.sha256(data).hexdigest(), convex


def _shape(path, cfg, where: str, name: str) -> Shape:
    if isinstance(cfg, _Hull):
        pts = np.asarray(cfg.points, dtype=float)
        if len(cfg.points) < 4 or any(len(p) != 3 for p in cfg.points):
            _fail(path, f"{where}.points", "expected at least 4 points of 3 numbers each")
        tris = _hull_triangles(path, pts, f"{where}.points")
        return Shape(name, "hull", np.zeros(3), np.zeros((3, 4)), tris, np.zeros(3), np.eye(3))
    origin = _vector(path, cfg.origin, 3, f"{where}.origin")
    rpy = _vector(path, cfg.rpy_deg, 3, f"{where}.rpy_deg")
    R = from_rpy(*np.radians(rpy))
    half, size, digest, convex = np.zeros(3), (), "", True
    if isinstance(cfg, _Box):
        dims = _vector(path, cfg.size, 3, f"{where}.size", positive=True)
        half, size = dims / 2, tuple(float(x) for x in dims)
        local = _box_triangles(half)
    elif isinstance(cfg, _Cylinder):
        for key in ("radius", "length"):
            if not getattr(cfg, key) > 0:
                _fail(path, f"{where}.{key}", f"expected a number > 0, got {getattr(cfg, key)!r}")
        size = (float(cfg.radius), float(cfg.length))
        local = _cylinder_triangles(cfg.radius, cfg.length, CYLINDER_SIDES)
    else:
        if not cfg.scale > 0:
            _fail(path, f"{where}.scale", f"expected a number > 0, got {cfg.scale!r}")
        local, digest, convex = _mesh_triangles(path, cfg, where)
    tris = np.einsum("ij,tkj->tki", R, local) + origin
    frame = np.hstack([R.T, (-R.T @ origin)[:, None]])
    return Shape(name, cfg.shape, half, frame, tris, origin, R, size, convex, digest)


def load_geometry(raw: Any, path: Path | None, robot: Any) -> Geometry:
    """Validate the ``[geometry]`` table ``raw`` of ``robot``'s config (None: no table).

    Raises
    ------
    ConfigError
        One line: ``file: geometry.location: what was expected, what came``.
    """
    if raw is None:
        return default_geometry(robot)
    try:
        cfg = _Geometry.model_validate(raw)
    except ValidationError as exc:
        loc, message = pydantic_message(exc.errors()[0], "shape", _SHAPES)
        raise ConfigError(path, _location(loc), message) from None
    names = list(robot.cable_names)
    if cfg.cable_diameter < 0:
        _fail(path, "geometry.cable_diameter", f"expected a number ≥ 0, got {cfg.cable_diameter}")
    diam = np.full(len(names), float(cfg.cable_diameter))
    for key, value in cfg.cable_diameters.items():
        where = f"geometry.cable_diameters.{key}"
        if key not in names:
            _fail(path, where, f"unknown cable {key!r}, expected one of {', '.join(names)}")
        if value < 0:
            _fail(path, where, f"expected a number ≥ 0, got {value}")
        diam[names.index(key)] = value
    platform = None
    if cfg.platform is not None:
        platform = _shape(path, cfg.platform, "geometry.platform", "platform")
    obstacles, seen = [], {"platform", *names}
    for k, ob in enumerate(cfg.obstacles):
        name = ob.name or f"obstacle[{k}]"
        if name in seen:
            _fail(path, f"geometry.obstacles[{k}].name", f"duplicate element name {name!r}")
        seen.add(name)
        obstacles.append(_shape(path, ob, f"geometry.obstacles[{k}]", name))
    exclusion = cfg.attachment_exclusion
    if exclusion is None:
        exclusion = _default_exclusion(robot)
    elif not exclusion > 0:
        _fail(path, "geometry.attachment_exclusion", f"expected a number > 0, got {exclusion}")
    return Geometry(diam / 2, float(exclusion), platform, tuple(obstacles))


def _default_exclusion(robot: Any) -> float:
    """ε by default: :data:`EXCLUSION_REL` of the moment length, whatever the shapes (module
    docstring: a body-dependent ε would break the monotonicity in the body)."""
    return EXCLUSION_REL * float(robot.moment_length)


def default_geometry(robot: Any) -> Geometry:
    """Lines (diameter 0), no shapes: what a robot without a ``[geometry]`` table gets."""
    return Geometry(np.zeros(robot.m), _default_exclusion(robot))


def geometry_of(robot: Any) -> Geometry:
    """The robot's geometry (:func:`default_geometry` for one built without a config file)."""
    geo = getattr(robot, "geometry", None)
    return default_geometry(robot) if geo is None else geo
