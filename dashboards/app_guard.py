"""What ``panel serve app.py`` answers: the dashboard for a page of this machine, a refusal for any other.

``rollover serve`` binds 127.0.0.1 and checks every request's ``Host`` and ``Origin`` before any
handler runs (:mod:`dashboards.serving`). A plain ``panel serve app.py`` runs none of that code: it
binds every interface and checks no ``Host``; and Bokeh's websocket origin allowlist is skipped by
Tornado (>= 6.5) whenever ``Origin`` equals ``Host`` or ``Sec-Fetch-Site`` says ``same-origin``/``none``,
so a DNS-rebinding page (``Host`` = ``Origin`` = ``evil.example:PORT``) gets a websocket. ``app.py``
calls :func:`servable_app`, which closes that in two layers:

1. Every session's build (``app.py`` runs once per session) checks the request the session was made
   for, with the same :class:`dashboards.hosts.HostCheck`, and also that the client is on this
   machine (``panel serve`` listens on every interface). A refused request gets a page saying why,
   and no dashboard. A session made by a websocket is checked on that websocket's own headers too
   (a forged session token carries whatever headers its author wrote).
2. The first build also installs the check as Panel's ``config.authorize_callback``, which Panel runs
   before a page's session is made, before ``autoload.js`` and before a websocket handshake
   (``WSHandler.prepare``). From then on a refused page gets 403 (:data:`REFUSED_TEMPLATE`) and a
   refused upgrade 403, never 101.

Until the first session of a process, layer 1 alone applies: the very first request, if refused,
gets a refusal page (status 200) or a websocket to a session holding only that refusal.

``autoload.js`` (Bokeh's embedding script) still answers a foreign ``Referer`` with
``Access-Control-Allow-Origin: *``, a session token and the ``bokeh-absolute-url`` it was given, as
Bokeh does by default (here and under ``rollover serve``): left open on purpose. Its ``Host`` is
checked like every request's, and the token is of no use to a foreign page: the websocket it would
open carries that page's ``Origin`` and is refused, so the embedded dashboard never connects.

Extra host names (a classroom machine's LAN name) come from ``ROLLOVER_ALLOW_HOSTS`` (comma list,
as for ``scripts/run-app.sh``) and Bokeh's ``BOKEH_ALLOW_WS_ORIGIN``; naming any also lets clients
on other machines in. ``rollover serve --address 0.0.0.0 --allow-host NAME`` remains the way to open
the dashboard to a network.
"""
from __future__ import annotations

import inspect
import ipaddress
import logging
import os
from urllib.parse import urlsplit

from . import panel_compat as compat
from .hosts import HostCheck, _split_host
from .url_state import session_location

__all__ = ["ALLOW_HOSTS_ENV", "REFUSED_TEMPLATE", "allowed_hosts", "request_refusal", "install_request_check",
           "session_location", "servable_app"]

#: Environment variable: comma-separated host names the served app allows besides this machine's.
ALLOW_HOSTS_ENV = "ROLLOVER_ALLOW_HOSTS"
#: The asset rendered (by Panel, as ``config.auth_template``) for a page refused with 403.
REFUSED_TEMPLATE = "request_refused.html"

log = logging.getLogger(__name__)


def allowed_hosts():
    """Host names allowed besides ``localhost`` and loopback addresses (:data:`ALLOW_HOSTS_ENV`,
    ``BOKEH_ALLOW_WS_ORIGIN`` without wildcard entries)."""
    from bokeh.settings import settings

    names = [h.strip() for h in os.environ.get(ALLOW_HOSTS_ENV, "").split(",") if h.strip()]
    return names + [h for h in (settings.allowed_ws_origin() or []) if "*" not in h]


def _local_client(address):
    try:
        ip = ipaddress.ip_address(address)
    except ValueError:
        return False
    return ip.is_loopback or bool(getattr(ip, "ipv4_mapped", None) and ip.ipv4_mapped.is_loopback)


