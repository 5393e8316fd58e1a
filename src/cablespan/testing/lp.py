"""The independent LP truth that the tests and scripts compare against (HiGHS, scipy.optimize).

A structure/grasp matrix W (n, m) positively spans R^n iff rank W = n and {W t = 0, t ≥ 1} is
feasible (scale any positive null vector until its smallest entry is 1). Needs scipy (the ``dev``
extra); nothing in cablespan itself imports this module.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

__all__ = ["lp_closed", "lp_feasible", "separation_depth", "tension_factor"]


def lp_closed(W: np.ndarray) -> bool:
    """Closure by HiGHS: rank n and {W t = 0, t ≥ 1} feasible."""
    n, m = W.shape
    if np.linalg.matrix_rank(W) < n:
        return False
    res = linprog(np.zeros(m), A_eq=W, b_eq=np.zeros(n), bounds=(1, None), method="highs")
    if res.status not in (0, 2):  # solved or proven infeasible, nothing else
        raise RuntimeError(f"HiGHS: {res.message}")
    return res.status == 0


def tension_factor(W: np.ndarray) -> float:
    """max over t with W t = 0, 0 ≤ t ≤ 1 of min t_i (HiGHS); 0 when there is none."""
    n, m = W.shape
    c = np.zeros(m + 1)
    c[-1] = -1.0  # maximise s
    A_ub = np.hstack([-np.eye(m), np.ones((m, 1))])  # s − t_i ≤ 0
    A_eq = np.hstack([W, np.zeros((n, 1))])
    bounds = [(0.0, 1.0)] * m + [(0.0, 1.0)]
    res = linprog(
        c, A_ub=A_ub, b_ub=np.zeros(m), A_eq=A_eq, b_eq=np.zeros(n), bounds=bounds, method="highs"
    )
    return float(-res.fun) if res.status == 0 else 0.0


def separation_depth(W: np.ndarray) -> float:
    """max over |c|_∞ ≤ 1 of min_i w_i·c (HiGHS), clipped at 0: > 0 proves W is not closed."""
    n, m = W.shape
    c = np.zeros(n + 1)
    c[-1] = -1.0  # maximise δ
    A_ub = np.hstack([-W.T, np.ones((m, 1))])  # δ − w_iᵀc ≤ 0
    bounds = [(-1.0, 1.0)] * n + [(0.0, 10.0)]
    res = linprog(c, A_ub=A_ub, b_ub=np.zeros(m), bounds=bounds, method="highs")
    return float(-res.fun) if res.status == 0 else 0.0


def lp_feasible(W: np.ndarray, lo: np.ndarray, hi: np.ndarray, w_e: np.ndarray) -> bool:
    """Wrench feasibility by HiGHS: is there t with lo ≤ t ≤ hi and W t = −w_e?"""
    box = list(zip(lo, hi, strict=True))
    res = linprog(np.zeros(W.shape[1]), A_eq=W, b_eq=-np.asarray(w_e), bounds=box, method="highs")
    if res.status not in (0, 2):  # solved or proven infeasible, nothing else
        raise RuntimeError(f"HiGHS: {res.message}")
    return res.status == 0
