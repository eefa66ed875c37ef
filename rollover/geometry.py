"""Geometry and inertia of the rigid-body coach shared by every section of the paper.

Symbols follow Wu, Wang & Chen (2024): track T (printed "wheelbase" W_T), centre-of-gravity height
H_g, roll inertia about the CG I_xx, and I_D = I_xx + m R1^2, the roll inertia about the outer wheel
contact A (parallel-axis theorem), with R1 = sqrt(T^2/4 + H_g^2) the distance from A to the CG.

References
----------
.. [1] Wu, X.; Wang, Z.; Chen, S. Critical Impact Force and Rollover Velocity of Coach Tripped
   Rollover. Symmetry 2024, 16, 543.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "static_stability_factor",
    "pivot_radius",
    "roll_inertia_from_k1",
    "pivot_roll_inertia",
    "effective_k1",
]


def static_stability_factor(track, cg_height):
    """Static stability factor SSF = T / (2 H_g) [-].

    It is also the lateral acceleration, in g, at which a rigid vehicle tips statically, and the
    threshold ``k_G = T/(2 H_g)`` below which the obstacle force of eq (4) has a negative roll moment.

    Parameters
    ----------
    track : float or array_like
        Track width T [m].
    cg_height : float or array_like
        Height of the centre of gravity above the pivot H_g [m].

    Returns
    -------
    float or ndarray
        SSF [-].

    Examples
    --------
    >>> round(float(static_stability_factor(1.9951, 1.083)), 4)
    0.9211
    """
    return np.asarray(track, dtype=float) / (2.0 * np.asarray(cg_height, dtype=float)) + 0.0


def pivot_radius(track, cg_height):
    """Distance R1 = sqrt(T^2/4 + H_g^2) [m] from the outer wheel contact A to the CG (§3.2, eq 33).

    Examples
    --------
    >>> round(float(pivot_radius(2.0, 1.0)), 6)
    1.414214
    """
    track = np.asarray(track, dtype=float)
    cg_height = np.asarray(cg_height, dtype=float)
    return np.hypot(track / 2.0, cg_height)


def roll_inertia_from_k1(k1, mass, track, cg_height):
    """Roll inertia about the CG estimated from k1, I_xx = k1 m (T^2/4 + H_g^2) [kg m^2] (§3.1).

    ``k1 = 1/3`` is a uniform rectangle of half-diagonal R1 (eq 30); ``k1 = 0.404`` is the paper's
    statistical correction (eq 31). ``cg_height`` is the true CG height above the ground, also when
    the coach trips on a curb: the inertia about the CG does not depend on where the pivot is.

    Examples
    --------
    >>> round(float(roll_inertia_from_k1(1/3, 3.0, 2.0, 1.0)), 9)
    2.0
    """
    return np.asarray(k1, dtype=float) * np.asarray(mass, dtype=float) * pivot_radius(track, cg_height) ** 2


def pivot_roll_inertia(roll_inertia, mass, track, cg_height):
    """Roll inertia about the pivot A, I_D = I_xx + m (T^2/4 + H_g^2) [kg m^2] (§2.2 and eq 28).

    Parameters
    ----------
    roll_inertia : float or array_like
        I_xx about the CG [kg m^2].
    mass : float or array_like
        m [kg].
    track, cg_height : float or array_like
        T and the CG height above the pivot [m].

    Examples
    --------
    >>> round(float(pivot_roll_inertia(1.0, 2.0, 2.0, 1.0)), 12)
    5.0
    """
    return np.asarray(roll_inertia, dtype=float) + np.asarray(mass, dtype=float) * pivot_radius(track, cg_height) ** 2


def effective_k1(roll_inertia, mass, track, cg_height):
    """The k1 that reproduces a measured I_xx: k1 = I_xx / (m (T^2/4 + H_g^2)) [-].

    Examples
    --------
    >>> round(float(effective_k1(11529, 10138, 1.9951, 1.083)), 4)
    0.5245
    """
    return np.asarray(roll_inertia, dtype=float) / (np.asarray(mass, dtype=float) * pivot_radius(track, cg_height) ** 2)
