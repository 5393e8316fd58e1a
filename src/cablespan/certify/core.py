"""Branch and bound over boxes of poses: :func:`certify`.

The sweep box is bisected level by level. At each level every box still undetermined is tested
in **one** batched compiled call (:func:`cablespan.feasible.feasible_poses` at the box centres,
parallel over boxes, times the orientation cells): a box whose centre margin exceeds the bound of
:mod:`.bounds` is proven inside, one whose margin is below minus the bound is proven outside, and
the others are bisected until their widest edge is at most ``tol`` or the box budget
``max_boxes`` is spent: along the edge that costs the affine proof most (:func:`_split_axis`),
else the widest (all axes in metres). Proofs are in :mod:`.bounds`, :mod:`.affine` and
:mod:`.separate`.

An orientation box (planar: a θ interval; spatial: roll–pitch–yaw ranges) certifies the *total*
workspace: the poses held at every orientation of the box. It is cut once into cells of at most
:data:`ORIENTATION_CELL` rad per axis; a position box is inside when it is inside at every cell,
outside when it is outside at one cell.
"""

from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ArgumentError
from ..model.orientation import from_rpy
from ..model.structure import CABLE_LENGTH_REL
from . import margins as _margins
from .affine import affine_columns, rotation_motion, tension_certificate
from .bounds import INFLATE, SLACK, BoxGeometry, unit_wrench_motion
from .separate import closure_direction, separated, separating_direction

__all__ = ["DEFAULT_TOL", "ORIENTATION_CELL", "Certificate", "certify"]

#: Default size tolerance, relative to the robot's scale (the anchors' extent).
DEFAULT_TOL: float = 2e-3
#: Default box budget (evaluations).
DEFAULT_MAX_BOXES: int = 4_000_000
#: Widest orientation cell of an orientation box, per axis (rad): 1°.
ORIENTATION_CELL: float = math.radians(1.0)
#: Labels of the store.
LABELS = ("outside", "undetermined", "inside")

#: Multiplies the bound (1: the proof). Only the tests change it, to show that a smaller bound
#: is caught (the mutant of tests/test_certify.py).
_BOUND_FACTOR = 1.0


