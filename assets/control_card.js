// Sidebar cards of the dashboard's controls drawn by the browser's own inputs
// (dashboards.control_card.ControlCard): <details> cards with their titles; per slider a label with its
// value, an <input type=range>, a box to type the value and a note; per choice its buttons; number
// boxes side by side; a range's two ends; a drop-down list; checkboxes. A change is sent to the server as a message {key, value}; the server
// checks it and answers with the held values and a new revision (a refused value snaps back).
// A slider's arrow keys move one declared step (about 1 % of the range), PageUp/PageDown ten, Home/End
// to the ends, and it announces its value unrounded, with the unit.
function format(item, value) {
  const v = Number(value)
  if (!Number.isFinite(v)) { return String(value) }
  return v.toLocaleString("en-US", {minimumFractionDigits: item.decimals, maximumFractionDigits: item.decimals,
                                    useGrouping: item.grouping})
}

function spoken(item, value) {
  const v = Number(Number(value).toPrecision(6))
  return item.unit && item.unit !== "-" ? `${v} ${item.unit}` : `${v}`
}

// A typed-value box the person is editing (typed into since its last change was sent) keeps its text
// when the server answers for another control; once sent, the answer shows (a refused value snaps back).
function typing_box(box) {
  box.addEventListener("input", () => { box.__rv_dirty = true })
  box.addEventListener("change", () => { box.__rv_dirty = false })
  return box
}
function editing(box) { return box.__rv_dirty === true && box.getRootNode().activeElement === box }

function element(tag, cls, text) {
  const el = document.createElement(tag)
  if (cls) { el.className = cls }
  if (text != null) { el.textContent = text }
  return el
}

