// One law's Web Worker (law-worker.js) and what the page knows of its run: requests in flight,
// the step and time reached, core's metrics so far, and core's reason if it refused a step.

export class LawRunner {
  #markReady;

  /** @param {string} law a law code name; @param {(runner: LawRunner, msg: object) => void} onReply */
  constructor(law, onReply) {
    this.law = law;
    this.isReady = false;
    /** Resolves once the worker has loaded its wasm. */
    this.ready = new Promise((resolve) => {
      this.#markReady = resolve;
    });
    this.worker = new Worker(new URL('./law-worker.js', import.meta.url), { type: 'module', name: law });
    this.worker.onmessage = (e) => {
      if (e.data.type === 'ready') {
        this.isReady = true;
        this.#markReady();
      }
      onReply(this, e.data);
    };
    this.reset({ finished: false, metrics: null, scenario: null });
  }

  /** A new run: nothing requested or reached yet; `finished`, `metrics`, `scenario` from core. */
  reset({ finished, metrics, scenario }) {
    Object.assign(this, { inFlight: 0, requested: 0, stepIndex: 0, time: 0, error: null, worst: 0 });
    Object.assign(this, { finished, metrics, scenario });
  }

  /** At the end of its run, or stopped by core (a diverged run ends there). */
  get done() {
    return this.finished || this.error !== null;
  }

  build(gen, scenario, every) {
    this.worker.postMessage({ type: 'build', gen, scenario, every });
  }

  advance(gen, steps) {
    this.inFlight += 1;
    this.requested += steps;
    this.worker.postMessage({ type: 'advance', gen, steps });
  }
}
