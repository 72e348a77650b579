"""``quatkit.transform``: a drop-in for ``scipy.spatial.transform`` on the quatkit kernels.

Change ``from scipy.spatial.transform import Rotation`` to ``from quatkit.transform import
Rotation``: the classes (``Rotation``, ``Slerp``, ``RotationSpline``, ``RigidTransform``) take
the same arguments, give the same results (within a few ulps, more accurate at tiny angles and
gimbal lock) and raise the same exceptions with the same messages. Differences:

* float32 input stays float32 (scipy converts every numpy input to float64); mixing float32 with
  float64 gives float64. A float32 ``Rotation`` computes in float32 with the kernels' float32
  bounds (a few float32 eps), except the mean, align_vectors and Davenport angles, which work in
  float64 and round the result.
* Arrays of other libraries on the CPU (torch, JAX, array-api-strict: anything with
  ``__dlpack__``) are taken as DLPack views and the results are of the input's kind, float32
  kept, as scipy does under ``SCIPY_ARRAY_API=1`` (``quatkit._xp``); arrays on an accelerator
  are refused, naming the device.

Calls on one rotation take the compiled single-row path of each kernel (about a microsecond);
arrays go through the batch kernels (SIMD, all cores from 65536 rows). More accurate than scipy
where scipy loses digits: Euler angles within 1e-7 rad of gimbal lock (scipy's threshold zeroes
the third angle there; quat-core's is a few eps, so round trips stay within a few eps), and
``approx_equal`` of rotations a tiny angle apart (an exact relative angle, not the angle of a
rounded product).

It follows scipy 1.18's API. Method by method, 1.18 differs from 1.17 in:

* ``RigidTransform * Rotation`` and ``Rotation * RigidTransform``: the rotation is promoted to a
  transform of zero translation (1.17 raised ``TypeError``); the shapes broadcast as for two
  transforms.
* ``Rotation[...]`` and ``RigidTransform[...]`` subscript in annotations (``__class_getitem__``).
* ``approx_equal`` of two single rotations returns a numpy bool (1.17: an array of shape (1,));
  here it is the numpy bool of 1.18.
* ``Rotation.__getitem__`` is documented to take index arrays (1.17 took them too, as this
  module does).

Every other constructor, method, property and signature is the same in both.

scipy's own test files for these classes (``test_rotation.py``, ``test_rotation_groups.py``,
``test_rotation_spline.py``, ``test_rigid_transform.py``) run against this module in quatkit's
test suite with only their import changed: those of scipy 1.17 on the default Python, those of
scipy 1.18 on Python 3.12 (scipy 1.18 needs 3.12 or newer). Excluded are the five tests of
scipy's private code: ``test_cython_backend_selection`` (which of scipy's two internal backends
an object uses), ``test_normalize_dual_quaternion`` (a private helper of scipy's rigid
transforms) and ``test_angular_rate_to_rotvec_conversions``, ``test_angular_rate_nonlinear_term``
and ``test_create_block_3_diagonal_matrix`` (private helpers of scipy's spline).
"""

from .._xp import kinded_class
from ._rigid import RigidTransform
from ._rotation import Rotation
from ._slerp import Slerp
from ._spline import RotationSpline

for _cls in (Rotation, RigidTransform, Slerp, RotationSpline):
    kinded_class(_cls)

__all__ = ["RigidTransform", "Rotation", "RotationSpline", "Slerp"]
