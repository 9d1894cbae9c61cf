// The demo page: both laws run on the same scenario in two wasm Simulation objects, advanced in
// batches every animation frame; each frame feeds the plots, the 3-D view and the metrics table.
// No control or model code is here: every number comes from the core compiled to wasm.
import init, { Simulation, columns } from './pkg/strato_wasm.js';
import { Trace } from './trace.js';
import { TimeSeriesPlots, PLOTTED_COLUMNS } from './plots.js';
import { TrajectoryView } from './trajectory.js';
import { MetricsTable } from './metrics-table.js';

const LAWS = ['bnftsmc', 'bsmc'];
const FRAME_BUDGET_MS = 14; // compute per frame, leaving room to draw at 60 Hz
const REDRAW_MS = 100; // plots and table redraw at 10 Hz: drawing every frame would halve the speed
const CHUNK = 500; // steps per run() call between budget checks
const PLOT_INTERVAL = 0.05; // simulated seconds between plotted samples

const $ = (id) => document.getElementById(id);
const status = $('status');
const errorBox = $('error');

const app = {
  sims: null,
  traces: null,
  playing: false,
  overrides: {}, // scenario keys set by the test hook, applied over the controls
  every: 1,
  lastFrame: null,
  carry: 0,
  rate: { simSeconds: 0, wallSeconds: 0, factor: 0 },
  waiters: [],
};

function deepMerge(a, b) {
  const out = { ...a };
  for (const [k, v] of Object.entries(b || {})) {
    out[k] = v && typeof v === 'object' && !Array.isArray(v) && a[k] && typeof a[k] === 'object' ? deepMerge(a[k], v) : v;
  }
  return out;
}

function settings() {
  const measurement = $('measurement').value;
  return {
    duration: Number($('duration').value),
    measurement,
    dt: measurement === 'sampled' ? 1 / Number($('rate').value) : 1e-3,
    preset: $('preset').value,
    distScale: Number($('dist-scale').value),
    limitScale: Number($('limit-scale').value),
    gains: { k1: Number($('k1').value), k2: Number($('k2').value), l: Number($('l').value), h: Number($('h').value) },
  };
}

/** The scenario patch of one law: the controls, then the test hook's overrides, then the law. */
function scenarioFor(s, law) {
  const base = {
    duration: s.duration,
    dt: s.dt,
    measurement: s.measurement,
    disturbance: { kind: 'paper', scale: s.distScale },
    controller: { ...s.gains },
  };
  return deepMerge(deepMerge(base, app.overrides), { controller: { law } });
}

/** Rebuilds both simulations from the controls; on a refused value keeps the old run. */
function restart() {
  const s = settings();
  let next = {};
  try {
    for (const law of LAWS) {
      const sim = new Simulation(scenarioFor(s, law));
      next[law] = sim;
      if (s.preset !== 'strato80') sim.setPreset(s.preset);
      if (s.limitScale !== 1) sim.setLimitScale(s.limitScale);
    }
  } catch (e) {
    Object.values(next).forEach((sim) => sim.free());
    errorBox.textContent = e.message;
    throw e;
  }
  errorBox.textContent = '';
  if (app.sims) Object.values(app.sims).forEach((sim) => sim.free());
  app.sims = next;
  const first = next[LAWS[0]];
  const scenario = first.scenario();
  app.every = Math.max(1, Math.round(PLOT_INTERVAL / scenario.dt));
  const capacity = Math.floor(first.totalSteps / app.every) + 2;
  app.traces = Object.fromEntries(LAWS.map((law) => [law, new Trace(app.cols, PLOTTED_COLUMNS.concat(['x', 'y', 'z']), capacity)]));
  app.limits = { u_max: scenario.controller.u_max, u_min: scenario.controller.u_min };
  view.reset(first.referencePath(400), scenario.initial.position, capacity, LAWS);
  app.carry = 0;
  window.strato.finished = false;
  draw();
}

function finished() {
  return LAWS.every((law) => app.sims[law].finished);
}

/** Advances both laws by up to `want` steps within the frame budget; returns steps taken. */
function advance(want) {
  const t0 = performance.now();
  let done = 0;
  while (done < want && !finished() && performance.now() - t0 < FRAME_BUDGET_MS) {
    const n = Math.min(CHUNK, want - done);
    for (const law of LAWS) app.traces[law].append(app.sims[law].run(n, app.every));
    done += n;
  }
  return done;
}

