# Type stubs of the extension module (python/src/*.rs). The public API is articheck/__init__.py;
# python/tests/test_stubs.py checks that these signatures match the compiled module.
from typing import Dict, List, Mapping, Optional, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class LoadError(Exception):
    code: str

class NativeAsset:
    def info(self) -> str: ...
    def path(self) -> str: ...
    def link_poses(self, q: Mapping[str, float]) -> Dict[str, npt.NDArray[np.float64]]: ...
    def mesh(
        self, link: str, kind: str = "collision"
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...

def check(
    paths: List[str],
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
    packages: Optional[Mapping[str, str]] = None,
    sandbox: bool = False,
    asset_root: Optional[str] = None,
) -> List[str]: ...
def explain(code: Optional[str] = None) -> str: ...
def calibrate(
    path: str,
    out: Optional[str] = None,
    *,
    margin: Optional[float] = None,
    in_place: bool = False,
    tolerance: Optional[float] = None,
    step: Optional[float] = None,
    skip_adjacent: bool = False,
    packages: Optional[Mapping[str, str]] = None,
    inertia: bool = False,
    density: float = 1000.0,
) -> str: ...
def compare(
    pred: str,
    gt: str,
    *,
    states: int = 6,
    points: int = 100000,
    part_points: Optional[int] = None,
    threshold: float = 0.05,
    align: str = "none",
    normalize: str = "gt",
    seed: int = 0,
    packages: Optional[Mapping[str, str]] = None,
    point_clouds: bool = False,
) -> Tuple[str, Optional[List[Tuple[np.ndarray, np.ndarray]]]]: ...
def load(
    path: str,
    *,
    packages: Optional[Mapping[str, str]] = None,
    sandbox: bool = False,
    asset_root: Optional[str] = None,
) -> NativeAsset: ...
def render(
    path: str,
    *,
    joints: Optional[Mapping[str, float]] = None,
    camera: Optional[str] = "iso",
    size: Tuple[int, int] = (512, 512),
    frame: str = "whole",
    ao: int = 0,
    depth: bool = False,
    normals: bool = False,
    packages: Optional[Mapping[str, str]] = None,
) -> Tuple[
    npt.NDArray[np.uint8],
    Optional[npt.NDArray[np.float32]],
    Optional[npt.NDArray[np.float32]],
]: ...
