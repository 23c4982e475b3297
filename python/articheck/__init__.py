"""articheck: does an articulated 3D asset (a URDF and its meshes) really work?

The Python face of the articheck Rust library: the same checks as the ``articheck`` command,
called in process. Every call releases the GIL while the library works, so threads run checks
in parallel.

    >>> import articheck
    >>> report = articheck.check("cabinet/mobility.urdf")
    >>> report.status                       # "pass", "fail" or "error"
    >>> [d.code for d in report.diagnostics]
    >>> report.to_dict()                    # the CLI's JSON for this asset (articheck.report/1)

    >>> asset = articheck.load("cabinet/mobility.urdf")
    >>> poses = asset.link_poses({"door_hinge": 0.5})   # link name -> 4x4 float64
    >>> vertices, faces = asset.mesh("door")           # trimesh.Trimesh(vertices, faces)

Errors: a path that does not exist raises ``FileNotFoundError``; a bad argument raises
``ValueError``; an asset that cannot be used raises :class:`LoadError`, whose message starts
with the diagnostic code (``articheck.explain(code)`` says what it means). A broken asset inside
a batch raises nothing: it comes back as a report with status ``"error"``, as in the CLI.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _articheck
from ._articheck import LoadError

__version__: str = _articheck.__version__

__all__ = [
    "Asset",
    "Comparison",
    "Diagnostic",
    "Joint",
    "LimitChange",
    "Link",
    "LoadError",
    "Location",
    "Report",
    "calibrate",
    "check",
    "compare",
    "explain",
    "load",
    "render",
]

PathLike = Union[str, "os.PathLike[str]"]


def _fields(cls: Any, d: Mapping[str, Any]) -> Dict[str, Any]:
    # Only the fields the class declares: a report that gains a field does not break it.
    return {k: d.get(k) for k in cls.__dataclass_fields__}


def _paths(packages: Optional[Mapping[str, PathLike]]) -> Optional[Dict[str, str]]:
    return None if packages is None else {k: os.fspath(v) for k, v in packages.items()}


@dataclass(frozen=True)
class Location:
    """Where a diagnostic points: the URDF file, 1-based line and column."""

    file: str
    line: int
    column: int


@dataclass(frozen=True)
class Diagnostic:
    """One coded finding. ``articheck.explain(code)`` documents the rule."""

    code: str
    """Stable rule code, e.g. ``"J004"``."""
    name: str
    """Rule name, e.g. ``"reference-outside-limits"``."""
    severity: str
    """``"error"``, ``"warning"`` or ``"info"``."""
    message: str
    subject: Dict[str, Any]
    """What it is about: ``{"kind": "robot"|"link"|"joint"|"file"|"link-pair", "name": ...}``."""
    location: Optional[Location]
    hint: Optional[str]

    @staticmethod
    def _from(d: Mapping[str, Any]) -> "Diagnostic":
        loc = d.get("location")
        return Diagnostic(
            code=d["code"],
            name=d["name"],
            severity=d["severity"],
            message=d["message"],
            subject=d.get("subject") or {},
            location=Location(loc["file"], loc["line"], loc["column"]) if loc else None,
            hint=d.get("hint"),
        )

    def __str__(self) -> str:
        at = f" at {self.location.file}:{self.location.line}:{self.location.column}" if self.location else ""
        return f"{self.severity}[{self.code}] {self.name}: {self.message}{at}"


def _field(key: str, default: Any, doc: str) -> Any:
    """A read-only property giving a copy of the report's ``key`` (``default`` when absent)."""
    return property(lambda self: copy.deepcopy(self._data.get(key, default)), doc=doc)


