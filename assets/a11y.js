// What the page's widgets need for keyboard and screen-reader users and BokehJS/Panel do not give:
// the WAI-ARIA Tabs pattern on the tab bar (roles, aria-selected, one Tab stop, arrow keys, Home/End,
// Enter/Space), names on slider handles, icon-only buttons (player, spinners) and file inputs; slider
// handles announce their value unrounded and step about 1 % of their range per arrow key.
// Run (as a Bokeh CustomJS) when the document is ready; it patches the render methods of those
// widgets' view classes once per page, so views built later (a tab opened) get the same.
(function () {
  const B = window.Bokeh
  if (B == null) { return }
  const state = window.__rollover_a11y || (window.__rollover_a11y = {patched: 0, tabs_id: 0})

  // from the CustomJS's args (dashboards.accessibility.slider_keys): a Map or a plain object
  const steps_of = typeof keyboard_steps !== "undefined" ? keyboard_steps : null
  function lookup(table, key) {
    if (table == null) { return null }
    const v = table instanceof Map ? table.get(key) : table[key]
    return v === undefined ? null : v
  }

  function title_of(view) {
    const m = view.model
    return (m.title || m.label || m.name || "").toString().replace(/:\s*$/, "")
  }
  function name_el(el, text) {
    if (el != null && text && !el.getAttribute("aria-label")) { el.setAttribute("aria-label", text) }
  }

  // The tab bar is rebuilt while a newly opened panel arrives (and again when its deferred views do):
  // for a few seconds after a key press in it, put the focus back on the tab the user is on if it was lost.
  function keep_focus(view, index) {
    view.__rv_want = index
    if (view.__rv_keep != null) { clearInterval(view.__rv_keep) }
    let n_checks = 0
    const keep = view.__rv_keep = setInterval(() => {
      const el = view.header_els[view.__rv_want]
      let deep = document.activeElement
      while (deep != null && deep.shadowRoot != null && deep.shadowRoot.activeElement != null) {
        deep = deep.shadowRoot.activeElement
      }
      const lost = deep == null || deep === document.body || !deep.isConnected ||
                   (deep.tabIndex < 0 && !view.header_els.includes(deep))
      if (el != null && el.isConnected && lost) { el.focus() }
      if (++n_checks >= 50) { clearInterval(keep); if (view.__rv_keep === keep) { view.__rv_keep = null } }
    }, 100)
  }

  const fixes = {
    slider(view) {
      const root = view.shadow_el || view.el
      const m = view.model
      const title = title_of(view) || "slider"
      const unit = (/\[([^\]]*)\]\s*$/.exec(title) || [null, "-"])[1]
      // the value as a screen reader announces it: six significant digits and the unit (noUiSlider's own
      // text is rounded to the slider's format, "2.00" for 1.9951)
      const text = () => `${Number(Number(m.value).toPrecision(6))}${unit == "-" || unit == "" ? "" : " " + unit}`
      for (const h of root.querySelectorAll(".noUi-handle")) {
        h.setAttribute("aria-label", title)
        const set_text = () => { const t = text(); if (h.getAttribute("aria-valuetext") !== t) { h.setAttribute("aria-valuetext", t) } }
        set_text()
        if (!h.__rv_text) {
          h.__rv_text = new MutationObserver(set_text)
          h.__rv_text.observe(h, {attributes: true, attributeFilter: ["aria-valuetext", "aria-valuenow"]})
        }
      }
      // one arrow key moves the declared step (about 1 % of the range), PageUp/PageDown ten of them
      const cls = (m.css_classes || []).find((c) => lookup(steps_of, c) != null)
      if (cls == null || root.__rv_keys) { return }
      root.__rv_keys = true
      const step = lookup(steps_of, cls)
      root.addEventListener("keydown", (event) => {
        if (event.target == null || event.target.classList == null || !event.target.classList.contains("noUi-handle")) { return }
        const n = {ArrowRight: 1, ArrowUp: 1, ArrowLeft: -1, ArrowDown: -1, PageUp: 10, PageDown: -10}[event.key]
        let v
        if (n != null) { v = m.value + n * step } else if (event.key == "Home") { v = m.start }
        else if (event.key == "End") { v = m.end } else { return }
        event.preventDefault()
        event.stopImmediatePropagation()
        v = Math.min(m.end, Math.max(m.start, Number(v.toPrecision(12))))
        m.setv({value: v, value_throttled: v})
      }, true)
    },
    spinner(view) {
      const root = view.shadow_el || view.el
      const t = title_of(view) || "value"
      for (const b of root.querySelectorAll("button")) {
        const up = /up/.test(b.className)
        name_el(b, `${up ? "Increase" : "Decrease"} ${t}`)
        b.tabIndex = -1  // the arrow keys in the box do the same
      }
      for (const i of root.querySelectorAll("input")) { name_el(i, t) }
    },
    text_input(view) {
      const root = view.shadow_el || view.el
      for (const i of root.querySelectorAll("input, select, textarea")) { name_el(i, title_of(view)) }
    },
    file_input(view) {
      const root = view.shadow_el || view.el
      for (const i of root.querySelectorAll("input[type=file]")) {
        name_el(i, title_of(view) || "Choose a vehicle file (JSON)")
      }
    },
    player(view) {
      const names = {slower: "Slower", first: "First frame", previous: "Previous frame", reverse: "Play backwards",
                     pause: "Pause", play: "Play", next: "Next frame", last: "Last frame", faster: "Faster"}
      for (const [key, text] of Object.entries(names)) {
        if (view[key] != null) { view[key].setAttribute("aria-label", text); view[key].title = text }
      }
      name_el(view.sliderEl, title_of(view) || "frame")
    },
    multi_choice(view) {
      // choices.js marks its chips aria-selected (not allowed on a plain div) and gives its input role=textbox
      const root = view.shadow_el || view.el
      const clean = () => {
        for (const el of root.querySelectorAll(".choices__item[aria-selected]")) {
          if (!el.getAttribute("role")) { el.removeAttribute("aria-selected") }
        }
        for (const el of root.querySelectorAll("input[role=textbox]")) { el.removeAttribute("role") }
        for (const el of root.querySelectorAll("input")) { name_el(el, title_of(view) || "choose") }
      }
      clean()
      if (!view.__rv_observer) {
        view.__rv_observer = new MutationObserver(clean)
        view.__rv_observer.observe(root, {subtree: true, childList: true, attributes: true,
                                          attributeFilter: ["aria-selected", "role"]})
      }
    },
    tabs(view) {
      const wrapper = view.headers_wrapper_el
      const headers = view.header_els || []
      if (wrapper == null) { return }
      if (view.__rv_id == null) { view.__rv_id = `rv-tabs-${state.tabs_id++}` }
      // BokehJS appends the tab bar after the panels (a grid places it above): put it first in the
      // DOM, so that it comes before the panel's contents in the focus order too
      const header = view.header_el
      if (header != null && header.parentNode != null && header.parentNode.firstElementChild !== header) {
        const first = [...header.parentNode.children].find((el) => el.tagName != "STYLE" && el.tagName != "LINK")
        if (first != null && first !== header) { header.parentNode.insertBefore(header, first) }
      }
      wrapper.setAttribute("role", "tablist")
      wrapper.setAttribute("aria-label", "Views")
      const active = view.model.active
      headers.forEach((el, i) => {
        el.setAttribute("role", "tab")
        el.id = `${view.__rv_id}-tab-${i}`
        el.setAttribute("aria-selected", String(i == active))
        el.tabIndex = i == active ? 0 : -1
        if (!el.__rv_keys) {
          el.__rv_keys = true
          el.addEventListener("keydown", (event) => {
            const n = view.header_els.length
            const k = event.key
            let j = null
            if (k == "ArrowRight") { j = (i + 1) % n } else if (k == "ArrowLeft") { j = (i - 1 + n) % n }
            else if (k == "Home") { j = 0 } else if (k == "End") { j = n - 1 }
            if (j != null) {
              event.preventDefault()
              const next = view.header_els[j]  // focus moves; the active tab stays the one Tab stop
              next.focus()
              keep_focus(view, j)
              next.scrollIntoView({block: "nearest", inline: "nearest"})
            } else if (k == "Enter" || k == " " || k == "Spacebar") {
              event.preventDefault()
              view.change_active(i)
              keep_focus(view, i)
            }
          })
          el.addEventListener("focus", () => el.scrollIntoView({block: "nearest", inline: "nearest"}))
        }
      })
      view.child_views.forEach((child, i) => {
        if (child == null || child.el == null) { return }
        child.el.setAttribute("role", "tabpanel")
        child.el.setAttribute("aria-labelledby", `${view.__rv_id}-tab-${i}`)
      })
    },
  }

  function kind(view) {
    const t = view.model.type || ""
    if (/Slider$/.test(t) && view.model.title !== undefined && !/Player/.test(t)) { return "slider" }
    if (/Spinner$/.test(t) || /FloatInput$/.test(t) || /IntInput$/.test(t)) { return "spinner" }
    if (/FileInput$/.test(t)) { return "file_input" }
    if (/Player$/.test(t)) { return "player" }
    if (/Tabs$/.test(t)) { return "tabs" }
    if (/MultiChoice$/.test(t)) { return "multi_choice" }
    if (/TextInput$/.test(t) || /Select$/.test(t) || t == "Checkbox") { return "text_input" }
    return null
  }

  function fix(view) {
    const k = kind(view)
    if (k == null) { return }
    try { fixes[k](view) } catch (e) { console.debug("a11y", k, e) }
  }

  function patch(proto, method) {
    const original = proto[method]
    if (typeof original != "function" || original.__rv_patched) { return }
    state.patched += 1
    proto[method] = function (...args) {
      const result = original.apply(this, args)
      if (result != null && typeof result.then == "function") {
        result.then(() => fix(this))
      } else {
        fix(this)
      }
      return result
    }
    proto[method].__rv_patched = true
  }

  function patch_view_class(view) {
    const proto = Object.getPrototypeOf(view)
    patch(proto, "render")
    if (kind(view) == "tabs") {
      patch(proto, "_update_headers")
      patch(proto, "update_active")
      patch(proto, "_after_layout")
    }
  }

  // view classes of models that may only appear later (a tab's first opening)
  for (const name of ["Slider", "RangeSlider", "Spinner", "FileInput", "panel.models.widgets.Player",
                      "panel.models.tabs.Tabs", "Tabs", "TextInput", "Select", "Checkbox", "MultiChoice"]) {
    const model = B.Models.get(name)
    const view_cls = model != null ? model.prototype.default_view : null
    if (view_cls != null) {
      patch(view_cls.prototype, "render")
      if (/Tabs$/.test(name)) {
        patch(view_cls.prototype, "_update_headers")
        patch(view_cls.prototype, "update_active")
        patch(view_cls.prototype, "_after_layout")
      }
    }
  }
  for (const view of B.index.query((v) => kind(v) != null)) {
    patch_view_class(view)
    fix(view)
  }
})()
