"""Input checks shared by the model functions.

Every public model function validates its physical parameters here so that a bad value raises a
``ValueError`` that names the parameter and its allowed range, instead of silently returning NaN.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["check_positive", "check_nonnegative", "check_range", "check_finite", "check_choice", "scalar_or_array"]


def _as_array(name, value):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of numbers, got {value!r}") from None
    return arr


_SCALARS = (float, int, np.float64)


def check_finite(name, value):
    """Return ``value`` as a float (array); raise ``ValueError`` if any element is NaN or infinite."""
    if type(value) in _SCALARS:  # fast path: the dashboard calls these many times per update
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite (got {value!r})")
        return float(value)
    arr = _as_array(name, value)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (got {value!r})")
    return arr


def check_positive(name, value, unit=""):
    """Require ``0 < value < inf`` element-wise; return the value as a float (array)."""
    arr = check_finite(name, value)
    if (arr <= 0) if type(arr) is float else np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0{(' ' + unit) if unit else ''} and finite (got {value!r})")
    return arr


def check_nonnegative(name, value, unit=""):
    """Require ``0 <= value < inf`` element-wise; return the value as a float (array)."""
    arr = check_finite(name, value)
    if (arr < 0) if type(arr) is float else np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0{(' ' + unit) if unit else ''} and finite (got {value!r})")
    return arr


def check_range(name, value, low=None, high=None, *, low_open=False, high_open=False, unit=""):
    """Require ``low <(=) value <(=) high`` element-wise (``None`` = unbounded); return a float array."""
    arr = check_finite(name, value)
    bad = np.zeros(arr.shape, dtype=bool)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if high is not None:
        bad |= (arr >= high) if high_open else (arr > high)
    if np.any(bad):
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        lo_s = "-inf" if low is None else f"{low:g}"
        hi_s = "inf" if high is None else f"{high:g}"
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must lie in {lo}{lo_s}, {hi_s}{hi}{u} (got {value!r})")
    return arr


def check_choice(name, value, choices):
    """Require ``value`` to be one of ``choices``."""
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))} (got {value!r})")
    return value


def scalar_or_array(arr):
    """Return a Python float for 0-d results, the array otherwise."""
    arr = np.asarray(arr)
    return float(arr) if arr.ndim == 0 else arr
