"""tf chains of a bag composed through the tree, checked against composing by hand with scipy."""

import numpy as np
import pytest

pytest.importorskip("rosbags")
from bagmaker import STORAGES, T0, Msgs, bag_path, typestore, write_bag  # noqa: E402
from scipy.spatial.transform import Rotation, Slerp  # noqa: E402

import quatkit.io as qio  # noqa: E402

S = 1_000_000_000


def _edge(rng, n, t0, dt):
    t = t0 + np.arange(n) * dt
    r = Rotation.from_rotvec(np.cumsum(rng.normal(scale=0.2, size=(n, 3)), axis=0))
    p = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    return t, r, p


def _tf_bag(tmp_path, storage):
    rng = np.random.default_rng(5)
    ms = Msgs(typestore(storage))
    T = ms.T
    edges = {
        ("map", "odom"): _edge(rng, 12, T0 * S, S // 10),
        ("odom", "base_link"): _edge(rng, 30, T0 * S + 7_000_000, S // 25),
    }
    static = {
        ("base_link", "camera"): (Rotation.from_rotvec([0.1, -0.4, 1.2]), np.array([0.2, 0.0, 0.5]))
    }
    tf, tf_static = [], []
    for (a, b), (t, r, p) in edges.items():
        for ti, qi, pi in zip(t, r.as_quat(scalar_first=True), p):
            tf.append(
                (
                    int(ti),
                    T["tf2_msgs/msg/TFMessage"](transforms=[ms.transform(int(ti), a, b, qi, pi)]),
                )
            )
    for (a, b), (r, p) in static.items():
        msg = T["tf2_msgs/msg/TFMessage"](
            transforms=[ms.transform(T0 * S, a, b, r.as_quat(scalar_first=True), p)]
        )
        tf_static.append((T0 * S, msg))
    path = bag_path(tmp_path, storage)
    write_bag(
        path,
        storage,
        [
            ("/tf", "tf2_msgs/msg/TFMessage", tf),
            ("/tf_static", "tf2_msgs/msg/TFMessage", tf_static),
        ],
    )
    return path, edges, static


def _at(edge, t):
    """An edge at times t by hand: scipy Slerp and linear positions."""
    te, r, p = edge
    # Times relative to the first stamp: int64 ns near 1.7e18 are not exact as float64.
    te = (te - T0 * S).astype(float)
    t = (np.asarray(t, np.int64) - T0 * S).astype(float)
    rot = Slerp(te, r)(t)
    pos = np.stack([np.interp(t, te, p[:, k]) for k in range(3)], axis=1)
    return rot, pos


def _compose(a, b):
    (ra, pa), (rb, pb) = a, b
    return ra * rb, ra.apply(pb) + pa


def _inverse(a):
    r, p = a
    return r.inv(), -r.inv().apply(p)


def _check(log, rot, pos):
    d = (Rotation.from_quat(log.q, scalar_first=True).inv() * rot).magnitude()
    assert d.max() < 1e-13
    assert np.allclose(log.p, pos, rtol=0, atol=1e-11)


@pytest.mark.parametrize("storage", STORAGES)
def test_tf_chain_through_the_tree(tmp_path, storage):
    path, edges, static = _tf_bag(tmp_path, storage)
    # One dynamic edge: its samples exactly.
    one = qio.read_rosbag(path, tf="odom:base_link")
    t, r, p = edges[("odom", "base_link")]
    assert np.array_equal(one.t, t)
    assert np.array_equal(one.q, r.as_quat(scalar_first=True)) and np.array_equal(one.p, p)
    # map -> camera: two dynamic edges (interpolated at each other's stamps) and a static one.
    log = qio.read_rosbag(path, tf="map:camera")
    t1, t2 = edges[("map", "odom")][0], t
    lo, hi = max(t1[0], t2[0]), min(t1[-1], t2[-1])
    want_t = np.unique(np.concatenate([t1, t2]))
    want_t = want_t[(want_t >= lo) & (want_t <= hi)]
    assert np.array_equal(log.t, want_t)
    tt = want_t
    m_o = _at(edges[("map", "odom")], tt)
    o_b = _at(edges[("odom", "base_link")], tt)
    (rs, ps) = static[("base_link", "camera")]
    chain = _compose(_compose(m_o, o_b), (rs, np.tile(ps, (len(tt), 1))))
    _check(log, *chain)
    # Up and down the tree: camera <- odom is the inverse of odom <- camera.
    inv = qio.read_rosbag(path, tf="camera:odom")
    _check(inv, *_inverse(_compose(_at(edges[("odom", "base_link")], inv.t), (rs, ps))))


def test_tf_errors(tmp_path):
    path, _, _ = _tf_bag(tmp_path, "ros1")
    with pytest.raises(
        qio.LogFormatError,
        match='frame "nowhere" is not in the tf tree; frames: base_link, camera, map, odom',
    ):
        qio.read_rosbag(path, tf="map:nowhere")
    with pytest.raises(ValueError, match="PARENT:CHILD"):
        qio.read_rosbag(path, tf="map")
    only_static = qio.read_rosbag(path, tf="base_link:camera")
    assert len(only_static) == 1


def test_tf_through_the_cli(tmp_path, capsys):
    from quatkit.cli import main

    path, _, _ = _tf_bag(tmp_path, "mcap")
    out = tmp_path / "cam.tum"
    assert (
        main(["convert", str(path), "--tf", "map:camera", "--to", "tum", "-o", str(out), "-q"]) == 0
    )
    back = qio.read(str(out), "tum")
    want = qio.read_rosbag(path, tf="map:camera")
    assert np.array_equal(back.t, want.t) and np.array_equal(back.q, want.q)
    assert main(["info", str(path), "--tf", "odom:base_link"]) == 0
    assert "/tf_static" in capsys.readouterr().out
