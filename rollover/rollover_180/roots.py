r"""Vectorised bracketing root finders for the array chain (:mod:`.vector_chain`, :mod:`.vectorised`).

Each works on many brackets at once, calling ``func(idx, x)`` → (f, ok) on the elements ``idx`` still
open, so that elements that converge drop out of the array calls:

- :func:`illinois` — regula falsi with halving of the stale end (Dowell & Jarratt), bisection every
  8th step: A's re-emergence in older code paths and the tests' reference;
- :func:`chandrupatla` — inverse quadratic interpolation where the last three points make it safe,
  else bisection (Chandrupatla): the V2 root and A's re-emergence, ~5 evaluations;
- :func:`k_section` — ``points`` equally spaced evaluations per element and call, for the last few
  brackets (a root on a jump of the function), whose array calls cost their overhead whatever their size.

References
----------
.. [1] Dowell, M.; Jarratt, P. A modified regula falsi method for computing the root of an equation.
   BIT 1971, 11, 168–174 (the Illinois method).
.. [2] Chandrupatla, T. R. A new hybrid quadratic/bisection algorithm for finding the zero of a
   nonlinear function without using derivatives. Adv. Eng. Softw. 1997, 28, 145–149.
"""
from __future__ import annotations

import numpy as np

__all__ = ["illinois", "chandrupatla", "k_section"]

_MAX_ROOT_ITER = 200


def illinois(func, lo, f_lo, hi, f_hi, *, xtol, rtol, max_iter=_MAX_ROOT_ITER):
    """Vectorised Illinois (regula falsi with halving of the stale end, bisection as a safeguard).

    ``func(idx, x)`` → (f, ok) on the active elements ``idx``; f_lo < 0 ≤ f_hi. Stops per element when
    the bracket is narrower than xtol + rtol |x| or f = 0. Returns (root, converged); ok False marks an
    element converged = False (its evaluation left the vectorised chain).
    """
    n = lo.size
    root, conv_out = hi.copy(), np.ones(n, dtype=bool)
    lo, f_lo, hi, f_hi = lo.copy(), f_lo.copy(), hi.copy(), f_hi.copy()
    act = np.arange(n)
    side = np.zeros(n, dtype=int)      # which end moved last (+1 hi, −1 lo): Illinois halves the other
    for it in range(max_iter):
        conv = hi - lo <= xtol + rtol * np.abs(hi)
        if conv.any():
            root[act[conv]] = hi[conv]
            keep = ~conv
            act, lo, f_lo, hi, f_hi, side = act[keep], lo[keep], f_lo[keep], hi[keep], f_hi[keep], side[keep]
        if act.size == 0:
            break
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            c = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        bad = ~((c > lo) & (c < hi)) | (it % 8 == 7)       # safeguard: bisect
        c = np.where(bad, 0.5 * (lo + hi), c)
        f, ok = func(act, c)
        conv_out[act[~ok]] = False
        up = f >= 0.0                  # NaN counts as < 0, as in the scalar searches
        f = np.where(np.isnan(f), -1.0, f)
        hi, f_hi, lo, f_lo = np.where(up, c, hi), np.where(up, f, f_hi), np.where(up, lo, c), np.where(up, f_lo, f)
        f_lo = np.where(up & (side == 1), 0.5 * f_lo, f_lo)
        f_hi = np.where(~up & (side == -1), 0.5 * f_hi, f_hi)
        side = np.where(up, 1, -1)
        exact = (f == 0.0) | ~ok
        if exact.any():
            root[act[exact]] = c[exact]
            keep = ~exact
            act, lo, f_lo, hi, f_hi, side = act[keep], lo[keep], f_lo[keep], hi[keep], f_hi[keep], side[keep]
    conv_out[act] = False
    root[act] = hi
    return root, conv_out


