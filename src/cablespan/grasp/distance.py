"""The cone distance from one target to ``co W`` of a grasp, compiled: the seed's §III
iteration on the support mapping of :mod:`cablespan.grasp.support`, with its stop codes.

(Compiled with :data:`cablespan.grasp.support.JIT`, whose ``sources`` key numba's cache on
every grasp kernel file: :mod:`~cablespan.grasp.support` says why.)
"""

from __future__ import annotations

from ..jit import njit
from .steps import (
    add_generator,
    evaluate,
    orthogonality_defect,
    refine,
    refresh,
    rounding_floor,
    subproblem,
    vec_norm,
)
from .support import JIT, separation, support

__all__ = [
    "CAP",
    "CERTIFIED",
    "INTERIOR",
    "ORIGIN",
    "PASSED",
    "POLAR",
    "SEPARATED",
    "STALLED",
    "TOLERANCE",
    "UNPROVEN",
    "target_distance",
]

# Stop codes per target (the reference's ``status``).
(
    TOLERANCE, INTERIOR, POLAR, ORIGIN, STALLED, CAP, CERTIFIED, PASSED, SEPARATED,
    UNPROVEN,
) = range(10)  # fmt: skip


@njit(**JIT)
def target_distance(
    kinds, GT, mus, mss, b, prm, cap, cut, half, below, probe, C, M, P, QA, ws, keys
):
    """Seed §III distance from ``b`` to ``co W``; returns ``(distance, iterations, status)``.

    Mirrors :func:`cablespan.cone.cone_distance` for a support-mapping set, step for step (the
    state's distance, floor and defect are computed once per state and reused). ``C``, ``P``
    (n + 2, n), ``M`` (n + 2, n + 2), ``QA`` (n, n + 2), ``ws`` (10, n + 2) and ``keys`` (n + 2)
    are scratch space.

    ``cut`` adds a certificate for the early exit: when ``h_W(r) ≤ 0`` the cone lies in the
    half-space ``{x : r·x ≤ 0}``, so ``d(b, co W) ≥ r̂·b``; once that is at least ``half`` (above
    the decision level ρ/2) the iteration stops (status ``"certified"``, the distance reported is
    the best upper bound so far). (A circular cone ``{x : r̂·x ≤ η|x|}`` with η > 0 is not convex
    and gives no such bound.)

    ``below`` (the margin cut; 0 disables it) stops the iteration as soon as the reported distance
    ``|b − A_k c⁺|``, an upper bound of ``d(b, co W)``, is below it (status ``"passed"``): the
    distance the full iteration reports is the smallest of these bounds, so it is below too.

    ``probe`` (> 0 enables it: the scale of :func:`separation`; the verdict-only mode, always
    set with ``cut``) tries, before each step, whether ``W`` lies strictly on one side of a
    hyperplane (status ``"separated"``): then ``co W ≠ R^n`` and the system is not closed,
    whatever the distance of ``b`` (reported as the best upper bound so far). ``ws`` needs 12
    rows then. In this mode every certificate must clear its rounding: the half-space test and
    the polar start need ``h_W < −γ n u |r| scale``, and a tolerance stop reached only through
    the state's defect (``h > τ|r| + floor``: the bound ``d_k − (τ + defect/|r|)‖c*‖₁ ≤ d`` is
    then too weak to be a proof) is reported as ``"unproven"`` with the same distance, which the
    simplex test uses as the reference does and the one-query test refuses.
    """
    n = b.shape[0]
    r = ws[0]
    a = ws[1]
    tmp = ws[2]
    c = ws[3]
    Atb = ws[4]
    x = ws[5]
    v = ws[6]
    w = ws[7]
    ap = ws[8]
    qb = ws[9]
    bnorm = vec_norm(b, n)
    if bnorm == 0.0:
        return 0.0, 0, ORIGIN
    for d in range(n):
        r[d] = b[d]
    k = 0
    h, hraw = support(kinds, GT, mus, mss, b, n, a)
    if h <= 0.0:
        if probe > 0.0 and not hraw < -prm[1] * n * bnorm * probe:
            return bnorm, 0, UNPROVEN  # h_W(b) ≤ 0 only within its rounding
        return bnorm, 0, POLAR
    iterations = 0
    best = bnorm
    dist = bnorm
    floor = rounding_floor(k, n, bnorm, c, prm)
    rnorm = bnorm
    defect = 0.0
    while True:
        if dist < best:
            best = dist
        if dist <= floor:
            return 0.0, iterations, INTERIOR
        if dist < below:
            return best, iterations, PASSED
        if h <= prm[0] * rnorm + max(floor, defect):
            if probe > 0.0 and h > prm[0] * rnorm + floor:
                return best, iterations, UNPROVEN  # reached through the state's defect only
            return best, iterations, TOLERANCE
        if iterations >= cap:
            return best, iterations, CAP
        if probe > 0.0 and k > 0:
            tilt = 4.0 * h / rnorm
            if tilt < 0.5 and separation(
                kinds, GT, mus, mss, b, r, n, tilt, probe, ws[10], ws[11], prm
            ):
                return best, iterations, SEPARATED
        if cut and rnorm > 0.0 and hraw < -prm[1] * n * rnorm * probe:
            # h_W(r) ≤ 0: co W lies in the half-space {x : r·x ≤ 0}, so d(b, co W) ≥ r̂·b
            ub = 0.0
            for d in range(n):
                ub += r[d] * b[d]
            if ub / rnorm >= half:
                return best, iterations, CERTIFIED
        for j in range(k):  # the pool A_{k+1}: the active generators, then the new one
            for d in range(n):
                P[j, d] = C[j, d]
            keys[j] = j
            x[j] = c[j]
        for d in range(n):
            P[k, d] = a[d]
        x[k] = 0.0
        npool = k + 1
        if not add_generator(C, k, n, a, b, r, M, Atb, c, keys, k, v, w, ap, prm):
            return best, iterations, STALLED
        k += 1
        k = subproblem(C, k, n, b, bnorm, r, M, Atb, c, keys, x, P, npool, v, w, ap, prm, QA, qb)
        refine(C, k, n, b, r, M, c, v)
        defect = orthogonality_defect(C, k, n, r)
        rnorm = vec_norm(r, n)
        floor = rounding_floor(k, n, bnorm, c, prm)
        if defect > prm[0] * rnorm + floor:
            refresh(C, k, n, b, r, M, c, QA, qb)
            neg = False
            for j in range(k):
                if c[j] < 0.0:
                    neg = True
            if neg:
                for j in range(k):
                    x[j] = max(c[j], 0.0)
                k = subproblem(
                    C, k, n, b, bnorm, r, M, Atb, c, keys, x, P, npool, v, w, ap, prm, QA, qb
                )
            defect = orthogonality_defect(C, k, n, r)
            rnorm = vec_norm(r, n)
            floor = rounding_floor(k, n, bnorm, c, prm)
        iterations += 1
        h, hraw = support(kinds, GT, mus, mss, r, n, a)
        dnew = evaluate(C, k, n, b, c, tmp)
        if dnew >= dist and not dnew <= floor:
            return best, iterations, STALLED
        dist = dnew
