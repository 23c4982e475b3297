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
