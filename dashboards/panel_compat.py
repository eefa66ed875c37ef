"""The one place that touches private Panel, Bokeh and Tornado API, each hook behind a version gate.

The project relies on a few internals that no public API offers. Every access to them is here, so
an upgrade of Panel or Bokeh has one module to check. Each hook names the versions it was tested
on (:data:`TESTED`); outside that range it warns once (``RuntimeWarning``) and takes the safe
fallback, which is what Panel or Bokeh do on their own:

=====================  ==========================================================  ==========================
hook                   what it touches                                             outside the tested range
=====================  ==========================================================  ==========================
``input_guard``        ``Widget._process_events`` (a client change's entry), the   the widget is not guarded:
                       widget's ``_models``, ``_changing`` and                     Panel applies (or logs)
                       ``_process_param_change``; ``Document.apply_json_patch``    the value itself
``bokeh_defaults``     ``HasProps._overridden_defaults``,                          Bokeh's own lookups
                       ``Property.themed_default``,                                (:mod:`dashboards.bokeh_defaults`)
                       ``PropertyDescriptor.has_unstable_default``
``notebook_cdn``       ``panel.io.notebook.diff``, ``panel.io.resources.CDN_DIST`` the stylesheets stay
                       and ``DIST_DIR`` (:mod:`dashboards.notebook`)               Panel's (from the CDN)
``init_params``        ``Syncable._init_params`` (the properties of a new Bokeh    Panel's own (one
                       model), replaced by one pass (:func:`install_init_params`)  ``_synced_params`` per
                                                                                   parameter)
``link_pass``          ``Callback._process_callbacks`` in ``Viewable.               Panel's own (every model
                       _preprocessing_hooks`` and ``Callback.registry``             of every new root walked)
                       (:func:`install_link_pass`)
``pane_layout``        ``PaneBase.__init__``, ``PaneBase._sync_layoutable`` and a    Panel's own (every pane
                       ``layout`` property on ``PaneBase``: a pane's layout made     makes its layout Row)
                       on first use (:func:`install_pane_layout_on_use`)
``page_render``        ``panel.io.server.patch_model_css`` (the page's stylesheets  Panel's own (each root's
                       found from the document's model index,                      models walked; the template
                       :func:`install_page_stylesheets`) and ``panel.io.server.     compiled per page)
                       _env`` (:func:`compiled_page_template`)
``host_check``         ``pn.config``'s process-wide values                         ``pn.config`` as it is;
                       (``_param__private``), the session request's Tornado        the Host header's port;
                       request (``_request``) and its socket                       the token's headers only
(serving)              the Bokeh server's Tornado application (``_tornado``)       (none: needed to serve)
=====================  ==========================================================  ==========================

Not here yet: :func:`dashboards.url_state.session_location` registers a session's Location in
``pn.state._locations``.
"""
from __future__ import annotations

import warnings

__all__ = ["TESTED", "version_tuple", "in_range", "hook_enabled",
           "wrap_process_events", "client_change", "widget_models", "widget_properties", "mark_own_change",
           "guard_json_patches", "bokeh_property_lookups", "install_init_params",
           "init_params_installed", "uninstall_init_params",
           "install_link_pass", "link_pass_installed", "uninstall_link_pass",
           "install_page_stylesheets", "page_stylesheets_installed", "uninstall_page_stylesheets",
           "compiled_page_template",
           "install_pane_layout_on_use", "pane_layout_on_use_installed", "uninstall_pane_layout_on_use",
           "panel_dist", "wrap_notebook_diff",
           "process_wide_config", "set_process_wide_config", "arrived_request", "listening_port",
           "tornado_application"]

#: hook -> (package, lowest tested version, first untested version).
TESTED = {
    "input_guard": ("panel", (1, 9), (1, 10)),
    "bokeh_defaults": ("bokeh", (3, 0), (3, 10)),  # Bokeh 3.10 reworked the defaults (bokeh/bokeh#15322)
    "notebook_cdn": ("panel", (1, 9), (1, 10)),
    "host_check": ("panel", (1, 9), (1, 10)),
    "init_params": ("panel", (1, 9), (1, 10)),
    "link_pass": ("panel", (1, 9), (1, 10)),
    "page_render": ("panel", (1, 9), (1, 10)),
    "pane_layout": ("panel", (1, 9), (1, 10)),
}
_warned = set()