@dataclass(frozen=True)
class Certificate:
    """Boxes of poses proven inside / outside a workspace, and the undetermined rest.

    Attributes
    ----------
    inside, outside, undetermined : ndarray, shape (K, 2, d)
        Boxes ``[lo, hi]`` over the position axes (d = 2 planar, 3 spatial), metres.
    volume_inside, volume_undetermined, volume_outside : float
        Their total volume (area for planar robots). The workspace's volume within ``bounds``
        lies in ``[volume_inside, volume_inside + volume_undetermined]``.
    criterion : str
    robot : str
    bounds : ndarray, shape (d, 2)
    orientations : dict
        What was certified: ``{"kind": "fixed", ...}`` or ``{"kind": "box", "ranges": ...}``.
    tol : float
        Size tolerance (m): no undetermined box was cut below it.
    evaluations : int
        Box × orientation-cell margins computed.
    levels : int
    elapsed : float
        Seconds.
    budget_spent : bool
        True when ``max_boxes`` stopped the bisection before ``tol``.
    """

    inside: np.ndarray
    outside: np.ndarray
    undetermined: np.ndarray
    volume_inside: float
    volume_undetermined: float
    volume_outside: float
    criterion: str
    robot: str
    axes: tuple[str, ...]
    bounds: np.ndarray
    orientations: dict = field(default_factory=dict)
    tol: float = 0.0
    evaluations: int = 0
    levels: int = 0
    elapsed: float = 0.0
    budget_spent: bool = False
    #: Per level: ``{"boxes", "kernel_s", "affine_s", "total_s", "inside", "outside",
    #: "inside_affine", "outside_affine"}`` (where the time goes; scripts/bench_certify.py).
    profile: tuple = ()

    @property
    def unit(self) -> str:
        return "m²" if len(self.axes) == 2 else "m³"

    @property
    def bracket(self) -> tuple[float, float]:
        """``(volume_inside, volume_inside + volume_undetermined)``."""
        return self.volume_inside, self.volume_inside + self.volume_undetermined

    def _orientation_line(self) -> list[str]:
        """An orientation box certifies the total workspace, cell by cell: say so (its budget
        is shared by the cells)."""
        o = self.orientations
        if o.get("kind") != "box":
            return []
        what = (f"θ in {_degrees([o['theta']])}" if "theta" in o
                else f"roll, pitch, yaw in {_degrees(o['rpy'])}")  # fmt: skip
        return [f"{'orient.':<10} every {what} (total workspace; cells of at most "
                f"{math.degrees(ORIENTATION_CELL):.3g}°)"]  # fmt: skip

    def __str__(self) -> str:
        lo, hi = self.bracket
        what = "area" if len(self.axes) == 2 else "volume"
        total = float(np.prod(self.bounds[:, 1] - self.bounds[:, 0]))
        return "\n".join(
            [
                f"{'criterion':<10} {self.criterion}  ({self.robot})",
                f"{what:<10} [{lo:.6g}, {hi:.6g}] {self.unit}  (proven bracket; "
                f"undetermined {self.volume_undetermined:.4g} {self.unit}, "
                f"{100 * self.volume_undetermined / total:.3g} % of the box)",
                f"{'boxes':<10} {len(self.inside)} inside, {len(self.undetermined)} undetermined, "
                f"{len(self.outside)} outside",
                *self._orientation_line(),
                f"{'cost':<10} {self.evaluations} box margins, {self.levels} levels, "
                f"{self.elapsed:.2f} s; tol {self.tol:.3g} m"
                + ("; box budget spent" if self.budget_spent else ""),
            ]
        )


def _degrees(ranges) -> str:
    return ", ".join(f"[{math.degrees(lo):.3g}°, {math.degrees(hi):.3g}°]" for lo, hi in ranges)


def _default_bounds(robot) -> np.ndarray:
    sweep = robot.default_sweep
    if sweep is None:
        raise ArgumentError(
            "bounds", "the robot file has no [sweep]: pass bounds [[min, max], ...] per axis"
        )
    return np.asarray(sweep.bounds, dtype=float)


def _check_bounds(robot, bounds) -> np.ndarray:
    d = 2 if robot.motion in ("planar", "planar-point") else 3
    b = _default_bounds(robot) if bounds is None else np.asarray(bounds, dtype=float)
    if b.shape != (d, 2) or not np.all(np.isfinite(b)) or not np.all(b[:, 1] > b[:, 0]):
        raise ArgumentError(
            "bounds", f"expected {d} finite intervals [min, max] with min < max, got {b.tolist()}"
        )
    return b


def _cells(lo: float, hi: float) -> np.ndarray:
    k = max(1, math.ceil((hi - lo) / ORIENTATION_CELL - 1e-9))
    edges = np.linspace(lo, hi, k + 1)
    return (edges[:-1] + edges[1:]) / 2.0, (hi - lo) / (2 * k)