class Report:
    """What ``check`` found for one asset.

    The fields are read from the asset's object in the JSON report (schema
    ``articheck.report/1``, see the README), which :meth:`to_dict` returns whole. Fields of the
    sweep (``sweeps``, ``rest_contacts``, ``sweep_setup``, ``copies``) are empty or ``None`` when
    the sweep was skipped (``sweep=False``) or the asset could not be swept.
    """

    __slots__ = ("_data",)

    def __init__(self, data: Mapping[str, Any]) -> None:
        self._data = dict(data)

    @property
    def asset(self) -> str:
        """The URDF's path, as given."""
        return self._data["asset"]

    @property
    def robot(self) -> Optional[str]:
        """The ``<robot name>``."""
        return self._data.get("robot")

    @property
    def status(self) -> str:
        """``"pass"``, ``"fail"`` (an error diagnostic, or a warning with ``deny="warnings"``)
        or ``"error"`` (the asset could not be checked at all)."""
        return self._data["status"]

    @property
    def passed(self) -> bool:
        """``status == "pass"``."""
        return self.status == "pass"

    @property
    def diagnostics(self) -> List[Diagnostic]:
        """Every finding, in report order."""
        return [Diagnostic._from(d) for d in self._data.get("diagnostics", [])]

    links = _field("links", [], "Per link: ``name``, ``parent_joint``, ``visual_triangles``, ``collision_triangles``, ``mass``.")
    joints = _field("joints", [], "Per joint: ``name``, ``type``, ``parent``, ``child``, ``axis``, ``limits``, ``mimic``.")
    sweeps = _field(
        "sweeps",
        [],
        "One sweep per non-fixed joint: ``joint``, ``declared``, ``free``, ``first_contact``, "
        '``status`` {``upper``, ``lower``}, ... (README, "JSON report").',
    )
    rest_contacts = _field(
        "rest_contacts", [], "Link pairs touching or overlapping at the reference pose: ``links``, ``overlap``, ``kind``, ..."
    )
    sweep_setup = _field("sweep_setup", None, "The sweep's tolerance, reference pose and settings, or ``None`` without a sweep.")
    copies = _field("copies", [], "Ghost / fused copies of a part found at rest.")

    @property
    def timing_ms(self) -> Dict[str, float]:
        """Milliseconds spent in ``load``, ``checks``, ``sweep`` and ``total``."""
        return dict(self._data.get("timing_ms", {}))

    def to_dict(self) -> Dict[str, Any]:
        """The asset's object of the CLI's JSON report (``articheck check --format json``),
        including ``hash`` (content of URDF + meshes) and ``config`` (settings fingerprint)."""
        return copy.deepcopy(self._data)

    def to_json(self, indent: Optional[int] = 2) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self._data, indent=indent)

    def __repr__(self) -> str:
        counts = {}
        for d in self._data.get("diagnostics", []):
            counts[d["severity"]] = counts.get(d["severity"], 0) + 1
        c = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
        return f"<Report {self.status} {self.asset!r}{': ' + c if c else ''}>"


