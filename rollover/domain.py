"""Where a critical impact force exists, and why not elsewhere.

The critical-force models of §2 are quadratics in the force coefficient. Their larger root is the
critical force; but a root may not exist, or may describe an impact whose roll moment is negative,
where the model's small-angle derivation does not hold. Every solver returns a
:class:`CriticalForce` whose ``status`` says which case each point is in, so a UI can shade and
explain regions instead of drawing a broken line.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CRITICAL", "ALWAYS_ROLLS", "OUTSIDE_MODEL", "STATUS_REASONS", "CriticalForce", "larger_root"]

#: A critical force exists: forces above it (for this duration) roll the coach 90°.
CRITICAL = 0
#: The energy balance has no real root: in this model every impact of this duration rolls the coach.
ALWAYS_ROLLS = 1
#: A real root exists, but it implies a roll moment <= 0 during the impact: outside the model.
OUTSIDE_MODEL = 2

STATUS_REASONS = {
    CRITICAL: "critical force exists",
    ALWAYS_ROLLS: "every impact rolls the vehicle over in this model (the lateral speed alone "
                  "carries enough energy: no real root)",
    OUTSIDE_MODEL: "outside the model: the root implies a roll moment <= 0 during the impact",
}


@dataclass(frozen=True)
class CriticalForce:
    """Critical force coefficient of a §2 model with its domain classification.

    Attributes
    ----------
    value : ndarray
        The critical force coefficient [-] (force / (m g)) where ``status == CRITICAL``, NaN elsewhere.
    root : ndarray
        The larger real root of the energy balance wherever one exists (also where it is outside
        the model), NaN where there is no real root.
    status : ndarray of int8
        :data:`CRITICAL`, :data:`ALWAYS_ROLLS` or :data:`OUTSIDE_MODEL` per point.
    """

    value: np.ndarray
    root: np.ndarray
    status: np.ndarray

    @property
    def reason(self):
        """The human-readable reason for each point's status (array of str)."""
        lookup = np.array([STATUS_REASONS[k] for k in sorted(STATUS_REASONS)], dtype=object)
        return lookup[np.asarray(self.status, dtype=int)]

    def counts(self):
        """Number of points in each status, keyed by reason text."""
        status = np.asarray(self.status)
        return {STATUS_REASONS[k]: int(np.count_nonzero(status == k)) for k in sorted(STATUS_REASONS)}


def larger_root(a, b, c):
    """Larger real root of ``a u² + b u + c = 0`` for ``a > 0``, element-wise; NaN where complex.

    Uses the cancellation-free form: for ``b < 0`` the larger root is ``(-b + √D)/(2a)``, for
    ``b >= 0`` it is ``2c / (-b - √D)``, so small-Δt values keep full precision.

    Examples
    --------
    >>> float(larger_root(1.0, -3.0, 2.0))
    2.0
    >>> import numpy as np; bool(np.isnan(larger_root(1.0, 0.0, 1.0)))
    True
    """
    a, b, c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, b, c)))
    disc = b * b - 4.0 * a * c
    sqrt_disc = np.sqrt(np.where(disc >= 0, disc, np.nan))
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.where(b < 0, (-b + sqrt_disc) / (2.0 * a), 2.0 * c / (-b - sqrt_disc))
        # b >= 0 and c == 0: the larger root is 0, the formula gives 0/(-b - |b|) = 0 except b == 0.
        root = np.where((b >= 0) & (c == 0), 0.0, root)
    return root


def classify(root, moment_positive):
    """Build a :class:`CriticalForce` from the larger roots and whether each implies a positive roll moment."""
    root = np.asarray(root, dtype=float)
    status = np.where(np.isnan(root), ALWAYS_ROLLS,
                      np.where(moment_positive, CRITICAL, OUTSIDE_MODEL)).astype(np.int8)
    value = np.where(status == CRITICAL, root, np.nan)
    return CriticalForce(value=value, root=root, status=status)
