"""load(): link poses equal to an independent forward kinematics, meshes that trimesh takes."""

import math
import xml.etree.ElementTree as ET

import articheck
import numpy as np
import pytest


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def axis_angle(axis, angle):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def floats(text, n, default):
    return [float(v) for v in text.split()] if text else [default] * n


def reference_fk(urdf_path, q):
    """Forward kinematics straight from the URDF text with numpy (no articheck code)."""
    root = ET.parse(urdf_path).getroot()
    joints = {}
    for j in root.findall("joint"):
        o = j.find("origin")
        a = j.find("axis")
        m = j.find("mimic")
        axis = np.array(floats(a.get("xyz"), 3, 0.0) if a is not None and a.get("xyz") else [1.0, 0, 0])
        if np.linalg.norm(axis) > 0:
            axis = axis / np.linalg.norm(axis)
        joints[j.get("name")] = dict(
            type=j.get("type"),
            parent=j.find("parent").get("link"),
            child=j.find("child").get("link"),
            xyz=floats(o.get("xyz") if o is not None else None, 3, 0.0),
            rpy=floats(o.get("rpy") if o is not None else None, 3, 0.0),
            axis=axis,
            mimic=None
            if m is None
            else (m.get("joint"), float(m.get("multiplier", 1)), float(m.get("offset", 0))),
        )
    value = {}
    for name, j in joints.items():
        if j["mimic"]:
            leader, mult, off = j["mimic"]
            value[name] = mult * q.get(leader, 0.0) + off
        else:
            value[name] = q.get(name, 0.0)
    by_child = {j["child"]: (n, j) for n, j in joints.items()}
    poses = {}

    def pose(link):
        if link in poses:
            return poses[link]
        if link not in by_child:
            poses[link] = np.eye(4)
            return poses[link]
        name, j = by_child[link]
        t = np.eye(4)
        t[:3, :3] = rpy_matrix(*j["rpy"])
        t[:3, 3] = j["xyz"]
        motion = np.eye(4)
        if j["type"] in ("revolute", "continuous"):
            motion[:3, :3] = axis_angle(j["axis"], value[name])
        elif j["type"] == "prismatic":
            motion[:3, 3] = j["axis"] * value[name]
        poses[link] = pose(j["parent"]) @ t @ motion
        return poses[link]

    for link in root.findall("link"):
        pose(link.get("name"))
    return poses


def movable(asset):
    return [j for j in asset.joints if j.type in ("revolute", "prismatic", "continuous") and j.mimic is None]


def some_state(asset, rng):
    q = {}
    for j in movable(asset):
        lim = j.limits or {}
        lo, hi = lim.get("lower"), lim.get("upper")
        if j.type == "continuous" or lo is None or hi is None or not lo < hi:
            lo, hi = -1.0, 1.0
        q[j.name] = float(rng.uniform(lo, hi))
    return q


def test_link_poses_equal_independent_fk_on_shared_assets(shared_urdfs):
    rng = np.random.default_rng(7)
    checked = 0
    for urdf in shared_urdfs:
        asset = articheck.load(urdf)
        for q in ({}, some_state(asset, rng), some_state(asset, rng)):
            got = asset.link_poses(q)
            want = reference_fk(urdf, q)
            assert set(got) == {link.name for link in asset.links}, urdf
            for name, pose in got.items():
                assert pose.shape == (4, 4) and pose.dtype == np.float64
                np.testing.assert_allclose(pose, want[name], atol=1e-9, err_msg=f"{urdf} {name} {q}")
                checked += 1
    assert checked > 100


def test_link_poses_move_the_child_by_the_joint(scenarios):
    asset = articheck.load(scenarios / "cabinet_drawer" / "cabinet_drawer.urdf")
    [j] = movable(asset)
    assert j.type == "prismatic"
    a, b = asset.link_poses(), asset.link_poses({j.name: 0.1})
    shift = b[j.child][:3, 3] - a[j.child][:3, 3]
    assert math.isclose(np.linalg.norm(shift), 0.1, rel_tol=1e-12)
    np.testing.assert_array_equal(a[j.parent], b[j.parent])


def test_link_poses_reject_bad_joints(scenarios):
    asset = articheck.load(scenarios / "mimic_gripper" / "mimic_gripper.urdf")
    follower = next(j for j in asset.joints if j.mimic)
    with pytest.raises(ValueError, match="mimics"):
        asset.link_poses({follower.name: 0.1})
    with pytest.raises(ValueError, match="no joint"):
        asset.link_poses({"no_such_joint": 0.1})
    fixed = [j for j in asset.joints if j.type == "fixed"]
    if fixed:
        with pytest.raises(ValueError, match="fixed"):
            asset.link_poses({fixed[0].name: 0.1})
    with pytest.raises(ValueError, match="finite"):
        asset.link_poses({movable(asset)[0].name: float("nan")})


def test_meshes_round_trip_through_trimesh(shared_urdfs):
    trimesh = pytest.importorskip("trimesh")
    faces_seen = 0
    for urdf in shared_urdfs:
        asset = articheck.load(urdf)
        report = articheck.check(urdf, sweep=False)
        counts = {link["name"]: link for link in report.links}
        for link in asset.links:
            for kind in ("collision", "visual"):
                v, f = asset.mesh(link.name, kind)
                assert v.dtype == np.float64 and v.ndim == 2 and v.shape[1] == 3
                assert f.dtype == np.int64 and f.ndim == 2 and f.shape[1] == 3
                assert len(f) == counts[link.name][f"{kind}_triangles"] == getattr(link, f"{kind}_triangles")
                if len(f) == 0:
                    continue
                assert f.min() >= 0 and f.max() < len(v)
                m = trimesh.Trimesh(*asset.mesh(link.name, kind))
                assert len(m.faces) == len(f), f"{urdf} {link.name} {kind}"
                back = trimesh.load_mesh(trimesh.util.wrap_as_stream(m.export(file_type="ply")), file_type="ply")
                assert len(back.faces) == len(f)
                np.testing.assert_allclose(back.bounds, m.bounds, rtol=0, atol=1e-5 * max(1.0, np.ptp(v)))
                faces_seen += len(f)
    assert faces_seen > 10_000


def test_mesh_arguments(scenarios):
    asset = articheck.load(scenarios / "cabinet_door" / "cabinet_door.urdf")
    with pytest.raises(ValueError, match="no link"):
        asset.mesh("nope")
    with pytest.raises(ValueError, match="kind"):
        asset.mesh(asset.links[0].name, "physics")


def test_load_errors_carry_the_code(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(articheck.LoadError) as e:
        articheck.load(bad)
    assert str(e.value).startswith("U001:") and e.value.code == "U001"
    assert "xml-syntax" in str(e.value) and str(bad) in str(e.value)
    assert "U001" in articheck.explain(e.value.code)
    with pytest.raises(FileNotFoundError):
        articheck.load(tmp_path / "missing.urdf")
    with pytest.raises(articheck.LoadError, match="^E000:"):
        articheck.load(tmp_path)  # a directory is not a URDF