def _orientation_cells(robot, orientations) -> tuple[np.ndarray, np.ndarray, float, dict]:
    """(rotations (C, 3, 3), thetas (C,), φ, description) of the orientation argument."""
    motion = robot.motion
    if motion in ("planar-point", "spatial-point"):
        if orientations is not None:
            raise ArgumentError("orientations", f"a {motion} robot has no orientation")
        return np.eye(3)[None], np.zeros(1), 0.0, {"kind": "none"}
    o = orientations
    if o is None:
        oset = robot.default_sweep.orientations if robot.default_sweep else None
        if oset is None or oset.kind == "fixed":
            o = (oset.theta if motion == "planar" else from_rpy(*oset.rpy)) if oset else None
            if o is None:
                o = 0.0 if motion == "planar" else np.eye(3)
        elif oset.kind in ("rpy_grid", "theta_range"):
            o = np.asarray(oset.ranges, dtype=float)
        else:
            raise ArgumentError(
                "orientations",
                f"the sweep's orientations are {oset.kind!r} samples, not a box: pass one "
                "orientation or an orientation box",
            )
    a = np.asarray(o, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ArgumentError("orientations", "expected finite numbers, got NaN or infinity")
    if motion == "planar":
        if a.ndim == 0:
            t = float(a)
            R = np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])
            return R[None], np.array([t]), 0.0, {"kind": "fixed", "theta": t}
        a = a.reshape(-1)
        if a.shape != (2,) or not a[1] >= a[0]:
            raise ArgumentError(
                "orientations", f"planar: expected θ (rad) or [θ_min, θ_max], got {a.tolist()}"
            )
        th, half = _cells(a[0], a[1])
        c, s = np.cos(th), np.sin(th)
        Rs = np.zeros((len(th), 3, 3))
        Rs[:, 0, 0], Rs[:, 0, 1], Rs[:, 1, 0], Rs[:, 1, 1], Rs[:, 2, 2] = c, -s, s, c, 1.0
        return Rs, th, float(half), {"kind": "box", "theta": a.tolist()}
    if a.shape == (3, 3):
        if not np.allclose(a @ a.T, np.eye(3), atol=1e-9) or np.linalg.det(a) <= 0:
            raise ArgumentError("orientations", "expected a rotation matrix (3, 3)")
        return a[None], np.zeros(1), 0.0, {"kind": "fixed", "rotation": a.tolist()}
    if a.shape == (3, 2) and np.all(a[:, 1] >= a[:, 0]):
        axes = [_cells(lo, hi) for lo, hi in a]
        grids = np.meshgrid(*[c for c, _ in axes], indexing="ij")
        rpy = np.stack([g.ravel() for g in grids], axis=1)
        Rs = np.array([from_rpy(*x) for x in rpy])
        phi = float(sum(h for _, h in axes))
        return Rs, np.zeros(len(Rs)), phi, {"kind": "box", "rpy": a.tolist()}
    raise ArgumentError(
        "orientations",
        "spatial: expected a rotation (3, 3) or roll, pitch, yaw ranges (3, 2) in rad, "
        f"got shape {a.shape}",
    )


def _affine_decide(
    robot, crit, geo, code, centres, half, rotation, orient, min_length, centre_in=None,
    phi=0.0,
):  # fmt: skip
    """(inside, outside, scores) by :func:`.affine.tension_certificate` (every required point)
    and :func:`.separate.separated` (one required point). ``centre_in`` (K,) bool, optional: the
    centre's margin is > 0; only those boxes try the inside proof, only the others the outside
    one (a box holds its centre; the margin only chooses which proof to try: either proves
    whatever it says by itself). ``scores`` (K, d): what each position axis costs the proof
    that was tried (the first required point whose certificate failed; the sum over the
    separating directions), NaN where none was computed: the axis to bisect. ``phi``: the
    proofs hold for every orientation within φ of ``rotation`` (an orientation cell)."""
    K = len(centres)
    d = half.shape[1]
    try_in = np.ones(K, dtype=bool) if centre_in is None else np.asarray(centre_in, dtype=bool)
    try_out = np.ones(K, dtype=bool) if centre_in is None else ~try_in
    C0, ell, G = affine_columns(geo, code, centres, rotation)
    rot = None
    if phi > 0.0:
        turn, kappa = rotation_motion(geo, ell, half, phi)
        rot = (turn, kappa, crit.point_motion(robot, geo, half, phi))
    ins = try_in.copy()
    outs = np.zeros(K, dtype=bool)
    sc_in = np.full((K, d), np.nan)
    sc_out = np.zeros((K, d))
    for mu, b, lo, hi, tstar in crit.targets(robot, centres, orient):
        i = np.flatnonzero(ins)
        if len(i):
            ins[i], sc = tension_certificate(
                C0[i], G[i], ell[i], half[i], mu[i], b, lo, hi, min_length, scores=True,
                rot=None if rot is None else tuple(r[i] for r in rot),
            )  # fmt: skip
            sc_in[i] = sc
        j = np.flatnonzero(try_out & ~outs)
        if len(j):
            nu = separating_direction(C0[j], tstar[j], b)
            if not np.any(np.isfinite(hi)):  # closure: the hull's most separating facet
                nf = closure_direction(C0[j])
                nu = np.where(np.isfinite(nf[:, :1]), nf, nu)
            outs[j], sc = separated(
                C0[j], G[j], ell[j], half[j], nu, b, lo, hi, scores=True,
                rot=None if rot is None else tuple(r[j] for r in rot),
            )  # fmt: skip
            sc_out[j] += sc
    scores = np.where(try_in[:, None], sc_in, np.where(try_out[:, None], sc_out, np.nan))
    return ins & ~outs, outs & ~ins, scores


