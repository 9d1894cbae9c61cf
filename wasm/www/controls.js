// The page's controls: what they say (the run's settings as scenario keys) and what the page shows
// in them (status, core's messages, the play button). The parameter controls ([data-parameter] in
// index.html) take their labels, units, tooltips (meaning and allowed range), code options and
// initial values from core's parameter table (`parameters()`) and core's defaults; so does the
// declared-noise switch, which sets core's `controller.measurement_noise`, and so do the wind
// controls ([data-wind]: the mean wind's speed and direction, and the turbulence switch, which
// sets core's `wind.turbulence_probability`).

const CHANGES_RESTART = [
  'duration',
  'preset',
  'dist-scale',
  'limit-scale',
  'measurement',
  'rate',
  'sensor',
  'declared-noise',
  'wind-speed',
  'wind-direction',
  'turbulence',
];
// The turbulence switch's intensity: MIL-F-8785C's high-altitude figure at a probability of
// exceedance of 1e-4, read by core at the airship's altitude (about 1.5 m/s at 20 km). The
// figure's "moderate" curve (1e-3) is zero above 65 000 ft: in the stratosphere turbulence is rare,
// and this is the lightest curve that has any (wasm/README.md, "Wind").
export const TURBULENCE_PROBABILITY = 1e-4;
// Every sensor class of the selector carries the AHRS on attitude (core's `sensors.attitude`).
const ATTITUDE_SENSOR = 'ahrs';

/** A group's std as the note prints it: one number when the axes agree. */
const stds = (v) => (v.every((x) => x === v[0]) ? `${v[0]}` : v.join(', '));
/** The range of a group's equivalent pole rates [rad/s] (three channels, three poles each). */
function rates(report, channels) {
  const r = channels.flatMap((i) => report.channels[i].rates.map((x) => x ?? Infinity));
  const [lo, hi] = [Math.min(...r), Math.max(...r)].map((x) => x.toPrecision(2));
  return lo === hi ? `${lo} rad/s` : `${lo}–${hi} rad/s`;
}

/** b over a: nested plain objects merged key by key, anything else replaced. */
export function deepMerge(a, b) {
  const out = { ...a };
  for (const [k, v] of Object.entries(b || {})) {
    const nested = v && typeof v === 'object' && !Array.isArray(v) && a[k] && typeof a[k] === 'object';
    out[k] = nested ? deepMerge(a[k], v) : v;
  }
  return out;
}

export class Controls {
  /** @param {Document} doc; @param {Map<string, object>} parameters core's table by key */
  constructor(doc, parameters) {
    this.doc = doc;
    this.parameters = parameters;
    this.parameterControls = [...doc.querySelectorAll('[data-parameter]')];
    this.status = this.el('status');
    this.errorBox = this.el('error');
  }

  el(id) {
    return this.doc.getElementById(id);
  }

  // An empty or unparsable number field is NaN, which core refuses with the key named (never 0).
  num(id) {
    const text = this.el(id).value.trim();
    return text === '' ? NaN : Number(text);
  }

  /** The run's settings from the controls. */
  settings() {
    const measurement = this.el('measurement').value;
    return {
      duration: this.num('duration'),
      measurement,
      dt: measurement === 'sampled' ? 1 / Number(this.el('rate').value) : 1e-3,
      preset: this.el('preset').value,
      distScale: this.num('dist-scale'),
      limitScale: this.num('limit-scale'),
      parameters: this.parameterValues(),
      sensors: this.sensors(),
      declareNoise: this.el('declared-noise').checked,
      wind: {
        speed: this.num('wind-speed'),
        direction: this.num('wind-direction'),
        turbulence: this.el('turbulence').checked,
      },
    };
  }

  /** The scenario's `sensors` table of the selected class (none: no sensor noise, exact y). */
  sensors() {
    const position = this.el('sensor').value;
    return position === 'none' ? {} : { position, attitude: ATTITUDE_SENSOR };
  }

  /** The parameter controls' values as scenario keys by section: numbers as typed (one number
   *  sets every channel), codes by name. */
  parameterValues() {
    const out = {};
    for (const el of this.parameterControls) {
      const p = this.parameters.get(el.dataset.parameter);
      (out[p.section] ??= {})[p.key] = p.kind === 'code' ? el.value : this.num(el.id);
    }
    return out;
  }

  /** Label (key and unit), tooltip (meaning and allowed range), options (codes) and initial
   *  value (`defaults.parameter(key)`, core's default) of each parameter control, and the
   *  label and tooltip of the declared-noise switch (core's `measurement_noise`). */
  setupParameterControls(defaults) {
    this.setupWindControls(defaults);
    const noise = this.parameters.get('measurement_noise');
    const declared = this.el('declared-noise');
    declared.after(` declare the noise (${noise.key} = the sensors' std)`);
    declared.closest('label').title = `${noise.description}; allowed ${noise.allowed}`;
    for (const el of this.parameterControls) {
      const p = this.parameters.get(el.dataset.parameter);
      const units = [...new Set(p.units)].filter((u) => u !== '1');
      el.before(`${p.key}${units.length ? ` [${units.join(', ')}]` : ''} `);
      el.closest('label').title = `${p.description}; allowed ${p.allowed}`;
      const value = defaults.parameter(p.key);
      if (p.kind === 'code') {
        for (const c of p.codes) el.add(new Option(c.name, c.name));
        el.value = p.codes.find((c) => c.code === value).name;
      } else {
        el.value = String(Array.isArray(value) ? value[0] : value);
      }
    }
  }

