"""The one error of bag reading and writing."""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .series import TrialData

__all__ = ["BagError"]


class BagError(ValueError):
    """A bag that cannot be used as asked: not a bag, truncated, corrupt, no navigation.

    ``partial`` holds the :class:`TrialData` recovered before the problem, when there is any.
    """

    def __init__(self, message: str, partial: "TrialData | None" = None) -> None:
        super().__init__(message)
        self.partial = partial