@dataclass(frozen=True)
class _Context:
    """What deciding a level of boxes needs (picklable: a Dask task gets it once)."""

    robot: Any
    criterion: str
    Rs: np.ndarray
    thetas: np.ndarray
    phi: float
    code: int
    d: int
    eps: float
    min_length: float
    affine_ok: bool
    orient0: Any
    adaptive: bool = True


def _decide(ctx: _Context, active: np.ndarray):
    """(inside, outside, stat, scores) of the boxes ``active`` (K, 2, d): the Lipschitz bound
    of :mod:`.bounds` at every orientation cell in one compiled call, then the affine proofs of
    :mod:`.affine` and :mod:`.separate` on the boxes it leaves undetermined, cell by cell.
    ``scores`` (K, d): each axis's cost in the affine proof (NaN: none; :func:`_split_axis`).
    Each box is decided from its own numbers only: chunks of a level give the same labels."""
    robot, crit = ctx.robot, _margins.get(ctx.criterion)
    Rs, thetas, phi, code, d = ctx.Rs, ctx.thetas, ctx.phi, ctx.code, ctx.d
    eps, min_length, affine_ok, orient0 = ctx.eps, ctx.min_length, ctx.affine_ok, ctx.orient0
    geo = BoxGeometry(robot, code)
    K, C = len(active), len(Rs)
    lo, hi = active[:, 0], active[:, 1]
    centre = (lo + hi) / 2.0
    half = (hi - lo) / 2.0
    radius = np.linalg.norm(half, axis=1)
    c3 = np.zeros((K, 3))
    c3[:, :d] = centre
    pm = crit.point_motion(robot, geo, half, phi)
    delta = np.empty((K, C, geo.A.shape[0]))
    valid = np.ones((K, C), dtype=bool)
    for j in range(C):
        delta[:, j], shortest = unit_wrench_motion(geo, c3, radius, Rs[j], phi)
        valid[:, j] = np.all(shortest > min_length, axis=1)  # no invalid pose
    weights = None
    if crit.weighted:  # wrench i scaled by 1/δ_i: the set then moves by at most 1
        weights = 1.0 / np.maximum(delta, 1e-300)
    # one compiled call for the whole level: every box centre at every orientation cell
    P = np.repeat(centre, C, axis=0)
    extra = {} if weights is None else {"weights": weights.reshape(K * C, -1)}
    t_kernel = time.perf_counter()
    s = crit.margin(
        robot,
        P,
        np.tile(Rs, (K, 1, 1)) if code == 3 else None,
        np.tile(thetas, K) if code == 1 else None,
        **extra,
    ).reshape(K, C)
    t_kernel = time.perf_counter() - t_kernel
    if weights is None:
        bound = crit.set_motion(robot, delta.reshape(K * C, -1)).reshape(K, C) + eps
    else:
        wd = (delta * weights).reshape(K * C, -1)
        bound = crit.set_motion(robot, wd).reshape(K, C)
        bound += SLACK * np.max(geo.wrench_norm() * weights, axis=2)
    bound = (bound + pm[:, None]) * INFLATE * _BOUND_FACTOR
    finite = np.isfinite(s)
    inside = np.all(finite & (s > bound) & valid, axis=1)
    outside = np.any(finite & (s < -bound), axis=1) & ~inside
    n_in, n_out = int(inside.sum()), int(outside.sum())
    t_affine = time.perf_counter()
    scores = np.full((K, d), np.nan)
    if affine_ok:  # the affine proofs, cell by cell, where the bound did not decide
        und = np.flatnonzero(~inside & ~outside)
        cell_in = finite & (s > bound) & valid  # (K, C): proven inside at that cell
        possible = np.ones(len(und), dtype=bool)  # no cell refuted inside yet
        out_u = np.zeros(len(und), dtype=bool)
        total = np.zeros((len(und), d))
        for j in range(C):
            if not len(und):
                break
            ci = finite[und, j] & (s[und, j] > 0.0)  # the centre holds at this cell
            try_in = ci & possible & ~cell_in[und, j]
            try_out = ~ci & ~out_u  # a held centre cannot be outside at this cell
            todo = np.flatnonzero(try_in | try_out)
            if len(todo):
                k = und[todo]
                orient = orient0 if C == 1 else (thetas[j] if code == 1 else Rs[j])
                ins_j, out_j, sc = _affine_decide(
                    robot, crit, geo, code, c3[k], half[k], Rs[j], orient, min_length,
                    try_in[todo], phi=phi,
                )  # fmt: skip
                cell_in[k, j] |= ins_j
                out_u[todo] |= out_j
                total[todo] += np.where(np.isfinite(sc), sc, 0.0)
            possible &= cell_in[und, j]  # inside needs every cell
        if len(und):
            ins_a = np.all(cell_in[und], axis=1) & ~out_u
            inside[und], outside[und] = ins_a, out_u & ~ins_a
            scores[und] = np.where(np.any(total > 0, axis=1)[:, None], total, np.nan)
    t_affine = time.perf_counter() - t_affine
    stat = {
        "kernel_s": t_kernel,
        "affine_s": t_affine,
        "inside": n_in,
        "outside": n_out,
        "inside_affine": int(inside.sum()) - n_in,
        "outside_affine": int(outside.sum()) - n_out,
    }
    return inside, outside, stat, scores


