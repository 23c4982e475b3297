"""check(): the CLI's JSON for the same asset, batches that never raise, clear errors."""

import os
import shutil

import articheck
import pytest
from conftest import cli_json, without_timing


def test_runs_against_the_installed_package():
    source = os.path.join(os.path.dirname(__file__), os.pardir, "articheck")
    assert os.path.realpath(os.path.dirname(articheck.__file__)) != os.path.realpath(source)
    assert "site-packages" in articheck.__file__ or "dist-packages" in articheck.__file__


def test_every_shared_asset_matches_the_cli(cli, shared_urdfs, shared_reports):
    # One CLI process and one Python batch over the same list, each on two workers.
    expected = cli_json(cli, "check", "--format", "json", "--jobs", "2", *shared_urdfs)["assets"]
    reports = shared_reports
    assert len(reports) == len(expected) == len(shared_urdfs)
    for report, want in zip(reports, expected):
        got = report.to_dict()
        assert got["asset"] == want["asset"]
        assert without_timing(got) == without_timing(want), got["asset"]
        assert report.status == want["status"]
        assert [d.code for d in report.diagnostics] == [d["code"] for d in want["diagnostics"]]
        assert without_timing(report.sweeps) == without_timing(want.get("sweeps", []))
        assert report.rest_contacts == want.get("rest_contacts", [])
    # The corpus is not trivially clean: the comparison covered findings and sweeps.
    assert any(r.sweeps for r in reports)
    assert any(r.rest_contacts for r in reports)
    assert {r.status for r in reports} >= {"fail"}


def test_scenarios_match_the_cli_with_cli_flags(cli, scenarios):
    flags = ["--tolerance", "0.002", "--skip-adjacent", "--deny", "warnings"]
    expected = cli_json(cli, "check", "--format", "json", *flags, scenarios)["assets"]
    reports = articheck.check(scenarios, tolerance=0.002, skip_adjacent=True, deny="warnings")
    assert [r.asset for r in reports] == [e["asset"] for e in expected]
    for r, e in zip(reports, expected):
        assert without_timing(r.to_dict()) == without_timing(e), r.asset
    expected = cli_json(cli, "check", "--format", "json", "--no-sweep", scenarios)["assets"]
    reports = articheck.check(scenarios, sweep=False)
    for r, e in zip(reports, expected):
        assert without_timing(r.to_dict()) == without_timing(e), r.asset
        assert r.sweeps == [] and r.sweep_setup is None


def test_depth_and_certify_match_the_cli(cli, scenarios):
    expected = cli_json(cli, "check", "--format", "json", "--depth", "--certify", scenarios)["assets"]
    reports = articheck.check(scenarios, depth=True, certify=True)
    for r, e in zip(reports, expected):
        assert without_timing(r.to_dict()) == without_timing(e), r.asset
    sweeps = [s for r in reports for s in r.sweeps]
    assert any(s["certified"]["upper"] for s in sweeps)
    assert all(s["certified"][d] == (s["uncertified"][d] is None) for s in sweeps for d in ("upper", "lower"))


def test_one_file_gives_one_report_with_typed_fields(scenarios):
    urdf = scenarios / "lid_past_contact" / "lid_past_contact.urdf"
    r = articheck.check(urdf)
    assert isinstance(r, articheck.Report)
    assert r.status == "fail" and not r.passed
    d = r.diagnostics[0]
    assert isinstance(d, articheck.Diagnostic)
    assert d.code[0].isalpha() and d.severity in {"error", "warning", "info"}
    assert any(x.location is not None and x.location.line > 0 for x in r.diagnostics)
    assert r.to_json().startswith("{")
    assert "fail" in repr(r)
    # to_dict() hands out a copy: editing it does not change the report.
    r.to_dict()["status"] = "pass"
    assert r.status == "fail"


def test_broken_assets_in_a_batch_raise_nothing(tmp_path, scenarios):
    bad_xml = tmp_path / "bad.urdf"
    bad_xml.write_text("<robot name='x'><link name='a'></robot>")
    binary = tmp_path / "binary.urdf"
    binary.write_bytes(b"\x00\x01\x02garbage")
    good = scenarios / "drawer_on_rails" / "drawer_on_rails.urdf"
    reports = articheck.check([bad_xml, good, binary])
    assert [r.status for r in reports] == ["fail", "pass", "fail"]
    assert "U001" in [d.code for d in reports[0].diagnostics]
    assert "U002" in [d.code for d in reports[2].diagnostics]
    # A file that cannot be read at all comes back as status "error" (E000), as in the CLI.
    empty = tmp_path / "empty"
    empty.mkdir()
    link = empty / "gone.urdf"
    os.symlink(tmp_path / "nowhere.urdf", link)
    [r] = articheck.check([empty])
    assert r.status == "error" and r.diagnostics[0].code == "E000"


def test_nonexistent_path_raises_file_not_found(tmp_path):
    missing = tmp_path / "missing.urdf"
    with pytest.raises(FileNotFoundError) as e:
        articheck.check(missing)
    assert e.value.filename == str(missing)
    with pytest.raises(FileNotFoundError):
        articheck.check([tmp_path, missing])


@pytest.mark.parametrize(
    "kwargs",
    [{"tolerance": -1.0}, {"step": 0.0}, {"jobs": 0}, {"deny": "everything"}, {"timeout": -2.0}],
)
def test_bad_arguments_raise_value_error(scenarios, kwargs):
    with pytest.raises(ValueError):
        articheck.check(scenarios / "cabinet_door" / "cabinet_door.urdf", **kwargs)


def test_directory_without_urdfs_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="no .urdf"):
        articheck.check(tmp_path)


def test_packages_resolve_like_the_cli(cli, tmp_path, scenarios):
    # A copy whose meshes are referenced through package://fixture/...
    src = scenarios / "drawer_on_rails"
    pkg = tmp_path / "pkg"
    shutil.copytree(src / "meshes", pkg / "meshes")
    urdf = tmp_path / "urdf" / "door.urdf"
    urdf.parent.mkdir()
    text = (src / "drawer_on_rails.urdf").read_text()
    assert 'filename="meshes/' in text
    urdf.write_text(text.replace('filename="meshes/', 'filename="package://fixture/meshes/'))
    want = cli_json(cli, "check", "--format", "json", "--package", f"fixture={pkg}", urdf)["assets"][0]
    got = articheck.check(urdf, packages={"fixture": pkg})
    assert without_timing(got.to_dict()) == without_timing(want)
    assert got.status == "pass"
    # Without the mapping the meshes cannot be found.
    unmapped = articheck.check(urdf)
    assert unmapped.status == "fail"
    assert len(unmapped.diagnostics) > len(got.diagnostics)
