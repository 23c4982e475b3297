"""compare() and calibrate(): the CLI's results, as calls."""

import filecmp
import json
import re

import articheck
import pytest
from conftest import cli_json, run_cli


def test_compare_equals_the_cli_on_a_pair_of_scenarios(cli, scenarios):
    pred = scenarios / "door_wrong_sign" / "door_wrong_sign.urdf"
    gt = scenarios / "cabinet_door" / "cabinet_door.urdf"
    flags = dict(states=3, points=4000, part_points=1000, seed=3)
    want = cli_json(
        cli, "compare", pred, gt, "--format", "json",
        "--states", 3, "--points", 4000, "--part-points", 1000, "--seed", 3,
    )
    got = articheck.compare(pred, gt, **flags)
    assert isinstance(got, articheck.Comparison)
    assert got.to_dict() == want
    assert got.schema == "articheck.compare/1"
    assert got.summary == want["summary"] and got.joints == want["joints"]
    assert 0 < got.summary["fscore"] <= 1
    # Another normalisation and alignment, still the CLI's numbers.
    want = cli_json(
        cli, "compare", pred, gt, "--format", "json", "--states", 2, "--points", 2000,
        "--normalize", "none", "--align", "rigid",
    )
    assert articheck.compare(pred, gt, states=2, points=2000, normalize="none", align="rigid").to_dict() == want


def test_compare_of_an_asset_with_itself_is_exact(scenarios):
    a = scenarios / "cabinet_drawer" / "cabinet_drawer.urdf"
    s = articheck.compare(a, a, states=2, points=2000).summary
    assert s["cd"] == 0 and s["fscore"] == 1


def test_compare_point_clouds_are_the_measured_points(scenarios):
    import numpy as np

    def mean_nearest(a, b):
        a, b = a.astype(np.float64), b.astype(np.float64)
        d2 = (a * a).sum(1)[:, None] - 2 * a @ b.T + (b * b).sum(1)[None, :]
        return np.sqrt(np.maximum(d2.min(1), 0)).mean()

    pred = scenarios / "door_wrong_sign" / "door_wrong_sign.urdf"
    gt = scenarios / "cabinet_door" / "cabinet_door.urdf"
    flags = dict(states=3, points=3000, part_points=500, seed=2)
    plain = articheck.compare(pred, gt, **flags)
    assert plain.point_clouds is None
    got = articheck.compare(pred, gt, point_clouds=True, **flags)
    assert got.to_dict() == plain.to_dict()
    assert len(got.point_clouds) == 3
    for state, (p, g) in zip(got.states, got.point_clouds):
        assert p.shape == g.shape == (3000, 3) and p.dtype == np.float32
        # The report's accuracy and completeness are the mean nearest distances of these points.
        assert mean_nearest(p, g) == pytest.approx(state["whole"]["accuracy"], rel=1e-6, abs=1e-9)
        assert mean_nearest(g, p) == pytest.approx(state["whole"]["completeness"], rel=1e-6, abs=1e-9)
    with pytest.raises(ValueError, match="point_clouds"):
        articheck.compare(scenarios, scenarios, point_clouds=True)


def test_compare_errors(tmp_path, scenarios):
    a = scenarios / "cabinet_drawer" / "cabinet_drawer.urdf"
    with pytest.raises(FileNotFoundError):
        articheck.compare(a, tmp_path / "missing.urdf")
    with pytest.raises(ValueError, match="normalize"):
        articheck.compare(a, a, normalize="bbox")
    with pytest.raises(ValueError, match="states"):
        articheck.compare(a, a, states=0)
    with pytest.raises(ValueError, match="both"):
        articheck.compare(a, scenarios)


def test_calibrate_writes_what_the_cli_writes(cli, copy_scenario, tmp_path):
    urdf = copy_scenario("lid_past_contact")
    before = urdf.read_bytes()
    out_py, out_cli = tmp_path / "py.urdf", tmp_path / "cli.urdf"
    changes = articheck.calibrate(urdf, out_py)
    printed = run_cli(cli, "calibrate", urdf, "-o", out_cli, ok=(0,)).stdout
    assert urdf.read_bytes() == before, "the input was changed"
    assert filecmp.cmp(out_py, out_cli, shallow=False)
    assert changes and all(isinstance(c, articheck.LimitChange) for c in changes)
    assert f"{len(changes)} limit(s) changed" in printed
    for c in changes:
        assert c.status in {"limit-past-contact", "blocked-at-reference"}
        assert abs(c.new) < abs(c.old)  # only ever narrowed (this scenario's limits are > 0)
        assert re.search(rf"joint `{c.joint}`: {c.bound} \S+ -> \S+ \({c.status}\)", printed)
    # Against the scenario's analytic truth: the new upper limit sits just before the contact.
    truth = json.loads((urdf.parent / "truth.json").read_text())["joints"]["lid_hinge"]
    [upper] = [c for c in changes if c.bound == "upper"]
    assert truth["first_contact"]["upper"] - 0.05 < upper.new < truth["first_contact"]["upper"]
    # The calibrated file sweeps clean where it was past contact.
    report = articheck.check(out_py)
    assert all(s["status"]["upper"] != "limit-past-contact" for s in report.sweeps)


def test_calibrate_with_inertia_writes_what_the_cli_writes(cli, copy_scenario, tmp_path):
    urdf = copy_scenario("lid_past_contact")
    # Without its inertials, so that there are some to compute.
    bare = re.sub(r"<inertial>.*?</inertial>", "", urdf.read_text(), flags=re.S)
    assert "<inertial>" not in bare
    urdf.write_text(bare)
    out_py, out_cli = tmp_path / "py.urdf", tmp_path / "cli.urdf"
    changes = articheck.calibrate(urdf, out_py, inertia=True, density=500.0)
    printed = run_cli(
        cli, "calibrate", urdf, "-o", out_cli, "--inertia", "--density", "500", ok=(0,)
    ).stdout
    assert filecmp.cmp(out_py, out_cli, shallow=False)
    assert changes and f"{len(changes)} limit(s) changed" in printed
    assert out_py.read_text().count("<inertial>") == printed.count("computed <inertial>") > 0
    with pytest.raises(ValueError, match="density"):
        articheck.calibrate(urdf, tmp_path / "x.urdf", inertia=True, density=0.0)


def test_calibrate_refuses_to_overwrite_unless_asked(copy_scenario):
    urdf = copy_scenario("lid_past_contact")
    before = urdf.read_bytes()
    with pytest.raises(ValueError, match="in_place"):
        articheck.calibrate(urdf, urdf)
    with pytest.raises(ValueError):
        articheck.calibrate(urdf)
    assert urdf.read_bytes() == before
    changes = articheck.calibrate(urdf, in_place=True)
    assert changes and urdf.read_bytes() != before


def test_calibrate_errors_carry_the_code(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(articheck.LoadError, match="^U001:"):
        articheck.calibrate(bad, tmp_path / "out.urdf")
    assert not (tmp_path / "out.urdf").exists()
    with pytest.raises(FileNotFoundError):
        articheck.calibrate(tmp_path / "missing.urdf", tmp_path / "out.urdf")
