// The page's controls: what they say (the run's settings as scenario keys) and what the page shows
// in them (status, core's messages, the play button). The parameter controls ([data-parameter] in
// index.html) take their labels, units, tooltips (meaning and allowed range), code options and
// initial values from core's parameter table (`parameters()`) and core's defaults.

const CHANGES_RESTART = ['duration', 'preset', 'dist-scale', 'limit-scale', 'measurement', 'rate'];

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
    };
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
   *  value (`defaults.parameter(key)`, core's default) of each parameter control. */
  setupParameterControls(defaults) {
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
  }

  /** handlers: { playPause(), reset(), showLaw(), change() } (change: a setting that restarts). */
  wire(handlers) {
    this.el('play').addEventListener('click', handlers.playPause);
    this.el('reset').addEventListener('click', handlers.reset);
    this.el('law').addEventListener('change', handlers.showLaw);
    this.el('measurement').addEventListener('change', () => this.syncEnabled());
    this.el('observer').addEventListener('change', () => this.syncEnabled());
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

  showPlaying(playing) {
    this.el('play').textContent = playing ? 'Pause' : 'Play';
  }

  showStatus(text, state) {
    this.status.textContent = text;
    this.status.dataset.state = state;
  }
}
