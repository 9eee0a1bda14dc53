"""Type stubs of the Rust extension ``islets._native`` (python/src/lib.rs).

Its functions take exactly typed arrays (``islets.triangulate`` prepares them) and raise
``islets.IsletsError``.
"""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

BAD_ARGUMENT: str
INVALID_OPTION: str
POINT_INDEX_OUT_OF_RANGE: str
BAD_POLYLINE_STARTS: str
MAX_POINTS: int
DOMAINS: Tuple[str, ...]
FILLS: Tuple[str, ...]
CROSSINGS: Tuple[str, ...]
PLACEMENTS: Tuple[str, ...]

def triangulate(
    points: npt.NDArray[np.float64],
    z: npt.NDArray[np.float64],
    rings: Tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32]],
    breaklines: Tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32]],
    hole_seeds: npt.NDArray[np.float64],
    options: Dict[str, Any],
) -> Tuple[
    npt.NDArray[np.uint32],
    npt.NDArray[np.uint32],
    npt.NDArray[np.uint32],
    Dict[str, Any],
    Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.uint32],
        List[Tuple[Optional[Tuple[str, int, int]], Optional[Tuple[str, int, int]]]],
    ],
]:
    """Triangulates (GIL released): ``(triangles (m, 3), regions (m,), depths (m,),
    summary, (steiner points (k, 2), steiner z (k,), steiner segments (k, 2),
    sources))``. ``z`` is empty or one per point; ``rings`` and ``breaklines`` are
    ``(indices, starts)``. ``options``, exactly typed: ``domain``, ``keep_islets``,
    ``fill`` and ``crossings`` (required), ``min_angle``, ``max_area``, ``max_steiner``,
    ``placement`` (default None), ``split_segments`` (default True) and ``threads``
    (default 0); another key raises IsletsError (ISLETS_BAD_ARGUMENT)."""

def interpolate(
    points: npt.NDArray[np.float64],
    z: npt.NDArray[np.float64],
    triangles: npt.NDArray[np.uint32],
    regions: npt.NDArray[np.uint32],
    x: npt.NDArray[np.float64],
    y: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """z at ``(x[i], y[i])``; NaN outside and in kept islet triangles (region > 0)."""

def write_mesh(
    path: str,
    mesh: Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.uint32],
        npt.NDArray[np.uint32],
        npt.NDArray[np.uint32],
    ],
    constraints: Tuple[
        Tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32]],
        Tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32]],
        int,
    ],
    settings: Tuple[bool, Optional[str], Optional[int], Optional[float]],
) -> None:
    """Writes the mesh in the format the extension of ``path`` names."""

def contours(
    points: npt.NDArray[np.float64],
    z: npt.NDArray[np.float64],
    triangles: npt.NDArray[np.uint32],
    interval: float,
    base: float,
) -> List[Tuple[float, npt.NDArray[np.float64]]]:
    """Contour lines ``(level, (k, 2) points)`` at ``base + k * interval``."""

def min_angle_deg(
    points: npt.NDArray[np.float64], triangles: npt.NDArray[np.uint32]
) -> float:
    """The smallest triangle angle in degrees."""

def check_point_count(n: int) -> None:
    """Raises IsletsError (ISLETS_TOO_MANY_POINTS) above MAX_POINTS."""

def parse_option(option: str, value: str) -> str:
    """``value`` of the named ``option`` (``"domain"``, ``"fill"``, ``"crossings"``,
    ``"placement"``) in the core's spelling; raises IsletsError
    (ISLETS_INVALID_OPTION, the core's message) for a name it does not know."""

def _panic_for_test() -> None:
    """Panics inside Rust; raises IsletsError (status ISLETS_PANIC)."""
