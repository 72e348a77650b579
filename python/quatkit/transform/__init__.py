"""``quatkit.transform``: a drop-in for ``scipy.spatial.transform`` on the quatkit kernels.

Change ``from scipy.spatial.transform import Rotation`` to ``from quatkit.transform import
Rotation``: the classes (``Rotation``, ``Slerp``, ``RotationSpline``, ``RigidTransform``) take
the same arguments, give the same results (within a few ulps, more accurate at tiny angles and
gimbal lock) and raise the same exceptions with the same messages. Differences:

* float32 input stays float32 (scipy converts every numpy input to float64); mixing float32 with
  float64 gives float64.
* Only numpy arrays: no other array-API namespaces (torch, jax, cupy).
"""

from ._rigid import RigidTransform
from ._rotation import Rotation
from ._slerp import Slerp
from ._spline import RotationSpline

__all__ = ["RigidTransform", "Rotation", "RotationSpline", "Slerp"]
