"""Bokeh property defaults worked out once per model class, not once per model (a serving speed-up).

Bokeh 3.9 works a property's default out afresh every time a model reads a property it has not
set. Each time it walks the model class's MRO for overridden defaults
(``HasProps._overridden_defaults``), copies the default and validates it
(``Property.themed_default`` → ``prepare_value``), and asks whether the default is "unstable"
(``PropertyDescriptor.has_unstable_default``).

A served dashboard session creates ~250 Bokeh models and reads ~9,000 such defaults while it builds
and serialises its first document. That was about a quarter of the session's server CPU (measured
here: 225 → 165 ms in-process for build + Bokeh models + serialisation; half of the
serialisation).

Every one of those answers depends only on the property, the model class and that class's
overridden defaults, and all three are fixed when the class is created (Bokeh's metaclass sets
``__overridden_defaults__``; nothing changes it later). So :func:`install` memoises:

- ``_overridden_defaults`` per class, as a read-only mapping;
- ``has_unstable_default`` per (property descriptor, class);
- ``themed_default`` per (property, class, name), only where the default is not made by a function.
  An immutable prepared value (``None``, bool, int, float, str, Bokeh's ``Undefined``, or tuples of
  them) is handed out as it is. A list, dict or set of such items (or Bokeh's owner-tracking
  wrapper of one) is handed out as a fresh shallow copy, which is what Bokeh's own copy of the
  default gave. A model, or a container holding anything else, is still made by Bokeh for every
  model, as before. A theme override is not cached either: it goes to Bokeh's own
  code.

The served document is byte-for-byte the same with and without (``tests/test_bokeh_defaults.py``
builds it in two processes and compares the JSON). The same test file checks every property of
every registered Bokeh and Panel model class against Bokeh's own answer.

Scope:

- Bokeh 3.10 reworked this machinery (bokeh/bokeh#15322). :func:`install` patches only the Bokeh
  versions it was tested on (3.x before 3.10) and does nothing on others (with a warning); the
  private lookups are reached through :mod:`dashboards.panel_compat`.
- :func:`dashboards.serving.tune_serving_process` installs it: :func:`~dashboards.serving.serve_dashboard`
  (``rollover serve``, the run script) before it serves, ``app.py`` at the first session of ``panel serve app.py``.
  ``ROLLOVER_BOKEH_DEFAULTS_CACHE=0`` keeps Bokeh as it is.
- A notebook or a report export does not install it: it changes Bokeh for the whole process, and
  there it would save little. The tests install it only while their ``dash`` fixture builds a dashboard
  (:func:`cached_defaults`, tests/conftest.py).
"""
from __future__ import annotations

import os
import types
from contextlib import contextmanager

from bokeh.core.property.singletons import Intrinsic, Undefined

from . import panel_compat as compat

__all__ = ["ENV", "supported", "install", "uninstall", "installed", "cached_defaults"]

#: Environment variable: "0" keeps Bokeh's own default lookup when serving.
ENV = "ROLLOVER_BOKEH_DEFAULTS_CACHE"

_IMMUTABLE = (type(None), bool, int, float, str)  # and Bokeh's Undefined/Intrinsic singletons (_immutable)
_MISSING = object()
_originals = {}  # Bokeh's own lookups (dashboards.panel_compat.bokeh_property_lookups), while installed


def _immutable(value):
    if isinstance(value, _IMMUTABLE) or value is Undefined or value is Intrinsic:
        return True
    return type(value) is tuple and all(_immutable(v) for v in value)


def _containers():
    from bokeh.core.property.wrappers import PropertyValueDict, PropertyValueList, PropertyValueSet

    return (list, dict, set, PropertyValueList, PropertyValueDict, PropertyValueSet)


def _shareable(value, containers):
    """How a prepared default can be handed out again: ``None`` as it is (immutable); its type, to be
    called for a fresh shallow copy (a list, dict or set, or Bokeh's wrapper of one, holding only
    immutable items: the copy has its own item list and, for a wrapper, its own owners); ``False``
    not at all."""
    if _immutable(value):
        return None
    kind = type(value)
    if kind not in containers:
        return False
    items = [*value.keys(), *value.values()] if isinstance(value, dict) else value
    return kind if all(_immutable(v) for v in items) else False


def supported(version=None):
    """True where :func:`install` was tested: Bokeh 3.x before 3.10 (``version`` default: the installed one;
    the range is :data:`dashboards.panel_compat.TESTED`'s ``"bokeh_defaults"``)."""
    return compat.in_range("bokeh_defaults", version)


def installed():
    """True while the memoised lookups replace Bokeh's own."""
    return bool(_originals)


def install():
    """Memoise Bokeh's per-class property defaults (see the module docstring).

    Returns True if installed (now or before); False on an untested Bokeh version or with
    ``ROLLOVER_BOKEH_DEFAULTS_CACHE=0``.
    """
    if installed():
        return True
    if os.environ.get(ENV, "1") == "0":
        return False
    lookups = compat.bokeh_property_lookups()  # None (and a warning) outside the tested Bokeh versions
    if lookups is None:
        return False
    containers = _containers()
    overridden_of = lookups["overridden_defaults"]
    themed_default_of = lookups["themed_default"]
    has_unstable_default_of = lookups["has_unstable_default"]
    overridden, themed, unstable = {}, {}, {}

    def _overridden_defaults(cls):
        try:
            return overridden[cls]
        except KeyError:
            value = overridden[cls] = types.MappingProxyType(overridden_of(cls))
            return value

    def themed_default(self, cls, name, theme_overrides, *, no_eval=False):
        if theme_overrides is not None and name in theme_overrides:
            return themed_default_of(self, cls, name, theme_overrides, no_eval=no_eval)
        key = (id(self), cls, name, no_eval)
        hit = themed.get(key, _MISSING)
        if hit is not _MISSING:
            _, value, fresh = hit
            return value if fresh is None else fresh(value)
        value = themed_default_of(self, cls, name, theme_overrides, no_eval=no_eval)
        raw = _overridden_defaults(cls).get(name, compat.property_default(self))
        how = _shareable(value, containers)
        if not callable(raw) and how is not False:
            # the property is kept alive with its entry, so its id() is not reused
            themed[key] = (self, value if how is None else how(value), how)
        return value

    def has_unstable_default(self, obj):
        key = (id(self), type(obj))
        hit = unstable.get(key, _MISSING)
        if hit is _MISSING:
            hit = unstable[key] = (self, has_unstable_default_of(self, obj))
        return hit[1]

    _originals.update(lookups)
    compat.set_bokeh_property_lookups(dict(overridden_defaults=_overridden_defaults, themed_default=themed_default,
                                           has_unstable_default=has_unstable_default))
    return True


def uninstall():
    """Put Bokeh's own lookups back (and drop the caches)."""
    if _originals:
        compat.set_bokeh_property_lookups(_originals)
        _originals.clear()


@contextmanager
def cached_defaults():
    """Install for the duration of a ``with`` block (tests), then restore what was there."""
    was = installed()
    install()
    try:
        yield installed()
    finally:
        if not was:
            uninstall()
