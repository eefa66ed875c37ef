"""Vehicle presets with their provenance, kept in ``assets/presets.json``.

Two kinds of preset:

* ``"overrides"`` presets are variants of the paper's Table 1 coach: a few overrides of
  :meth:`Coach.paper` (which keeps the paper coach's marked assumptions).
* ``"values"`` presets are other vehicles given in full: every model parameter in SI, with a source
  per parameter (``sources``), the assumed ones marked (``assumptions``), and ``notes`` saying how
  the SI values were derived from the published figures (which are kept, in their original US
  units, in ``us_figures``). Nothing is inherited from the paper coach.

The published bus data (McHenry Software, "Discussion: Bus Properties") give the whole vehicle's
weight but the *sprung* mass's roll inertia and CG; the model needs the whole rigid body. The
functions below turn the published figures plus stated assumptions into the model's parameters;
``tests/test_presets.py`` checks that the numbers stored in the JSON file are what they give.

References
----------
.. [1] McHenry Software, m-smac documentation, "Discussion: Bus Properties" (citing its
   references 23 and 24, pp. 96-98).
.. [2] Wu, Wang & Chen (2024), Symmetry 16, 543, Table 1.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .coach import Coach
from .notes import assumption_note
from .resources import asset_path

__all__ = ["PRESETS_FILE", "PAPER_PRESET", "Preset", "preset_names", "short_names", "short_name", "preset_title", "load_presets", "get_preset", "notes",
           "coach_from_preset", "preset_document", "bus_from_sprung_data", "tripping_track", "tipping_axis_track",
           "whole_vehicle_roll_properties", "combined_cg_height", "with_load"]

PAPER_PRESET = "Paper coach (Table 1)"
_PAPER_SOURCE = "Wu, Wang & Chen (2024), Table 1"


def _presets_path():
    """Where ``presets.json`` lives (the one place that knows): the installed ``rollover.assets``."""
    return asset_path("presets.json")


PRESETS_FILE = _presets_path()


@dataclass(frozen=True)
class Preset:
    """One preset as the UI shows it: values, where each comes from, what is assumed, and notes.

    Attributes
    ----------
    name, source : str
        Name (the title the UI shows) and the preset's overall source.
    short : str
        The short name a person types (``--preset school-bus``); lower case, digits and dashes.
    kind : str
        ``"overrides"`` (a variant of :meth:`Coach.paper`) or ``"values"`` (a vehicle given in full).
    overrides : dict
        Coach parameters in SI (the overrides, or every parameter for ``"values"``).
    sources : dict
        Parameter name -> its source.
    assumptions : dict
        Parameter name -> why its value is assumed (empty for a preset of the paper coach: those
        are :meth:`Coach.paper`'s own).
    notes : tuple of str
        How the values were derived; shown wherever the preset is shown.
    us_figures : dict
        The published figures in their original units (e.g. ``{"weight_lb": 22633}``).
    assumed_inputs : dict
        The assumed quantities (SI) the derivation used besides the published figures.
    """

    name: str
    source: str
    short: str = ""
    kind: str = "overrides"
    overrides: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)
    assumptions: dict = field(default_factory=dict)
    notes: tuple = ()
    us_figures: dict = field(default_factory=dict)
    assumed_inputs: dict = field(default_factory=dict)

    def coach(self, **overrides):
        """A :class:`Coach` of this preset, keyword ``overrides`` applied on top."""
        if self.kind == "values":
            values = dict(self.overrides, name=self.name, source=self.source, assumptions=dict(self.assumptions))
            values.update(overrides)
            return Coach(**values)
        values = dict(self.overrides, name=self.name)
        if self.name != PAPER_PRESET:
            values["source"] = self.source
        values.update(overrides)
        return Coach.paper(**values)


def _preset_from_entry(entry):
    if "values" in entry and "overrides" in entry:
        raise ValueError(f"preset {entry.get('name')!r} must give either 'values' or 'overrides', not both")
    kind = "values" if "values" in entry else "overrides"
    return Preset(name=entry["name"], source=entry.get("source", ""), short=entry.get("short", ""), kind=kind,
                  overrides=dict(entry.get(kind, {})), sources=dict(entry.get("sources", {})),
                  assumptions=dict(entry.get("assumptions", {})), notes=tuple(entry.get("notes", ())),
                  us_figures=dict(entry.get("us_figures", {})),
                  assumed_inputs=dict(entry.get("assumed_inputs", {})))


#: path -> ((mtime, size), presets) of the files read (a dashboard session asks for the presets a dozen times).
_READ = {}


def _load(path=None):
    path = Path(path) if path is not None else _presets_path()
    # a missing file is an error, not an empty list: it means a broken install (see rollover.resources)
    stat = path.stat()
    stamp = (stat.st_mtime_ns, stat.st_size)
    read = _READ.get(path)
    if read is None or read[0] != stamp:
        presets = {PAPER_PRESET: Preset(PAPER_PRESET, _PAPER_SOURCE)}
        for entry in json.loads(path.read_text(encoding="utf-8"))["presets"]:
            preset = _preset_from_entry(entry)
            presets[preset.name] = preset
        read = _READ[path] = (stamp, presets)
    return dict(read[1])


def load_presets(path=None):
    """Return ``{name: {"source", "overrides", "kind", "sources", "assumptions", "notes", "us_figures", "assumed_inputs"}}``.

    In file order, the paper coach first. ``overrides`` holds every SI value of a ``"values"`` preset.

    Examples
    --------
    >>> next(iter(load_presets()))
    'Paper coach (Table 1)'
    """
    return {name: {"source": p.source, "overrides": dict(p.overrides), "kind": p.kind, "sources": dict(p.sources),
                   "assumptions": dict(p.assumptions), "notes": list(p.notes), "us_figures": dict(p.us_figures),
                   "assumed_inputs": dict(p.assumed_inputs)}
            for name, p in _load(path).items()}


def preset_names(path=None):
    """Names of the presets, the paper coach first."""
    return list(_load(path))


def short_names(path=None):
    """``{short name: title}`` of the presets, the paper coach first.

    Examples
    --------
    >>> short_names()["school-bus"]
    'School bus (McHenry, Ref. 24)'
    """
    return {p.short: name for name, p in _load(path).items() if p.short}


def short_name(title, path=None):
    """The short name of the preset titled ``title`` ("" when it has none)."""
    return get_preset(title, path).short


def preset_title(name, path=None):
    """The title of the preset ``name`` (a short name or a title)."""
    return get_preset(name, path).name


def get_preset(name, path=None):
    """The :class:`Preset` of a title or a short name; ``ValueError`` listing the known names for an unknown one."""
    presets = _load(path)
    if name in presets:
        return presets[name]
    for preset in presets.values():
        if preset.short and preset.short == name:
            return preset
    raise ValueError(f"preset must be one of {', '.join(p.short or repr(n) for n, p in presets.items())} "
                     f"(short names, 'rollover presets') or a title: {', '.join(map(repr, presets))} (got {name!r})")


def notes(name, path=None):
    """The notes of a preset (list of str) that the UI shows beside it: derivations and assumptions.

    Each assumed parameter adds a line "<parameter label> (assumed): <why>"
    (:func:`rollover.notes.assumption_note`), after the preset's own notes.

    Examples
    --------
    >>> any("Body height H (assumed)" in line for line in notes("GMC PD-4107 intercity coach, empty"))
    True
    """
    preset = get_preset(name, path)
    assumptions = preset.assumptions or (Coach.paper().assumptions if preset.kind == "overrides" else {})
    return list(preset.notes) + [assumption_note(k, v) for k, v in assumptions.items()]


def coach_from_preset(name, path=None, **overrides):
    """A :class:`Coach` for the named preset, with extra keyword ``overrides`` applied on top.

    Raises
    ------
    ValueError
        For an unknown preset name (the message lists the known ones).

    Examples
    --------
    >>> coach_from_preset("Paper coach on a 15 cm curb").trip_height
    0.15
    """
    return get_preset(name, path).coach(**overrides)


def preset_document(name, path=None):
    """The preset as a vehicle document (:meth:`Coach.to_dict`) with its sources and notes."""
    preset = get_preset(name, path)
    return preset.coach().to_dict(sources=preset.sources or None, notes=notes(name, path))


# ---- from published sprung-mass data to the model's rigid body ---------------------------------
def tripping_track(nominal_track, dual_spacing=0.0):
    """Track between the tripping contacts [m]: the nominal track plus one dual spacing for dual tyres.

    The nominal track of a dual-tyred axle is measured between the centres of the dual pairs; a
    vehicle sliding sideways trips on the outer tyre of the pair, whose centre plane lies half the
    dual spacing (the distance between the centre planes of the two tyres of a pair) outboard of the
    pair's centre on each side: T = nominal + spacing. For single tyres give ``dual_spacing = 0``: the
    pivot is the tyre's centre plane, as for the nominal track.

    Parameters
    ----------
    nominal_track : float
        Axle track between dual-pair (or tyre) centres [m].
    dual_spacing : float, default 0
        Centre-to-centre spacing of the two tyres of a dual pair [m]; 0 for single tyres.

    Examples
    --------
    >>> round(tripping_track(1.6891, 0.3175), 4)  # 66.5 in between pair centres, 12.5 in dual spacing
    2.0066
    """
    return float(nominal_track) + float(dual_spacing)


def tipping_axis_track(front_track, rear_track, cg_to_front_axle, wheelbase):
    """Equivalent track of a 2-axle vehicle for a 2-D roll model [m]: twice the CG's distance to the tipping axis.

    The vehicle tips about the line through the outer front and rear tripping contacts; in plan the
    CG's lateral distance to that line is the linear interpolation of the half tracks at the CG's
    longitudinal position, T = T_f + (T_r − T_f) a/L.

    Parameters
    ----------
    front_track, rear_track : float
        Tripping tracks of the front and rear axles [m].
    cg_to_front_axle : float
        Longitudinal distance a from the front axle back to the CG [m].
    wheelbase : float
        L [m].

    Examples
    --------
    >>> tipping_axis_track(2.0, 1.0, 1.0, 4.0)
    1.75
    """
    return float(front_track) + (float(rear_track) - float(front_track)) * float(cg_to_front_axle) / float(wheelbase)


def combined_cg_height(masses, heights):
    """Height of the combined centre of gravity Σ m_i h_i / Σ m_i [m] of parts of masses [kg] at heights [m].

    Examples
    --------
    >>> combined_cg_height([1.0, 3.0], [2.0, 1.0])
    1.25
    """
    m = np.asarray(masses, dtype=float)
    return float(np.sum(m * np.asarray(heights, dtype=float)) / np.sum(m))


def whole_vehicle_roll_properties(mass, sprung_roll_inertia, sprung_cg_height, unsprung_masses,
                                  unsprung_heights, unsprung_half_tracks):
    r"""Whole-vehicle CG height and roll inertia about its CG from sprung-mass data plus the axles [m, kg m²].

    The sprung mass m_s = m − Σ m_u,i (inertia I_s about its own CG at height h_s) and each axle i
    (mass m_u,i at height h_u,i, taken as two point masses at its wheels ±t_i) combine by the
    parallel-axis theorem:

    .. math::

        H_g = \frac{m_s h_s + \sum m_{u,i} h_{u,i}}{m},\qquad
        I_{xx} = I_s + m_s (h_s - H_g)^2 + \sum m_{u,i}\left[(h_{u,i} - H_g)^2 + t_i^2\right]

    Lumping each axle's mass at its wheels overstates the axle's own roll inertia (the axle beam
    and brakes lie inboard); the term is a few per cent of I_xx.

    Parameters
    ----------
    mass : float
        Whole-vehicle mass m [kg].
    sprung_roll_inertia : float
        Sprung mass's roll inertia about its own CG I_s [kg m²].
    sprung_cg_height : float
        Sprung mass's CG height h_s [m].
    unsprung_masses, unsprung_heights, unsprung_half_tracks : sequence of float
        Per axle: mass [kg], CG height (wheel centre) [m], half track t [m].

    Returns
    -------
    (float, float)
        H_g [m] and I_xx about the whole-vehicle CG [kg m²].

    Examples
    --------
    >>> h, i = whole_vehicle_roll_properties(4.0, 1.0, 2.0, [2.0], [0.5], [1.0])
    >>> round(h, 6), round(i, 6)  # h = (2·2 + 2·0.5)/4; I = 1 + 2·0.75² + 2·(0.75² + 1²)
    (1.25, 5.25)
    """
    m_u = np.asarray(unsprung_masses, dtype=float)
    h_u = np.asarray(unsprung_heights, dtype=float)
    t_u = np.asarray(unsprung_half_tracks, dtype=float)
    m_s = float(mass) - float(np.sum(m_u))
    if m_s <= 0.0:
        raise ValueError(f"unsprung_masses must sum to less than mass = {mass:g} kg (got {np.sum(m_u):g} kg)")
    h = combined_cg_height(np.append(m_u, m_s), np.append(h_u, sprung_cg_height))
    inertia = (float(sprung_roll_inertia) + m_s * (float(sprung_cg_height) - h) ** 2
               + float(np.sum(m_u * ((h_u - h) ** 2 + t_u ** 2))))
    return h, inertia


def with_load(coach, load_mass, load_height, load_gyration=0.0):
    r"""A copy of ``coach`` carrying a load: mass, CG height and roll inertia moved together [SI].

    A load Δm [kg] whose centre is at height h_p [m] and whose own roll radius of gyration about that
    centre is k_p [m] (passengers spread across the width) gives, by the parallel-axis theorem
    (:func:`whole_vehicle_roll_properties` with the coach as the "sprung" part),

    .. math::

        m' = m + \Delta m,\quad H_g' = \frac{m H_g + \Delta m\, h_p}{m'},\quad
        I_{xx}' = I_{xx} + m (H_g - H_g')^2 + \Delta m \left[(h_p - H_g')^2 + k_p^2\right]

    The one consistent way to study a load (``docs/uncertainty.md``: the mass spread is not one). With
    ``inertia_source = "k1"`` the coach's I_xx follows k1 with the new m and H_g instead.

    Examples
    --------
    >>> c = with_load(Coach.paper(), 3175.0, 1.85, 0.8)
    >>> round(c.mass), round(c.cg_height, 4), round(c.roll_inertia)
    (13313, 1.2659, 14983)
    """
    load_mass, load_height, load_gyration = float(load_mass), float(load_height), float(load_gyration)
    if not load_mass >= 0.0 or not math.isfinite(load_mass):
        raise ValueError(f"load_mass must be >= 0 kg and finite (got {load_mass!r})")
    if not 0.0 <= load_height <= coach.body_height:
        raise ValueError(f"load_height must lie in [0, body_height = {coach.body_height:g}] m (got {load_height!r})")
    if not load_gyration >= 0.0 or not math.isfinite(load_gyration):
        raise ValueError(f"load_gyration must be >= 0 m and finite (got {load_gyration!r})")
    mass = coach.mass + load_mass
    cg_height, inertia = whole_vehicle_roll_properties(mass, coach.roll_inertia, coach.cg_height, [load_mass],
                                                       [load_height], [load_gyration])
    values = {k: getattr(coach, k) for k in coach.param if k != "name"}
    values.update(mass=mass, cg_height=cg_height, roll_inertia=inertia,
                  name=f"{coach.name} + {load_mass:g} kg at {load_height:g} m")
    return type(coach)(**values)


def bus_from_sprung_data(us_figures, assumed_inputs):
    """The model parameters [SI] of a 2-axle bus from McHenry-style sprung-mass data plus assumptions.

    Parameters
    ----------
    us_figures : dict
        Published figures in US units: ``weight_lb`` (whole vehicle), ``sprung_ix_lbf_s2_in``,
        ``sprung_cg_height_in`` (empty), ``sprung_a_in``/``sprung_b_in`` (sprung CG to front/rear
        axle), ``track_front_in``, ``track_rear_in``; for a laden vehicle also
        ``empty_weight_lb`` (the load is the difference).
    assumed_inputs : dict
        ``unsprung_front_kg``, ``unsprung_rear_kg``, ``unsprung_cg_height_m``, ``rear_dual_spacing_m``
        (centre-to-centre spacing of the rear dual tyres; 0 for single rear tyres), and for a laden
        vehicle ``load_cg_height_m``.

    Returns
    -------
    dict
        ``mass`` [kg], ``track`` [m], ``cg_height`` [m], ``roll_inertia`` [kg m²], and the
        intermediate ``sprung_cg_height`` [m], ``front_track``/``rear_track`` (tripping) [m],
        ``cg_to_front_axle`` [m], ``wheelbase`` [m].
    """
    from .units import inch_to_m, lb_to_kg, lbf_s2_in_to_kg_m2

    f, a = us_figures, assumed_inputs
    mass = float(lb_to_kg(f["weight_lb"]))
    m_front, m_rear = float(a["unsprung_front_kg"]), float(a["unsprung_rear_kg"])
    m_u = m_front + m_rear
    h_s = float(inch_to_m(f["sprung_cg_height_in"]))
    if "empty_weight_lb" in f:
        # laden: the load raises the sprung CG; the empty sprung mass keeps the published empty height
        m_empty_sprung = float(lb_to_kg(f["empty_weight_lb"])) - m_u
        load = mass - float(lb_to_kg(f["empty_weight_lb"]))
        h_s = combined_cg_height([m_empty_sprung, load], [h_s, a["load_cg_height_m"]])
    i_s = float(lbf_s2_in_to_kg_m2(f["sprung_ix_lbf_s2_in"]))
    front_nominal = float(inch_to_m(f["track_front_in"]))
    rear_nominal = float(inch_to_m(f["track_rear_in"]))
    h, i_xx = whole_vehicle_roll_properties(mass, i_s, h_s, [m_front, m_rear],
                                            [a["unsprung_cg_height_m"]] * 2,
                                            [front_nominal / 2, rear_nominal / 2])
    a_s = float(inch_to_m(f["sprung_a_in"]))
    wheelbase = a_s + float(inch_to_m(f["sprung_b_in"]))
    # whole-vehicle CG behind the front axle: the rear axle's mass sits at the wheelbase
    x = ((mass - m_u) * a_s + m_rear * wheelbase) / mass
    front = tripping_track(front_nominal)
    rear = tripping_track(rear_nominal, a["rear_dual_spacing_m"])
    return dict(mass=mass, track=tipping_axis_track(front, rear, x, wheelbase), cg_height=h, roll_inertia=i_xx,
                sprung_cg_height=h_s, front_track=front, rear_track=rear, cg_to_front_axle=x, wheelbase=wheelbase)
