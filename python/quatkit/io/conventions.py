"""Named conventions: component order, Hamilton/JPL, direction, frame presets.

The pipeline's internal form is a Hamilton quaternion, w x y z, **body -> world** (it rotates a
vector given in body axes into world axes), with named world and body axes.

* ``jpl``: with the storage held fixed, a JPL quaternion's numbers are the conjugate of the Hamilton
  quaternion of the same rotation, so switching is a conjugation.
* ``world->body``: the inverse rotation, also a conjugation (so JPL + world->body is a no-op, as
  the research note says: "two flips cancel out").
* frames: ``WORLD/BODY`` presets, world ``ENU``, ``NED``, ``NWU``; body ``FLU``, ``FRD``, ``RDF``
  (camera: x right, y down, z forward). Changing them is a constant left and right product:
  ``q_out = q(W_out <- W_in) * q_in * q(B_in <- B_out)``.
"""

from __future__ import annotations

from typing import Optional, Tuple

import numpy as np

# columns: the frame's axes expressed in the reference axes (world: ENU, body: FLU)
WORLD = {
    "ENU": np.eye(3),
    "NED": np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),
    "NWU": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
}
BODY = {
    "FLU": np.eye(3),
    "FRD": np.diag([1.0, -1.0, -1.0]),
    "RDF": np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]),
}
CONVENTIONS = ("hamilton", "jpl")
DIRECTIONS = ("body->world", "world->body")


def parse_frame(s: Optional[str], option: str) -> Optional[Tuple[str, str]]:
    if s is None:
        return None
    parts = s.upper().replace("-", "/").split("/")
    if len(parts) != 2 or parts[0] not in WORLD or parts[1] not in BODY:
        raise ValueError(f"{option}: expected WORLD/BODY with WORLD in {sorted(WORLD)} and BODY in "
                         f"{sorted(BODY)}, e.g. NED/FRD or ENU/FLU; got {s!r}")
    return parts[0], parts[1]


def _mat_to_quat(m: np.ndarray) -> np.ndarray:
    """w x y z of an exact signed-permutation rotation matrix (numpy only, for the constants)."""
    tr = np.trace(m)
    cands = [
        np.array([1 + tr, m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]),
        np.array([m[2, 1] - m[1, 2], 1 + m[0, 0] - m[1, 1] - m[2, 2], m[0, 1] + m[1, 0], m[0, 2] + m[2, 0]]),
        np.array([m[0, 2] - m[2, 0], m[0, 1] + m[1, 0], 1 - m[0, 0] + m[1, 1] - m[2, 2], m[1, 2] + m[2, 1]]),
        np.array([m[1, 0] - m[0, 1], m[0, 2] + m[2, 0], m[1, 2] + m[2, 1], 1 - m[0, 0] - m[1, 1] + m[2, 2]]),
    ]
    k = int(np.argmax([1 + tr, 1 + m[0, 0] - m[1, 1] - m[2, 2], 1 - m[0, 0] + m[1, 1] - m[2, 2],
                       1 - m[0, 0] - m[1, 1] + m[2, 2]]))
    q = cands[k]
    q = q / np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of w x y z arrays (broadcasting; numpy, for constants times rows)."""
    aw, ax, ay, az = np.moveaxis(np.asarray(a, dtype=np.float64), -1, 0)
    bw, bx, by, bz = np.moveaxis(np.asarray(b, dtype=np.float64), -1, 0)
    return np.stack([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ], axis=-1)


class FrameChange:
    """q_out = qL * q * qR and p_out = ML p for a change of WORLD/BODY presets."""

    def __init__(self, src: Tuple[str, str], dst: Tuple[str, str]):
        self.src, self.dst = src, dst
        self.ML = WORLD[dst[0]].T @ WORLD[src[0]]
        MR = BODY[src[1]].T @ BODY[dst[1]]
        self.qL = _mat_to_quat(self.ML)
        self.qR = _mat_to_quat(MR)
        self.identity = src == dst

    def apply_q(self, q: np.ndarray) -> np.ndarray:
        if self.identity:
            return q
        return qmul(qmul(self.qL, q), self.qR)

    def apply_p(self, p: Optional[np.ndarray]) -> Optional[np.ndarray]:
        if p is None or self.identity:
            return p
        return p @ self.ML.T


def conjugate(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def to_internal(q: np.ndarray, convention: str, direction: str) -> np.ndarray:
    """Hamilton body->world from the stated convention and direction (w x y z storage)."""
    flips = (convention == "jpl") + (direction == "world->body")
    return conjugate(q) if flips % 2 else q


from_internal = to_internal  # the same involution
