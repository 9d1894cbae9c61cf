// The demo page's entry module: loads the wasm core, builds the controls, plots, 3-D view and
// metrics table, and starts the live run of both laws (demo.js). The page opens running, sampled
// at 100 Hz with the discrete-time observer as a flight computer runs it; switching to the paper's
// ESO at that rate shows why the discrete observer exists. Every fact about a parameter (key,
// unit, meaning, allowed range, codes) is core's table's; the laws run side by side are its law
// codes.
import init, { Simulation, columns, parameters } from './pkg/strato_wasm.js';
import { Controls } from './controls.js';
import { Demo } from './demo.js';
import { TimeSeriesPlots } from './plots.js';
import { TrajectoryView } from './trajectory.js';
import { MetricsTable } from './metrics-table.js';

async function start() {
  await init();
  const table = new Map(parameters().map((p) => [p.key, p]));
  const laws = table.get('law').codes.map((c) => c.name);
  const controls = new Controls(document, table);
  const defaults = new Simulation();
  try {
    controls.setupParameterControls(defaults);
  } finally {
    defaults.free();
  }
  controls.setLaws(laws);
  controls.syncEnabled();
  const demo = new Demo({
    wasm: { Simulation, columns },
    laws,
    controls,
    plots: new TimeSeriesPlots(document.getElementById('plots')),
    view: new TrajectoryView(document.getElementById('trajectory')),
    table: new MetricsTable(document.getElementById('metrics-table'), laws),
  });
  demo.start();
  await demo.ready;
  return demo;
}

/** The running demo, once both law workers are ready (for modules that observe the page). */
export const demo = start();
