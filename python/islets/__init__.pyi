"""Type stubs of the ``islets`` package (the implementation is ``__init__.py``)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._error import IsletsError as IsletsError

__version__: str
DOMAINS: Tuple[str, ...]
FILLS: Tuple[str, ...]

_Indices = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]

class Mesh:
    triangles: npt.NDArray[np.uint32]
    points: npt.NDArray[np.float64]
    z: Optional[npt.NDArray[np.float64]]
    regions: npt.NDArray[np.uint32]
    depths: npt.NDArray[np.uint32]
    crs: Any
    def __init__(
        self,
        triangles: npt.NDArray[np.uint32],
        points: npt.NDArray[np.float64],
        z: Optional[npt.NDArray[np.float64]],
        regions: npt.NDArray[np.uint32],
        depths: npt.NDArray[np.uint32],
        summary: Dict[str, Any],
        crs: Any = ...,
    ) -> None: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    def __len__(self) -> int: ...
    def to_shapely(self) -> npt.NDArray[np.object_]: ...
    def to_geopandas(self, crs: Any = ...) -> Any: ...
    def interpolate(self, x: npt.ArrayLike, y: npt.ArrayLike) -> Union[float, npt.NDArray[np.float64]]: ...
    def contours(self, interval: float, base: float = ...) -> List[Tuple[float, npt.NDArray[np.float64]]]: ...

def triangulate(
    points: npt.ArrayLike,
    rings: Optional[_Indices] = ...,
    breaklines: Optional[_Indices] = ...,
    *,
    domain: str = ...,
    holes: Optional[npt.ArrayLike] = ...,
    keep_islets: bool = ...,
    fill: str = ...,
    ring_starts: Optional[npt.ArrayLike] = ...,
    breakline_starts: Optional[npt.ArrayLike] = ...,
) -> Mesh: ...
def from_shapely(geometries: Any, points: Optional[npt.ArrayLike] = ..., **options: Any) -> Mesh: ...
