// What the page's widgets need for keyboard and screen-reader users and BokehJS/Panel do not give:
// names on slider handles, icon-only buttons (player, spinners) and file inputs; slider handles
// announce their value unrounded and step about 1 % of their range per arrow key. (The tab bar is
// the project's own, dashboards.tab_bar, with the WAI-ARIA Tabs pattern built in.)
// Run (as a Bokeh CustomJS) when the document is ready; it patches the render methods of those
// widgets' view classes once per page, so views built later (a tab opened) get the same.
(function () {
  const B = window.Bokeh
  if (B == null) { return }
  const state = window.__rollover_a11y || (window.__rollover_a11y = {patched: 0})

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
  }

  function kind(view) {
    const t = view.model.type || ""
    if (/Slider$/.test(t) && view.model.title !== undefined && !/Player/.test(t)) { return "slider" }
    if (/Spinner$/.test(t) || /FloatInput$/.test(t) || /IntInput$/.test(t)) { return "spinner" }
    if (/FileInput$/.test(t)) { return "file_input" }
    if (/Player$/.test(t)) { return "player" }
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
  }

  // view classes of models that may only appear later (a tab's first opening)
  for (const name of ["Slider", "RangeSlider", "Spinner", "FileInput", "panel.models.widgets.Player",
                      "TextInput", "Select", "Checkbox", "MultiChoice"]) {
    const model = B.Models.get(name)
    const view_cls = model != null ? model.prototype.default_view : null
    if (view_cls != null) {
      patch(view_cls.prototype, "render")
    }
  }
  for (const view of B.index.query((v) => kind(v) != null)) {
    patch_view_class(view)
    fix(view)
  }
})()
