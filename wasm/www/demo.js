// The live run of both laws on the same scenario, each in its own Web Worker (LawRunner: one wasm
// Simulation each, so the two laws use both cores), advanced in batches at the chosen speed;
// every batch feeds the plots, the 3-D view and the metrics table. No control or model code is
// here: every number comes from the core compiled to wasm. The page thread builds each scenario
// with the same wasm, so a refused value shows core's message at once and nothing restarts.
import { Trace } from './trace.js';
import { PLOTTED_COLUMNS } from './plots.js';
import { SETTLED_BY_S } from './metrics-table.js';
import { LawRunner } from './law-runner.js';
import { deepMerge, TURBULENCE_PROBABILITY } from './controls.js';

const REQUEST_STEPS = 4000; // steps per worker request, about 20 ms of compute
const IN_FLIGHT = 2; // requests queued per worker, so that it never waits for the page
const REDRAW_MS = 100; // plots, table and 3-D view redraw at 10 Hz at most ...
const DRAW_SHARE = 0.1; // ... and spend at most a tenth of the time drawing: the cores are for the laws
const MAX_SPEED_REDRAW_MS = 500; // at "max" speed, 2 Hz: painting (canvas, software WebGL) competes with the laws
const PLOT_INTERVAL = 0.05; // simulated seconds between plotted samples
const MAX_LAG_S = 0.25; // a law that falls behind the chosen speed does not build a backlog

const minOf = (runners, key) => Math.min(...runners.map((r) => r[key]));
const WIND_COLUMNS = ['wind_north', 'wind_east', 'wind_down', 'airspeed'];

export class Demo {
  #gen = 0; // generation of the run: replies of older runs are ignored
  #runners;
  #traces = null;
  #playing = false;
  #overrides = {}; // scenario keys applied over the controls (runToEnd, override)
  #target = 0; // step index the chosen speed asks for
  #dt = 1e-3;
  #duration = 0;
  #totalSteps = 0;
  #limits = null;
  #lastFrame = null;
  #lastDraw = 0;
  #redrawMs = REDRAW_MS;
  #rate = { simSeconds: 0, wallSeconds: 0, factor: 0, lastTime: 0 };
  #endWaiters = [];