#: Boxes per Dask task (a level is cut into tasks of about this many boxes).
DASK_CHUNK: int = 20_000


def _decide_on_dask(client, ctx_remote, active: np.ndarray):
    """:func:`_decide` over chunks of the level as tasks on a Dask cluster, in order."""
    parts = max(1, math.ceil(len(active) / DASK_CHUNK))
    chunks = np.array_split(active, parts)
    futures = [client.submit(_decide, ctx_remote, c, pure=False) for c in chunks]
    results = client.gather(futures)
    inside = np.concatenate([r[0] for r in results])
    outside = np.concatenate([r[1] for r in results])
    stat = {k: sum(r[2][k] for r in results) for k in results[0][2]}
    scores = np.concatenate([r[3] for r in results])
    return inside, outside, stat, scores


def _split_axis(width: np.ndarray, scores: np.ndarray, tol: float) -> np.ndarray:
    """The axis to bisect each box along, (K,): among the edges still wider than ``tol``, the
    one the affine proof says costs it most (``scores``), else the widest. Near a flat face of
    the workspace only the normal axis costs much, so the boxes there become slabs instead of
    cubes. Only the choice of the cut: every box is still proven by its own numbers."""
    open_ = width > tol
    sc = np.where(open_ & np.isfinite(scores), scores, -1.0)
    widest = np.argmax(np.where(open_, width, -1.0), axis=1)
    has = np.any(sc > 0, axis=1)
    return np.where(has, np.argmax(sc, axis=1), widest)