def check(
    path_or_paths: Union[PathLike, Iterable[PathLike]],
    *,
    sweep: bool = True,
    tolerance: Optional[float] = None,
    step: Optional[float] = None,
    skip_adjacent: bool = False,
    depth: bool = False,
    certify: bool = False,
    jobs: Optional[int] = None,
    deny: Optional[str] = None,
    timeout: Optional[float] = None,
    packages: Optional[Mapping[str, PathLike]] = None,
    sandbox: bool = False,
    asset_root: Optional[PathLike] = None,
) -> Union[Report, List[Report]]:
    """Check URDF assets, as ``articheck check`` does.

    ``path_or_paths`` is one URDF file (returns one :class:`Report`), or a directory (searched
    recursively for ``*.urdf``) or a list of files and directories (returns a list of reports in
    input order, directories expanded in sorted order). An asset that cannot be read or that
    crashes the checker comes back as a report with status ``"error"``; nothing raises for it.

    Keywords mirror the CLI's flags:

    - ``sweep=False``: ``--no-sweep``, static checks only.
    - ``tolerance``: ``--tolerance LEN``, penetration (asset units) below which contact counts as
      touching (default 0.0005 x the bounding-box diagonal).
    - ``step``: ``--step LEN``, largest surface displacement between sweep samples (default 2 x tolerance).
    - ``skip_adjacent``: ``--skip-adjacent``, leave out pairs of links joined by a joint (robots).
    - ``depth``: ``--depth``, measure contact depth (open-shell rest pairs tested, contacts classed).
    - ``certify``: ``--certify``, prove the stretches between sweep samples, so that a sweep's
      ``certified`` reads true where nothing was left to the samples.
    - ``jobs``: ``--jobs N``, assets checked at once (default: the number of cores).
    - ``deny="warnings"``: ``--deny warnings``, warnings fail too.
    - ``timeout``: ``--timeout SECS``, give up on an asset (status ``"error"``).
    - ``packages``: ``{"name": "dir"}`` for ``package://name/...`` (``--package name=dir``).
    - ``sandbox`` / ``asset_root``: ``--sandbox`` / ``--asset-root DIR``.

    Raises ``FileNotFoundError`` for a path that does not exist and ``ValueError`` for a bad
    keyword or a directory without URDFs.
    """
    single = isinstance(path_or_paths, (str, os.PathLike)) and not os.path.isdir(path_or_paths)
    if isinstance(path_or_paths, (str, os.PathLike)):
        paths = [os.fspath(path_or_paths)]
    else:
        paths = [os.fspath(p) for p in path_or_paths]
    lines = _articheck.check(
        paths,
        sweep=sweep,
        tolerance=tolerance,
        step=step,
        skip_adjacent=skip_adjacent,
        depth=depth,
        certify=certify,
        jobs=jobs,
        deny=deny,
        timeout=timeout,
        packages=_paths(packages),
        sandbox=sandbox,
        asset_root=None if asset_root is None else os.fspath(asset_root),
    )
    reports = [Report(json.loads(line)) for line in lines]
    return reports[0] if single else reports


@dataclass(frozen=True)
class LimitChange:
    """One limit that ``calibrate`` narrowed."""

    joint: str
    bound: str
    """``"lower"`` or ``"upper"``."""
    old: float
    new: float
    status: str
    """Why: ``"limit-past-contact"`` or ``"blocked-at-reference"``."""


def calibrate(
    path: PathLike,
    out: Optional[PathLike] = None,
    *,
    margin: Optional[float] = None,
    in_place: bool = False,
    tolerance: Optional[float] = None,
    step: Optional[float] = None,
    skip_adjacent: bool = False,
    packages: Optional[Mapping[str, PathLike]] = None,
    inertia: bool = False,
    density: float = 1000.0,
) -> List[LimitChange]:
    """Sweep ``path`` and write a copy to ``out`` whose limits stop at the first contacts
    (``articheck calibrate``): only the ``lower``/``upper`` values change, every other byte stays.

    ``margin`` is the back-off from each contact in joint units (default: twice the joint's
    tolerance travel). ``in_place=True`` overwrites ``path`` (then leave ``out`` out); the input is
    never overwritten otherwise. ``inertia=True`` also writes a computed ``<inertial>`` for every
    link whose own is missing or unusable, from its collision geometry at ``density`` (kg/m³), as
    ``articheck calibrate --inertia`` does. Returns the limit changes made (empty: the limits were
    copied unchanged). Raises :class:`LoadError` when the asset cannot be swept.
    """
    changes = _articheck.calibrate(
        os.fspath(path),
        None if out is None else os.fspath(out),
        margin=margin,
        in_place=in_place,
        tolerance=tolerance,
        step=step,
        skip_adjacent=skip_adjacent,
        packages=_paths(packages),
        inertia=inertia,
        density=density,
    )
    return [LimitChange(**_fields(LimitChange, c)) for c in json.loads(changes)]


