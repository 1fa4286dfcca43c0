"""Curves (body.model.Curve, read by its fields) as tables of cubic pieces, evaluated as OpenSim
evaluates its functions.

A table is knots x_0 < ... < x_(n-1) and, for each interval k, coefficients (y, b, c, d) of
y + b t + c t^2 + d t^3 with t = x - x_k; before x_0 and after x_(n-1) the curve goes on straight
with its slope there. A SimmSpline's coefficients are OpenSim's (Forsythe, Malcolm and Moler's
cubic spline, its end conditions from third divided differences).
"""

from __future__ import annotations

import weakref

import numpy as np

TINY = 1e-7  # OpenSim's TINY_NUMBER: the least interval between knots
_TABLES: dict[int, tuple] = {}  # id of a (frozen) curve -> its table, while the curve lives


def _table_of(curve) -> tuple:
    """`table(curve)`, made once per curve (a curve is frozen)."""
    t = _TABLES.get(id(curve))
    if t is None:
        t = _TABLES[id(curve)] = table(curve)
        weakref.finalize(curve, _TABLES.pop, id(curve), None)
    return t


def table(curve) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(knots (n), coefficients (n-1, 4), slope before, slope after); not of a composite or a
    polynomial (which go on as themselves beyond any knots)."""
    if curve.type in ("composite", "polynomial"):
        raise ValueError(f"a {curve.type} curve has no table of cubic pieces")
    if curve.type == "constant":
        return np.array([0.0, 1.0]), np.array([[curve.value, 0.0, 0.0, 0.0]]), 0.0, 0.0
    if curve.type == "linear":
        return (
            np.array([0.0, 1.0]),
            np.array([[curve.intercept, curve.slope, 0.0, 0.0]]),
            curve.slope,
            curve.slope,
        )
    x, y = np.asarray(curve.x, dtype=float), np.asarray(curve.y, dtype=float)
    if curve.type == "piecewise_linear":
        b = np.diff(y) / np.maximum(np.diff(x), TINY)
        coefs = np.column_stack([y[:-1], b, np.zeros_like(b), np.zeros_like(b)])
        return x, coefs, float(b[0]), float(b[-1])
    b, c, d = simm_spline(x, y)
    return x, np.column_stack([y[:-1], b[:-1], c[:-1], d[:-1]]), float(b[0]), float(b[-1])


def simm_spline(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """OpenSim's SimmSpline coefficients b, c, d at every knot."""
    n = len(x)
    b, c, d = np.zeros(n), np.zeros(n), np.zeros(n)
    if n == 2:
        b[:] = (y[1] - y[0]) / max(TINY, x[1] - x[0])
        return b, c, d
    d[0] = max(TINY, x[1] - x[0])
    c[1] = (y[1] - y[0]) / d[0]
    for i in range(1, n - 1):  # the tridiagonal system: b its diagonal, d off it, c the right side
        d[i] = max(TINY, x[i + 1] - x[i])
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (y[i + 1] - y[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0], b[n - 1] = -d[0], -d[n - 2]
    c[0] = c[n - 1] = 0.0
    if n > 3:  # third derivatives at the ends from divided differences
        d31, d20 = max(TINY, x[3] - x[1]), max(TINY, x[2] - x[0])
        d1, d2 = max(TINY, x[n - 1] - x[n - 3]), max(TINY, x[n - 2] - x[n - 4])
        d30, d3 = max(TINY, x[3] - x[0]), max(TINY, x[n - 1] - x[n - 4])
        c[0] = (c[2] / d31 - c[1] / d20) * d[0] * d[0] / d30
        c[n - 1] = -(c[n - 2] / d1 - c[n - 3] / d2) * d[n - 2] * d[n - 2] / d3
    for i in range(1, n):  # forward elimination
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[n - 1] /= b[n - 1]
    for i in range(n - 2, -1, -1):  # back substitution
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[n - 1] = (y[n - 1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[n - 1])
    for i in range(n - 1):
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] *= 3.0
    c[n - 1] *= 3.0
    d[n - 1] = d[n - 2]
    return b, c, d


def evaluate(curve, x: float) -> tuple[float, float]:
    """The curve's value and slope at x (the reference the path kernel's C is checked against)."""
    if curve.type == "composite":
        y, dy = evaluate(curve.inner, x)
        z, dz = evaluate(curve.outer, y)
        return z, dz * dy
    if curve.type == "polynomial":
        c = np.asarray(curve.coefficients, dtype=float)
        return float(np.polyval(c, x)), float(np.polyval(np.polyder(c), x)) if len(c) > 1 else 0.0
    knots, coefs, before, after = _table_of(curve)
    if x < knots[0]:
        return float(coefs[0, 0] + (x - knots[0]) * before), float(before)
    if x > knots[-1]:
        y_end = np.polyval(coefs[-1, ::-1], knots[-1] - knots[-2])
        return float(y_end + (x - knots[-1]) * after), float(after)
    k = min(int(np.searchsorted(knots, x, side="right")) - 1, len(coefs) - 1)
    t = x - knots[k]
    y, b, c, d = coefs[k]
    return float(y + t * (b + t * (c + t * d))), float(b + t * (2 * c + 3 * t * d))
