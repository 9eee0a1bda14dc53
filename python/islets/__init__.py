"""Constrained Delaunay triangulation of terrain points with islets.

An outer boundary, lakes (holes), islands in lakes, nested to any depth, and open
breaklines; exact predicates; the Rust core ``islets`` does the work with the GIL
released.

>>> import islets
>>> mesh = islets.triangulate([[0, 0], [4, 0], [4, 4], [0, 4],
...                            [1, 1], [3, 1], [3, 3], [1, 3]],
...                           rings=[[0, 1, 2, 3], [4, 5, 6, 7]])
>>> mesh.triangles.shape
(8, 3)

Entry points: :func:`triangulate` (numpy arrays and index lists), :func:`from_shapely`
(shapely geometries, a GeoSeries or a GeoDataFrame). Both return a :class:`Mesh`. Every
bad input raises :class:`IsletsError`, a ``ValueError`` that carries the C status name
(``.status``) and the item at fault (``.detail``).
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._error import IsletsError

__all__ = [
    "IsletsError",
    "Mesh",
    "Steiner",
    "from_shapely",
    "triangulate",
    "DOMAINS",
    "FILLS",
    "CROSSINGS",
]
__version__ = "0.5.0"

# The names below are the core's (its enums' ``ALL``); the core reads them (``FromStr``,
# which also takes ``_`` for ``-``: ``"hole_seeds"``).

#: The accepted values of ``domain`` (see the README's "Islet semantics"):
#: ``("nesting", "convex-hull", "hole-seeds")``.
DOMAINS: Tuple[str, ...] = _native.DOMAINS
#: The accepted values of ``fill`` (see the README's "Islet semantics"): ``"even-odd"``
#: (land inside an odd number of rings, orientation ignored) and ``"winding"`` (land where
#: the rings' winding numbers sum to more than 0, orientation as given).
FILLS: Tuple[str, ...] = _native.FILLS
#: The accepted values of ``crossings``: ``"resolve"`` (a point is added where
#: constraints cross, overlaps are merged) and ``"refuse"`` (the named error instead).
CROSSINGS: Tuple[str, ...] = _native.CROSSINGS
# The accepted values of ``placement`` (``islets::Placement``): ``"off-center"``,
# ``"petal"`` and ``"farthest"`` (the default, what ``None`` means).
_PLACEMENTS: Tuple[str, ...] = _native.PLACEMENTS

_U32 = 2**32


class Steiner:
    """The points the core added where constraints cross (``crossings="resolve"``), then
    those quality refinement added (``quality``, ``max_area``).

    Added point ``i`` is vertex ``n + i`` of :attr:`Mesh.triangles` (``n`` input points)
    and row ``n + i`` of :attr:`Mesh.points` and :attr:`Mesh.z`.

    Attributes:
        points: ``(k, 2)`` ``float64`` coordinates: at a crossing the exact intersection,
            rounded once.
        z: ``(k,)`` ``float64`` heights, interpolated along the first of the two segments
            (the one embedded first: rings before breaklines, then input order); a
            refinement point's on the mesh before refinement; NaN when the input has no
            z.
        segments: ``(k, 2)`` ``uint32`` global segment ids of the two input segments the
            point lies on: the position in the flat ring index array (``rings``
            concatenated, or ``rings`` with ``ring_starts``) of the segment's first vertex,
            or the number of ring indices plus the position in the flat breakline index
            array. A refinement point has ``2**32 - 1`` for the second (and for the
            first when it lies on no input segment).
        sources: ``segments`` decoded, one pair per point of ``(kind, polyline, edge)``
            tuples: ``kind`` is ``"ring"`` or ``"breakline"``, ``polyline`` its number and
            ``edge`` the edge in it (edge ``j`` joins vertices ``j`` and ``j + 1``, a
            ring's last edge closes it), e.g. ``(("breakline", 1, 0), ("breakline", 0,
            0))``; ``None`` for the missing segments of a refinement point.
    """

    __slots__ = ("points", "z", "segments", "sources")

    def __init__(
        self,
        points: Optional[np.ndarray] = None,
        z: Optional[np.ndarray] = None,
        segments: Optional[np.ndarray] = None,
        sources: Optional[List[Tuple[Tuple[str, int, int], Tuple[str, int, int]]]] = None,
    ) -> None:
        self.points = np.zeros((0, 2)) if points is None else points
        self.z = np.zeros(0) if z is None else z
        self.segments = np.zeros((0, 2), dtype=np.uint32) if segments is None else segments
        self.sources = [] if sources is None else sources

    def __len__(self) -> int:
        return int(self.points.shape[0])

    def __repr__(self) -> str:
        return f"<islets.Steiner: {len(self)} added points>"


class Mesh:
    """A triangulation.

    Attributes:
        triangles: ``(m, 3)`` ``uint32``, counter-clockwise, by point index (an equal
            later point is replaced by its first occurrence).
        points: ``(n + k, 2)`` ``float64``: the input points in input order, then the
            ``k`` points the core added where constraints cross (:attr:`steiner`). With
            no added point and a C-contiguous ``float64`` ``(n, 2)`` input, this is that
            very array, not a copy.
        z: ``(n + k,)`` ``float64`` heights (the third input column, then the added
            points' ``steiner.z``), or ``None``.
        steiner: the added points (:class:`Steiner`; empty when none was added).
        regions: ``(m,)`` ``uint32``: 0 for land, ``k + 1`` for a kept triangle inside
            islet ring ``k`` (``keep_islets=True``; hole seed ``k`` with
            ``domain="hole-seeds"``).
        depths: ``(m,)`` ``uint32`` nesting depth of each triangle's region: 0 outer land,
            1 islet, 2 island in an islet, ... (with ``fill="even-odd"`` odd depths are
            islets; in general the number of rings around it, less one).
        crs: the coordinate reference system of the input GeoSeries / GeoDataFrame
            (``from_shapely``), else ``None``; used by ``to_geopandas``.
    """

    __slots__ = (
        "triangles",
        "points",
        "z",
        "regions",
        "depths",
        "crs",
        "steiner",
        "_summary",
        "_source",
    )

    def __init__(
        self,
        triangles: np.ndarray,
        points: np.ndarray,
        z: Optional[np.ndarray],
        regions: np.ndarray,
        depths: np.ndarray,
        summary: Dict[str, Any],
        crs: Any = None,
        steiner: Optional[Steiner] = None,
        source: Optional[Tuple[Any, Any, int, bool]] = None,
    ) -> None:
        self.triangles = triangles
        self.points = points
        self.z = z
        self.regions = regions
        self.depths = depths
        self.crs = crs
        self.steiner = Steiner() if steiner is None else steiner
        self._summary = summary
        # The rings and breaklines (flat indices, starts), the number of input points
        # and keep_islets: what `write` needs beyond the arrays.
        self._source = source

    @property
    def summary(self) -> Dict[str, Any]:
        """Counts, milliseconds per phase and workspace bytes, with the keys and meaning
        of the command line's ``--stats`` where they apply: ``points``, ``vertices``,
        ``duplicates``, ``rings``, ``breaklines``, ``hole_seeds``, ``triangles``,
        ``removed``, ``islet_triangles``, ``islet_triangles_removed``,
        ``constraint_edges``, ``splits``, ``steiner`` (points added), ``crossings``
        (crossings split), ``overlaps`` (overlapping pieces merged), ``z_conflicts``
        (added points where two constraints' heights differ), ``refined`` (of
        ``steiner``, the points quality refinement added), ``left_input_angle``,
        ``left_budget``, ``left_unsplit`` (triangles still failing a refinement criterion
        because two constraints meet at a smaller angle, because ``max_steiner`` ran
        out, because a segment could not be split), ``workspace_bytes``, ``threads``
        (the threads the Delaunay phase ran on, see :func:`triangulate`), ``validate_ms``,
        ``delaunay_ms``, ``constrain_ms``, ``islets_ms``, ``refine_ms``, ``output_ms``,
        ``total_ms`` (the core call, timed as the CLI times it) and ``min_angle_deg``
        (the smallest angle of the triangles, computed when first asked for)."""
        if "min_angle_deg" not in self._summary:
            self._summary["min_angle_deg"] = _native.min_angle_deg(
                self.points, self.triangles
            )
        return self._summary

    def __len__(self) -> int:
        return int(self.triangles.shape[0])

    def __repr__(self) -> str:
        return (
            f"<islets.Mesh: {len(self)} triangles on {self.points.shape[0]} points"
            f"{', with z' if self.z is not None else ''}>"
        )

    def _corners(self) -> np.ndarray:
        xy = self.points[self.triangles]
        if self.z is None:
            return xy
        return np.concatenate([xy, self.z[self.triangles][..., None]], axis=2)

    def to_shapely(self) -> np.ndarray:
        """The triangles as a numpy array of shapely Polygons (3-D when there is z)."""
        import shapely

        return shapely.polygons(self._corners())

    def to_geopandas(self, crs: Any = None) -> Any:
        """A GeoDataFrame with one row per triangle: columns ``region``, ``depth`` and
        the triangle as ``geometry``. ``crs`` defaults to the input's (``self.crs``)."""
        import geopandas

        return geopandas.GeoDataFrame(
            {"region": self.regions, "depth": self.depths},
            geometry=self.to_shapely(),
            crs=crs if crs is not None else self.crs,
        )

    def write(self, path: Any, *, cell: Optional[float] = None) -> None:
        """Writes the mesh to ``path`` in the format its extension names, as the command
        line's ``--out`` does: ``.ele``, ``.node`` (Triangle), ``.obj``, ``.ply``,
        ``.geojson``, ``.svg``, ``.xml`` (LandXML), ``.tif`` (a GeoTIFF DEM: give
        ``cell``, the cell size), ``.glb`` (glTF) or ``.html`` (a 3-D view). The CRS
        (:attr:`crs`: a pyproj CRS, or anything ``pyproj.CRS.from_user_input`` takes)
        goes into the formats that hold one, and to a ``.prj`` beside the others.

        Raises:
            IsletsError: for an unknown extension or a bad ``cell``.
            OSError: when the file cannot be written.
        """
        ring_flat, line_flat, n_input, keep = self._source or (
            (np.zeros(0, np.uint32), np.zeros(0, np.uint32)),
            (np.zeros(0, np.uint32), np.zeros(0, np.uint32)),
            int(self.points.shape[0]) - len(self.steiner),
            bool(np.any(self.regions != 0)),
        )
        z = np.zeros(0) if self.z is None else _c_array(self.z, np.float64)
        wkt, epsg = _crs_parts(self.crs)
        if cell is not None:
            try:
                cell = float(cell)
            except (TypeError, ValueError) as e:
                raise _bad(f"cell must be a number: {e}") from e
        _native.write_mesh(
            os.fspath(path),
            (
                _c_array(self.points, np.float64),
                z,
                _c_array(self.triangles, np.uint32),
                _c_array(self.regions, np.uint32),
                _c_array(self.depths, np.uint32),
            ),
            (ring_flat, line_flat, n_input),
            (keep, wkt, epsg, cell),
        )

    def _z(self) -> np.ndarray:
        if self.z is None:
            raise IsletsError(
                "this mesh has no z: triangulate (n, 3) points to interpolate or contour",
                _native.BAD_ARGUMENT,
            )
        return self.z

    def interpolate(self, x: Any, y: Any) -> Any:
        """z at the points ``(x, y)`` (broadcast together) by linear interpolation in
        the containing triangle; NaN outside every triangle and inside a kept islet
        triangle (a region other than 0). A scalar query gives a float."""
        z = self._z()
        try:
            xb, yb = np.broadcast_arrays(
                np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
            )
        except (TypeError, ValueError) as e:
            raise IsletsError(
                f"x and y must be numbers or arrays of one shape: {e}",
                _native.BAD_ARGUMENT,
            ) from e
        shape = xb.shape
        out = _native.interpolate(
            self.points,
            _c_array(z, dtype=np.float64),
            _c_array(self.triangles, dtype=np.uint32),
            _c_array(self.regions, dtype=np.uint32),
            _c_array(xb.ravel()),
            _c_array(yb.ravel()),
        )
        if shape == ():
            return float(out[0])
        return out.reshape(shape)

    def contours(
        self, interval: float, base: float = 0.0
    ) -> List[Tuple[float, np.ndarray]]:
        """Contour lines at the levels ``base + k * interval``, joined across
        triangles: a list of ``(level, points)`` with ``points`` a ``(k, 2)``
        ``float64`` array; a closed line repeats its first point at the end."""
        z = self._z()
        try:
            interval, base = float(interval), float(base)
        except (TypeError, ValueError) as e:
            raise IsletsError(
                f"interval and base must be numbers: {e}", _native.BAD_ARGUMENT
            ) from e
        return _native.contours(
            self.points,
            _c_array(z, dtype=np.float64),
            _c_array(self.triangles, dtype=np.uint32),
            interval,
            base,
        )


def _crs_parts(crs: Any) -> Tuple[Optional[str], Optional[int]]:
    """The WKT and EPSG code of ``crs`` (via pyproj when it is installed, as it is with
    geopandas; without it, an ``int`` is an EPSG code and a ``str`` a WKT or a name such
    as ``"EPSG:25832"``)."""
    if crs is None:
        return None, None
    try:
        import pyproj
    except ImportError:
        if isinstance(crs, (int, np.integer)):
            return None, int(crs)
        if isinstance(crs, str):
            text = crs.strip()
            if text.upper().startswith("EPSG:") and text[5:].isdigit():
                return None, int(text[5:])
            return text, None
        raise _bad(f"crs {crs!r} needs pyproj to be read")
    try:
        c = pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError as e:
        raise _bad(f"crs {crs!r} is not a coordinate reference system: {e}") from e
    return c.to_wkt(), c.to_epsg()


def _bad(message: str, status: str = _native.BAD_ARGUMENT, **detail: Any) -> IsletsError:
    return IsletsError(message, status, detail)


def _c_array(a: Any, dtype: Any = None) -> np.ndarray:
    """``a`` as a C-contiguous, aligned array of ``dtype`` in the machine's byte order:
    ``a`` itself when it already is one, else a copy. ``np.ascontiguousarray`` alone
    keeps an unaligned array (``np.frombuffer`` at an odd offset, or one that dask
    deserialised) as it is, which the native module cannot read in place."""
    return np.require(np.asarray(a, dtype=dtype), requirements=("C", "A"))

def _points(
    points: Any, name: str = "points", allow_z: bool = True
) -> Tuple[np.ndarray, Optional[np.ndarray]]:
    """``(n, 2)`` C-contiguous float64 xy (the input itself when it already is one) and
    the z column or None."""
    if isinstance(points, np.ndarray):
        arr = points
    else:
        try:
            arr = np.asarray(points)
        except (TypeError, ValueError) as e:
            raise _bad(f"{name} must be an (n, 2) or (n, 3) array of numbers: {e}") from e
    if arr.ndim == 1 and arr.size == 0:
        arr = np.zeros((0, 2), dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in ((2, 3) if allow_z else (2,)):
        shapes = "(n, 2) or (n, 3)" if allow_z else "(n, 2)"
        raise _bad(
            f"{name} must have shape {shapes}, got shape {arr.shape}",
            shape=tuple(arr.shape),
        )
    if arr.dtype.kind not in "fiu":
        raise _bad(
            f"{name} must be numbers (float or int), got dtype {arr.dtype}",
            dtype=str(arr.dtype),
        )
    _native.check_point_count(arr.shape[0])
    if arr.shape[1] == 2:
        xy = _c_array(arr, dtype=np.float64)
        return xy, None
    xy = _c_array(arr[:, :2], dtype=np.float64)
    z = np.array(arr[:, 2], dtype=np.float64)
    return xy, z


def _indices(a: Any, what: str, k: Optional[int]) -> np.ndarray:
    """A 1-D integer index array as int64 (range checked later)."""
    name = what if k is None else f"{what} {k}"
    try:
        arr = np.asarray(a)
    except (TypeError, ValueError) as e:
        raise _bad(f"{name} must be an array of point indices: {e}") from e
    if arr.ndim != 1:
        raise _bad(
            f"{name} must be a 1-D array of point indices, got shape {arr.shape}",
            shape=tuple(arr.shape),
        )
    if arr.size == 0:
        return np.zeros(0, dtype=np.int64)
    if arr.dtype.kind not in "iu":
        raise _bad(
            f"{name} must hold integer point indices, got dtype {arr.dtype}",
            dtype=str(arr.dtype),
        )
    return arr


def _polylines(
    lines: Any, starts: Any, kind: str
) -> Tuple[np.ndarray, np.ndarray]:
    """(indices, starts) as C-contiguous uint32, from a sequence of index arrays or one
    flat index array with its starts. ``kind`` is "ring" or "breakline"."""
    if lines is None:
        if starts is not None:
            raise _bad(f"{kind}_starts given without {kind}s")
        return np.zeros(0, dtype=np.uint32), np.zeros(0, dtype=np.uint32)
    if starts is not None:
        flat = _indices(lines, f"{kind}s", None)
        st = _indices(starts, f"{kind}_starts", None)
        lengths = None
    else:
        if isinstance(lines, np.ndarray) and lines.ndim == 2:
            parts: Sequence[Any] = list(lines)
        elif isinstance(lines, np.ndarray) and lines.ndim == 1 and lines.dtype.kind in "iu":
            raise _bad(
                f"{kind}s is one flat index array: pass its {kind}_starts too, or a "
                f"sequence of index arrays, one per {kind}"
            )
        else:
            try:
                parts = list(lines)
            except TypeError as e:
                raise _bad(f"{kind}s must be a sequence of index arrays: {e}") from e
            if parts and all(isinstance(p, (int, np.integer)) for p in parts):
                raise _bad(
                    f"{kind}s is one flat list of indices: pass a sequence of index "
                    f"lists, one per {kind} (or the flat list with {kind}_starts)"
                )
        arrays = [_indices(p, kind, k) for k, p in enumerate(parts)]
        lengths = np.array([a.size for a in arrays], dtype=np.int64)
        flat = np.concatenate(arrays) if arrays else np.zeros(0, dtype=np.int64)
        st = np.zeros(len(arrays) + 1, dtype=np.int64)
        np.cumsum(lengths, out=st[1:])
        if not arrays:
            st = np.zeros(0, dtype=np.int64)
    flat = _checked_u32(flat, kind, st, lengths)
    if st.size and (st.min() < 0 or st.max() >= _U32):
        bad = int(np.flatnonzero((st < 0) | (st >= _U32))[0])
        raise _bad(
            f"{kind} starts array is invalid at position {bad}",
            _native.BAD_POLYLINE_STARTS,
            breaklines=kind == "breakline",
            position=bad,
        )
    return flat, _c_array(st, dtype=np.uint32)


def _checked_u32(
    flat: np.ndarray, kind: str, starts: np.ndarray, lengths: Optional[np.ndarray]
) -> np.ndarray:
    """``flat`` as uint32, or the core's PointIndexOutOfRange wording for an index no
    uint32 can hold (a negative one); indices past the points are the core's to find."""
    if flat.size and flat.dtype != np.uint32 and (flat.min() < 0 or flat.max() >= _U32):
        at = int(np.flatnonzero((flat < 0) | (flat >= _U32))[0])
        # Which polyline holds entry `at`: the last start at or before it.
        s = starts.astype(np.int64)
        k = max(int(np.searchsorted(s, at, side="right")) - 1, 0)
        pos = at - int(s[k]) if s.size else at
        index = int(flat[at])
        raise _bad(
            f"{kind} {k} vertex {pos} refers to point {index}, which does not exist",
            _native.POINT_INDEX_OUT_OF_RANGE,
            **{kind: k, "position": pos, "index": index},
        )
    return _c_array(flat, dtype=np.uint32)


def _option(option: str, value: Any, names: Tuple[str, ...]) -> str:
    """The named ``option``'s ``value`` in the core's spelling, or ``IsletsError``
    (``ISLETS_INVALID_OPTION``): for a name the core does not know, its message."""
    if not isinstance(value, str):
        raise _bad(
            f"{option} {value!r} is not one of {', '.join(map(repr, names))}",
            _native.INVALID_OPTION,
            option=option,
        )
    return _native.parse_option(option, value)


def _real(value: Any) -> Optional[float]:
    """``value`` as a float when it is a real number (not a bool), else None."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        return None
    return float(value)


def _option_detail(option: str, value: Optional[float]) -> Dict[str, Any]:
    """The detail of an option out of range: the argument, and its value when it is a
    number (as the core's ``InvalidOption`` and the C ABI's ``value``)."""
    return {"option": option} if value is None else {"option": option, "value": value}


def _quality(
    quality: Any, max_area: Any, max_steiner: Any, split_segments: Any, placement: Any = None
) -> Tuple[Optional[float], Optional[float], Optional[int], bool, Optional[str]]:
    """The refinement arguments checked: ``(min_angle, max_area, max_steiner,
    split_segments, placement)`` for the core (``None``: no criterion, so ``quality=0``
    and an infinite ``max_area`` are ``None``; ``placement`` is one of ``_PLACEMENTS``, or
    ``None`` for the core's default), or ``IsletsError`` (a ValueError, status
    ``ISLETS_INVALID_OPTION``) naming the argument, and for a criterion out of range the
    number it was (``value``), as the C ABI's detail does."""
    min_angle = None
    if quality is not None:
        q = _real(quality)
        if q is None or not (0.0 <= q < 60.0):
            raise _bad(
                f"quality must be a smallest angle in degrees, at least 0 and below 60, "
                f"got {quality!r}",
                _native.INVALID_OPTION,
                **_option_detail("quality", q),
            )
        min_angle = q if q > 0.0 else None
    area = None
    if max_area is not None:
        a = _real(max_area)
        if a is None or not a > 0.0:
            raise _bad(
                f"max_area must be a positive number, got {max_area!r}",
                _native.INVALID_OPTION,
                **_option_detail("max_area", a),
            )
        area = a if a < float("inf") else None
    budget = None
    if max_steiner is not None:
        if isinstance(max_steiner, (bool, np.bool_)) or not isinstance(
            max_steiner, (int, np.integer)
        ) or max_steiner < 0:
            raise _bad(
                f"max_steiner must be an integer >= 0, got {max_steiner!r}",
                _native.INVALID_OPTION,
                option="max_steiner",
            )
        budget = min(int(max_steiner), _native.MAX_POINTS)
    if not isinstance(split_segments, (bool, np.bool_)):
        raise _bad(
            f"split_segments must be True or False, got {split_segments!r}",
            _native.INVALID_OPTION,
            option="split_segments",
        )
    if placement is not None:
        placement = _option("placement", placement, _PLACEMENTS)
    refining = quality is not None or max_area is not None
    if not refining and (max_steiner is not None or not split_segments or placement is not None):
        name = (
            "max_steiner" if max_steiner is not None
            else "split_segments" if not split_segments
            else "placement"
        )
        raise _bad(
            f"{name} limits quality refinement: give quality or max_area too",
            _native.INVALID_OPTION,
            option=name,
        )
    return min_angle, area, budget, bool(split_segments), placement


def triangulate(
    points: Any,
    rings: Any = None,
    breaklines: Any = None,
    *,
    domain: str = "nesting",
    holes: Any = None,
    keep_islets: bool = False,
    fill: str = "even-odd",
    crossings: str = "resolve",
    ring_starts: Any = None,
    breakline_starts: Any = None,
    quality: Optional[float] = None,
    max_area: Optional[float] = None,
    max_steiner: Optional[int] = None,
    split_segments: bool = True,
    threads: int = 0,
    placement: Optional[str] = None,
) -> Mesh:
    """Constrained Delaunay triangulation of ``points`` with rings and breaklines.

    Args:
        points: ``(n, 2)`` or ``(n, 3)`` array-like (the third column is z). A
            C-contiguous ``float64`` ``(n, 2)`` array is used in place, without a copy.
        rings: closed rings (outer boundaries, lakes, islands, ...), a repeated closing
            point allowed: a sequence of point index arrays, one per ring, or one flat
            index array with ``ring_starts`` (ring ``k`` is
            ``rings[ring_starts[k]:ring_starts[k + 1]]``; ``ring_starts`` ends with
            ``len(rings)``). Their roles come from the fill rule (see ``fill`` and
            ``domain``); orientation matters only with ``fill="winding"``. Rings may
            cross, overlap, touch and pass a point twice (see ``crossings``).
        breaklines: open constraint polylines, in the same forms (``breakline_starts``).
        domain: ``"nesting"`` (default: outside every ring is out, then land and islets
            alternate with depth), ``"convex-hull"`` (the hull is the boundary, every
            outermost ring an islet) or ``"hole-seeds"`` (Triangle's rule with
            ``holes``).
        holes: ``(k, 2)`` hole seed points, only with ``domain="hole-seeds"``.
        keep_islets: keep the triangles inside islets (with their region id) instead of
            removing them.
        fill: the fill rule: ``"even-odd"`` (default: land inside an odd number of
            rings, orientation ignored; where rings nest this is nesting parity) or
            ``"winding"`` (land where the rings' winding numbers, orientation as given,
            sum to more than 0: counter-clockwise exteriors with clockwise holes unite
            where they overlap, as GIS polygons do; :func:`from_shapely` orients rings by
            their role).
        crossings: ``"resolve"`` (default: a point is added where two constraints cross,
            see :attr:`Mesh.steiner`; overlapping pieces are merged) or ``"refuse"``
            (crossing or overlapping constraints and rings through one point twice raise
            IsletsError, and no point is added).
        ring_starts, breakline_starts: see ``rings`` and ``breaklines``.
        quality: quality refinement: the smallest angle every triangle of the domain
            should have, in degrees (``0 <= quality < 60``; 30 is Triangle's ``-q``), or
            ``None`` (default) for none. Angles between two constraints that meet at a
            smaller angle stay (``summary["left_input_angle"]``). Refinement points are
            added points (:attr:`Mesh.steiner`, after the crossings' ones).
        max_area: refinement to a largest triangle area (a positive number), with or
            without ``quality``; ``None`` (default) for no limit.
        max_steiner: the most points refinement may add (an integer ``>= 0``); when they
            run out refinement stops and ``summary["left_budget"]`` counts the triangles
            still failing a criterion. ``None`` (default): no limit.
        split_segments: ``False`` keeps every ring, breakline and hull segment whole
            (Triangle's ``-Y``); the triangles this leaves below the criteria are
            ``summary["left_unsplit"]``.
        threads: the most threads for the Delaunay phase (an integer ``>= 0``): 0
            (default) for every core the machine reports, 1 for one. Each thread
            triangulates a strip of at least 32768 points, so smaller inputs, and quality
            refinement, run on one; ``summary["threads"]`` says how many ran. The mesh has
            the same triangles (with the same regions and depths) for any ``threads``,
            in another order.
        placement: where refinement puts a point for a triangle below the angle bound:
            ``"farthest"`` (what ``None``, the default, means: of its circumcenter or
            off-center and five points of its shortest edge's petal, the one farthest
            from the six vertices around the triangle, its corners and the apexes across
            its edges), ``"off-center"`` (its circumcenter or off-center, as Triangle:
            1.02 to 1.3 times farthest's points) or ``"petal"`` (the point of the petal
            that makes the fewest new bad triangles: 0.85 to 0.99 times farthest's
            points, in 1.1 to 1.6 times the time). Any other value raises IsletsError, as
            does a placement given without ``quality`` or ``max_area``.

    Returns:
        A :class:`Mesh`.

    Raises:
        IsletsError: for every bad input (NaN or infinite coordinates, a wrong shape or
            dtype, an index out of range, crossing or overlapping constraints with
            ``crossings="refuse"``, ...), naming the item at fault. The arrays passed in
            must not be changed by another thread during the call.
    """
    fill = _option("fill", fill, FILLS)
    crossings = _option("crossings", crossings, CROSSINGS)
    domain = _option("domain", domain, DOMAINS)
    if not isinstance(keep_islets, (bool, np.bool_)):
        raise _bad(
            f"keep_islets must be True or False, got {keep_islets!r}",
            _native.INVALID_OPTION,
            option="keep_islets",
        )
    min_angle, area, budget, split, placement = _quality(
        quality, max_area, max_steiner, split_segments, placement
    )
    if isinstance(threads, (bool, np.bool_)) or not isinstance(
        threads, (int, np.integer)
    ) or threads < 0:
        raise _bad(
            f"threads must be an integer >= 0, got {threads!r}",
            _native.INVALID_OPTION,
            option="threads",
        )
    xy, z = _points(points)
    ring_idx, ring_st = _polylines(rings, ring_starts, "ring")
    line_idx, line_st = _polylines(breaklines, breakline_starts, "breakline")
    if holes is None:
        seeds = np.zeros((0, 2), dtype=np.float64)
    else:
        if domain != "hole-seeds":
            raise _bad(
                f"holes are only used with domain='hole-seeds', not {domain!r}",
                _native.INVALID_OPTION,
                option="holes",
            )
        seeds, _ = _points(holes, "holes", allow_z=False)
    zin = np.zeros(0) if z is None else _c_array(z, dtype=np.float64)
    options = {
        "domain": domain,
        "keep_islets": bool(keep_islets),
        "fill": fill,
        "crossings": crossings,
        "min_angle": min_angle,
        "max_area": area,
        "max_steiner": budget,
        "split_segments": split,
        # More threads than strips of 32768 points never run: the clamp changes nothing.
        "threads": min(int(threads), _native.MAX_POINTS),
        "placement": placement,
    }
    triangles, regions, depths, summary, added = _native.triangulate(
        xy, zin, (ring_idx, ring_st), (line_idx, line_st), seeds, options
    )
    n_input = int(xy.shape[0])
    steiner = Steiner(*added)
    if len(steiner):
        xy = np.concatenate([xy, steiner.points])
        if z is not None:
            z = np.concatenate([z, steiner.z])
    source = ((ring_idx, ring_st), (line_idx, line_st), n_input, bool(keep_islets))
    return Mesh(
        triangles, xy, z, regions, depths, summary, steiner=steiner, source=source
    )


from ._shapely import from_shapely  # noqa: E402  (it needs triangulate)
