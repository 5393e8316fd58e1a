"""Pose sets for workspace sweeps: position grids or lists × orientation sets.

A sweep visits every pair (position, orientation) of a :class:`PositionGrid` (or a
:class:`PositionList`) and an :class:`Orientations` set. Nothing here materialises the full product:
a grid hands out the positions of any block of its index space on demand
(:meth:`PositionGrid.block`), so a sweep of 10⁸ poses never holds more than one chunk.

Positions are in metres, in the world frame W: ``(x, y)`` for planar robots, ``(x, y, z)`` for
spatial ones. Orientations are ``world_R_platform``; planar ones are a rotation θ about the world
z axis. Rotations go through pinocchio (``pin.rpy.rpyToMatrix``, ``pin.Quaternion``, ``pin.exp3``);
roll-pitch-yaw is pinocchio's convention ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

Every set carries ``describe()``: a JSON-ready dict of the parameters that define it, recorded in
the results store (attribute ``sweep``) and compared when a sweep is resumed.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ArgumentError, ConfigError

__all__ = [
    "MAX_GRID_POINTS",
    "MAX_LENGTH",
    "MOTIONS",
    "Orientations",
    "PositionGrid",
    "PositionList",
    "csv_numbers",
    "grid_counts",
    "position_dim",
    "read_csv_lines",
]

#: Motion types of a CableRobot and whether the platform has an orientation.
MOTIONS = {"planar-point": False, "planar": True, "spatial-point": False, "spatial": True}

#: The largest coordinate accepted anywhere (m): positions, bounds, anchors, attachments,
#: contacts. 10⁹ m is far beyond any cable robot, and keeps every squared length (10¹⁸) and
#: product of two (10³⁶) far inside the floats: 10²⁰⁰ overflowed the scale of a robot.
MAX_LENGTH = 1e9

#: The most points per grid axis a step may give (2⁵³: every index is an exact float). A sweep's
#: size is limited far below that by the command line (``cablespan sweep --allow-large``).
MAX_GRID_POINTS = 2**53

#: The golden angle (rad), the azimuth increment of Fibonacci spirals.
GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))

#: Super-Fibonacci constants (Alexa, "Super-Fibonacci Spirals", CVPR 2022): φ = √2 and ψ, the real
#: root of ψ⁴ = ψ + 4.
_SF_PHI = math.sqrt(2.0)
_SF_PSI = 1.533751168755204288118041


def position_dim(motion: str) -> int:
    """Number of position coordinates of a motion type: 2 planar, 3 spatial."""
    if motion not in MOTIONS:
        raise ValueError(f"motion: expected one of {sorted(MOTIONS)}, got {motion!r}")
    return 2 if motion.startswith("planar") else 3


def _axis_names(dim: int) -> tuple[str, ...]:
    return ("x", "y", "z")[:dim]


# --------------------------------------------------------------------------------------------------
# positions


def grid_counts(bounds, step) -> list[int]:
    """Points per axis of the grid ``min, min + step, …`` up to ``max`` (included when on it).

    Arithmetic only, nothing is allocated: the one place the count of a grid by step is derived
    (:meth:`PositionGrid.from_step`, and the robot file's default sweep).
    """
    steps = [float(step)] * len(bounds) if np.ndim(step) == 0 else [float(h) for h in step]
    counts = []
    for (lo, hi), h in zip(bounds, steps, strict=True):
        q = (hi - lo) / h * (1 + 1e-12) + 1e-9 if h > 0 else math.inf
        if not math.isfinite(q) or q >= MAX_GRID_POINTS:
            raise ArgumentError(
                "resolution",
                f"expected a step giving at most 2^53 points per axis, got {h:g} m over "
                f"[{lo:g}, {hi:g}]",
            )
        counts.append(math.floor(q) + 1)
    return counts


@dataclass(frozen=True)
class PositionGrid:
    """A regular grid of positions over a box, axis by axis (x, y planar; x, y, z spatial).

    Attributes
    ----------
    axes : tuple of ndarray, each shape (k_d,)
        Coordinates per axis, metres, increasing.
    bounds : tuple of (min, max)
        The box the grid was built from.
    step : tuple of float or None
        The step per axis when built by step (:meth:`from_step`), else None.
    count : tuple of int or None
        The count per axis when built by count (:meth:`from_count`), else None.
    """

    axes: tuple[np.ndarray, ...]
    bounds: tuple[tuple[float, float], ...]
    step: tuple[float, ...] | None = None
    count: tuple[int, ...] | None = None

    @classmethod
    def from_step(cls, bounds, step) -> PositionGrid:
        """Grid ``min, min + step, …`` up to ``max`` (included when ``max − min`` is a multiple).

        Parameters
        ----------
        bounds : sequence of (min, max), length 2 or 3
        step : float or sequence of float, metres, > 0
        """
        b = _check_bounds(bounds)
        steps = _per_axis(step, len(b), "step", float)
        for h in steps:
            if not (math.isfinite(h) and h > 0):
                raise ArgumentError("resolution", f"expected a finite step > 0 m, got {h}")
        axes = [
            lo + h * np.arange(k)
            for (lo, _), h, k in zip(b, steps, grid_counts(b, steps), strict=True)
        ]
        return cls(axes=tuple(axes), bounds=b, step=tuple(steps))

    @classmethod
    def from_count(cls, bounds, count) -> PositionGrid:
        """Grid of ``count`` evenly spaced points per axis, both ends included (1: the midpoint)."""
        b = _check_bounds(bounds)
        counts = _per_axis(count, len(b), "count", int)
        axes = []
        for (lo, hi), k in zip(b, counts, strict=True):
            if k < 1:
                raise ArgumentError("count", f"expected a count ≥ 1 per axis, got {k}")
            axes.append(np.array([(lo + hi) / 2.0]) if k == 1 else np.linspace(lo, hi, k))
        return cls(axes=tuple(axes), bounds=b, count=tuple(counts))

    @classmethod
    def from_axes(cls, axes) -> PositionGrid:
        """The grid of given coordinates per axis (e.g. a results dataset's ``x, y[, z]``)."""
        axes = tuple(np.asarray(a, dtype=float).reshape(-1) for a in axes)
        bounds = tuple((float(a[0]), float(a[-1])) for a in axes)
        return cls(axes=axes, bounds=bounds)

    @property
    def dim(self) -> int:
        return len(self.axes)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dataset dimension names of the positions: ``("x", "y")`` or ``("x", "y", "z")``."""
        return _axis_names(self.dim)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def spacing(self) -> tuple[float | None, ...]:
        """The grid step per axis, m (``axes[d][1] − axes[d][0]``); None on a flat axis.

        The one place the spacing of a grid is derived: the summary's area or volume
        (:attr:`cell_measure`) and the outputs' point sizes read it, also for a grid rebuilt
        from a results dataset (:meth:`from_axes`).
        """
        return tuple(float(a[1] - a[0]) if len(a) > 1 else None for a in self.axes)

    @property
    def cell_measure(self) -> float | None:
        """Area (planar) or volume (spatial) of one grid cell, m² or m³; None if an axis is flat."""
        spacing = self.spacing
        if any(h is None for h in spacing):
            return None
        return math.prod(spacing)

    def block(self, slices: tuple[slice, ...]) -> np.ndarray:
        """Positions of a block of the grid, in C order of the block.

        Parameters
        ----------
        slices : tuple of slice, one per axis

        Returns
        -------
        ndarray, shape (k, dim)
        """
        parts = [a[s] for a, s in zip(self.axes, slices, strict=True)]
        mesh = np.meshgrid(*parts, indexing="ij")
        return np.stack([m.reshape(-1) for m in mesh], axis=1)

    def describe(self) -> dict[str, Any]:
        d: dict[str, Any] = {"type": "grid", "bounds": [list(b) for b in self.bounds]}
        if self.step is not None:
            d["step"] = list(self.step)
        if self.count is not None:
            d["count"] = list(self.count)
        d["shape"] = list(self.shape)
        return d


@dataclass(frozen=True)
class PositionList:
    """An explicit list of positions (a trajectory), shape (N, 2) planar or (N, 3) spatial.

    Files (:meth:`load`):

    * ``.npy``: a float array of shape (N, 2) — columns x, y — or (N, 3) — columns x, y, z.
    * ``.csv``: one position per line, comma-separated, columns ``x,y`` (planar) or ``x,y,z``
      (spatial), metres. An optional first line naming the columns (``x,y,z``) is skipped, as are
      blank lines and lines starting with ``#``.

    The orientation set of the sweep is applied to every listed position.
    """

    positions: np.ndarray
    source: str | None = None
    digest: str | None = None

    def __post_init__(self):
        raw = np.asarray(self.positions)
        if raw.dtype.kind not in "iuf":  # complex (would lose its imaginary part), strings, bools
            raise self._error(
                "positions", f"expected real numbers, got an array of dtype {raw.dtype}"
            )
        p = np.ascontiguousarray(raw, dtype=float)
        if p.ndim != 2 or p.shape[1] not in (2, 3) or p.shape[0] < 1:
            raise self._error("positions", f"expected shape (N ≥ 1, 2 or 3), got {p.shape}")
        if not np.all(np.isfinite(p)):
            raise self._error("positions", "expected finite numbers")
        if np.any(np.abs(p) > MAX_LENGTH):
            raise self._error("positions", f"expected coordinates within ±{MAX_LENGTH:g} m")
        object.__setattr__(self, "positions", p)
        if self.digest is None:
            import hashlib

            object.__setattr__(self, "digest", hashlib.sha256(p.tobytes()).hexdigest())

    def _error(self, location: str, message: str) -> ConfigError:
        if self.source is None:  # given as an argument, not read from a file
            return ArgumentError(location, message)
        return ConfigError(self.source, location, message)

    @classmethod
    def load(cls, path: str | Path) -> PositionList:
        """Read a trajectory from ``.npy`` or ``.csv`` (columns as in the class docstring)."""
        path = Path(path)
        if path.suffix.lower() != ".npy":
            lines = read_csv_lines(path)
            if lines and lines[0][1] and lines[0][1][0].lower() == "x":
                lines = lines[1:]  # the optional header line
            return cls(positions=csv_numbers(path, lines, "x, y[, z]"), source=str(path))
        try:
            data = np.load(path, allow_pickle=False)
        except OSError as exc:
            raise ConfigError(path, None, f"cannot read: {exc.strerror or exc}") from None
        except ValueError as exc:
            raise ConfigError(path, None, str(exc)) from None
        return cls(positions=data, source=str(path))

    @property
    def dim(self) -> int:
        return int(self.positions.shape[1])

    @property
    def dims(self) -> tuple[str, ...]:
        return ("pose",)

    @property
    def shape(self) -> tuple[int, ...]:
        return (int(self.positions.shape[0]),)

    @property
    def size(self) -> int:
        return int(self.positions.shape[0])

    @property
    def cell_measure(self) -> None:
        return None

    def block(self, slices: tuple[slice, ...]) -> np.ndarray:
        (s,) = slices
        return self.positions[s]

    def describe(self) -> dict[str, Any]:
        # the content, not the file name: the same trajectory from another path is the same sweep
        return {"type": "list", "count": self.size, "sha256": self.digest}


def read_csv_lines(path: str | Path) -> list[tuple[int, list[str]]]:
    """The non-blank records of a CSV file that are not ``#`` comments, as ``(line number, cells)``
    with the cells stripped; the line number is the physical line where the record starts. A
    comment is a physical line whose first non-blank character is ``#`` (removed before the CSV
    parser sees it, so quotes in comments do not matter). A UTF-8 byte-order mark (Excel) is
    dropped. The one CSV reader of the package: trajectories (:meth:`PositionList.load`) and
    recorded poses (:func:`cablespan.cli.record.read_poses`) both go through it and
    :func:`csv_numbers`.

    Raises
    ------
    ConfigError
        Unreadable file (naming the OS error), bytes that are not UTF-8, or a malformed CSV
        record (naming its line).
    """
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            physical = list(f)
    except OSError as exc:
        raise ConfigError(path, None, f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise ConfigError(path, None, "expected a UTF-8 text CSV, got undecodable bytes") from None
    kept = [
        (n, line) for n, line in enumerate(physical, start=1) if not line.lstrip().startswith("#")
    ]
    reader = csv.reader(line for _, line in kept)
    records = []
    while True:
        start = kept[reader.line_num][0] if reader.line_num < len(kept) else len(physical)
        try:
            row = next(reader)
        except StopIteration:
            break
        except csv.Error as exc:
            raise ConfigError(path, f"line {start}", f"expected a CSV record: {exc}") from None
        cells = [c.strip() for c in row]
        if any(cells):
            records.append((start, cells))
    return records


def csv_numbers(
    path: str | Path, lines: list[tuple[int, list[str]]], columns: str, width: int | None = None
) -> np.ndarray:
    """The lines' cells as a float array: ``width`` finite numbers per line (default: as many as
    on the first line). ``columns`` names the expected columns in the messages (``"x, y[, z]"``).
    """
    if not lines:
        raise ConfigError(path, None, f"no data lines: expected lines of {columns}")
    if width is None:
        width = len(lines[0][1])
    rows = []
    for n, cells in lines:
        if len(cells) != width:
            raise ConfigError(path, f"line {n}", f"expected {width} values, got {len(cells)}")
        try:
            if any("_" in c for c in cells):  # Python's float() takes 1_0; a CSV number does not
                raise ValueError(cells)
            values = [float(c) for c in cells]
        except ValueError:
            raise ConfigError(
                path, f"line {n}", f"expected numbers {columns}, got {cells}"
            ) from None
        if not all(math.isfinite(v) for v in values):
            raise ConfigError(path, f"line {n}", f"expected finite numbers, got {cells}")
        rows.append(values)
    return np.array(rows, dtype=float)


def _check_bounds(bounds) -> tuple[tuple[float, float], ...]:
    try:
        b = tuple((float(lo), float(hi)) for lo, hi in bounds)
    except (TypeError, ValueError):
        raise ArgumentError("bounds", f"expected (min, max) per axis, got {bounds!r}") from None
    if len(b) not in (2, 3):
        raise ArgumentError("bounds", f"expected 2 or 3 axes, got {len(b)}")
    for name, (lo, hi) in zip("xyz", b, strict=False):
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise ArgumentError(f"bounds.{name}", f"expected finite min ≤ max, got {lo}, {hi}")
        if max(abs(lo), abs(hi)) > MAX_LENGTH:
            raise ArgumentError(
                f"bounds.{name}", f"expected bounds within ±{MAX_LENGTH:g} m, got {lo:g}, {hi:g}"
            )
    return b


def _per_axis(value, dim: int, what: str, kind):
    if np.ndim(value) == 0:
        return [kind(value)] * dim
    values = [kind(v) for v in value]
    if len(values) != dim:
        raise ArgumentError(what, f"expected one value or {dim}, got {len(values)}")
    return values


# --------------------------------------------------------------------------------------------------
# orientations


@dataclass(frozen=True)
class Orientations:
    """A finite set of platform orientations ``world_R_platform``, materialised (K is small).

    Build one with the class methods: :meth:`identity`, :meth:`theta`, :meth:`theta_grid`,
    :meth:`rpy`, :meth:`rpy_grid`, :meth:`so3`, :meth:`tilt_cone`, :meth:`from_matrices`.

    Attributes
    ----------
    motion : str
        ``"planar"`` (θ about z) or ``"spatial"``; point robots use :meth:`identity`.
    matrices : ndarray, shape (K, 3, 3)
    spec : dict
        The parameters that built the set (JSON-ready).
    angles : ndarray, shape (K,), or None
        Planar sets: the exact θ values (rad) the matrices were built from; passed to the closure
        test as they are, so a sweep sees the very angles it was given.
    """

    motion: str
    matrices: np.ndarray
    spec: dict[str, Any] = field(default_factory=dict)
    angles: np.ndarray | None = None

    def __post_init__(self):
        R = np.ascontiguousarray(np.asarray(self.matrices, dtype=float).reshape(-1, 3, 3))
        R.setflags(write=False)
        object.__setattr__(self, "matrices", R)
        if self.angles is not None:
            t = np.array(self.angles, dtype=float).reshape(-1)
            if t.shape != (len(R),):
                raise ValueError(f"angles: expected shape ({len(R)},), got {t.shape}")
            t.setflags(write=False)
            object.__setattr__(self, "angles", t)

    def __len__(self) -> int:
        return int(self.matrices.shape[0])

    # ---- constructors ----
    @classmethod
    def identity(cls, motion: str) -> Orientations:
        """The one orientation of a point robot (or the nominal one): ``R = I``."""
        m = "planar" if motion.startswith("planar") else "spatial"
        return cls(m, np.eye(3)[None], {"type": "identity"})

    @classmethod
    def theta(cls, theta: float) -> Orientations:
        """One planar orientation θ (rad) about z."""
        return cls.theta_grid(theta, theta, 1)

    @classmethod
    def theta_grid(cls, lo: float, hi: float, count: int) -> Orientations:
        """``count`` planar angles evenly spaced over [lo, hi] rad, both ends included."""
        count = int(count)
        if count < 1:
            raise ArgumentError("theta", f"expected a count ≥ 1, got {count}")
        t = np.linspace(float(lo), float(hi), count)
        spec = {"type": "theta", "range": [float(lo), float(hi)], "count": count}
        if count == 1:
            spec = {"type": "theta", "theta": float(lo)}
        return cls.from_angles(t, spec)

    @classmethod
    def from_angles(cls, thetas, spec: dict | None = None) -> Orientations:
        """Planar orientations from θ values (rad), shape (K,)."""
        import pinocchio as pin

        t = np.asarray(thetas, dtype=float).reshape(-1)
        mats = np.array([pin.rpy.rpyToMatrix(0.0, 0.0, float(v)) for v in t]).reshape(-1, 3, 3)
        if spec is None:
            spec = {"type": "thetas", "thetas": [float(v) for v in t]}
        return cls("planar", mats, spec, angles=t)

    @classmethod
    def rpy(cls, roll: float, pitch: float, yaw: float) -> Orientations:
        """One spatial orientation, roll-pitch-yaw in rad (pinocchio's convention)."""
        import pinocchio as pin

        R = np.array(pin.rpy.rpyToMatrix(float(roll), float(pitch), float(yaw)))
        return cls(
            "spatial", R[None], {"type": "rpy", "rpy": [float(roll), float(pitch), float(yaw)]}
        )

    @classmethod
    def rpy_grid(cls, roll, pitch, yaw) -> Orientations:
        """A roll × pitch × yaw grid; each argument ``(min, max, count)`` in rad (roll-major)."""
        import pinocchio as pin

        axes = []
        for name, r in zip(("roll", "pitch", "yaw"), (roll, pitch, yaw), strict=True):
            lo, hi, k = float(r[0]), float(r[1]), int(r[2])
            if k < 1:
                raise ArgumentError(name, f"expected a count ≥ 1, got {k}")
            axes.append(np.linspace(lo, hi, k))
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        R = np.array([pin.rpy.rpyToMatrix(*map(float, g)) for g in grid])
        spec = {
            "type": "rpy_grid",
            "roll": [float(roll[0]), float(roll[1]), int(roll[2])],
            "pitch": [float(pitch[0]), float(pitch[1]), int(pitch[2])],
            "yaw": [float(yaw[0]), float(yaw[1]), int(yaw[2])],
        }
        return cls("spatial", R, spec)

    @classmethod
    def so3(cls, count: int) -> Orientations:
        """``count`` orientations spread uniformly over SO(3), deterministically.

        The super-Fibonacci spiral of Alexa (CVPR 2022): for ``s = i + ½``, ``r = √(s/N)``,
        ``R = √(1 − s/N)``, ``α = 2πs/φ``, ``β = 2πs/ψ`` the unit quaternion
        ``(r sin α, r cos α, R sin β, R cos β)`` (x, y, z, w) covers S³ — hence SO(3) — with low
        discrepancy. No randomness: the same N always gives the same set.
        """
        import pinocchio as pin

        count = int(count)
        if count < 1:
            raise ArgumentError("so3", f"expected a count ≥ 1, got {count}")
        s = np.arange(count) + 0.5
        r, Rr = np.sqrt(s / count), np.sqrt(1.0 - s / count)
        alpha, beta = 2 * np.pi * s / _SF_PHI, 2 * np.pi * s / _SF_PSI
        q = np.stack(
            [r * np.sin(alpha), r * np.cos(alpha), Rr * np.sin(beta), Rr * np.cos(beta)], 1
        )
        mats = [pin.Quaternion(w, x, y, z).normalized().toRotationMatrix() for x, y, z, w in q]
        return cls("spatial", np.array(mats), {"type": "so3", "count": count})

    @classmethod
    def tilt_cone(cls, max_tilt: float, count: int, nominal=(0.0, 0.0, 0.0)) -> Orientations:
        """``count`` orientations whose z axis tilts by at most ``max_tilt`` rad from the nominal's.

        A Fibonacci spiral on the spherical cap: orientation i tilts the nominal z axis by
        ``t_i = acos(1 − (1 − cos max_tilt)·i/(N−1))`` (area-uniform; i = 0 is the nominal itself,
        i = N−1 the rim) towards the azimuth ``i × golden angle``, as
        ``R = R_nominal · exp3(t_i a_i)`` with the horizontal axis ``a_i = (−sin φ_i, cos φ_i, 0)``
        of the platform frame. No spin about the tilted axis.

        Parameters
        ----------
        max_tilt : float, rad, in [0, π]
        count : int ≥ 1
        nominal : (roll, pitch, yaw), rad
        """
        import pinocchio as pin

        count, max_tilt = int(count), float(max_tilt)
        if count < 1:
            raise ArgumentError("tilt", f"expected a count ≥ 1, got {count}")
        if not 0.0 <= max_tilt <= math.pi:
            raise ConfigError(
                None, "tilt", f"expected a maximal tilt in [0°, 180°], got {max_tilt}"
            )
        R0 = np.array(pin.rpy.rpyToMatrix(*map(float, nominal)))
        i = np.arange(count)
        frac = i / (count - 1) if count > 1 else np.zeros(1)
        tilt = np.arccos(np.clip(1.0 - (1.0 - math.cos(max_tilt)) * frac, -1.0, 1.0))
        phi = i * GOLDEN_ANGLE
        axes = np.stack([-np.sin(phi), np.cos(phi), np.zeros(count)], axis=1)
        mats = [R0 @ pin.exp3(a * t) for a, t in zip(axes, tilt, strict=True)]
        spec = {
            "type": "tilt_cone",
            "max_tilt": max_tilt,
            "count": count,
            "nominal": [float(v) for v in nominal],
        }
        return cls("spatial", np.array(mats), spec)

    @classmethod
    def from_matrices(cls, motion: str, matrices, spec: dict | None = None) -> Orientations:
        """Wrap given rotation matrices (shape (K, 3, 3)); planar ones must be rotations about z."""
        m = "planar" if motion.startswith("planar") else "spatial"
        R = np.asarray(matrices, dtype=float).reshape(-1, 3, 3)
        if spec is None:
            import hashlib

            spec = {
                "type": "matrices",
                "count": len(R),
                "sha256": hashlib.sha256(R.tobytes()).hexdigest(),
            }
        return cls(m, R, spec)

    # ---- views ----
    def subset(self, s: slice) -> Orientations:
        angles = None if self.angles is None else self.angles[s]
        spec = {"type": "subset", "of": self.spec}
        return Orientations(self.motion, self.matrices[s], spec, angles=angles)

    @property
    def thetas(self) -> np.ndarray:
        """Planar angles θ (rad), shape (K,): as given, else ``atan2(R[1, 0], R[0, 0])``."""
        if self.angles is not None:
            return self.angles
        return np.arctan2(self.matrices[:, 1, 0], self.matrices[:, 0, 0])

    @property
    def rpys(self) -> np.ndarray:
        """Roll, pitch, yaw (rad) per orientation, pinocchio's ``matrixToRpy``, shape (K, 3)."""
        import pinocchio as pin

        return np.array([pin.rpy.matrixToRpy(R) for R in self.matrices]).reshape(-1, 3)

    @property
    def quaternions(self) -> np.ndarray:
        """Unit quaternions, order x y z w, w ≥ 0, shape (K, 4)."""
        import pinocchio as pin

        q = np.array([pin.Quaternion(R).coeffs() for R in self.matrices]).reshape(-1, 4)
        q *= np.where(q[:, 3:4] < 0, -1.0, 1.0)
        return q

    def describe(self) -> dict[str, Any]:
        return dict(self.spec)
