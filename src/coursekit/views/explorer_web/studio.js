// coursekit design studio, the entry module: the one ES module the static book and JupyterLab
// (anywidget) load for the studio, as coursekit.views.explorer_web.studio.bundle() writes it with
// the modules it imports. Its exports are the studio's interface:
//
// - studioCompute(plant, state): one state, pure (studio_loop.js);
// - checkStudioField(name, text, tFinal): a typed value checked (studio_ui.js);
// - mountStudio(el, model), mountStudioStatic(el) (studio_ui.js);
// - the anywidget entry (the default export): render({model, el}) mounts the studio.
//
// The modules, by role: numerics.js, loop.js, canvas.js, views.js and model.js (the explorer's,
// shared), compensator.js
// (any compensator), frequency.js (Bode, margins, Nyquist), freqviews.js (their drawing),
// studio_loop.js (one state), studio_views.js (the locus with handles, the step with its
// envelope), studio_ui.js (the page). It holds no published number.

import { studioCompute } from "./studio_loop.js";
import { checkStudioField, mountStudio, mountStudioStatic } from "./studio_ui.js";

export { studioCompute, checkStudioField, mountStudio, mountStudioStatic };

export default { render({ model, el }) { return mountStudio(el, model); } };
