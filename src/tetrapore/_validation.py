"""Input checks shared by the public fronts.

Every check raises an error that names what is wrong and how to fix it, before
any array reaches the compiled core (which expects C-contiguous float64).
"""

from __future__ import annotations

import math
import numbers

import numpy as np


def as_float_array(value, name: str, *, ndim: int, width: int | None = None) -> np.ndarray:
    """Return `value` as a C-contiguous float64 array of `ndim` dimensions.

    Checks dimensions first, then shape, then finiteness, so that the message
    names the first real problem.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be numeric, got {type(value).__name__}: {exc}") from None
    if arr.ndim != ndim:
        shape = "(N,)" if ndim == 1 else f"(N, {width})"
        raise ValueError(f"{name} must have shape {shape}, got an array of shape {arr.shape}")
    if width is not None and arr.shape[1] != width:
        raise ValueError(f"{name} must have shape (N, {width}), got {arr.shape}")
    # A NaN or an infinity makes the sum non-finite: one pass and no mask when
    # all are finite; the mask only when the sum is not (an overflow, say).
    if not math.isfinite(arr.sum()):
        bad = ~np.isfinite(arr)
        if bad.any():
            rows = np.unique(np.nonzero(bad)[0])
            raise ValueError(
                f"{name} has NaN or infinite values at index {_list(rows)}; "
                "remove or correct those entries"
            )
    return np.ascontiguousarray(arr)


def positive_number(value, name: str, *, allow_zero: bool = False) -> float:
    """A finite real number > 0 (or >= 0 with allow_zero)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    v = float(value)
    if not np.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound}, got {value!r}")
    return v


def contact_angle(theta, *, degrees: bool = False) -> float:
    """A contact angle in radians, checked to be in [0, 90) degrees.

    The angle is measured through the wetting phase; 90 degrees or more
    would make the "wetting" phase non-wetting, which primary drainage
    (and the MS-P entry condition) does not describe.
    """
    if isinstance(theta, bool) or not isinstance(theta, numbers.Real):
        raise ValueError(f"theta must be a real number, got {theta!r}")
    value = math.radians(theta) if degrees else float(theta)
    if not (math.isfinite(value) and 0.0 <= value < math.pi / 2):
        unit = "degrees" if degrees else "radians, [0, pi/2)"
        raise ValueError(
            f"theta must be a contact angle in [0, 90) degrees ({unit}), got {theta!r}"
            + ("" if degrees else "; pass an angle in degrees through math.radians")
        )
    return value


def check_threads(threads) -> int:
    """Thread count: 0 (all cores) or a positive integer."""
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 0:
        raise ValueError(f"threads must be 0 (all cores) or a positive integer, got {threads!r}")
    return int(threads)


def _list(indices, limit: int = 8) -> str:
    """'3, 7, 12' or '3, 7, 12, ... (40 in all)'."""
    indices = [int(i) for i in indices]
    text = ", ".join(str(i) for i in indices[:limit])
    if len(indices) > limit:
        text += f", ... ({len(indices)} in all)"
    return text
