"""render() arrays, and the GIL released during work."""

import threading
import time

import articheck
import numpy as np
import pytest


def test_render_returns_arrays(scenarios):
    urdf = scenarios / "cabinet_door" / "cabinet_door.urdf"
    image = articheck.render(urdf, size=(64, 48))
    assert image.shape == (48, 64, 3) and image.dtype == np.uint8
    background = image[0, 0]
    assert (image != background).any(axis=2).mean() > 0.05, "the asset is not in the picture"
    image2, depth, normals = articheck.render(urdf, size=(64, 48), depth=True, normals=True, joints={"door_hinge": 1.0})
    assert depth.shape == (48, 64) and depth.dtype == np.float32
    assert normals.shape == (48, 64, 3) and normals.dtype == np.float32
    hit = depth > 0
    assert hit.any() and (~hit).any()
    np.testing.assert_allclose(np.linalg.norm(normals[hit], axis=1), 1.0, atol=1e-4)
    assert (image2 != image).any(), "opening the door changed nothing"
    img, d = articheck.render(urdf, size=(32, 32), depth=True, camera="front;ortho")
    assert img.shape == (32, 32, 3) and d.shape == (32, 32)


def test_render_errors(tmp_path, scenarios):
    urdf = scenarios / "cabinet_door" / "cabinet_door.urdf"
    with pytest.raises(FileNotFoundError):
        articheck.render(tmp_path / "missing.urdf")
    with pytest.raises(ValueError):
        articheck.render(urdf, camera="sideways")
    with pytest.raises(ValueError):
        articheck.render(urdf, size=(0, 10))
    with pytest.raises(ValueError):
        articheck.render(urdf, joints={"no_such_joint": 1.0})


def test_two_threads_beat_one_after_the_other(shared_urdfs, capsys):
    """Reports the figure; asserts nothing about timing (the machine may be busy)."""
    # Two different, non-trivial assets.
    a, b = shared_urdfs[0], shared_urdfs[-1]
    articheck.check([a, b])  # warm the file cache
    t0 = time.perf_counter()
    ra, rb = articheck.check(a), articheck.check(b)
    sequential = time.perf_counter() - t0
    out = {}
    threads = [threading.Thread(target=lambda p=p: out.__setitem__(p, articheck.check(p))) for p in (a, b)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    assert out[a].status == ra.status and out[b].status == rb.status
    with capsys.disabled():
        print(
            f"\nGIL: check({a.parent.name}) + check({b.parent.name}): one after the other {sequential:.2f} s, "
            f"two threads {parallel:.2f} s (ratio {parallel / sequential:.2f})"
        )
