// coursekit root-locus explorer, the entry module: the one ES module the static book and
// JupyterLab (anywidget) load, as coursekit.views.explorer_web.bundle() writes it with the
// modules it imports. Its exports are the explorer's interface:
//
// - compute(plant, params): one position, pure (loop.js); overshootText(res) (loop.js);
// - checkTyped(name, text, tFinal, plant): a typed value checked (ui.js);
// - mount(el, model), mountStatic(el) (ui.js); staticModel(initial) (model.js);
// - the anywidget entry (the default export): render({model, el}) mounts the explorer.
//
// The modules, by role: numerics.js (polynomials, roots, matrices, step responses), loop.js
// (the PID loop around a plant: the locus, the conditions, the sampled loop, compute),
// canvas.js (the canvas set-up and axis ticks), views.js (the canvas drawing), model.js (the
// model without a kernel), ui.js (the page, its controls and its state). The design studio
// (studio.js) has its own entry beside this one; chapter 7's twin explorer (../twin_web)
// imports canvas.js and model.js from here.
//
// It holds no published number: every plant comes as a dict built by
// coursekit.views.explorer_web.plant_data at build time.

import { compute, overshootText } from "./loop.js";
import { staticModel } from "./model.js";
import { checkTyped, mount, mountStatic } from "./ui.js";

export { compute, overshootText, checkTyped, mount, staticModel, mountStatic };

export default { render({ model, el }) { return mount(el, model); } };
