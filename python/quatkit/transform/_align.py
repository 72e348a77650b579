"""``Rotation.align_vectors``: the rotation that best maps vectors ``b`` onto ``a`` (Wahba's
problem, minimising ``sum w_i |a_i - R b_i|^2``).

* Finite weights: Kabsch's SVD solution. With ``B = sum w_i a_i b_i^T = U S V^T``, ``R = U diag(1,
  1, d) V^T``, ``d = sign det(U V^T)``; the residual is ``sum w_i (|a_i|^2 + |b_i|^2) - 2 (s_1 +
  s_2 + d s_3)``, and the sensitivity matrix (the covariance of the rotation error, Markley 1988)
  is ``mean(w) (kappa I + B B^T) / zeta`` with ``zeta = (s_1 + s_2)(s_2 + s_3)(s_3 + s_1)`` and
  ``kappa = s_1 s_2 + s_2 s_3 + s_3 s_1``.
* One infinite weight (or a single pair): the primary pair is aligned exactly by the shortest arc,
  then the rotation about the primary vector that best aligns the others is added in closed form.

The matrix ``U diag(1, 1, d) V^T`` becomes a quaternion by quat-core's exact conversion.
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from .. import _quatkit as _rs
from . import _quat as qu


def _vectors(a: Any, b: Any) -> Tuple[np.ndarray, np.ndarray, np.dtype]:
    a0, b0 = qu.floats(a), qu.floats(b)
    dt = qu.common(a0, b0)
    a2, b2 = np.atleast_2d(a0).astype(qu.F64), np.atleast_2d(b0).astype(qu.F64)
    if a2.shape[-1] != 3:
        raise ValueError(f"Expected input `a` to have shape (3,) or (N, 3), got {a0.shape}")
    if b2.shape[-1] != 3:
        raise ValueError(f"Expected input `b` to have shape (3,) or (N, 3), got {b0.shape}")
    if a2.shape != b2.shape:
        raise ValueError(
            "Expected inputs `a` and `b` to have same shapes, got "
            f"{a0.shape} and {b0.shape} respectively."
        )
    if a2.ndim > 2:
        raise ValueError(
            "Expected inputs `a` and `b` to have shape (3,) or (N, 3), got "
            f"{a0.shape} and {b0.shape} respectively."
        )
    return a2, b2, dt


def _weights(weights: Any, n: int) -> np.ndarray:
    if weights is None:
        return np.ones(n)
    w = np.asarray(weights, dtype=qu.F64)
    if w.ndim != 1:
        raise ValueError(f"Expected `weights` to be 1 dimensional, got shape {w.shape}.")
    if n > 1 and w.shape[0] != n:
        raise ValueError(
            "Expected `weights` to have number of values equal to number of input vectors, "
            f"got {w.shape[0]} values and {n} vectors."
        )
    if np.any(w < 0):
        raise ValueError("`weights` may not contain negative values")
    return w


def _matrix_quat(m: np.ndarray) -> np.ndarray:
    out = np.empty(4)
    _rs.matrix_to_quat(np.ascontiguousarray(m), out, qu.ORDER, "checked", np.inf)
    return out


def _kabsch(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> Tuple[np.ndarray, float, np.ndarray]:
    big_b = (w[:, None] * a).T @ b
    u, s, vh = np.linalg.svd(big_b)
    if np.linalg.det(u @ vh) < 0:
        s = s.copy()
        s[-1] = -s[-1]
        u = u.copy()
        u[:, -1] = -u[:, -1]
    ssd = np.sum(w * np.sum(a * a + b * b, axis=-1)) - 2.0 * np.sum(s)
    rssd = float(np.sqrt(max(ssd, 0.0)))
    zeta = (s[0] + s[1]) * (s[1] + s[2]) * (s[2] + s[0])
    kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        sens = np.mean(w) / zeta * (kappa * np.eye(3) + big_b @ big_b.T)
    return _matrix_quat(u @ vh), rssd, sens


def _shortest_arc(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The smallest rotation taking the unit ``b`` to the unit ``a``. ``[b x a, 1 + b.a]``
    normalised is well conditioned while ``b.a >= 0``; otherwise ``b`` is first turned by pi
    about an axis perpendicular to it, which leaves the arc from ``-b``."""
    if np.dot(a, b) >= 0:
        q = np.append(np.cross(b, a), 1.0 + np.dot(a, b))
        return q / np.linalg.norm(q)
    k = int(np.argmin(np.abs(b)))
    perp = np.cross(b, np.eye(3)[k])
    flip = qu.about(perp, np.pi)
    return qu.compose(_shortest_arc(-b, a), flip)


def _primary(a: np.ndarray, b: np.ndarray, w: np.ndarray, k: int) -> Tuple[np.ndarray, float]:
    na, nb = np.linalg.norm(a[k]), np.linalg.norm(b[k])
    if na == 0 or nb == 0:
        raise ValueError("Cannot align zero length primary vectors")
    a_pri = a[k] / na
    q = _shortest_arc(b[k] / nb, a_pri)
    rest = np.arange(len(a)) != k
    if np.any(rest):
        c = qu.rotate(q, b[rest], (int(rest.sum()),))
        a_sec, w_sec = a[rest], w[rest]
        sin_t = np.cross(c, a_sec) @ a_pri
        cos_t = np.sum(c * a_sec, axis=-1) - (c @ a_pri) * (a_sec @ a_pri)
        phi = np.arctan2(np.sum(w_sec * sin_t), np.sum(w_sec * cos_t))
        q = qu.compose(qu.about(a_pri, phi), q)
    # The exactly aligned pair has no residual; a single finite pair keeps its weight.
    w_res = w.copy()
    if len(a) > 1 or np.isinf(w[k]):
        w_res[k] = 0.0
    est = qu.rotate(q, b, (len(b),))
    return q, float(np.sqrt(np.sum(w_res * np.sum((a - est) ** 2, axis=-1))))


def align_vectors(
    a: Any, b: Any, weights: Any, return_sensitivity: bool
) -> Tuple[np.ndarray, Any, Any]:
    """(quaternion, rssd, sensitivity or None) in the inputs' common dtype."""
    a2, b2, dt = _vectors(a, b)
    n = a2.shape[0]
    w = _weights(weights, n)
    is_inf = np.array([True]) if n == 1 else np.isinf(w)
    n_inf = int(is_inf.sum())
    if n_inf > 1:
        raise ValueError("Only one infinite weight is allowed")
    if n_inf == 1 and return_sensitivity:
        raise ValueError(
            "Cannot return sensitivity matrix with an infinite weight or one vector pair"
        )
    if n_inf == 1:
        q, rssd = _primary(a2, b2, w, int(np.argmax(is_inf)))
        sens = None
    else:
        q, rssd, sens = _kabsch(a2, b2, w)
    if np.any(np.isnan(w)):
        q = np.full(4, np.nan)
    out_sens = None if not return_sensitivity else sens.astype(dt)
    return q.astype(dt), dt.type(rssd), out_sens