def version_tuple(version):
    """``"3.9.2"`` -> ``(3, 9)``; None for a version that does not start with two numbers."""
    try:
        major, minor = (int("".join(ch for ch in p if ch.isdigit()) or "x") for p in str(version).split(".")[:2])
    except ValueError:
        return None
    return major, minor


def _installed(package):
    if package == "panel":
        import panel
        return panel.__version__
    import bokeh
    return bokeh.__version__


def in_range(hook, version=None):
    """True if ``version`` (default: the installed one) of the hook's package is in its tested range."""
    package, low, high = TESTED[hook]
    v = version_tuple(_installed(package) if version is None else version)
    return v is not None and low <= v < high


def hook_enabled(hook):
    """True inside the tested range; else False, with one ``RuntimeWarning`` per hook and process."""
    if in_range(hook):
        return True
    if hook not in _warned:
        _warned.add(hook)
        package, low, high = TESTED[hook]
        warnings.warn(f"rollover: the {hook} hook was tested with {package} {low[0]}.{low[1]} to before "
                      f"{high[0]}.{high[1]}, not {_installed(package)}; using {package}'s own behaviour instead",
                      RuntimeWarning, stacklevel=2)
    return False


# ---- the input guard (dashboards.controls.InputGuard) -------------------------------------------
def wrap_process_events(widget, process):
    """Route the client changes of ``widget`` through ``process(original, events)``; False if not installed."""
    if not hook_enabled("input_guard"):
        return False
    original = widget._process_events

    def process_events(events):
        process(original, events)

    widget._process_events = process_events  # the instance's entry point for client changes
    return True


def client_change(widget, events):
    """Apply ``events`` (Bokeh property name -> value) to ``widget`` as a client's change would be applied
    (through the input guard when one wraps it): a value the page sends by a message rather than a property."""
    widget._process_events(events)


def widget_models(widget):
    """``[(ref, model)]`` of the Bokeh models showing ``widget`` (one per root), [] when unknown. For an ESM
    component (``panel.custom``) the model holding its values: its ``data`` model."""
    if not hook_enabled("input_guard"):
        return []
    from panel.custom import ReactiveESM

    esm = isinstance(widget, ReactiveESM)
    return [(ref, model.data if esm else model) for ref, (model, _) in list(widget._models.items())]


def widget_properties(widget, values):
    """``values`` (parameter name -> value) as the widget's Bokeh properties."""
    return widget._process_param_change(values)


def mark_own_change(widget, ref, attr):
    """Mark a model change as Panel's own, so the widget does not take it for a client's."""
    widget._changing.setdefault(ref, []).append(attr)


def guard_json_patches(doc, on_refused):
    """Call ``on_refused(patch, exc)`` for a client patch Bokeh refuses (instead of a logged traceback)."""
    if not hook_enabled("input_guard"):
        return False
    original = doc.apply_json_patch

    def apply_json_patch(patch_json, *, setter=None):
        try:
            return original(patch_json, setter=setter)
        except (ValueError, TypeError, KeyError, IndexError, AttributeError, RuntimeError) as exc:
            # RuntimeError: Bokeh's "unknown patch event type"; RecursionError (a RuntimeError): a
            # value nested thousands deep
            on_refused(patch_json, exc)
    doc.apply_json_patch = apply_json_patch
    return True


# ---- the Bokeh defaults cache (dashboards.bokeh_defaults) ---------------------------------------
def _bokeh_lookup_owners():
    from bokeh.core.has_props import HasProps
    from bokeh.core.property.bases import Property
    from bokeh.core.property.descriptors import PropertyDescriptor

    return {"overridden_defaults": (HasProps, "_overridden_defaults"), "themed_default": (Property, "themed_default"),
            "has_unstable_default": (PropertyDescriptor, "has_unstable_default")}


def bokeh_property_lookups():
    """Bokeh's own ``{"overridden_defaults": f(cls), "themed_default": f(prop, cls, name, theme_overrides,
    *, no_eval), "has_unstable_default": f(descriptor, obj)}`` (the three lookups the cache memoises), or
    None outside the tested Bokeh versions."""
    if not hook_enabled("bokeh_defaults"):
        return None
    out = {}
    for key, (owner, name) in _bokeh_lookup_owners().items():
        value = owner.__dict__[name]
        out[key] = value.__func__ if isinstance(value, classmethod) else value
    return out