function frame(now) {
  requestAnimationFrame(frame);
  const wall = app.lastFrame === null ? 0 : Math.min(0.1, (now - app.lastFrame) / 1000);
  app.lastFrame = now;
  if (!app.playing || !app.sims) return;
  const dt = app.sims[LAWS[0]].scenario().dt;
  const speed = $('speed').value;
  let want;
  if (speed === 'max') want = Number.MAX_SAFE_INTEGER;
  else {
    const exact = app.carry + (Number(speed) * wall) / dt;
    want = Math.floor(exact);
    app.carry = exact - want;
  }
  let done = 0;
  try {
    done = advance(want);
  } catch (e) {
    errorBox.textContent = e.message;
    setPlaying(false);
  }
  if (done < want && speed !== 'max') app.carry = 0; // falling behind: show the speed reached
  app.rate.simSeconds += done * dt;
  app.rate.wallSeconds += wall;
  if (app.rate.wallSeconds >= 0.5) {
    app.rate.factor = app.rate.simSeconds / app.rate.wallSeconds;
    app.rate.simSeconds = app.rate.wallSeconds = 0;
  }
  if (finished() || now - (app.lastDraw ?? 0) >= REDRAW_MS) {
    app.lastDraw = now;
    draw();
  } else {
    view.render();
  }
  if (finished()) {
    setPlaying(false);
    window.strato.finished = true;
    const metrics = currentMetrics();
    app.waiters.splice(0).forEach((resolve) => resolve(metrics));
  }
}

function currentMetrics() {
  return Object.fromEntries(LAWS.map((law) => [law, app.sims[law].metrics()]));
}

function draw() {
  const shown = $('law').value;
  plots.update(app.traces[shown], app.limits);
  for (const law of LAWS) view.update(law, app.traces[law]);
  view.render();
  table.update(currentMetrics());
  const sim = app.sims[LAWS[0]];
  const state = finished() ? 'finished' : app.playing ? 'running' : 'paused';
  const speed = app.playing && app.rate.factor > 0 ? ` · ${Math.round(app.rate.factor)}× real time` : '';
  status.textContent = `t = ${sim.time.toFixed(2)} / ${sim.scenario().duration} s · ${state}${speed}`;
  status.dataset.state = state;
}

function setPlaying(on) {
  app.playing = on && !finished();
  $('play').textContent = app.playing ? 'Pause' : 'Play';
  app.rate = { simSeconds: 0, wallSeconds: 0, factor: app.rate.factor };
}

function wireControls() {
  $('play').addEventListener('click', () => setPlaying(!app.playing));
  $('reset').addEventListener('click', () => {
    try {
      restart();
    } catch {
      /* shown in the error box */
    }
  });
  $('law').addEventListener('change', draw);
  $('measurement').addEventListener('change', () => ($('rate').disabled = $('measurement').value !== 'sampled'));
  for (const id of ['duration', 'preset', 'dist-scale', 'limit-scale', 'measurement', 'rate', 'k1', 'k2', 'l', 'h']) {
    $(id).addEventListener('change', () => {
      const playing = app.playing;
      try {
        restart();
        setPlaying(playing);
      } catch {
        /* shown in the error box; the previous run goes on */
      }
    });
  }
}

// The test hook: drive a complete run at full speed and hand back the metrics of both laws.
window.strato = {
  ready: false,
  finished: false,
  /** Restarts with the controls plus `patch` (scenario keys), runs to the end, returns metrics. */
  runToEnd(patch = {}) {
    app.overrides = patch;
    $('speed').value = 'max';
    restart();
    const done = new Promise((resolve) => app.waiters.push(resolve));
    setPlaying(true);
    return done;
  },
  metrics: () => currentMetrics(),
  scenario: (law) => app.sims[law].scenario(),
  plotPoints: () => plots.pointCounts(),
  plotLast: () => plots.lastValues(),
  trajectoryPoints: () => view.pointCounts(),
  webgl: () => view.enabled,
};

await init();
app.cols = columns();
const plots = new TimeSeriesPlots($('plots'));
const view = new TrajectoryView($('trajectory'));
const table = new MetricsTable($('metrics-table'), LAWS);
{
  // The gain fields start at core's defaults.
  const probe = new Simulation();
  const c = probe.scenario().controller;
  probe.free();
  for (const k of ['k1', 'k2', 'l', 'h']) $(k).value = String(c[k]);
}
wireControls();
restart();
requestAnimationFrame(frame);
window.strato.ready = true;
