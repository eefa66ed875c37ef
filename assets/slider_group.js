// The sidebar's sliders as native inputs (dashboards.slider_group.SliderGroup): per slider a label with
// its value, an <input type=range>, a box to type the value and a note. A change is sent to the server
// as a message {key, value}; the server checks it and answers with the held values and a new revision
// (a refused value snaps back). The arrow keys move one declared step (about 1 % of the range), PageUp/PageDown ten, Home/End
// to the ends; the range input announces its value unrounded, with the unit.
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

export function render({ model, el }) {
  const root = document.createElement("div")
  root.className = "rv-slider-group"
  const rows = {}
  const uid = Math.random().toString(36).slice(2, 9)
  const registry = window.__rollover_controls || (window.__rollover_controls = {})

  // One message in flight: a value sent while the server has not answered (model.revision) waits, and
  // only the latest per slider is sent, so a fast drag or the sweep never builds a backlog on a slow server.
  const queued = new Map()
  let in_flight = null
  function send(key, value) {
    if (in_flight != null) { queued.delete(key); queued.set(key, value); return }
    in_flight = setTimeout(answered, 2000)  // (a lost answer does not block the sliders)
    model.send_msg({key: key, value: value})
  }
  function answered() {
    if (in_flight != null) { clearTimeout(in_flight); in_flight = null }
    const next = queued.entries().next()
    if (!next.done) { queued.delete(next.value[0]); send(next.value[0], next.value[1]) }
  }

  for (const item of model.items) {
    const row = document.createElement("div")
    row.className = `rv-slider rv-w-${item.key}`
    const id = `rv-${item.key}-${uid}`
    const label = document.createElement("label")
    label.htmlFor = id
    label.className = "rv-slider-label"
    const name = document.createElement("span")
    name.textContent = `${item.label}: `
    const shown = document.createElement("b")
    label.append(name, shown)
    const line = document.createElement("div")
    line.className = "rv-slider-line"
    const range = document.createElement("input")
    range.type = "range"
    range.id = id
    range.min = item.start
    range.max = item.end
    range.step = "any"  // a typed value stays exact; the keys step item.key_step
    const box_wrap = document.createElement("span")
    box_wrap.className = `rv-w-${item.key}-box rv-value-box`
    const box = document.createElement("input")
    box.type = "number"
    box.step = item.step
    box.setAttribute("aria-label", `${item.label}, typed value`)
    box_wrap.append(box)
    line.append(range, box_wrap)
    const note = document.createElement("div")
    note.className = `rv-note-${item.key}`
    row.append(label, line, note)
    root.append(row)

    const state = {item, range, box, shown, note, dragging: false, pending: null, frame: null}
    rows[item.key] = state

    function show(value, from_server) {
      range.setAttribute("aria-valuetext", spoken(item, value))
      if (!(from_server && state.dragging)) { range.value = value; shown.textContent = format(item, value) }
      if (document.activeElement !== box || from_server) { box.value = Number(Number(value).toPrecision(12)) }
    }
    state.show = show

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
      const held = model.values[item.key]
      if (held != null && state.pending == null) { show(held, true) }
    }
    range.addEventListener("pointerup", release)
    range.addEventListener("pointercancel", release)
    range.addEventListener("input", () => {
      // a drag moves in the declared step (the browser's own steps would be from the range's start)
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
    box.addEventListener("change", () => {
      // an empty or unreadable box is sent as typed: the server's message says what is expected
      const v = box.value === "" ? box.validity.badInput ? "not a number" : "" : Number(box.value)
      send(item.key, v)
    })
    const entries = registry[item.key] || (registry[item.key] = [])
    entries.push({
      el: row,
      get: () => Number(model.values[item.key]),
      start: item.start, end: item.end,
      set: (v) => { show(v, false); send(item.key, v) },
    })
  }

  function show_values() {
    for (const [key, state] of Object.entries(rows)) {
      const v = model.values[key]
      if (v != null) { state.show(v, true) }
    }
  }
  function show_notes() {
    for (const [key, state] of Object.entries(rows)) {
      const html = model.notes[key] || ""
      if (state.note.innerHTML !== html) { state.note.innerHTML = html }
    }
  }
  show_values()
  show_notes()
  model.on("values", show_values)
  model.on("revision", () => { show_values(); answered() })
  model.on("notes", show_notes)
  return root
}
