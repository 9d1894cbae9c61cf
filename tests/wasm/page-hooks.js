// The demo page's test hook, never shipped with the page: the Playwright tests serve this file
// at /test-hooks.js (demo-page.mjs routes the request) and import it into the page. It drives and
// observes the running demo through the public API of the page's own module, app.js.
import { demo } from './app.js';

/** Resolves once both law workers are ready and window.strato is set. */
export const ready = demo.then((d) => {
  window.strato = {
    /** Restarts with the controls plus `patch` (scenario keys, kept by later restarts), runs to
     *  the end at full speed (or until core refuses a step: see errors()); both laws' metrics. */
    runToEnd: (patch) => d.runToEnd(patch),
    /** Replaces the scenario keys applied over the controls and restarts. */
    override: (patch) => d.override(patch),
    metrics: () => d.metrics(),
    errors: () => d.errors(),
    scenario: (law) => d.scenario(law),
    plotPoints: () => d.plots.pointCounts(),
    plotLast: () => d.plots.lastValues(),
    plotNonFinite: () => d.plots.nonFiniteCount(),
    trajectoryPoints: () => d.view.pointCounts(),
    windArrow: () => d.view.windArrow(),
    webgl: () => d.view.enabled,
  };
  return true;
});
