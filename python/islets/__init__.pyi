"""Type stubs of the ``islets`` package (the implementation is ``__init__.py``)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._error import IsletsError as IsletsError

__version__: str
DOMAINS: Tuple[str, ...]
FILLS: Tuple[str, ...]
CROSSINGS: Tuple[str, ...]

_Indices = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]

_Source = Optional[Tuple[str, int, int]]

class Steiner:
    points: npt.NDArray[np.float64]
    z: npt.NDArray[np.float64]
    segments: npt.NDArray[np.uint32]
    sources: List[Tuple[_Source, _Source]]
    def __init__(
        self,
        points: Optional[npt.NDArray[np.float64]] = ...,
        z: Optional[npt.NDArray[np.float64]] = ...,
        segments: Optional[npt.NDArray[np.uint32]] = ...,
        sources: Optional[List[Tuple[_Source, _Source]]] = ...,
    ) -> None: ...
    def __len__(self) -> int: ...

class Mesh:
    triangles: npt.NDArray[np.uint32]
    points: npt.NDArray[np.float64]
    z: Optional[npt.NDArray[np.float64]]
    regions: npt.NDArray[np.uint32]
    depths: npt.NDArray[np.uint32]
    crs: Any
    steiner: Steiner
    def __init__(
        self,
        triangles: npt.NDArray[np.uint32],
        points: npt.NDArray[np.float64],
        z: Optional[npt.NDArray[np.float64]],
        regions: npt.NDArray[np.uint32],
        depths: npt.NDArray[np.uint32],
        summary: Dict[str, Any],
        crs: Any = ...,
        steiner: Optional[Steiner] = ...,
        source: Optional[Tuple[Any, Any, int, bool]] = ...,
    ) -> None: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    def __len__(self) -> int: ...
    def to_shapely(self) -> npt.NDArray[np.object_]: ...
    def to_geopandas(self, crs: Any = ...) -> Any: ...
    def interpolate(self, x: npt.ArrayLike, y: npt.ArrayLike) -> Union[float, npt.NDArray[np.float64]]: ...
    def contours(self, interval: float, base: float = ...) -> List[Tuple[float, npt.NDArray[np.float64]]]: ...
    def write(self, path: Union[str, "os.PathLike[str]"], *, cell: Optional[float] = ...) -> None: ...

def triangulate(
    points: npt.ArrayLike,
    rings: Optional[_Indices] = ...,
    breaklines: Optional[_Indices] = ...,
    *,
    domain: str = ...,
    holes: Optional[npt.ArrayLike] = ...,
    keep_islets: bool = ...,
    fill: str = ...,
    crossings: str = ...,
    ring_starts: Optional[npt.ArrayLike] = ...,
    breakline_starts: Optional[npt.ArrayLike] = ...,
    quality: Optional[float] = ...,
    max_area: Optional[float] = ...,
    max_steiner: Optional[int] = ...,
    split_segments: bool = ...,
    threads: int = ...,
    placement: Optional[str] = ...,
) -> Mesh: ...
def from_shapely(geometries: Any, points: Optional[npt.ArrayLike] = ..., **options: Any) -> Mesh: ...
