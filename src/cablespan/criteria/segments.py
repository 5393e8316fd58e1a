"""Closed-form distances between segments, boxes and triangles, and the batched clearance kernel.

**Segment–segment.** For ``P(s) = p0 + s u`` and ``Q(t) = q0 + t v``, ``s, t ∈ [0, 1]``, the squared
distance ``f(s, t) = |P(s) − Q(t)|²`` is a convex quadratic on the unit square, so its minimum is
either the stationary point (when it lies inside the square) or on the square's boundary. With
``a = u·u, b = u·v, c = v·v, d = u·w, e = v·w, w = p0 − q0`` and ``D = a c − b²``:

* interior candidate (only when ``D > 0``): ``s = (b e − c d)/D``, ``t = (a e − b d)/D``;
* boundary candidates: the four point–segment distances ``|p0, Q|, |p1, Q|, |q0, P|, |q1, P|``
  (``s`` or ``t`` fixed at 0 or 1; the other, the clamped projection ``(w·v)/(v·v)``).

:func:`seg_seg_dist2` returns the smallest candidate, each evaluated as the squared length of an
actual vector ``P(s) − Q(t)``. That makes it robust: every candidate is the distance of a real pair
of points, so it is never below the true minimum (up to the rounding of one subtraction), and the
true minimum is always among the candidates.

When the segments are far from parallel (``D > 10⁻⁶ a c``: an angle above 10⁻³ rad) one candidate
is enough, found by clamping (Ericson, *Real-Time Collision Detection*, §5.1.9): ``s`` the
stationary ``s`` clamped to [0, 1], ``t = (b s + e)/c``; if that ``t`` is outside [0, 1] it is
clamped and ``s`` becomes the best ``s`` for it, clamped. Why this is the minimum: ``t(s) = (b s +
e)/c`` minimises f over t for each s, and ``g(s) = f(s, t(s))`` is convex with its minimum at the
stationary s, so on [0, 1] g is smallest at the clamped s; if ``t(s)`` lies in [0, 1] that pair
is optimal (``f ≥ g ≥ g(s)`` everywhere). Otherwise, say ``t(s) > 1``: for an optimum
``(s°, t°)`` with ``t° < 1``, the chord from it to ``(s, t(s))`` crosses ``t = 1`` at a feasible
point, where f is at most ``max(f(s°, t°), g(s)) = f(s°, t°)`` by convexity (``g(s) ≤ g(s°) ≤
f(s°, t°)``): an optimum lies on the edge ``t = 1``, and on that edge the best s is the clamped
one-variable minimiser (likewise ``t = 0``). The tests check it against dense sampling and coal;
near-parallel pairs take the five-candidate path. Parallel segments (``D = 0``, or ``D`` at rounding
level: the interior candidate is then ill-conditioned but still a real pair) attain their minimum
on the boundary; degenerate (zero-length) segments make ``a`` or ``c`` zero, and the point–segment
projection then uses ``t = 0``: a point.

**Segment–box.** In the box's frame (half extents ``h``), ``g(s) = dist(p0 + s u, box)² =
Σ_k max(0, |y_k(s)| − h_k)²`` is convex and piecewise quadratic in s, with breakpoints where a
coordinate crosses ``±h_k`` (at most 6). When g does not decrease at ``s = 0`` (``g'(0) = 2 Σ_k
e_k u_k ≥ 0``, e the signed excess of the end point over the box), convexity puts the minimum at
that end point; likewise at ``s = 1`` (``g'(1) ≤ 0``): a cable that leaves the platform outward,
the common case, costs one point–box distance. A segment that enters the box (the slab test:
the parameter intervals of the three slabs overlap within [0, 1]) is at distance 0. Otherwise
:func:`seg_box_dist2` minimises each
piece in closed form and keeps the smallest value of g at the piece minimisers: the exact minimum
(0 when the segment enters the box).

**Segment–triangle.** The minimum distance between a segment and a triangle (both convex) is
attained at a pair of features; the segment meets the triangle (distance 0), or the closest pair
is (segment, a triangle edge) — three segment–segment distances — or (a segment end point, the
triangle's interior) — the projection of that end point onto the plane, kept when it falls
inside. An interior point of the segment against an interior point of the triangle is either a
crossing or a parallel configuration, whose minimum an end point or an edge attains too.
:func:`seg_tri_dist2` is the minimum over these cases: exact for any triangle mesh (a convex hull
or a closed mesh file).

:func:`clearance_kernel` evaluates, per pose in parallel (``prange``), every cable pair and every
cable against the platform (in the platform frame) and the obstacles (in the world frame), and
returns the minimum clearance (distance minus the radii) and the pair of elements attaining it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = [
    "clearance_kernel",
    "point_seg_dist2",
    "rotation_errors",
    "seg_box_dist2",
    "seg_seg_dist2",
    "seg_tri_dist2",
]

_JIT = {"cache": True, "fastmath": False, "error_model": "numpy"}

#: ``D = a c − b² > WELL_CONDITIONED · a c`` (sin² of the angle between the segments): the
#: stationary point is then accurate and, when it lies in the unit square, is the minimum; below
#: it the boundary candidates are evaluated too (see the module docstring).
_WELL_CONDITIONED = 1e-6

#: Poses per block of the parallel loop (the scratch arrays are allocated once per block).
_BLOCK = 256


@njit(**_JIT)
def _pt_seg(px, py, pz, ax, ay, az, ux, uy, uz, uu):
    """Squared distance from point p to segment a + t u, t ∈ [0, 1] (``uu = u·u``)."""
    wx, wy, wz = px - ax, py - ay, pz - az
    t = 0.0
    if uu > 0.0:
        t = (wx * ux + wy * uy + wz * uz) / uu
        t = min(1.0, max(0.0, t))
    ex, ey, ez = wx - t * ux, wy - t * uy, wz - t * uz
    return ex * ex + ey * ey + ez * ez


@njit(**_JIT)
def _seg_seg(p0x, p0y, p0z, ux, uy, uz, q0x, q0y, q0z, vx, vy, vz):
    """Squared distance between segments p0 + s u and q0 + t v (s, t ∈ [0, 1])."""
    a = ux * ux + uy * uy + uz * uz
    c = vx * vx + vy * vy + vz * vz
    b = ux * vx + uy * vy + uz * vz
    den = a * c - b * b
    if den > _WELL_CONDITIONED * a * c:
        # far from parallel: clamp the stationary s, take the best t for it, and if that t
        # is clamped, the best s for the clamped t (the minimum: module docstring)
        wx, wy, wz = p0x - q0x, p0y - q0y, p0z - q0z
        d = ux * wx + uy * wy + uz * wz
        e = vx * wx + vy * wy + vz * wz
        s = min(1.0, max(0.0, (b * e - c * d) / den))
        t = (b * s + e) / c
        if t < 0.0:
            t = 0.0
            s = min(1.0, max(0.0, -d / a))
        elif t > 1.0:
            t = 1.0
            s = min(1.0, max(0.0, (b - d) / a))
        ex = wx + s * ux - t * vx
        ey = wy + s * uy - t * vy
        ez = wz + s * uz - t * vz
        return ex * ex + ey * ey + ez * ez
    if den > 0.0:  # nearly parallel: the interior candidate is one more real pair of points
        wx, wy, wz = p0x - q0x, p0y - q0y, p0z - q0z
        d = ux * wx + uy * wy + uz * wz
        e = vx * wx + vy * wy + vz * wz
        s = (b * e - c * d) / den
        t = (a * e - b * d) / den
        best = np.inf
        if 0.0 < s < 1.0 and 0.0 < t < 1.0:
            ex = wx + s * ux - t * vx
            ey = wy + s * uy - t * vy
            ez = wz + s * uz - t * vz
            best = ex * ex + ey * ey + ez * ez
        return min(best, _seg_seg_boundary(p0x, p0y, p0z, ux, uy, uz, q0x, q0y, q0z, vx, vy, vz))
    return _seg_seg_boundary(p0x, p0y, p0z, ux, uy, uz, q0x, q0y, q0z, vx, vy, vz)


@njit(**_JIT)
def _seg_seg_boundary(p0x, p0y, p0z, ux, uy, uz, q0x, q0y, q0z, vx, vy, vz):
    """The smallest of the four point–segment distances (the boundary of the unit square)."""
    a = ux * ux + uy * uy + uz * uz
    c = vx * vx + vy * vy + vz * vz
    best = _pt_seg(p0x, p0y, p0z, q0x, q0y, q0z, vx, vy, vz, c)
    best = min(best, _pt_seg(p0x + ux, p0y + uy, p0z + uz, q0x, q0y, q0z, vx, vy, vz, c))
    best = min(best, _pt_seg(q0x, q0y, q0z, p0x, p0y, p0z, ux, uy, uz, a))
    return min(best, _pt_seg(q0x + vx, q0y + vy, q0z + vz, p0x, p0y, p0z, ux, uy, uz, a))


@njit(**_JIT)
def point_seg_dist2(p, a, b):
    """Squared distance from point ``p`` to segment ``[a, b]`` (3-vectors)."""
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    return _pt_seg(p[0], p[1], p[2], a[0], a[1], a[2], ux, uy, uz, ux * ux + uy * uy + uz * uz)


@njit(**_JIT)
def seg_seg_dist2(p0, p1, q0, q1):
    """Squared distance between segments ``[p0, p1]`` and ``[q0, q1]`` (3-vectors)."""
    return _seg_seg(
        p0[0],
        p0[1],
        p0[2],
        p1[0] - p0[0],
        p1[1] - p0[1],
        p1[2] - p0[2],
        q0[0],
        q0[1],
        q0[2],
        q1[0] - q0[0],
        q1[1] - q0[1],
        q1[2] - q0[2],
    )


@njit(**_JIT)
def _excess(y, h):
    """Signed excess of a coordinate over the slab |y| ≤ h (0 inside)."""
    if y > h:
        return y - h
    if y < -h:
        return y + h
    return 0.0


@njit(**_JIT)
def _box_g(y0, y1, y2, h0, h1, h2):
    g0 = max(0.0, abs(y0) - h0)
    g1 = max(0.0, abs(y1) - h1)
    g2 = max(0.0, abs(y2) - h2)
    return g0 * g0 + g1 * g1 + g2 * g2


@njit(**_JIT)
def _seg_box(p0x, p0y, p0z, ux, uy, uz, h0, h1, h2, cuts):
    """Squared distance from segment p0 + s u to the box |y_k| ≤ h_k (in the box's frame);
    ``cuts``: scratch of 8 floats."""
    # g is convex: when it does not decrease from an end point, that end point is the minimum
    e0 = _excess(p0x, h0)
    e1 = _excess(p0y, h1)
    e2 = _excess(p0z, h2)
    g0 = e0 * e0 + e1 * e1 + e2 * e2
    if g0 == 0.0 or e0 * ux + e1 * uy + e2 * uz >= 0.0:  # g'(0) = 2 Σ excess_k u_k
        return g0
    f0 = _excess(p0x + ux, h0)
    f1 = _excess(p0y + uy, h1)
    f2 = _excess(p0z + uz, h2)
    if f0 * ux + f1 * uy + f2 * uz <= 0.0:  # g'(1) ≤ 0
        return f0 * f0 + f1 * f1 + f2 * f2
    p = (p0x, p0y, p0z)
    u = (ux, uy, uz)
    h = (h0, h1, h2)
    # the slab test: does the segment enter the box? (then the distance is 0)
    lo, hi = 0.0, 1.0
    for k in range(3):
        if u[k] == 0.0:
            if abs(p[k]) > h[k]:
                lo, hi = 1.0, 0.0
                break
        else:
            a = (-h[k] - p[k]) / u[k]
            b = (h[k] - p[k]) / u[k]
            lo = max(lo, min(a, b))
            hi = min(hi, max(a, b))
            if lo > hi:
                break
    if lo <= hi:
        return 0.0
    cuts[0] = 0.0
    n = 1
    for k in range(3):
        if u[k] != 0.0:
            for sign in (-1.0, 1.0):
                s = (sign * h[k] - p[k]) / u[k]
                if 0.0 < s < 1.0:
                    cuts[n] = s
                    n += 1
    cuts[n] = 1.0
    n += 1
    for i in range(1, n):  # insertion sort, at most 8 entries
        x = cuts[i]
        j = i - 1
        while j >= 0 and cuts[j] > x:
            cuts[j + 1] = cuts[j]
            j -= 1
        cuts[j + 1] = x
    best = min(_box_g(p0x, p0y, p0z, h0, h1, h2), _box_g(p0x + ux, p0y + uy, p0z + uz, h0, h1, h2))
    for i in range(n - 1):
        lo, hi = cuts[i], cuts[i + 1]
        if hi <= lo:
            continue
        mid = 0.5 * (lo + hi)
        # on this piece each coordinate's excess is 0 or y_k − c_k with a fixed c_k = ±h_k
        A = 0.0
        B = 0.0
        for k in range(3):
            yk = p[k] + mid * u[k]
            if yk > h[k]:
                c = h[k]
            elif yk < -h[k]:
                c = -h[k]
            else:
                continue
            A += u[k] * u[k]
            B += (p[k] - c) * u[k]
        s = lo if A == 0.0 else min(hi, max(lo, -B / A))
        best = min(best, _box_g(p0x + s * ux, p0y + s * uy, p0z + s * uz, h0, h1, h2))
    return best


@njit(**_JIT)
def seg_box_dist2(p0, p1, half):
    """Squared distance from segment ``[p0, p1]`` to the box ``|y_k| ≤ half_k`` (box frame)."""
    u0, u1, u2 = p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]
    return _seg_box(p0[0], p0[1], p0[2], u0, u1, u2, half[0], half[1], half[2], np.empty(8))


@njit(**_JIT)
def _seg_tri(p0x, p0y, p0z, ux, uy, uz, tri):
    """Squared distance from segment p0 + s u to triangle ``tri`` (3 × 3 rows: vertices)."""
    v0x, v0y, v0z = tri[0, 0], tri[0, 1], tri[0, 2]
    e1x, e1y, e1z = tri[1, 0] - v0x, tri[1, 1] - v0y, tri[1, 2] - v0z
    e2x, e2y, e2z = tri[2, 0] - v0x, tri[2, 1] - v0y, tri[2, 2] - v0z
    best = _seg_seg(p0x, p0y, p0z, ux, uy, uz, v0x, v0y, v0z, e1x, e1y, e1z)
    best = min(best, _seg_seg(p0x, p0y, p0z, ux, uy, uz, v0x, v0y, v0z, e2x, e2y, e2z))
    best = min(
        best,
        _seg_seg(
            p0x,
            p0y,
            p0z,
            ux,
            uy,
            uz,
            tri[1, 0],
            tri[1, 1],
            tri[1, 2],
            e2x - e1x,
            e2y - e1y,
            e2z - e1z,
        ),
    )
    nx = e1y * e2z - e1z * e2y
    ny = e1z * e2x - e1x * e2z
    nz = e1x * e2y - e1y * e2x
    nn = nx * nx + ny * ny + nz * nz
    if nn == 0.0:  # a degenerate triangle is its edges
        return best
    d00 = e1x * e1x + e1y * e1y + e1z * e1z
    d01 = e1x * e2x + e1y * e2y + e1z * e2z
    d11 = e2x * e2x + e2y * e2y + e2z * e2z
    den = d00 * d11 - d01 * d01
    h0 = nx * (p0x - v0x) + ny * (p0y - v0y) + nz * (p0z - v0z)  # signed height · |n|
    h1 = h0 + nx * ux + ny * uy + nz * uz
    for end in range(3):
        if end < 2:  # an end point's projection onto the plane
            s = float(end)
            height = h0 if end == 0 else h1
        else:  # the segment's crossing of the plane
            if (h0 > 0.0 and h1 > 0.0) or (h0 < 0.0 and h1 < 0.0) or h0 == h1:
                continue
            s = h0 / (h0 - h1)
            height = 0.0
        qx = p0x + s * ux - height * nx / nn - v0x
        qy = p0y + s * uy - height * ny / nn - v0y
        qz = p0z + s * uz - height * nz / nn - v0z
        d20 = qx * e1x + qy * e1y + qz * e1z
        d21 = qx * e2x + qy * e2y + qz * e2z
        beta = (d11 * d20 - d01 * d21) / den
        gamma = (d00 * d21 - d01 * d20) / den
        if beta >= 0.0 and gamma >= 0.0 and beta + gamma <= 1.0:
            best = min(best, height * height / nn)
    return best


@njit(**_JIT)
def seg_tri_dist2(p0, p1, tri):
    """Squared distance from segment ``[p0, p1]`` to triangle ``tri`` (shape (3, 3))."""
    return _seg_tri(p0[0], p0[1], p0[2], p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2], tri)


@njit(**_JIT)
def _shape_dist2(p0x, p0y, p0z, ux, uy, uz, kind, box_half, box_T, tris, t0, t1, cuts):
    """Squared distance from a segment to one shape: a box (kind 0; ``box_T`` (3, 4) maps the
    segment's frame to the box's: y = R x + t) or the triangles ``tris[t0:t1]`` (kind 1)."""
    if kind == 0:
        q0 = box_T[0, 0] * p0x + box_T[0, 1] * p0y + box_T[0, 2] * p0z + box_T[0, 3]
        q1 = box_T[1, 0] * p0x + box_T[1, 1] * p0y + box_T[1, 2] * p0z + box_T[1, 3]
        q2 = box_T[2, 0] * p0x + box_T[2, 1] * p0y + box_T[2, 2] * p0z + box_T[2, 3]
        w0 = box_T[0, 0] * ux + box_T[0, 1] * uy + box_T[0, 2] * uz
        w1 = box_T[1, 0] * ux + box_T[1, 1] * uy + box_T[1, 2] * uz
        w2 = box_T[2, 0] * ux + box_T[2, 1] * uy + box_T[2, 2] * uz
        return _seg_box(q0, q1, q2, w0, w1, w2, box_half[0], box_half[1], box_half[2], cuts)
    best = np.inf
    for k in range(t0, t1):
        best = min(best, _seg_tri(p0x, p0y, p0z, ux, uy, uz, tris[k]))
        if best == 0.0:
            break
    return best


@njit(parallel=True, **_JIT)
def clearance_kernel(
    positions,
    rotations,
    anchors,
    attachments,
    radii,
    pair_i,
    pair_j,
    trim_attach,
    trim_anchor,
    exclusion,
    shape_kind,
    shape_in_platform,
    shape_half,
    shape_T,
    shape_t0,
    shape_t1,
    shape_ball,
    tris,
    tiny,
    clearance,
    elem_a,
    elem_b,
    valid,
):
    """Minimum clearance per pose (distance − radii) and the pair of elements attaining it.

    Parameters
    ----------
    positions : ndarray, shape (N, 3)
    rotations : ndarray, shape (N, 3, 3)
    anchors, attachments : ndarray, shape (m, 3)
        ``a_i`` in W, ``b_i`` in P.
    radii : ndarray, shape (m,)
    pair_i, pair_j : ndarray of int64, shape (K,)
        The cable pairs checked.
    trim_attach, trim_anchor : ndarray, shape (K,)
        Length cut from both cables of a pair at their common attachment / anchor end (0 where
        they share none): the neighbourhood of a shared end point is not checked.
    exclusion : ndarray, shape (m,)
        Length of cable i next to its attachment (against the platform) or its anchor
        (against an obstacle) that is not checked against that shape.
    shape_kind : ndarray of int64, shape (S,)
        0 a box, 1 triangles.
    shape_in_platform : ndarray of bool, shape (S,)
        True for the platform (given in P; cables checked beyond the attachment neighbourhood),
        False for an obstacle (in W; beyond the anchor neighbourhood).
    shape_half : ndarray, shape (S, 3)
        Box half extents.
    shape_T : ndarray, shape (S, 3, 4)
        Box: its frame from the shape's frame (P or W), ``y = R x + t``.
    shape_t0, shape_t1 : ndarray of int64, shape (S,)
        Triangle range of a mesh in ``tris``.
    shape_ball : ndarray, shape (S, 4)
        A ball holding an obstacle (centre in W, radius): a cable whose distance to the ball,
        less its radius, is no smaller than the best clearance so far cannot attain the minimum
        and is skipped (the clearance and the closest pair are those of the full check).
    tris : ndarray, shape (T, 3, 3)
    tiny : float
        A cable not longer than this is zero-length: the pose is invalid.
    clearance : ndarray, shape (N,), out
        ``+inf`` when nothing is checked.
    elem_a, elem_b : ndarray of int16, shape (N,), out
        Elements of the closest pair: cable i is i, shape k is m + k; -1 when none.
    valid : ndarray of bool, shape (N,), out
    """
    N = positions.shape[0]
    m = anchors.shape[0]
    K = pair_i.shape[0]
    S = shape_kind.shape[0]
    n_blocks = (N + _BLOCK - 1) // _BLOCK
    for blk in prange(n_blocks):
        # scratch once per block of poses: attachment points x_i = p + R b_i, unit directions
        # x_i → a_i and lengths, in W
        X = np.empty((m, 3))
        U = np.empty((m, 3))
        D = np.empty((m, 3))
        Lc = np.empty(m)
        cuts = np.empty(8)
        for n in range(blk * _BLOCK, min(N, (blk + 1) * _BLOCK)):
            _one_pose(n, positions, rotations, anchors, attachments, radii, pair_i, pair_j,
                      trim_attach, trim_anchor, exclusion, shape_kind, shape_in_platform,
                      shape_half, shape_T, shape_t0, shape_t1, shape_ball, tris, tiny,
                      clearance, elem_a, elem_b, valid, X, U, D, Lc, cuts, m, K, S)  # fmt: skip


@njit(**_JIT)
def _one_pose(n, positions, rotations, anchors, attachments, radii, pair_i, pair_j, trim_attach,
              trim_anchor, exclusion, shape_kind, shape_in_platform, shape_half, shape_T,
              shape_t0, shape_t1, shape_ball, tris, tiny, clearance, elem_a, elem_b, valid, X, U,
              D, Lc, cuts, m, K, S):  # fmt: skip
    """One pose of :func:`clearance_kernel` (scratch X, U, D, Lc, cuts from the caller)."""
    R = rotations[n]
    px, py, pz = positions[n, 0], positions[n, 1], positions[n, 2]
    ok = True
    for i in range(m):
        b0, b1, b2 = attachments[i, 0], attachments[i, 1], attachments[i, 2]
        X[i, 0] = px + R[0, 0] * b0 + R[0, 1] * b1 + R[0, 2] * b2
        X[i, 1] = py + R[1, 0] * b0 + R[1, 1] * b1 + R[1, 2] * b2
        X[i, 2] = pz + R[2, 0] * b0 + R[2, 1] * b1 + R[2, 2] * b2
        lx, ly, lz = anchors[i, 0] - X[i, 0], anchors[i, 1] - X[i, 1], anchors[i, 2] - X[i, 2]
        D[i, 0], D[i, 1], D[i, 2] = lx, ly, lz
        L = math.sqrt(lx * lx + ly * ly + lz * lz)
        Lc[i] = L
        if not L > tiny:
            ok = False
            U[i, 0] = U[i, 1] = U[i, 2] = 0.0
        else:
            U[i, 0], U[i, 1], U[i, 2] = lx / L, ly / L, lz / L
    best = np.inf
    ea = -1
    eb = -1
    for k in range(K):
        i, j = pair_i[k], pair_j[k]
        ti, ta = trim_attach[k], trim_anchor[k]
        if ti == 0.0 and ta == 0.0:  # no shared end: the whole cables
            d2 = _seg_seg(
                X[i, 0], X[i, 1], X[i, 2], D[i, 0], D[i, 1], D[i, 2],
                X[j, 0], X[j, 1], X[j, 2], D[j, 0], D[j, 1], D[j, 2],
            )  # fmt: skip
        else:
            li = Lc[i] - ti - ta
            lj = Lc[j] - ti - ta
            if li < 0.0 or lj < 0.0:
                continue  # a cable inside the excluded neighbourhoods of both its ends
            d2 = _seg_seg(
                X[i, 0] + ti * U[i, 0], X[i, 1] + ti * U[i, 1], X[i, 2] + ti * U[i, 2],
                li * U[i, 0], li * U[i, 1], li * U[i, 2],
                X[j, 0] + ti * U[j, 0], X[j, 1] + ti * U[j, 1], X[j, 2] + ti * U[j, 2],
                lj * U[j, 0], lj * U[j, 1], lj * U[j, 2],
            )  # fmt: skip
        reach = best + radii[i] + radii[j]  # a smaller clearance: sqrt(d2) < reach
        if reach > 0.0 and d2 < reach * reach:
            best, ea, eb = math.sqrt(d2) - radii[i] - radii[j], i, j
    for s in range(S):
        for i in range(m):
            keep = Lc[i] - exclusion[i]
            if keep <= 0.0:
                continue
            if shape_in_platform[s]:
                # the cable beyond its attachment neighbourhood, in P: y = Rᵀ(x − p)
                sx = X[i, 0] + exclusion[i] * U[i, 0] - px
                sy = X[i, 1] + exclusion[i] * U[i, 1] - py
                sz = X[i, 2] + exclusion[i] * U[i, 2] - pz
                q0 = R[0, 0] * sx + R[1, 0] * sy + R[2, 0] * sz
                q1 = R[0, 1] * sx + R[1, 1] * sy + R[2, 1] * sz
                q2 = R[0, 2] * sx + R[1, 2] * sy + R[2, 2] * sz
                wx, wy, wz = keep * U[i, 0], keep * U[i, 1], keep * U[i, 2]
                w0 = R[0, 0] * wx + R[1, 0] * wy + R[2, 0] * wz
                w1 = R[0, 1] * wx + R[1, 1] * wy + R[2, 1] * wz
                w2 = R[0, 2] * wx + R[1, 2] * wy + R[2, 2] * wz
            else:  # in W, from the attachment to the anchor's neighbourhood
                q0, q1, q2 = X[i, 0], X[i, 1], X[i, 2]
                w0, w1, w2 = keep * U[i, 0], keep * U[i, 1], keep * U[i, 2]
            if not shape_in_platform[s]:  # a cable starts at the platform: no use there
                ball = shape_ball[s]
                reach = best + radii[i] + ball[3]  # skip when |c, segment| ≥ reach
                if reach <= 0.0:
                    continue
                c2 = _pt_seg(ball[0], ball[1], ball[2], q0, q1, q2, w0, w1, w2,
                             w0 * w0 + w1 * w1 + w2 * w2)  # fmt: skip
                if c2 >= reach * reach:
                    continue
            d2 = _shape_dist2(
                q0,
                q1,
                q2,
                w0,
                w1,
                w2,
                shape_kind[s],
                shape_half[s],
                shape_T[s],
                tris,
                shape_t0[s],
                shape_t1[s],
                cuts,
            )
            c = math.sqrt(d2) - radii[i]
            if c < best:
                best, ea, eb = c, i, m + s
    clearance[n] = best
    elem_a[n] = ea
    elem_b[n] = eb
    valid[n] = ok


@njit(parallel=True, **_JIT)
def rotation_errors(R):
    """Per matrix of ``R`` (N, 3, 3): ``max(max|RᵀR − I|, |det R − 1|)`` (0 for a rotation)."""
    N = R.shape[0]
    out = np.empty(N)
    for n in prange(N):
        worst = 0.0
        for i in range(3):
            for k in range(3):
                dot = R[n, 0, i] * R[n, 0, k] + R[n, 1, i] * R[n, 1, k] + R[n, 2, i] * R[n, 2, k]
                worst = max(worst, abs(dot - (1.0 if i == k else 0.0)))
        det = (
            R[n, 0, 0] * (R[n, 1, 1] * R[n, 2, 2] - R[n, 1, 2] * R[n, 2, 1])
            - R[n, 0, 1] * (R[n, 1, 0] * R[n, 2, 2] - R[n, 1, 2] * R[n, 2, 0])
            + R[n, 0, 2] * (R[n, 1, 0] * R[n, 2, 1] - R[n, 1, 1] * R[n, 2, 0])
        )
        out[n] = max(worst, abs(det - 1.0))  # NaN propagates: not a rotation
    return out
