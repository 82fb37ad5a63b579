// coursekit browser views' model without a kernel, shared by the explorer, the design studio and
// chapter 7's twin explorer (../twin_web): each page is driven by an anywidget-like model (get,
// set, save_changes, on, off); in JupyterLab anywidget gives it, and in the static book it is
//
// - staticModel(initial): the same interface over an in-page object, with no kernel behind it;
// - staticModelOf(el, caller): that model on the JSON of the <script type="application/json"> in el
//   (the static book's embed); caller names the mount function in the error when there is none.

export function staticModel(initial = {}) {
  // an in-page model with the anywidget interface (no kernel): get/set/save_changes/on/off
  const state = { ...initial };
  const listeners = new Map();
  return {
    get: (name) => state[name],
    set(name, value) {
      const old = state[name];
      state[name] = value;
      if (old !== value) for (const cb of [...(listeners.get(`change:${name}`) || [])]) cb({ name, old, new: value });
    },
    save_changes() {},
    on(event, cb) {
      if (!listeners.has(event)) listeners.set(event, []);
      listeners.get(event).push(cb);
    },
    off(event, cb) {
      if (event === undefined) { listeners.clear(); return; }
      if (cb === undefined) { listeners.delete(event); return; }
      const list = listeners.get(event) || [];
      const i = list.indexOf(cb);
      if (i >= 0) list.splice(i, 1);
    },
  };
}

export function staticModelOf(el, caller) {
  const script = el.querySelector('script[type="application/json"]');
  if (!script) throw new Error(`${caller}: no <script type="application/json"> in the element`);
  return staticModel(JSON.parse(script.textContent));
}