def set_bokeh_property_lookups(lookups):
    """Install ``lookups`` (as :func:`bokeh_property_lookups` returns them) in Bokeh's classes."""
    for key, (owner, name) in _bokeh_lookup_owners().items():
        value = lookups[key]
        setattr(owner, name, classmethod(value) if key == "overridden_defaults" else value)


def property_default(prop):
    """A Bokeh property's declared default (a value, or a function making it)."""
    return prop._default


class _Replacement:
    """One attribute of Panel replaced by one of ours behind a hook's version gate: ``install()`` (once; True if
    installed now or before, False outside the tested versions), ``installed()``, ``uninstall()`` and
    ``original`` (Panel's own, while replaced). ``where()`` imports and returns the object that holds it."""

    def __init__(self, hook, where, name, replacement):
        self.hook, self.where, self.name, self.replacement = hook, where, name, replacement
        self._original = []

    @property
    def original(self):
        return self._original[0]

    @original.setter
    def original(self, value):  # (tests: Panel's own, watched)
        self._original[0] = value

    def install(self):
        if self._original:
            return True
        if not hook_enabled(self.hook):
            return False
        owner = self.where()
        self._original.append(owner.__dict__[self.name] if isinstance(owner, type) else getattr(owner, self.name))
        setattr(owner, self.name, self.replacement)
        return True

    def installed(self):
        return bool(self._original)

    def uninstall(self):
        if self._original:
            setattr(self.where(), self.name, self._original.pop())


def _syncable():
    from panel.reactive import Syncable
    return Syncable


def _panel_server_module():
    from panel.io import server
    return server


# ---- a widget's first model properties in one pass (a serving speed-up) ---------------------------


def _init_params_one_pass(self):
    """What Panel 1.9's ``Syncable._init_params`` returns (every synced parameter that is not None, in
    parameter order), with ``_synced_params`` worked out once instead of once per parameter."""
    synced = set(self._synced_params)
    params = {}
    for p in self.param:
        if p in synced:
            v = getattr(self, p)
            if v is not None:
                params[p] = v
    return params


_INIT_PARAMS = _Replacement("init_params", _syncable, "_init_params", _init_params_one_pass)


def install_init_params():
    """Replace ``Syncable._init_params`` by :func:`_init_params_one_pass` (same result).

    Panel 1.9 rebuilds the list ``_synced_params`` (a pass over every parameter) for each parameter
    of a widget or pane when it makes its Bokeh model: quadratic in the ~30–40 parameters of a
    widget, ~15 % of the model build of a slider or a number box (measured here). Subclasses that
    override ``_init_params`` and call ``super()`` get the one pass too. Returns True if installed
    (now or before), False outside the tested Panel versions.
    """
    return _INIT_PARAMS.install()


def init_params_installed():
    """True while :func:`install_init_params` replaces Panel's own ``Syncable._init_params``."""
    return _INIT_PARAMS.installed()


def uninstall_init_params():
    """Put Panel's own ``Syncable._init_params`` back."""
    _INIT_PARAMS.uninstall()


# ---- Panel's pass over a new root for its JS links ------------------------------------------------
_panel_link_pass = []  # Panel's own Callback._process_callbacks (the function), while replaced


def _link_pass_where_linked(cls, root_view, root_model, changed=None, old_models=None):
    """Panel's link pass (``Callback._process_callbacks``), only for a root that holds a link's source.

    Panel 1.9 walks every Bokeh model of every new root (and part) of every session once any ``jslink`` or
    ``jscallback`` exists in the process (the motion player's frame callback), to find the links whose source
    is in it. Where every link's source is a Panel object (none is a Bokeh model) and none of them is in
    this root, that pass finds nothing and does nothing: it is skipped. Otherwise Panel's own runs."""
    from bokeh.model import Model
    from panel.viewable import Viewable

    sources = list(cls.registry.keys())
    if not sources:
        return None
    if not any(isinstance(src, Model) for src in sources):
        here = {id(v) for v in root_view.select(Viewable)}
        if not any(id(src) in here for src in sources):
            return None
    return _panel_link_pass[0](cls, root_view, root_model, changed, old_models)


def install_link_pass():
    """Replace Panel's link pass by :func:`_link_pass_where_linked` (the same links made, the walk skipped
    where it finds none; in ``Viewable._preprocessing_hooks`` too if Panel has put its own there). Returns
    True if installed (now or before), False outside the tested Panel versions."""
    if _panel_link_pass:
        return True
    if not hook_enabled("link_pass"):
        return False
    from panel.links import Callback
    from panel.viewable import Viewable

    original = Callback.__dict__["_process_callbacks"]
    _panel_link_pass.append(original.__func__)
    Callback._process_callbacks = classmethod(_link_pass_where_linked)
    hooks = Viewable._preprocessing_hooks
    hooks[:] = [Callback._process_callbacks if getattr(h, "__func__", None) is original.__func__ else h
                for h in hooks]
    return True


