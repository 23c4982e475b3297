"""Shared fixtures: the repository, the CLI binary to compare against, the shared assets.

Tests run against the *installed* package (``pip install ./python``), never the source tree:
``python/tests`` has no ``__init__.py`` and ``python/`` is not put on ``sys.path``.
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
ON_CI = os.environ.get("CI") == "true"


def need(what: str, why: str):
    """Skip with a clear message, except on CI, where a missing prerequisite is a broken setup."""
    if ON_CI:
        pytest.fail(f"{what} not found (required when CI=true): {why}")
    pytest.skip(f"SKIP: {what} not found: {why}")


@pytest.fixture(scope="session")
def cli() -> Path:
    """The articheck binary built from this checkout (ARTICHECK_BIN, else target/{debug,release})."""
    env = os.environ.get("ARTICHECK_BIN")
    candidates = [Path(env)] if env else [REPO / "target" / p / "articheck" for p in ("debug", "release")]
    found = [c for c in candidates if c.is_file()]
    if not found:
        need("the articheck CLI", f"looked for {', '.join(map(str, candidates))}; run `cargo build` or set ARTICHECK_BIN")
    return max(found, key=lambda p: p.stat().st_mtime)


@pytest.fixture(scope="session")
def shared_assets() -> Path:
    d = REPO.parent / "shared" / "assets"
    if not d.is_dir():
        need("the shared assets", f"expected at {d}")
    return d


@pytest.fixture(scope="session")
def shared_urdfs(shared_assets):
    urdfs = sorted(shared_assets.rglob("*.urdf"))
    assert urdfs, f"no URDF under {shared_assets}"
    return urdfs


@pytest.fixture(scope="session")
def shared_reports(shared_urdfs):
    """check() of every shared asset, once per session, on two workers."""
    import articheck

    return articheck.check([str(u) for u in shared_urdfs], jobs=2)


@pytest.fixture(scope="session")
def scenarios() -> Path:
    return REPO / "scenarios"


def run_cli(cli, *args, ok=(0, 1)):
    p = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert p.returncode in ok, f"articheck {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}"
    return p


def cli_json(cli, *args):
    return json.loads(run_cli(cli, *args).stdout)


def without_timing(value):
    """The report without its timing fields (every key ending in `_ms`: `timing_ms`,
    `sweep_setup.time_ms`, `sweeps[].time_ms`), which differ between any two runs."""
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if not k.endswith("_ms")}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


@pytest.fixture
def copy_scenario(tmp_path, scenarios):
    """A writable copy of a bundled scenario folder; returns its URDF."""

    def make(name: str) -> Path:
        dst = tmp_path / name
        shutil.copytree(scenarios / name, dst)
        return dst / f"{name}.urdf"

    return make
