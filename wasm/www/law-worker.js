// A Web Worker that runs one law's Simulation (wasm), so that the two laws use both cores and the
// page thread only draws. Messages (in order, from app.js):
//   {type: 'build', gen, scenario, every}        new run (a complete scenario the page validated)
//   {type: 'advance', gen, steps}                up to `steps` more steps
// Replies: {type: 'ready'} once, then {type: 'batch', gen, batch, time, stepIndex, finished, metrics,
// error} (error: core's message when it refused a step, e.g. a diverged run; the batch holds the
// samples before it) or {type: 'error', gen, message} (a build refused). A reply for an older
// `gen` is stale and ignored by the page.
import init, { Simulation } from './pkg/strato_wasm.js';

const CHUNK = 500;
let sim = null;
let gen = -1;
let every = 1;

function build(msg) {
  const next = new Simulation(msg.scenario);
  sim?.free();
  sim = next;
  gen = msg.gen;
  every = msg.every;
}

function advance(msg) {
  const parts = [];
  let done = 0;
  let length = 0;
  let error = null;
  while (done < msg.steps && !sim.finished) {
    const n = Math.min(CHUNK, msg.steps - done);
    let b;
    try {
      b = sim.run(n, every);
    } catch (err) {
      // run() returns the samples up to a refused step; the next call throws core's reason.
      error = err.message ?? String(err);
      break;
    }
    parts.push(b);
    length += b.length;
    done += n;
  }
  const batch = new Float64Array(length);
  let at = 0;
  for (const p of parts) {
    batch.set(p, at);
    at += p.length;
  }
  self.postMessage(
    {
      type: 'batch',
      gen,
      batch,
      time: sim.time,
      stepIndex: sim.stepIndex,
      finished: sim.finished,
      metrics: sim.metrics(),
      error,
    },
    [batch.buffer],
  );
}

const queue = [];
let loaded = false;
self.onmessage = (e) => {
  queue.push(e.data);
  if (loaded) drain();
};

function drain() {
  while (queue.length) {
    const msg = queue.shift();
    try {
      if (msg.type === 'build') build(msg);
      else if (msg.type === 'advance' && msg.gen === gen) advance(msg);
    } catch (err) {
      self.postMessage({ type: 'error', gen: msg.gen, message: err.message ?? String(err) });
    }
  }
}

await init();
loaded = true;
self.postMessage({ type: 'ready' });
drain();