def link_pass_installed():
    """True while :func:`install_link_pass` replaces Panel's own link pass."""
    return bool(_panel_link_pass)


def uninstall_link_pass():
    """Put Panel's own link pass back (in the preprocessing hooks too)."""
    if _panel_link_pass:
        from panel.links import Callback
        from panel.viewable import Viewable

        func = _panel_link_pass.pop()
        Callback._process_callbacks = classmethod(func)
        hooks = Viewable._preprocessing_hooks
        hooks[:] = [Callback._process_callbacks if getattr(h, "__func__", None) is _link_pass_where_linked else h
                    for h in hooks]


# ---- a served page: its stylesheets and its template ---------------------------------------------
def _patch_css_from_index(root, dist_url):
    """Panel's ``patch_model_css`` (point the page's ``ImportedStyleSheet`` addresses at this server's copy),
    with the stylesheets found in the document's model index instead of a walk over every model of ``root``.

    Panel 1.9 renders a served page by calling it once per root (the app, its Location and BrowserInfo):
    three walks over a session's ~100 models, 5 ms per page. While the document is not frozen its index is
    the models of all its roots (Bokeh recomputes it on every change), so one pass over the index patches
    the same stylesheets (those of the other roots too, which the same loop patches anyway; patching one
    twice changes nothing). A root outside a document, or a frozen document, takes Panel's own walk."""
    from bokeh.models import ImportedStyleSheet
    from panel.io.resources import patch_stylesheet
    from panel.io.state import state

    doc = root.document
    if doc is None or doc.models._freeze_count or root not in doc.roots:
        return _PAGE_CSS.original(root, dist_url)
    held = doc.callbacks.hold_value
    events = list(doc.callbacks._held_events)
    doc.hold()
    for model in list(doc.models):
        if isinstance(model, ImportedStyleSheet):
            patch_stylesheet(model, dist_url)
    doc.callbacks._held_events = events
    if held or not state._loaded.get(doc):
        doc.callbacks._hold = held
    else:
        doc.unhold()


_PAGE_CSS = _Replacement("page_render", _panel_server_module, "patch_model_css", _patch_css_from_index)


def install_page_stylesheets():
    """Make a served page find its stylesheets in the document's model index (:func:`_patch_css_from_index`).
    Returns True if installed (now or before), False outside the tested Panel versions."""
    return _PAGE_CSS.install()


def page_stylesheets_installed():
    """True while :func:`install_page_stylesheets` replaces Panel's per-root walk."""
    return _PAGE_CSS.installed()


def uninstall_page_stylesheets():
    """Put Panel's own ``patch_model_css`` back."""
    _PAGE_CSS.uninstall()


def compiled_page_template(text):
    """``text`` (a Jinja block that extends Panel's page) compiled once, as Panel compiles a document's string
    template on every page it renders (``html_page_for_render_items``); ``text`` itself outside the tested
    Panel versions (Panel then compiles it per page)."""
    if not hook_enabled("page_render"):
        return text
    from panel.io.server import _env
    return _env.from_string("{% extends base %}\n" + text)


# ---- a pane's layout, made on first use -----------------------------------------------------------
_panel_pane = {}  # Panel's own PaneBase.__init__ and _sync_layoutable (kept: a pane made while replaced calls them)
_pane_installed = []


def _pane_init(self, object=None, **params):
    """Panel 1.9's ``PaneBase.__init__`` without making the pane's ``layout`` (a Row holding the pane) yet.

    Panel makes that Row for every pane; it is used where the pane is shown on its own (``get_root`` of the pane,
    ``pn.panel``), never where the pane sits in a layout, as every pane of the dashboard does (12 of a served
    session's 43 Panel objects, each a Parameterized with watchers). Here it is made when first read, with the
    parameters the pane was made with and then its current ones (:func:`_pane_layout`)."""
    from panel.pane.base import PaneBase
    from panel.viewable import Layoutable

    self._object_changing = False
    super(PaneBase, self).__init__(object=object, **params)
    if not hasattr(self, "_internal_callbacks"):
        self._internal_callbacks = []
    applies = self.applies(self.object, **(params if self._applies_kw else {}))
    if (isinstance(applies, bool) and not applies) and self.object is not None:
        self._type_error(self.object)
    self.__dict__["_rv_layout_params"] = {k: v for k, v in params.items()
                                          if k in Layoutable.param and k not in self._skip_layoutable}
    self._internal_callbacks.append(self.param.watch(self._sync_layoutable, list(Layoutable.param)))


