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


def test_two_threads_beat_one_after_the_other(shared_urdfs, shared_reports, capsys):
    """Reports the figure; asserts nothing about timing (the machine may be busy)."""
    # The two slowest shared assets (their files are in the page cache by now).
    slowest = sorted(zip(shared_reports, shared_urdfs), key=lambda rp: -rp[0].timing_ms["total"])
    (_, a), (_, b) = slowest[:2]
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
            f"\nGIL: check({a.name}) + check({b.name}): one after the other {sequential:.2f} s, "
            f"two threads {parallel:.2f} s (ratio {parallel / sequential:.2f})"
        )


def test_python_keeps_running_while_check_works(shared_urdfs, shared_reports):
    """The GIL is released: the main thread keeps looping while another thread is inside check().

    Held, the main thread would stall for the whole native call; released, its longest pause is
    an OS scheduling slice. (A functional check, not a speed claim.)"""
    _, slowest = max(zip(shared_reports, shared_urdfs), key=lambda rp: rp[0].timing_ms["total"])
    done = threading.Event()
    took = []

    def work():
        t0 = time.perf_counter()
        articheck.check(slowest)
        took.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    last, longest, spins = time.perf_counter(), 0.0, 0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        longest, last, spins = max(longest, now - last), now, spins + 1
    worker.join()
    assert spins > 100
    assert longest < 0.5 * took[0], f"main thread stalled {longest:.3f} s of a {took[0]:.3f} s check"