export function render({ model, el }) {
  // one <details> card per title (model.titles); each item names its card (item.group)
  const cards = element("div", "rv-cards")
  const bodies = model.titles.map((title) => {
    const card = element("details", "rv-card")
    card.open = true
    const body = element("div", "rv-card-body")
    card.append(element("summary", "rv-card-title", title), body)
    cards.append(card)
    return body
  })
  const rows = {}
  const uid = Math.random().toString(36).slice(2, 9)
  const registry = window.__rollover_controls || (window.__rollover_controls = {})

  // One message in flight: a value sent while the server has not answered (model.revision) waits, and
  // only the latest per control is sent, so a fast drag or the sweep never builds a backlog on a slow server.
  const queued = new Map()
  let in_flight = null
  function send(key, value) {
    if (in_flight != null) { queued.delete(key); queued.set(key, value); return }
    in_flight = setTimeout(answered, 2000)  // (a lost answer does not block the controls)
    model.send_msg({key: key, value: value})
  }
  function answered() {
    if (in_flight != null) { clearTimeout(in_flight); in_flight = null }
    const next = queued.entries().next()
    if (!next.done) { queued.delete(next.value[0]); send(next.value[0], next.value[1]) }
  }

  function slider(item) {
    const row = element("div", `rv-slider rv-w-${item.key}`)
    const id = `rv-${item.key}-${uid}`
    const label = element("label", "rv-slider-label")
    label.htmlFor = id
    const shown = element("b")
    label.append(element("span", null, `${item.label}: `), shown)
    const line = element("div", "rv-slider-line")
    const range = element("input")
    range.type = "range"
    range.id = id
    range.min = item.start
    range.max = item.end
    range.step = "any"  // a typed value stays exact; drags and keys make the steps below
    const box_wrap = element("span", `rv-w-${item.key}-box rv-value-box`)
    const box = element("input")
    box.type = "number"
    box.step = item.step
    box.setAttribute("aria-label", `${item.label}, typed value`)
    box_wrap.append(box)
    line.append(range, box_wrap)
    row.append(label, line)
    const state = {dragging: false, pending: null, frame: null}

    function show(value, from_server) {
      range.setAttribute("aria-valuetext", spoken(item, value))
      if (!(from_server && state.dragging)) { range.value = value; shown.textContent = format(item, value) }
      if (!(from_server && editing(box))) { box.value = Number(Number(value).toPrecision(12)) }
    }
    // a drag sends at most one value per animation frame (the latest)
    function send_soon(value) {
      state.pending = value
      if (state.frame == null) {
        state.frame = requestAnimationFrame(() => {
          const v = state.pending
          state.frame = null
          state.pending = null
          send(item.key, v)
        })
      }
    }
    range.addEventListener("pointerdown", () => { state.dragging = true })
    const release = () => {
      if (!state.dragging) { return }
      state.dragging = false
      if (state.pending == null && model.values[item.key] != null) { show(model.values[item.key], true) }
    }
    range.addEventListener("pointerup", release)
    range.addEventListener("pointercancel", release)
    range.addEventListener("input", () => {
      // a drag moves in the declared step (the browser's own steps would count from the range's start)
      const v = Math.min(item.end, Math.max(item.start,
        Number((Math.round(Number(range.value) / item.step) * item.step).toPrecision(12))))
      shown.textContent = format(item, v)
      send_soon(v)
    })
    range.addEventListener("keydown", (event) => {
      const n = {ArrowRight: 1, ArrowUp: 1, ArrowLeft: -1, ArrowDown: -1, PageUp: 10, PageDown: -10}[event.key]
      const now = Number(model.values[item.key])
      let v
      if (n != null) { v = now + n * item.key_step } else if (event.key === "Home") { v = item.start }
      else if (event.key === "End") { v = item.end } else { return }
      event.preventDefault()
      v = Math.min(item.end, Math.max(item.start, Number(v.toPrecision(12))))
      show(v, false)
      send(item.key, v)
    })
    typing_box(box).addEventListener("change", () => { send(item.key, typed(box)) })
    return {row, show, control: {start: item.start, end: item.end, set: (v) => { show(v, false); send(item.key, v) }}}
  }

  // an empty or unreadable box is sent as typed: the server's message says what is expected
  function typed(box) { return box.value === "" ? (box.validity.badInput ? "not a number" : "") : Number(box.value) }

  function choice(item) {
    const row = element("div", `rv-choice rv-w-${item.key}`)
    const label = element("div", "rv-choice-label", item.label)
    label.id = `rv-${item.key}-${uid}`
    const group = element("div", "rv-choice-buttons")
    group.setAttribute("role", "group")
    group.setAttribute("aria-labelledby", label.id)
    const buttons = item.options.map((text, i) => {
      const b = element("button", "rv-choice-button", text)
      b.type = "button"
      b.addEventListener("click", () => { show(i); send(item.key, i) })
      group.append(b)
      return b
    })
    row.append(label, group)
    function show(index) {
      buttons.forEach((b, i) => {
        const on = i === Number(index)
        b.setAttribute("aria-pressed", on ? "true" : "false")
        b.classList.toggle("rv-active", on)
      })
    }
    return {row, show, control: {set: (v) => { send(item.key, v) }}}
  }

  function number(item, line) {
    const wrap = element("label", `rv-number rv-w-${item.key}`)
    const box = element("input")
    box.type = "number"
    box.step = item.step
    wrap.append(element("span", "rv-number-label", item.label), box)
    line.append(wrap)
    typing_box(box).addEventListener("change", () => { send(item.key, typed(box)) })
    const show = (value, from_server) => {
      if (!(from_server && editing(box))) { box.value = Number(Number(value).toPrecision(12)) }
    }
    return {row: wrap, show, control: {set: (v) => { show(v); send(item.key, v) }}}
  }

  function range_pair(item) {
    // a range: its low and high ends in two boxes
    const row = element("div", `rv-range rv-w-${item.key}`)
    const label = element("div", "rv-choice-label", item.label)
    const line = element("div", "rv-numbers")
    const ends = ["low", "high"].map((end) => {
      const wrap = element("label", "rv-number")
      const box = element("input")
      box.type = "number"
      box.step = item.step
      wrap.append(element("span", "rv-number-label", `${end} [${item.unit}]`), box)
      line.append(wrap)
      return box
    })
    row.append(label, line)
    const send_pair = () => { send(item.key, ends.map(typed)) }
    for (const box of ends) { typing_box(box).addEventListener("change", send_pair) }
    const show = (value, from_server) => {
      if (!Array.isArray(value)) { return }
      value.forEach((v, i) => {
        if (!(from_server && editing(ends[i]))) { ends[i].value = Number(Number(v).toPrecision(6)) }
      })
    }
    return {row, show, control: {set: (v) => { show(v); send(item.key, v) }}}
  }

  function select(item) {
    const row = element("label", `rv-select rv-w-${item.key}`)
    const box = element("select")
    for (const text of item.options) { box.append(element("option", null, text)) }
    row.append(element("span", "rv-number-label", item.label), box)
    box.addEventListener("change", () => { send(item.key, box.value) })
    const show = (value) => { box.value = value }
    return {row, show, control: {set: (v) => { show(v); send(item.key, v) }}}
  }

  function check(item) {
    const row = element("label", `rv-checkbox rv-w-${item.key}`)
    const box = element("input")
    box.type = "checkbox"
    row.append(box, element("span", null, item.label))
    box.addEventListener("change", () => { send(item.key, box.checked) })
    const show = (value) => { box.checked = Boolean(value) }
    return {row, show, control: {set: (v) => { show(v); send(item.key, v) }}}
  }

  function button(item) {
    const row = element("div", `rv-button rv-w-${item.key}`)
    const b = element("button", null, item.label)
    b.type = "button"
    b.addEventListener("click", () => { send(item.key, true) })
    row.append(b)
    return {row, show: () => {}, control: {set: () => { send(item.key, true) }}}
  }

  function note_only(item) {
    return {row: element("div", `rv-note-only rv-w-${item.key}`), show: () => {}, control: {}}
  }

  function extra(item) {
    // the card's extra page element (model.extra, a Panel object drawn by its own view)
    const row = element("div", `rv-extra rv-w-${item.key}`)
    const child = model.get_child("extra")
    if (child != null) { row.append(child) }
    return {row, show: () => {}, control: {}}
  }

  let numbers = null  // consecutive number boxes share one line
  for (const item of model.items) {
    const body = bodies[item.group || 0]
    let made
    if (item.kind === "number" && numbers != null && numbers.parentElement !== body) { numbers = null }
    if (item.kind === "number") {
      if (numbers == null) { numbers = element("div", "rv-numbers"); body.append(numbers) }
      made = number(item, numbers)
    } else {
      numbers = null
      made = {slider, choice, check, range: range_pair, select, button, note: note_only, extra}[item.kind](item)
      body.append(made.row)
    }
    if (item.note) {
      made.note = element("div", `rv-note-${item.note}`)
      made.row.append(made.note)
    }
    made.item = item
    rows[item.key] = made
    if (item.kind === "note" || item.kind === "extra") { continue }
    const entries = registry[item.key] || (registry[item.key] = [])
    entries.push({el: made.row, get: () => model.values[item.key], ...made.control})
  }

  function show_values() {
    for (const [key, made] of Object.entries(rows)) {
      const v = model.values[key]
      if (v != null) { made.show(v, true) }
    }
  }
  function show_notes() {
    for (const made of Object.values(rows)) {
      if (made.note == null) { continue }
      const html = model.notes[made.item.note] || ""
      if (made.note.innerHTML !== html) { made.note.innerHTML = html }
    }
  }
  show_values()
  show_notes()
  model.on("values", show_values)
  model.on("revision", () => { show_values(); answered() })
  model.on("notes", show_notes)
  return cards
}
