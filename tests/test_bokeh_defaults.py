"""dashboards.bokeh_defaults: Bokeh's property defaults worked out once per model class.

The cache must give Bokeh's own answers, and only cache what cannot be shared by mistake:
- every property of every registered Bokeh and Panel model class has the same default with and without;
- a mutable default is still a fresh object for every model;
- the served first document serialises to the same JSON, byte for byte, in two fresh processes.
The counting test fails without the cache, so the cache is really in the path.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from dashboards import bokeh_defaults as BD

ROOT = Path(__file__).resolve().parent.parent
#: The cache patches only the Bokeh versions it was tested on; elsewhere there is nothing to test.
needs_supported_bokeh = pytest.mark.skipif(not BD.supported(),
                                           reason="dashboards.bokeh_defaults patches Bokeh 3.x before 3.10 only")


@pytest.fixture
def bokeh_as_shipped():
    """Bokeh's own lookups for the test (put back as they were afterwards)."""
    was = BD.installed()
    BD.uninstall()
    yield
    if was:
        BD.install()


def _all_model_classes():
    import panel.models  # noqa: F401 - registers Panel's models
    import panel.models.layout  # noqa: F401
    import panel.models.markup  # noqa: F401
    import panel.models.widgets  # noqa: F401
    from bokeh.model import Model

    return sorted(Model.model_class_reverse_map.values(), key=lambda c: c.__qualname__ + c.__module__)


def _describe(value):
    """A value with its models replaced by their types (model ids differ from one object to the next)."""
    from bokeh.core.has_props import HasProps

    if isinstance(value, HasProps):
        return type(value)
    if isinstance(value, (list, tuple)):
        return type(value), [_describe(v) for v in value]
    if isinstance(value, dict):
        return type(value), {k: _describe(v) for k, v in value.items()}
    return type(value), repr(value)


def _defaults(cls):
    """{property name: (kind, value or type)} of a class's defaults, evaluated twice (is each one fresh?)."""
    from bokeh.core.has_props import HasProps

    out = {}
    for name in sorted(cls.properties(_with_props=True)):
        descriptor = cls.lookup(name)
        try:
            a, b = descriptor.class_default(cls), descriptor.class_default(cls)
        except Exception as exc:  # noqa: BLE001 - the cached path must fail the same way
            out[name] = ("raises", type(exc).__name__)
            continue
        if isinstance(a, HasProps):
            out[name] = ("model", type(a), a is b)
        else:  # an immutable value may or may not be the same object; a mutable one must be fresh
            out[name] = ("value", _describe(a), None if BD._immutable(a) else a is not b)
    return out


@needs_supported_bokeh
def test_every_model_class_has_bokehs_own_defaults(bokeh_as_shipped):
    """All ~530 registered classes, every property: the same default, equally fresh or shared, and the
    same overridden defaults per class."""
    classes = _all_model_classes()
    assert len(classes) > 300
    expected = {cls: _defaults(cls) for cls in classes}
    overridden = {cls: dict(cls._overridden_defaults()) for cls in classes}
    with BD.cached_defaults() as on:
        assert on
        for cls in classes:
            assert _defaults(cls) == expected[cls], cls
            assert dict(cls._overridden_defaults()) == overridden[cls], cls


@needs_supported_bokeh
def test_mutable_defaults_stay_fresh_for_every_model(bokeh_as_shipped):
    from bokeh.models import ColumnDataSource, Row, Spacer
    from bokeh.plotting import figure

    with BD.cached_defaults():
        first, second = Row(), Row()
        first.children.append(Spacer())
        assert second.children == [] and Row().children == []
        a, b = ColumnDataSource(), ColumnDataSource()
        a.data["x"] = [1]
        assert b.data == {}
        f, g = figure(), figure()
        assert f.toolbar is not g.toolbar and f.x_range is not g.x_range
        f.title.text = "changed"
        assert figure().title.text == ""


@needs_supported_bokeh
def test_each_default_is_prepared_once_per_class(bokeh_as_shipped, monkeypatch):
    """Without the cache every figure works its defaults out again (the second figure as often as the
    first); with it the second figure works out only what is made fresh (lists, models, factories)."""
    from bokeh.core.property.bases import Property
    from bokeh.plotting import figure

    calls = [0]
    themed_default = Property.themed_default

    def counting(self, *args, **kwargs):  # Bokeh's own work, which the cache wraps
        calls[0] += 1
        return themed_default(self, *args, **kwargs)

    monkeypatch.setattr(Property, "themed_default", counting)

    def count():
        calls[0] = 0
        figure().line([0, 1], [0, 1])
        return calls[0]

    count()  # first use of each class
    without = count()
    with BD.cached_defaults():
        count()
        with_cache = count()
    assert with_cache < 0.3 * without, (with_cache, without)


_DOCUMENT_SCRIPT = textwrap.dedent("""
    import json, sys
    sys.path.insert(0, sys.argv[1])
    from bokeh.document import Document
    from panel.io.state import set_curdoc
    import dashboards.dashboard as D
    import dashboards.scheduler as S
    from dashboards import bokeh_defaults

    if sys.argv[2] == "1":
        assert bokeh_defaults.install()
    S.in_server = lambda: True  # the document a new server session sends
    doc = Document()
    with set_curdoc(doc):
        d = D.RolloverDashboard()
        doc.add_root(d.__panel__().get_root(doc))
        d.scenario.lateral_speed = 30 / 3.6  # and after an update
        sys.stdout.write(json.dumps(doc.to_json(deferred=False), sort_keys=True))
""")


@needs_supported_bokeh
def test_served_document_is_the_same_with_and_without():
    """Two fresh processes build the served first document (ids come from one counter, so they match)."""
    # one hash seed for both: a page element's subscribed events are a set, serialised in hash order
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONHASHSEED="0")
    out = {}
    for flag in ("0", "1"):
        run = subprocess.run([sys.executable, "-c", _DOCUMENT_SCRIPT, str(ROOT), flag], cwd=ROOT, env=env,
                             capture_output=True, text=True, timeout=180)
        assert run.returncode == 0, run.stderr[-3000:]
        out[flag] = run.stdout
    assert len(out["1"]) > 50_000 and json.loads(out["1"])["roots"]
    assert out["0"] == out["1"]


@pytest.mark.parametrize("version, ok", [("3.9.2", True), ("3.3.0", True), ("3.10.0", False), ("4.0.0", False),
                                         ("2.4.3", False), ("dev", False)])
def test_only_tested_bokeh_versions_are_patched(version, ok):
    assert BD.supported(version) is ok


@needs_supported_bokeh
def test_environment_can_keep_bokeh_as_shipped(bokeh_as_shipped, monkeypatch):
    from bokeh.core.property.bases import Property

    original = Property.themed_default
    monkeypatch.setenv(BD.ENV, "0")
    assert BD.install() is False and not BD.installed()
    assert Property.themed_default is original
    monkeypatch.delenv(BD.ENV)
    assert BD.install() is True and Property.themed_default is not original
    BD.uninstall()
    assert Property.themed_default is original
