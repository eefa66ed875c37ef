// The dashboard's tab bar (dashboards.tab_bar.TabBar), after the WAI-ARIA Tabs pattern: a tablist of
// tab buttons; the open tab is the one Tab stop; ArrowLeft/ArrowRight (wrapping) and Home/End move the
// focus; Enter, Space or a click opens the focused tab (model.active goes to the server).
export function render({ model }) {
  const list = document.createElement("div")
  list.className = "rv-tablist"
  list.setAttribute("role", "tablist")
  list.setAttribute("aria-label", model.label)
  const uid = Math.random().toString(36).slice(2, 9)
  const tabs = model.labels.map((text, i) => {
    const tab = document.createElement("button")
    tab.type = "button"
    tab.className = "rv-tab"
    tab.id = `rv-tab-${uid}-${i}`
    tab.setAttribute("role", "tab")
    tab.textContent = text
    tab.addEventListener("click", () => { model.active = i; show() })
    tab.addEventListener("keydown", (event) => {
      const n = tabs.length
      const j = {ArrowRight: (i + 1) % n, ArrowLeft: (i - 1 + n) % n, Home: 0, End: n - 1}[event.key]
      if (j == null) { return }  // (Enter and Space click the button)
      event.preventDefault()
      tabs[j].focus()
    })
    list.append(tab)
    return tab
  })
  function show() {
    tabs.forEach((tab, i) => {
      const open = i === model.active
      tab.setAttribute("aria-selected", open ? "true" : "false")
      tab.tabIndex = open ? 0 : -1
    })
  }
  show()
  model.on("active", show)
  return list
}