def _levels(active, ctx, client, ctx_remote, C, max_boxes, tol, ins, outs, unds, profile):
    """The branch and bound, level by level (appends to ins, outs, unds, profile):
    ``(levels, evaluations, budget spent)``."""
    evaluations = 0
    levels = 0
    spent = False
    while len(active):
        K = len(active)
        if evaluations + K * C > max_boxes:  # the budget: the largest boxes first, then stop
            spent = True
            take = (max_boxes - evaluations) // C
            vol = np.prod(active[:, 1] - active[:, 0], axis=1)
            # boxes of one size tie exactly, whatever the rounding of their corners (units, a
            # far-away origin): then the order of the level decides, not the last bits
            order = np.argsort(-np.round(vol / np.max(vol), 9), kind="stable")
            unds.append(active[order[take:]])
            active = active[order[:take]]
            K = take
            if K == 0:
                break
        levels += 1
        t_level = time.perf_counter()
        if client is None:
            inside, outside, stat, scores = _decide(ctx, active)
        else:
            inside, outside, stat, scores = _decide_on_dask(client, ctx_remote, active)
        evaluations += K * C
        profile.append({"boxes": K * C, **stat})
        ins.append(active[inside])
        outs.append(active[outside])
        keep = ~inside & ~outside
        rest, scores = active[keep], scores[keep]
        profile[-1]["total_s"] = time.perf_counter() - t_level
        if spent:
            unds.append(rest)
            break
        if not len(rest):
            break
        width = rest[:, 1] - rest[:, 0]
        done = np.max(width, axis=1) <= tol
        unds.append(rest[done])
        rest = rest[~done]
        width = width[~done]
        axis = _split_axis(width, scores[~done], tol) if ctx.adaptive else np.argmax(width, 1)
        mid = (rest[np.arange(len(rest)), 0, axis] + rest[np.arange(len(rest)), 1, axis]) / 2.0
        left, right = rest.copy(), rest.copy()
        left[np.arange(len(rest)), 1, axis] = mid
        right[np.arange(len(rest)), 0, axis] = mid
        active = np.concatenate([left, right])
        profile[-1]["total_s"] = time.perf_counter() - t_level

    return levels, evaluations, spent