def _pane_layout(self):
    layout = self.__dict__.get("_rv_layout")
    if layout is None:
        layout = self.__dict__["_rv_layout"] = self.default_layout(self, **self.__dict__.pop("_rv_layout_params", {}))
        _panel_pane["sync"](self)  # as Panel does once it has made the layout
    return layout


def _set_pane_layout(self, layout):
    self.__dict__["_rv_layout"] = layout
    self.__dict__.pop("_rv_layout_params", None)


def _sync_layout_if_made(self, *events):
    """Panel's ``_sync_layoutable``, for a pane whose layout exists (one made later syncs when made)."""
    if self.__dict__.get("_rv_layout") is not None:
        _panel_pane["sync"](self, *events)


def install_pane_layout_on_use():
    """Make each new pane's layout Row on first use (:func:`_pane_init`). Returns True if installed (now or
    before), False outside the tested Panel versions."""
    if _pane_installed:
        return True
    if not hook_enabled("pane_layout"):
        return False
    from panel.pane.base import PaneBase

    if not _panel_pane:
        _panel_pane.update(init=PaneBase.__dict__["__init__"], sync=PaneBase.__dict__["_sync_layoutable"])
    _pane_installed.append(True)
    PaneBase.__init__ = _pane_init
    PaneBase._sync_layoutable = _sync_layout_if_made
    PaneBase.layout = property(_pane_layout, _set_pane_layout)
    return True


def pane_layout_on_use_installed():
    """True while :func:`install_pane_layout_on_use` replaces Panel's pane set-up."""
    return bool(_pane_installed)


def uninstall_pane_layout_on_use():
    """Put Panel's own pane set-up back. (The ``layout`` property stays: a pane made meanwhile makes its layout
    when first read, and Panel's own set-up stores a new pane's layout through it.)"""
    if _pane_installed:
        from panel.pane.base import PaneBase

        PaneBase.__init__ = _panel_pane["init"]
        PaneBase._sync_layoutable = _panel_pane["sync"]
        _pane_installed.clear()


# ---- the notebook's stylesheets (dashboards.notebook) -------------------------------------------
def panel_dist():
    """(the CDN address Panel gives its stylesheets, Panel's own ``dist`` directory)."""
    from panel.io.resources import CDN_DIST, DIST_DIR
    return CDN_DIST, DIST_DIR


def wrap_notebook_diff(make):
    """Replace Panel's notebook comm diff by ``make(original)`` (once); False if not installed."""
    if not hook_enabled("notebook_cdn"):
        return False
    from panel.io import notebook

    if getattr(notebook.diff, "_rollover_wrapped", False):
        return True
    original = notebook.diff
    diff = make(original)
    diff._rollover_wrapped = True
    diff.__wrapped__ = original
    notebook.diff = diff
    return True


# ---- the Host check (dashboards.app_guard) ------------------------------------------------------
def process_wide_config(name):
    """``pn.config``'s process-wide value of ``name`` (not a value set inside the current session)."""
    import panel as pn

    if not hook_enabled("host_check"):
        return getattr(pn.config, name)
    return pn.config._param__private.values.get(name)


def set_process_wide_config(name, value):
    """Set ``pn.config.<name>`` for every later request (Panel keeps a value set inside a session for
    that session only)."""
    import panel as pn
    import param

    if not hook_enabled("host_check"):
        setattr(pn.config, name, value)
        return
    param.Parameterized.__setattr__(pn.config, name, value)


def arrived_request(request):
    """The Tornado request a Bokeh session's request proxy wraps (the page or websocket that arrived), or None."""
    return getattr(request, "_request", None) if hook_enabled("host_check") else None


def tornado_application(server):
    """The ``tornado.web.Application`` of a ``bokeh.server.server.Server`` (Bokeh has no public accessor)."""
    return server._tornado


def listening_port(request):
    """The port of the socket ``request`` arrived on, or None."""
    try:
        return int(request.connection.stream.socket.getsockname()[1])
    except (AttributeError, OSError, IndexError, TypeError, ValueError):
        return None