def _listening_port(request):
    """The port the request arrived on (its socket's), else the ``Host`` header's, else 80."""
    port = compat.listening_port(request)
    if port is None:
        _, port = _split_host(str(request.headers.get("Host", "")))
    return port or 80


def request_refusal(request, allowed=None):
    """Why the app must not answer ``request`` (a Bokeh session's request), or ``None``.

    Parameters
    ----------
    request : bokeh.server.contexts._RequestProxy
        ``session_context.request``: ``headers`` are those the session token carries, and the
        Tornado request it wraps (the page or websocket that arrived) has its own.
    allowed : iterable of str, optional
        Extra host names (default :func:`allowed_hosts`). With none, only clients on this machine
        are answered.
    """
    allowed = allowed_hosts() if allowed is None else list(allowed)
    check = HostCheck(_listening_port(request), allowed)
    arrived = compat.arrived_request(request)
    for headers in (request.headers, getattr(arrived, "headers", None)):
        if headers is not None:
            reason = check.refusal(headers)
            if reason:
                return reason
    client = getattr(request, "remote_ip", None)
    if not allowed and client and not _local_client(client):
        return f"the client {client} is not this machine"
    return None


def _authorize(user_info, path):
    """Panel's ``authorize_callback``: False (403) for a request :func:`request_refusal` refuses."""
    import panel as pn

    doc = pn.state.curdoc
    request = doc.session_context.request if doc is not None and doc.session_context is not None else None
    reason = request_refusal(request) if request is not None else None
    if reason:
        log.warning("refused a request to %s: %s", path, reason)
    return reason is None


def install_request_check():
    """Make Panel refuse (403) pages, ``autoload.js`` and websocket upgrades :func:`request_refusal` refuses.

    Sets ``panel.config.authorize_callback`` process-wide (an authorize callback already there still
    runs after ours) and ``auth_template`` to :data:`REFUSED_TEMPLATE`. Idempotent; returns True when
    it installed the check now.
    """
    from rollover.resources import asset_path

    current = compat.process_wide_config("authorize_callback")
    if current is _authorize or getattr(current, "_rollover_request_check", False):
        return False
    if current is None:
        callback = _authorize
    else:
        def callback(user_info, path):
            if not _authorize(user_info, path):
                return False
            args = (user_info,) if len(inspect.signature(current).parameters) == 1 else (user_info, path)
            return current(*args)
        callback._rollover_request_check = True
    # Panel's config keeps a value set inside a session for that session only; this one must hold for
    # every later request, so it is set as a process-wide parameter value (what pn.config does outside
    # a session).
    compat.set_process_wide_config("authorize_callback", callback)
    compat.set_process_wide_config("auth_template", str(asset_path(REFUSED_TEMPLATE)))
    return True


def servable_app(title):
    """``app.py``'s body: the dashboard, marked servable, for an allowed request; else a refusal page."""
    import panel as pn

    doc = pn.state.curdoc
    request = doc.session_context.request if doc is not None and doc.session_context is not None else None
    if request is None:  # not a server session (e.g. ``python app.py``)
        from . import create_dashboard
        return create_dashboard().servable(title=title)
    from .serving import tune_serving_process

    tune_serving_process()  # once per process: a session as cheap as under `rollover serve`
    install_request_check()
    reason = request_refusal(request)
    session_location()
    if reason:
        log.warning("refused a session: %s", reason)
        return pn.pane.Alert(
            f"**Refused: {reason}.** This dashboard answers pages opened from this machine only "
            "(http://localhost:PORT/app, 127.0.0.1 or [::1]), which also defeats DNS rebinding. To open it to a "
            "network, serve it with `rollover serve --address 0.0.0.0 --allow-host NAME`.",
            alert_type="danger", css_classes=["rv-request-refused"]).servable(title=f"{title}: refused")
    from . import create_dashboard
    return create_dashboard().servable(title=title)