class Comparison:
    """A prediction compared with its ground truth: the fields of the CLI's
    ``articheck compare --format json`` (schema ``articheck.compare/1``; two directories give
    ``articheck.compare-batch/1``), as attributes and whole from :meth:`to_dict`."""

    __slots__ = ("_data", "_clouds")

    def __init__(
        self,
        data: Mapping[str, Any],
        point_clouds: Optional[List[Tuple[np.ndarray, np.ndarray]]] = None,
    ) -> None:
        self._data = dict(data)
        self._clouds = point_clouds

    @property
    def point_clouds(self) -> Optional[List[Tuple[np.ndarray, np.ndarray]]]:
        """Per protocol state (as in ``states``), the ``(pred, gt)`` surface points the
        whole-asset metrics were computed on: float32 arrays of shape ``(points, 3)``, in the
        comparison frame (after ``normalize`` and ``align``). ``None`` unless ``compare`` was
        called with ``point_clouds=True``."""
        return self._clouds

    def __getattr__(self, name: str) -> Any:
        try:
            return copy.deepcopy(self._data[name])
        except KeyError:
            raise AttributeError(f"Comparison has no field {name!r} (fields: {', '.join(self._data)})") from None

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self._data))

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's JSON report as a dict."""
        return copy.deepcopy(self._data)

    def to_json(self, indent: Optional[int] = 2) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self._data, indent=indent)

    def __repr__(self) -> str:
        s = self._data.get("summary") or {}
        return f"<Comparison cd={s.get('cd')} fscore={s.get('fscore')}>"


def compare(
    pred: PathLike,
    gt: PathLike,
    *,
    states: int = 6,
    points: int = 100_000,
    part_points: Optional[int] = None,
    threshold: float = 0.05,
    align: str = "none",
    normalize: str = "gt",
    seed: int = 0,
    packages: Optional[Mapping[str, PathLike]] = None,
    point_clouds: bool = False,
) -> Comparison:
    """Compare a predicted asset with its ground truth (``articheck compare``): Chamfer
    distance, F-score and joint errors over ``states`` joint states, ``points`` surface points per
    side and state. ``normalize`` is ``"gt"``, ``"per-asset"`` or ``"none"``; ``align`` is
    ``"none"`` or ``"rigid"`` (ICP at state 0). Two directories compare every URDF pair by
    relative path. With ``point_clouds=True`` (two files only), :attr:`Comparison.point_clouds`
    holds the points the whole-asset metrics were computed on."""
    text, clouds = _articheck.compare(
        os.fspath(pred),
        os.fspath(gt),
        states=states,
        points=points,
        part_points=part_points,
        threshold=threshold,
        align=align,
        normalize=normalize,
        seed=seed,
        packages=_paths(packages),
        point_clouds=point_clouds,
    )
    return Comparison(json.loads(text), clouds)


@dataclass(frozen=True)
class Link:
    """A link, as in the report's ``links``."""

    name: str
    parent_joint: Optional[str]
    visual_triangles: int
    collision_triangles: int
    mass: Optional[float]


@dataclass(frozen=True)
class Joint:
    """A joint, as in the report's ``joints``: ``axis`` as written, ``limits``
    (``lower``/``upper``/``effort``/``velocity``) and ``mimic`` (``joint``/``multiplier``/``offset``)
    or ``None``."""

    name: str
    type: str
    parent: Optional[str]
    child: Optional[str]
    axis: Tuple[float, float, float]
    limits: Optional[Dict[str, Optional[float]]]
    mimic: Optional[Dict[str, Any]]