  /** Label (key and unit), tooltip and initial value of the wind controls, from core's wind table
   *  (the mean wind's speed and direction) and the turbulence switch's (turbulence_probability). */
  setupWindControls(defaults) {
    for (const el of this.doc.querySelectorAll('[data-wind]')) {
      const p = this.parameters.get(el.dataset.wind);
      el.before(`wind ${p.key} [${p.units[0]}] `);
      el.closest('label').title = `${p.description}; allowed ${p.allowed}`;
      el.value = String(defaults.parameter(p.key));
    }
    const p = this.parameters.get('turbulence_probability');
    const switchEl = this.el('turbulence');
    switchEl.after(` turbulence (${p.key} = ${TURBULENCE_PROBABILITY})`);
    switchEl.closest('label').title = `${p.description}; allowed ${p.allowed}`;
  }

  /** The laws in "Plots show" and the 3-D view's legend. */
  setLaws(laws) {
    for (const law of laws) {
      this.el('law').add(new Option(law.toUpperCase(), law));
      const key = this.el('legend').appendChild(this.doc.createElement('span'));
      key.className = law;
      key.textContent = law.toUpperCase();
    }
  }

  /** Continuous measurement has no samples (and always runs the paper's ESO); ω_o is the
   *  discrete observer's. */
  syncEnabled() {
    const sampled = this.el('measurement').value === 'sampled';
    this.el('rate').disabled = !sampled;
    this.el('observer').disabled = !sampled;
    this.el('omega-o').disabled = !sampled || this.el('observer').value !== 'discrete';
    // Without a sensor there is no noise to declare.
    this.el('declared-noise').disabled = this.el('sensor').value === 'none';
  }

  /** handlers: { playPause(), reset(), showLaw(), change() } (change: a setting that restarts). */
  wire(handlers) {
    this.el('play').addEventListener('click', handlers.playPause);
    this.el('reset').addEventListener('click', handlers.reset);
    this.el('law').addEventListener('change', handlers.showLaw);
    this.el('measurement').addEventListener('change', () => this.syncEnabled());
    this.el('observer').addEventListener('change', () => this.syncEnabled());
    this.el('sensor').addEventListener('change', () => this.syncEnabled());
    for (const el of [...CHANGES_RESTART.map((id) => this.el(id)), ...this.parameterControls]) {
      el.addEventListener('change', handlers.change);
    }
  }

  get speed() {
    return this.el('speed').value;
  }

  set speed(value) {
    this.el('speed').value = value;
  }

  get shownLaw() {
    return this.el('law').value;
  }

  showError(text) {
    this.errorBox.textContent = text;
  }

  /** Core's advice on the sample time for this observer, in core's words: shown, not hidden. */
  showAdvice(text) {
    this.el('observer-note').textContent = text;
  }

  /** What the sensors put on y (core's figures for the class) and what the observer makes of
   *  it: with the noise declared, the poles of core's Kalman gains (`observerReport()`,
   *  undefined when the run corrects with the paper's ESO); otherwise omega_o's. */
  showSensors(std, report, declared) {
    const note = this.el('sensor-note');
    if (std.every((x) => x === 0)) {
      note.textContent = '';
      return;
    }
    const noise = `y noise std (core's sensor classes): x, y, z ${stds(std.slice(0, 3))} m; φ, θ, ψ ${stds(std.slice(3))} rad.`;
    let observer;
    if (!report) observer = "This run corrects with the paper's ESO, whose gains do not use the declared noise.";
    else if (declared)
      observer =
        `Declared: the observer's gains are core's steady-state Kalman gains, poles at ${rates(report, [0, 1, 2])}` +
        ` (position) and ${rates(report, [3, 4, 5])} (attitude).`;
    else observer = `Not declared: the observer's poles stay at ω_o (${rates(report, [0, 1, 2, 3, 4, 5])}).`;
    note.textContent = `${noise} ${observer}`;
  }

  /** The run's turbulence as core gives it (sigma of each component), or nothing. */
  showTurbulence(sigma, altitude) {
    this.el('wind-note').textContent =
      sigma > 0 ? `Turbulence: Dryden, σ = ${sigma.toFixed(2)} m/s per component (core, at ${altitude} m).` : '';
  }

  /** The wind at the airship and its airspeed, from the shown law's last sample. */
  showWind(text) {
    this.el('wind-readout').textContent = text;
  }

  showPlaying(playing) {
    this.el('play').textContent = playing ? 'Pause' : 'Play';
  }

  showStatus(text, state) {
    this.status.textContent = text;
    this.status.dataset.state = state;
  }
}
