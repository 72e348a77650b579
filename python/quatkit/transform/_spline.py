"""``RotationSpline``: a rotation curve through key rotations with continuous angular rate and
angular acceleration (scipy's ``RotationSpline``).

On ``[t_i, t_i+1]``, ``R(t) = R_i exp(r(tau))`` with ``tau = t - t_i`` and the cubic
``r(tau) = a tau^3 + b tau^2 + w_i tau`` in rotation vectors, which meets ``r(dt_i) = theta_i``
(the rotation vector of ``R_i^-1 R_i+1``) with ``r'(dt_i) = A(theta_i) w_i+1``. Here ``w_i`` is
the (body) angular rate at the knot, and ``A(r)`` maps angular rates to rotation-vector rates,
the inverse of the right Jacobian ``J(r) = I - k1 [r]x + k2 [r]x^2`` (``k1 = (1 - cos t) / t^2``,
``k2 = (t - sin t) / t^3``, ``t = |r|``). The knot rates make the angular acceleration
``J(r) r'' + n(r, r')`` continuous at the inner keys: a block-tridiagonal linear system in the
``w_i`` once the small nonlinear term ``n`` is fixed. It is factorised once (block cyclic
reduction) and solved again with ``n`` from the last rates, as scipy iterates (at most 10
solves, until no rate moves by 1e-9 of itself), so the curve is scipy's to rounding. The end
rates are the mean rates of the end intervals (scipy's boundary condition). Before the first and
after the last key the end cubics continue.
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from . import _quat as qu
from ._rotation import Rotation

_SMALL = 1e-4


def _skew(v: np.ndarray) -> np.ndarray:
    s = np.zeros(v.shape + (3,))
    s[..., 0, 1], s[..., 0, 2], s[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    s[..., 1, 0], s[..., 2, 0], s[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return s


def _series(t: np.ndarray, exact, small) -> np.ndarray:
    """``exact(t)``, or its Taylor series ``small(t)`` below ``_SMALL`` (no 0/0)."""
    big = t > _SMALL
    safe = np.where(big, t, 1.0)
    return np.where(big, exact(safe), small(t))


def _k12(t: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    k1 = _series(t, lambda t: (1 - np.cos(t)) / t**2, lambda t: 0.5 - t**2 / 24)
    k2 = _series(t, lambda t: (t - np.sin(t)) / t**3, lambda t: 1 / 6 - t**2 / 120)
    return k1, k2


def _jacobian(r: np.ndarray) -> np.ndarray:
    """``J(r)``: rotation-vector rates to body angular rates."""
    k1, k2 = _k12(np.linalg.norm(r, axis=-1))
    s = _skew(r)
    return np.eye(3) - k1[..., None, None] * s + k2[..., None, None] * (s @ s)


def _jacobian_inv(r: np.ndarray) -> np.ndarray:
    """``A(r) = J(r)^-1 = I + [r]x / 2 + k [r]x^2``, ``k = (1 - (t / 2) cot(t / 2)) / t^2``."""
    k = _series(
        np.linalg.norm(r, axis=-1),
        lambda t: (1 - 0.5 * t / np.tan(0.5 * t)) / t**2,
        lambda t: 1 / 12 + t**2 / 720,
    )
    s = _skew(r)
    return np.eye(3) + 0.5 * s + k[..., None, None] * (s @ s)


def _nonlinear(r: np.ndarray, rd: np.ndarray) -> np.ndarray:
    """``n(r, r') = (dJ/dt) r'``: with ``d = r . r'`` and ``c = r x r'``, it is ``-k3 d c + k4 d
    (r x c) + k2 (r' x c)``, where ``k3 = k1'(t) / t`` and ``k4 = k2'(t) / t``."""
    t = np.linalg.norm(r, axis=-1)
    _, k2 = _k12(t)
    k3 = _series(
        t,
        lambda t: (t * np.sin(t) - 2 * (1 - np.cos(t))) / t**4,
        lambda t: -1 / 12 + t**2 / 180,
    )
    k4 = _series(
        t,
        lambda t: ((1 - np.cos(t)) * t - 3 * (t - np.sin(t))) / t**5,
        lambda t: -1 / 60 + t**2 / 1260,
    )
    d = np.einsum("...i,...i->...", r, rd)[..., None]
    c = np.cross(r, rd)
    return (
        -k3[..., None] * d * c
        + k4[..., None] * d * np.cross(r, c)
        + k2[..., None] * np.cross(rd, c)
    )


def _shifted(a: np.ndarray) -> np.ndarray:
    """``a`` moved one place on, a zero block first: row ``k`` is ``a[k - 1]``."""
    return np.concatenate([np.zeros_like(a[:1]), a[:-1]])


def _mv(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("nij,nj->ni", m, v)


class _BlockTridiagonal:
    """``low[i] x[i-1] + diag[i] x[i] + up[i] x[i+1] = rhs[i]`` (3x3 blocks; ``low[0]`` and
    ``up[-1]`` ignored), factorised once by block cyclic reduction and solved for any number of
    right-hand sides. Each level eliminates the odd unknowns through their neighbours'
    equations, which leaves a system of half the size in the even ones; the odd ones follow from
    them. log2(n) levels of batched 3x3 products; stable for this block diagonally dominant
    system."""

    def __init__(self, low: np.ndarray, diag: np.ndarray, up: np.ndarray):
        self.n = n = len(diag)
        if n == 1:
            self.inv0 = np.linalg.inv(diag[0])
            return
        low, up = low.copy(), up.copy()
        low[0] = 0.0
        up[-1] = 0.0
        if n % 2:
            # An uncoupled extra unknown makes every even unknown have an odd one after it.
            pad = np.zeros((1, 3, 3))
            low, up = np.concatenate([low, pad]), np.concatenate([up, pad])
            diag = np.concatenate([diag, np.eye(3)[None]])
        self.low_od, self.up_od = low[1::2], up[1::2]
        self.inv = np.linalg.inv(diag[1::2])
        # Even row k meets odd row k - 1 (through a) and odd row k (through c).
        self.a = low[0::2] @ _shifted(self.inv)
        self.c = up[0::2] @ self.inv
        self.child = _BlockTridiagonal(
            -self.a @ _shifted(self.low_od),
            diag[0::2] - self.a @ _shifted(self.up_od) - self.c @ self.low_od,
            -self.c @ self.up_od,
        )

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        if self.n == 1:
            return (self.inv0 @ rhs[0])[None]
        if self.n % 2:
            rhs = np.concatenate([rhs, np.zeros((1, 3))])
        r_ev, r_od = rhs[0::2], rhs[1::2]
        x_ev = self.child.solve(r_ev - _mv(self.a, _shifted(r_od)) - _mv(self.c, r_od))
        after = np.concatenate([x_ev[1:], np.zeros((1, 3))])
        x_od = _mv(self.inv, r_od - _mv(self.low_od, x_ev) - _mv(self.up_od, after))
        x = np.empty((len(rhs), 3))
        x[0::2], x[1::2] = x_ev, x_od
        return x[: self.n]


def _knot_rates(dt: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """The angular rates at the knots (see the module text), iterated on the nonlinear term."""
    n = len(dt) + 1
    a_inv = _jacobian_inv(theta)
    jac = _jacobian(theta)
    rate = np.concatenate([theta[:1] / dt[0], theta / dt[:, None]])
    eye = np.eye(3)
    low, diag, up = np.zeros((n, 3, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    # The end rates are clamped to the end intervals' mean rates (scipy's choice).
    diag[0] = diag[-1] = eye
    # Row i (1..n-2): the accelerations at the end of interval i-1 and the start of interval i.
    inv = 1 / dt[:, None, None]
    low[1:-1] = 2 * inv[:-1] * jac[:-1]
    diag[1:-1] = 4 * (inv[:-1] + inv[1:]) * eye
    up[1:-1] = 2 * inv[1:] * a_inv[1:]
    base = np.zeros((n, 3))
    base[0], base[-1] = rate[0], rate[-1]
    base[1:-1] = 6 * (theta[:-1] / dt[:-1, None] ** 2 + theta[1:] / dt[1:, None] ** 2)
    system = _BlockTridiagonal(low, diag, up)
    # scipy's iteration: from the mean rates of the intervals ending at each knot, at most 10
    # solves, stopping when every rate moved less than 1e-9 (1 + |rate|).
    for _ in range(10):
        rd_end = np.einsum("nij,nj->ni", a_inv, rate[1:])
        rhs = base.copy()
        rhs[1:-1] -= _nonlinear(theta[:-1], rd_end[:-1])
        new = system.solve(rhs)
        done = np.all(np.abs(new - rate) < 1e-9 * (1 + np.abs(new)))
        rate = new
        if done:
            break
    return rate


def _relative(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``p^-1 q`` by the plain product formula, which is exactly the identity for equal keys
    (a fused multiply-add product leaves a rounding residue there, and a constant attitude
    would get a rate of 1e-17)."""
    pv, pw, qv, qw = p[:, :3], p[:, 3:], q[:, :3], q[:, 3:]
    v = pw * qv - qw * pv - np.cross(pv, qv)
    w = pw * qw + np.sum(pv * qv, axis=-1, keepdims=True)
    return np.concatenate([v, w], axis=-1)


class RotationSpline:
    """Interpolate key ``rotations`` at strictly increasing ``times`` with continuous angular
    rate and acceleration; ``spline(t)`` gives rotations, ``spline(t, 1)`` angular rates and
    ``spline(t, 2)`` angular accelerations.

    >>> import numpy as np
    >>> from quatkit.transform import Rotation as R, RotationSpline
    >>> keys = R.from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]])
    >>> spline = RotationSpline([0.0, 1.0, 2.0], keys)
    >>> np.round(spline([0.5, 1.5]).as_rotvec()[:, 2], 12), np.round(spline(1.0, 1), 12) + 0.0
    (array([0.5, 1.5]), array([0., 0., 1.]))
    """

    def __init__(self, times: Any, rotations: Rotation):
        if rotations.single:
            raise ValueError("`rotations` must be a sequence of rotations.")
        if rotations._quat.ndim > 2:
            raise ValueError("Rotations with more than 1 leading dimension are not supported.")
        if len(rotations) == 1:
            raise ValueError("`rotations` must contain at least 2 rotations.")
        t = np.asarray(times, dtype=qu.F64)
        if t.ndim != 1:
            raise ValueError("`times` must be 1-dimensional.")
        if len(t) != len(rotations):
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {len(rotations)} rotations and {len(t)} timestamps."
            )
        dt = np.diff(t)
        if np.any(dt <= 0):
            raise ValueError("Values in `times` must be in a strictly increasing order.")
        q = rotations._quat.astype(qu.F64)
        theta = qu.to_rotvec(_relative(q[:-1], q[1:]))
        rate = theta / dt[:, None] if len(t) == 2 else None
        w = np.concatenate([rate, rate[-1:]]) if rate is not None else _knot_rates(dt, theta)
        w0 = w[:-1]
        d = np.einsum("nij,nj->ni", _jacobian_inv(theta), w[1:])
        h = dt[:, None]
        self._a = (w0 + d) / h**2 - 2 * theta / h**3
        self._b = (3 * theta - (2 * w0 + d) * h) / h**2
        self._c = w0
        self.times = t
        self.rotations = rotations
        self._keys = q

    def __call__(self, times: Any, order: int = 0) -> Any:
        if order not in (0, 1, 2):
            raise ValueError("`order` must be 0, 1 or 2.")
        t = np.asarray(times, dtype=qu.F64)
        if t.ndim > 1:
            raise ValueError("`times` must be at most 1-dimensional.")
        flat = np.atleast_1d(t)
        i = np.clip(np.searchsorted(self.times, flat, side="right") - 1, 0, len(self.times) - 2)
        tau = (flat - self.times[i])[:, None]
        a, b, c = self._a[i], self._b[i], self._c[i]
        r = ((a * tau + b) * tau + c) * tau
        if order == 0:
            res: Any = Rotation._raw(qu.compose(self._keys[i], qu.from_rotvec(r)))
            return res[0] if t.ndim == 0 else res
        rd = (3 * a * tau + 2 * b) * tau + c
        jac = _jacobian(r)
        if order == 1:
            out = np.einsum("nij,nj->ni", jac, rd)
        else:
            rdd = 6 * a * tau + 2 * b
            out = np.einsum("nij,nj->ni", jac, rdd) + _nonlinear(r, rd)
        return out[0] if t.ndim == 0 else out
