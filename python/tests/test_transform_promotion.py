"""scipy 1.18's additions to ``RigidTransform`` and ``Rotation``, checked on every scipy: a
``Rotation`` in a product with a ``RigidTransform`` is promoted to a transform of zero translation
(either side), and both classes take a subscript in annotations. scipy 1.18's own tests check the
same on the Python that has it; these keep the behaviour tested where scipy 1.17 is installed."""

import numpy as np
import pytest
from scipy.spatial.transform import RigidTransform as SciRigid
from scipy.spatial.transform import Rotation as SciRot

from quatkit.transform import RigidTransform, Rotation


def _pair(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(5, 4))
    t = rng.normal(size=(5, 3))
    return q, t


@pytest.mark.parametrize("single", [True, False])
def test_rigid_times_rotation_is_promoted(single):
    q, t = _pair(1)
    if single:
        q, t = q[0], t[0]
    tf, r = RigidTransform.from_translation(t), Rotation.from_quat(q)
    ref = SciRigid.from_translation(t) * SciRigid.from_rotation(SciRot.from_quat(q))
    got = tf * r
    assert isinstance(got, RigidTransform) and got.single == single
    np.testing.assert_allclose(got.as_matrix(), ref.as_matrix(), atol=1e-14)


@pytest.mark.parametrize("single", [True, False])
def test_rotation_times_rigid_is_promoted(single):
    q, t = _pair(2)
    if single:
        q, t = q[0], t[0]
    tf, r = RigidTransform.from_translation(t), Rotation.from_quat(q)
    ref = SciRigid.from_rotation(SciRot.from_quat(q)) * SciRigid.from_translation(t)
    got = r * tf
    assert isinstance(got, RigidTransform)
    np.testing.assert_allclose(got.as_matrix(), ref.as_matrix(), atol=1e-14)
    # The rotation applies second: the translation turns with it.
    np.testing.assert_allclose(got.translation, r.apply(t), atol=1e-14)


def test_promotion_broadcasts_and_rejects_mismatch():
    q, t = _pair(3)
    tf = RigidTransform.from_translation(t[:, None, :])  # shape (5, 1)
    r = Rotation.from_quat(q[:4])  # shape (4,)
    assert (tf * r).shape == (5, 4)
    with pytest.raises(ValueError, match="broadcast"):
        RigidTransform.from_translation(t[:3]) * Rotation.from_quat(q[:4])


def test_other_operands_still_refused():
    tf = RigidTransform.identity()
    with pytest.raises(TypeError):
        tf * 2.0
    with pytest.raises(TypeError):
        [1.0, 0.0, 0.0] * tf


def test_subscript_in_annotations():
    assert Rotation[int].__origin__ is Rotation
    assert RigidTransform[float].__origin__ is RigidTransform