class Asset:
    """A loaded URDF with its meshes (from :func:`load`)."""

    __slots__ = ("_native", "links", "joints")

    def __init__(self, native: "_articheck.NativeAsset") -> None:
        self._native = native
        info = json.loads(native.info())
        self.links: List[Link] = [Link(**_fields(Link, link)) for link in info["links"]]
        """Every ``<link>``, in file order."""
        self.joints: List[Joint] = [
            Joint(**{**_fields(Joint, j), "axis": tuple(j["axis"])}) for j in info["joints"]
        ]
        """Every ``<joint>``, in file order."""

    @property
    def path(self) -> str:
        """The URDF's path, as given."""
        return os.fspath(self._native.path())

    def link_poses(self, q: Optional[Mapping[str, float]] = None) -> Dict[str, np.ndarray]:
        """World pose (4x4 float64, the root link's frame) of every link attached to a root, with
        the joints named in ``q`` at those values (rad or m) and every other joint at 0 (not
        clamped into its limits). Mimic followers move with their leaders; naming a follower, a
        fixed joint or an unknown joint raises ``ValueError``."""
        return self._native.link_poses(dict(q or {}))

    def mesh(self, link: str, kind: str = "collision") -> Tuple[np.ndarray, np.ndarray]:
        """The link's ``"collision"`` or ``"visual"`` triangles in the link frame: ``(vertices
        N x 3 float64, faces M x 3 int64)``, ready for ``trimesh.Trimesh(*asset.mesh(link))``.
        Pose it with ``link_poses(q)[link]``. A link without such geometry gives empty arrays."""
        return self._native.mesh(link, kind)

    def __repr__(self) -> str:
        return f"<Asset {self.path!r}: {len(self.links)} links, {len(self.joints)} joints>"


def load(
    path: PathLike,
    *,
    packages: Optional[Mapping[str, PathLike]] = None,
    sandbox: bool = False,
    asset_root: Optional[PathLike] = None,
) -> Asset:
    """Load a URDF and every mesh it references. Raises ``FileNotFoundError`` when ``path``
    does not exist and :class:`LoadError` when it holds no readable robot (the message starts
    with the code, e.g. ``U001: ... xml-syntax ...``). Lesser problems (a missing mesh) do not
    raise: :func:`check` reports them."""
    native = _articheck.load(
        os.fspath(path),
        packages=_paths(packages),
        sandbox=sandbox,
        asset_root=None if asset_root is None else os.fspath(asset_root),
    )
    return Asset(native)


def render(
    path: PathLike,
    *,
    joints: Optional[Mapping[str, float]] = None,
    camera: Optional[str] = "iso",
    size: Tuple[int, int] = (512, 512),
    frame: str = "whole",
    ao: int = 0,
    depth: bool = False,
    normals: bool = False,
    packages: Optional[Mapping[str, PathLike]] = None,
) -> Union[np.ndarray, Tuple[np.ndarray, ...]]:
    """Render ``path`` (``articheck render``) and return the picture as an H x W x 3 uint8 array.

    ``joints`` are values over the reference pose (the parts they move are tinted); ``camera`` is a
    preset (``iso``, ``front``, ``back``, ``left``, ``right``, ``top``, ``bottom``) or
    ``"eye=x,y,z;target=x,y,z;fov=deg"``, or ``None`` for the view that shows the moving parts best;
    ``size`` is ``(width, height)``; ``frame`` is ``"whole"`` or ``"moving"``; ``ao`` ambient-
    occlusion samples per pixel. With ``depth=True`` and/or ``normals=True`` a tuple comes back:
    ``(image, depth)``, ``(image, normals)`` or ``(image, depth, normals)``, depth H x W float32
    (metres along the view axis, 0 for background), normals H x W x 3 float32 (camera frame).
    """
    image, d, n = _articheck.render(
        os.fspath(path),
        joints=None if joints is None else dict(joints),
        camera=camera,
        size=tuple(size),
        frame=frame,
        ao=ao,
        depth=depth,
        normals=normals,
        packages=_paths(packages),
    )
    extra = tuple(x for x in (d, n) if x is not None)
    return (image, *extra) if extra else image


def explain(code: Optional[str] = None) -> str:
    """What a diagnostic code (or rule name) means, why it matters and how to fix it
    (``articheck explain CODE``); without a code, one line per rule."""
    return _articheck.explain(code)
