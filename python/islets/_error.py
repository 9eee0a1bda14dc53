"""The one exception of the package."""

from __future__ import annotations

from typing import Any, Dict, Optional


class IsletsError(ValueError):
    """Invalid input, or a triangulation that cannot be done.

    ``str(error)`` is the message, which names the item at fault (for a core error,
    exactly as the Rust error's ``Display`` does: ``"point 2 has a NaN or infinite
    coordinate"``, ``"ring 1 edge 0 crosses ring 0 edge 1"``).

    Attributes:
        status: the name of the C ABI status for this failure, e.g.
            ``"ISLETS_NON_FINITE_COORDINATE"`` (``include/islets.h``).
        detail: the items at fault as a dict, e.g. ``{"point": 2}``,
            ``{"ring": 1, "position": 3, "index": 99}`` or
            ``{"first": {"ring": 1, "edge": 0}, "second": {"ring": 0, "edge": 1}}``.
        message: the message (also ``str(error)``).
    """

    def __init__(
        self,
        message: str,
        status: str = "ISLETS_BAD_ARGUMENT",
        detail: Optional[Dict[str, Any]] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.status = status
        self.detail: Dict[str, Any] = dict(detail or {})

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (type(self), (self.message, self.status, self.detail))