def certify(
    robot,
    bounds: Any = None,
    *,
    criterion: str = "closure",
    orientations: Any = None,
    tol: float | None = None,
    max_boxes: int | None = None,
    use_affine: bool = True,
    scheduler: Any = None,
    split: str = "cost",
) -> Certificate:
    """Certified workspace of ``robot``: boxes proven inside, outside, and undetermined.

    Parameters
    ----------
    robot : CableRobot
    bounds : array_like, shape (d, 2), optional
        ``[[x_min, x_max], [y_min, y_max](, [z_min, z_max])]`` (m); default the robot file's
        ``[sweep]`` bounds.
    criterion : str
        ``"closure"``, ``"static"`` or ``"feasible"`` (:data:`.margins.CERTIFIABLE`).
    orientations : optional
        One orientation (planar θ in rad; spatial rotation (3, 3)), or an orientation box
        (planar ``[θ_min, θ_max]``; spatial roll, pitch, yaw ranges (3, 2) in rad), which
        certifies the total workspace. Default: the sweep's (a fixed orientation, or its
        ``rpy_grid`` / ``theta_range`` ranges as a box). Point masses take none.
    tol : float, optional
        Undetermined boxes are not cut below this edge (m); default
        :data:`DEFAULT_TOL` × ``robot.scale``.
    max_boxes : int, optional
        Budget of box margins computed (default :data:`DEFAULT_MAX_BOXES`).

    use_affine : bool
        Also try the tension certificate over affine columns (:mod:`.affine`) on the boxes the
        Lipschitz bound leaves undetermined, at every orientation cell (default True; False
        measures what it adds).
    split : str
        How an undetermined box is bisected: ``"cost"`` (default) along the edge that costs
        its affine proof most (:func:`_split_axis`; near a flat face of the workspace the
        boxes become slabs), ``"widest"`` along its widest edge (metres).
    scheduler : str or distributed.Client, optional
        Decide each level's boxes as Dask tasks on this cluster (an address like
        ``tcp://HOST:8786``, or a client), in chunks of :data:`DASK_CHUNK` boxes; the labels
        are those of the in-process run (each box is decided from its own numbers).

    Returns
    -------
    Certificate
        The true volume within ``bounds`` lies in ``[volume_inside, volume_inside +
        volume_undetermined]``.
    """
    start = time.perf_counter()
    crit = _margins.get(criterion)
    crit.check(robot)
    b = _check_bounds(robot, bounds)
    d = b.shape[0]
    if tol is None:
        tol = DEFAULT_TOL * float(robot.scale)
    if not (isinstance(tol, int | float) and math.isfinite(tol) and tol > 0):
        raise ArgumentError("tol", f"expected a length > 0 (m), got {tol!r}")
    tol = float(tol)
    if max_boxes is None:
        max_boxes = DEFAULT_MAX_BOXES
    if isinstance(max_boxes, bool) or not isinstance(max_boxes, int | np.integer) or max_boxes < 1:
        raise ArgumentError("max_boxes", f"expected a whole number ≥ 1, got {max_boxes!r}")
    Rs, thetas, phi, odesc = _orientation_cells(robot, orientations)
    C = len(Rs)
    _, code = _margins.kernel_motion(robot)
    geo = BoxGeometry(robot, code)
    scale = crit.point_scale(robot, geo) + crit.set_scale(robot, geo.wrench_norm())
    eps = SLACK * scale
    min_length = CABLE_LENGTH_REL * float(robot.scale)  # the kernels' zero-length rule
    affine_ok = use_affine and crit.targets is not None
    orient0 = None
    if code == 1:
        orient0 = float(thetas[0])
    elif code == 3:
        orient0 = Rs[0]
    if split not in ("cost", "widest"):
        raise ArgumentError("split", f"expected 'cost' or 'widest', got {split!r}")
    ctx = _Context(
        robot, crit.name, Rs, thetas, phi, code, d, eps, min_length, affine_ok, orient0,
        adaptive=split == "cost",
    )  # fmt: skip
    client = ctx_remote = None
    session = contextlib.ExitStack()
    if scheduler is not None:
        from ..sweeps.dask_executor import connect

        client = session.enter_context(connect(scheduler))
        [ctx_remote] = client.scatter([ctx], broadcast=True)

    active = b[None, :, :].transpose(0, 2, 1).copy()  # (K, 2, d): [lo, hi]
    ins, outs, unds = [], [], []
    profile = []
    with session:
        levels, evaluations, spent = _levels(
            active, ctx, client, ctx_remote, C, max_boxes, tol, ins, outs, unds, profile
        )

    def cat(parts):
        return np.concatenate(parts) if parts else np.zeros((0, 2, d))

    inside_b, outside_b, und_b = cat(ins), cat(outs), cat(unds)

    def vol(x):
        return float(np.sum(np.prod(x[:, 1] - x[:, 0], axis=1))) if len(x) else 0.0

    return Certificate(
        inside=inside_b,
        outside=outside_b,
        undetermined=und_b,
        volume_inside=vol(inside_b),
        volume_undetermined=vol(und_b),
        volume_outside=vol(outside_b),
        criterion=crit.name,
        robot=robot.name,
        axes=("x", "y") if d == 2 else ("x", "y", "z"),
        bounds=b,
        orientations=odesc,
        tol=tol,
        evaluations=evaluations,
        levels=levels,
        elapsed=time.perf_counter() - start,
        budget_spent=spent,
        profile=tuple(profile),
    )