def chandrupatla(func, lo, f_lo, hi, f_hi, *, xtol, rtol, max_iter=_MAX_ROOT_ITER, tail=(0, 0)):
    """Vectorised Chandrupatla root finder: inverse quadratic interpolation where the last three points
    make it safe, bisection otherwise [3]_ (fewer evaluations than :func:`illinois` on smooth functions).

    Same interface as :func:`illinois`: ``func(idx, x)`` → (f, ok) on the active elements ``idx``;
    f_lo < 0 ≤ f_hi (NaN counts as < 0). Stops per element when the bracket is narrower than about
    xtol + rtol |x| or f = 0. ``tail`` = (k, m): after k steps, once at most m elements are left, the
    rest is finished by :func:`k_section` (a root at a jump of the function needs ~45 bisections, and an
    array call on a handful of elements costs as much as on thousands: 32 points per element and call
    take 8 calls instead of 40). Returns (root, converged).

    References
    ----------
    .. [2] Chandrupatla (1997), see the module's references.
    """
    n = lo.size
    root, conv_out = hi.copy(), np.ones(n, dtype=bool)
    # x1 the newest point, x2 the other end of the bracket, x3 the point before
    x1, f1, x2, f2 = hi.copy(), f_hi.copy(), lo.copy(), f_lo.copy()
    x3, f3 = x2.copy(), f2.copy()
    with np.errstate(divide="ignore", invalid="ignore"):    # first step: the secant (regula falsi) point
        t = np.clip(np.nan_to_num(f1 / (f1 - f2), nan=0.5), 0.02, 0.98)
    act = np.arange(n)
    for it in range(max_iter):
        if it >= tail[0] and 0 < act.size <= tail[1]:
            neg = f1 < 0.0
            r, ok = k_section(lambda idx, x: func(act[idx], x), np.where(neg, x1, x2), np.where(neg, x2, x1),
                              xtol=xtol, rtol=rtol)
            root[act], conv_out[act] = r, conv_out[act] & ok
            return root, conv_out
        xt = x1 + t * (x2 - x1)
        ft, ok = func(act, xt)
        conv_out[act[~ok]] = False
        ft = np.where(np.isnan(ft), -1.0, ft)          # NaN counts as < 0, as in the scalar searches
        same = (ft >= 0.0) == (f1 >= 0.0)
        x3, f3 = np.where(same, x1, x2), np.where(same, f1, f2)
        x2, f2 = np.where(same, x2, x1), np.where(same, f2, f1)
        x1, f1 = xt, ft
        better = np.abs(f1) < np.abs(f2)
        xm = np.where(better, x1, x2)
        tol = 0.5 * (xtol + rtol * np.abs(xm))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            tl = tol / np.abs(x2 - x1)
            xi, phi = (x1 - x2) / (x3 - x2), (f1 - f2) / (f3 - f2)
            iqi = (phi * phi < xi) & ((1.0 - phi) ** 2 < 1.0 - xi)
            t_iqi = (f1 / (f2 - f1) * f3 / (f2 - f3)
                     + (x3 - x1) / (x2 - x1) * f1 / (f3 - f1) * f2 / (f3 - f2))
        done = (tl > 0.5) | (f1 == 0.0) | ~ok
        if done.any():
            root[act[done]] = np.where(f1[done] == 0.0, x1[done], xm[done])
            keep = ~done
            act, x1, f1, x2, f2, x3, f3, tl, iqi, t_iqi = (
                a[keep] for a in (act, x1, f1, x2, f2, x3, f3, tl, iqi, t_iqi))
        if act.size == 0:
            break
        t = np.clip(np.where(iqi & np.isfinite(t_iqi), t_iqi, 0.5), tl, 1.0 - tl)
    conv_out[act] = False
    root[act] = np.where(np.abs(f1) < np.abs(f2), x1, x2)
    return root, conv_out


def k_section(func, lo, hi, *, xtol, rtol, points=32, max_rounds=20):
    """Root of ``func`` in the brackets [lo, hi] (f(lo) < 0 ≤ f(hi), NaN counting as < 0) by evaluating
    ``points`` equally spaced points per element in one call and keeping the first interval where the
    sign changes: the bracket shrinks by ``points + 1`` per call (bisection: 2). For a few elements, whose
    array calls cost their fixed overhead whatever their length.

    ``func(idx, x)`` → (f, ok) with ``idx`` and ``x`` of the same length (one row per point). Returns
    (root, converged): the root is the upper end of the final bracket (narrower than xtol + rtol |x|).
    """
    n = lo.size
    lo, hi = lo.copy(), hi.copy()
    ok_out = np.ones(n, dtype=bool)
    frac = np.arange(1, points + 1) / (points + 1.0)
    for _ in range(max_rounds):
        open_ = (hi - lo > xtol + rtol * np.abs(hi)) & ok_out
        if not open_.any():
            break
        i = np.flatnonzero(open_)
        x = lo[i, None] + (hi[i] - lo[i])[:, None] * frac                 # (elements, points)
        f, ok = func(np.repeat(i, points), x.ravel())
        f, ok = f.reshape(x.shape), ok.reshape(x.shape)
        ok_out[i] &= ok.all(axis=1)
        up = f >= 0.0                                                      # NaN counts as < 0
        k = np.where(up.any(axis=1), up.argmax(axis=1), points)            # first point at or above 0
        new_lo = np.where(k > 0, x[np.arange(i.size), np.maximum(k - 1, 0)], lo[i])
        new_hi = np.where(k < points, x[np.arange(i.size), np.minimum(k, points - 1)], hi[i])
        lo[i], hi[i] = new_lo, new_hi
    ok_out &= hi - lo <= xtol + rtol * np.abs(hi)
    return hi, ok_out
