// coursekit twin explorer, the entry module: chapter 7's firmware twin run in the reader's browser,
// the one ES module the static book and JupyterLab (anywidget) load, as
// coursekit.views.twin_web.bundle() writes it with the modules it imports. Its exports are the
// explorer's interface:
//
// - run(config), checkConfig(config) (twin.js: coursekit.sim.twin.run, tick for tick);
// - checkState, configFor, runState, verdict, parseTyped, checkTyped (twin_state.js: a state
//   checked, turned into twin.js's config and run, and said in one line);
// - mount(el, model), mountStatic(el) (twin_ui.js); staticModel(initial) (../explorer_web/model.js);
// - the anywidget entry (the default export): render({model, el}) mounts the explorer.
//
// The modules, by role: twin.js (the engine), twin_state.js (the state), twin_views.js (the
// canvas drawing), twin_ui.js (the page). No published number is typed in any of them: every
// number comes in the JSON of coursekit.views.twin_web.state.static_state.

import { run, checkConfig } from "./twin.js";
import { checkState, configFor, runState, verdict, parseTyped, checkTyped } from "./twin_state.js";
import { mount, mountStatic } from "./twin_ui.js";
import { staticModel } from "../explorer_web/model.js";

export { run, checkConfig, checkState, configFor, runState, verdict, parseTyped, checkTyped, mount, staticModel, mountStatic };

export default { render({ model, el }) { return mount(el, model); } };