  /** wasm: { Simulation, columns }; laws: law code names; controls: Controls; plots, view, table:
   *  TimeSeriesPlots, TrajectoryView, MetricsTable. */
  constructor({ wasm, laws, controls, plots, view, table }) {
    this.wasm = wasm;
    this.laws = laws;
    this.controls = controls;
    this.plots = plots;
    this.view = view;
    this.table = table;
    this.columns = wasm.columns();
    this.#runners = laws.map((law) => new LawRunner(law, (r, msg) => this.#onReply(r, msg)));
    /** Resolves when both workers have loaded their wasm. */
    this.ready = Promise.all(this.#runners.map((r) => r.ready));
    controls.wire({
      playPause: () => this.setPlaying(!this.#playing),
      reset: () => this.#tryRestart(),
      showLaw: () => this.#draw(),
      change: () => {
        const playing = this.#playing;
        if (this.#tryRestart()) this.setPlaying(playing);
      },
    });
  }

  /** Builds the run from the controls and plays it; frames from here on. */
  start() {
    this.restart();
    this.setPlaying(true);
    const frame = (now) => {
      requestAnimationFrame(frame);
      this.#frame(now);
    };
    requestAnimationFrame(frame);
  }

  get playing() {
    return this.#playing;
  }

  get finished() {
    return this.#runners.every((r) => r.done);
  }

  /** Core's metrics so far, by law. */
  metrics() {
    return Object.fromEntries(this.#runners.map((r) => [r.law, r.metrics]));
  }

  /** Core's message for each law whose run a refused step ended (null while it runs or finished). */
  errors() {
    return Object.fromEntries(this.#runners.map((r) => [r.law, r.error]));
  }

  /** The complete scenario a law runs (core's, after the controls and overrides). */
  scenario(law) {
    return structuredClone(this.#runners.find((r) => r.law === law)?.scenario ?? null);
  }

  /** Replaces the scenario keys applied over the controls (kept by later restarts) and restarts. */
  override(patch = {}) {
    this.#overrides = patch;
    this.restart();
  }

  /** Restarts with the controls plus `patch` at full speed; resolves with both laws' metrics at
   *  the end (or when core refused a step: see errors()). */
  runToEnd(patch = {}) {
    this.#overrides = patch;
    this.controls.speed = 'max';
    this.restart();
    if (this.finished) return Promise.resolve(this.metrics());
    const ended = new Promise((resolve) => this.#endWaiters.push(resolve));
    this.setPlaying(true);
    return ended;
  }

  setPlaying(on) {
    this.#playing = on && !this.finished;
    this.controls.showPlaying(this.#playing);
    this.#rate = { simSeconds: 0, wallSeconds: 0, factor: 0, lastTime: minOf(this.#runners, 'time') };
    if (this.#playing) this.#pump();
    if (this.#traces) this.#draw();
  }

  /** Restarts both laws from the controls; on a refused value keeps the current run and throws
   *  core's message (also shown in the error box). */
  restart() {
    const settings = this.controls.settings();
    let next;
    try {
      next = this.#scenarios(settings);
    } catch (e) {
      this.controls.showError(e.message);
      throw e;
    }
    this.controls.showError('');
    const first = next[this.laws[0]];
    this.controls.showAdvice(first.advice);
    this.controls.showSensors(first.measurementStd, first.observerReport, settings.declareNoise);
    this.controls.showTurbulence(first.turbulenceSigma, first.scenario.wind?.turbulence_altitude);
    this.#gen += 1;
    this.#dt = first.scenario.dt;
    this.#totalSteps = first.totalSteps;
    this.#duration = first.scenario.duration;
    const every = Math.max(1, Math.round(PLOT_INTERVAL / this.#dt));
    const capacity = Math.floor(this.#totalSteps / every) + 2;
    const kept = [...new Set([...PLOTTED_COLUMNS, 'x', 'y', 'z', ...WIND_COLUMNS])];
    this.#traces = Object.fromEntries(this.laws.map((law) => [law, new Trace(this.columns, kept, capacity)]));
    const { u_max, u_min } = first.scenario.controller;
    this.#limits = { u_max, u_min };
    for (const r of this.#runners) {
      const { metrics, scenario } = next[r.law];
      r.reset({ finished: this.#totalSteps === 0, metrics, scenario });
      r.build(this.#gen, scenario, every);
    }
    this.view.reset(first.reference, first.scenario.initial.position, capacity, this.laws);
    this.#target = 0;
    this.#rate.lastTime = 0;
    this.#draw();
  }

  /** restart(), with a refused value left in the error box; true if it restarted. */
  #tryRestart() {
    try {
      this.restart();
      return true;
    } catch {
      return false; // shown in the error box; the previous run goes on
    }
  }

  /** The scenario patch of one law: the controls, then the overrides, then the law. */
  #patchFor(s, law) {
    const base = {
      duration: s.duration,
      dt: s.dt,
      measurement: s.measurement,
      disturbance: { kind: 'paper', scale: s.distScale },
      sensors: s.sensors,
    };
    return deepMerge(deepMerge(deepMerge(base, s.parameters), this.#overrides), { controller: { law } });
  }

  /** The complete scenario of each law, built and validated by core; throws core's message. */
  #scenarios(s) {
    const out = {};
    for (const law of this.laws) {
      const sim = new this.wasm.Simulation(this.#patchFor(s, law));
      try {
        if (s.preset !== 'strato80') sim.setPreset(s.preset);
        if (s.limitScale !== 1) sim.setLimitScale(s.limitScale);
        // The declared noise is what the sensors draw, as core's sensor classes give it.
        if (s.declareNoise) sim.patch({ controller: { measurement_noise: sim.measurementStd } });
        this.#applyWind(sim, s.wind);
        out[law] = {
          scenario: sim.scenario(),
          totalSteps: sim.totalSteps,
          metrics: sim.metrics(),
          reference: sim.referencePath(400),
          advice: sim.samplingAdvice ?? '',
          measurementStd: sim.measurementStd,
          observerReport: sim.observerReport(),
          turbulenceSigma: sim.turbulenceSigma,
        };
      } finally {
        sim.free();
      }
    }
    return out;
  }

  /** The wind controls through core's wind table: the speed, then the direction it blows to
   *  (core keeps the speed when the direction is set), then the turbulence switch; still air
   *  (speed 0, no turbulence) leaves the scenario's wind as it is. An override's wind keys win. */
  #applyWind(sim, wind) {
    if (wind.speed !== 0 || wind.turbulence) {
      sim.setParameter('speed', wind.speed);
      sim.setParameter('direction', wind.direction);
      if (wind.turbulence) sim.setParameter('turbulence_probability', TURBULENCE_PROBABILITY);
    }
    if (this.#overrides.wind) sim.patch({ wind: this.#overrides.wind });
  }

  /** Sends each idle worker its next request, up to the step the chosen speed asks for. */
  #pump() {
    if (!this.#playing) return;
    for (const r of this.#runners) {
      if (!r.isReady || r.error !== null) continue;
      while (r.inFlight < IN_FLIGHT) {
        const want = Math.floor(Math.min(this.#target, this.#totalSteps) - r.requested);
        if (want < 1) break;
        r.advance(this.#gen, Math.min(want, REQUEST_STEPS));
      }
    }
  }

  #onReply(r, msg) {
    if (msg.type === 'ready') {
      this.#pump();
      return;
    }
    if (msg.gen !== this.#gen) return; // a reply of a run that was replaced
    if (msg.type === 'error') {
      // Only a build can fail this way (the page validated the scenario): nothing runs.
      r.inFlight = 0;
      r.error = msg.message;
      this.#showStepErrors();
    } else {
      this.#noteWorst(r, this.#traces[r.law], msg.batch);
      const { stepIndex, time, finished, metrics } = msg;
      Object.assign(r, { inFlight: r.inFlight - 1, stepIndex, time, finished, metrics });
      if (msg.error) {
        // Core refused a step (e.g. diverged): the run of this law ends at its last good
        // sample, with core's reason on the page; the other law goes on.
        r.inFlight = 0;
        r.error = msg.error;
        this.#showStepErrors();
      }
    }
    if (this.finished) {
      this.setPlaying(false);
      this.#draw();
      const metrics = this.metrics();
      this.#endWaiters.splice(0).forEach((resolve) => resolve(metrics));
    } else {
      this.#pump();
    }
  }

  #frame(now) {
    const wall = this.#lastFrame === null ? 0 : Math.min(0.1, (now - this.#lastFrame) / 1000);
    this.#lastFrame = now;
    if (!this.#playing) return;
    const speed = this.controls.speed;
    if (speed === 'max') {
      this.#target = Infinity;
    } else {
      const slowest = minOf(this.#runners, 'stepIndex');
      const ahead = this.#target + (Number(speed) * wall) / this.#dt;
      this.#target = Math.min(ahead, slowest + (Number(speed) * MAX_LAG_S) / this.#dt);
    }
    this.#pump();
    this.#measureRate(wall);
    if (now - this.#lastDraw >= (speed === 'max' ? MAX_SPEED_REDRAW_MS : this.#redrawMs)) {
      this.#lastDraw = now;
      const t0 = performance.now();
      this.#draw();
      this.#redrawMs = Math.max(REDRAW_MS, (performance.now() - t0) / DRAW_SHARE);
    }
  }

  /** Simulated seconds per wall second, over half-second windows (the status line's "× real time"). */
  #measureRate(wall) {
    const rate = this.#rate;
    const t = minOf(this.#runners, 'time');
    rate.simSeconds += t - rate.lastTime;
    rate.lastTime = t;
    rate.wallSeconds += wall;
    if (rate.wallSeconds >= 0.5) {
      rate.factor = rate.simSeconds / rate.wallSeconds;
      rate.simSeconds = rate.wallSeconds = 0;
    }
  }

  /** Appends a batch to a law's trace and keeps the largest |e_ζ| of its samples from SETTLED_BY_S on. */
  #noteWorst(r, trace, batch) {
    const from = trace.length;
    trace.append(batch);
    const [t, ex, ey, ez] = ['t', 'e_x', 'e_y', 'e_z'].map((c) => trace.view(c));
    for (let i = from; i < trace.length; i++) {
      if (t[i] >= SETTLED_BY_S) r.worst = Math.max(r.worst, Math.hypot(ex[i], ey[i], ez[i]));
    }
  }

  #showStepErrors() {
    const stopped = this.#runners.filter((r) => r.error !== null);
    this.controls.showError(
      stopped.map((r) => `${r.law.toUpperCase()} stopped at t = ${r.time.toFixed(2)} s: ${r.error}`).join(' · '),
    );
    this.#draw();
  }

  /** The wind at the shown law's airship (its last sample): the 3-D view's arrow and the readout. */
  #drawWind(law) {
    const trace = this.#traces[law];
    const n = trace.length;
    if (n === 0) {
      this.view.showWind(null);
      this.controls.showWind('');
      return;
    }
    const [w, a] = [WIND_COLUMNS.slice(0, 3).map((c) => trace.view(c)[n - 1]), trace.view('airspeed')[n - 1]];
    const at = ['x', 'y', 'z'].map((c) => trace.view(c)[n - 1]);
    this.view.showWind(w, at);
    const speed = Math.hypot(...w);
    const to = (Math.atan2(w[1], w[0]) * 180) / Math.PI;
    const wind = speed > 0 ? `${speed.toFixed(2)} m/s to ${((to + 360) % 360).toFixed(0)}° from north` : 'still air';
    this.controls.showWind(
      `${law.toUpperCase()} at t = ${trace.view('t')[n - 1].toFixed(2)} s: wind at the airship ${wind}` +
        ` (N ${w[0].toFixed(2)}, E ${w[1].toFixed(2)}, D ${w[2].toFixed(2)} m/s), airspeed ${a.toFixed(2)} m/s`,
    );
  }

  #draw() {
    this.plots.update(this.#traces[this.controls.shownLaw], this.#limits);
    for (const law of this.laws) this.view.update(law, this.#traces[law]);
    this.#drawWind(this.controls.shownLaw);
    this.view.render();
    const runs = Object.fromEntries(
      this.#runners.map((r) => [r.law, { time: r.time, error: r.error, worst: r.worst }]),
    );
    this.table.update(this.metrics(), runs);
    const t = minOf(this.#runners, 'time');
    const stopped = this.#runners.some((r) => r.error !== null);
    const state = this.finished ? (stopped ? 'stopped' : 'finished') : this.#playing ? 'running' : 'paused';
    const speed = this.#playing && this.#rate.factor > 0 ? ` · ${Math.round(this.#rate.factor)}× real time` : '';
    this.controls.showStatus(`t = ${t.toFixed(2)} / ${this.#duration} s · ${state}${speed}`, state);
  }
}
