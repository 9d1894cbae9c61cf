// Node test of the npm package in wasm/pkg (the --target web output, loaded with initSync):
// the package runs the paper scenario headlessly and reproduces `strato simulate` bit for bit
// (continuous, the paper's ESO sampled at 1 kHz and 100 Hz, the discrete observer at 100 Hz);
// every parameter of core's tables is listed, set and read by key; bad input is a thrown Error
// with core's message naming the key, never an abort; a diverged
// run ends with core's reason, as in the CLI; real sensors (issue 17: [sensors], declared noise,
// a 10 Hz GNSS) run as the CLI runs them, the observer's report is the CLI's, and the Controller
// stepped with a freshness mask reproduces the multi-rate simulation; the size budget holds.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const root = process.env.STRATO_ROOT ?? path.resolve(import.meta.dirname, '../..');
const out = process.env.STRATO_WASM_TEST_OUT ?? path.join(root, 'target/wasm-test');
const pkg = path.join(root, 'wasm/pkg');
const { initSync, Simulation, Controller, columns, parameters } = await import(path.join(pkg, 'strato_wasm.js'));
const wasmBytes = fs.readFileSync(path.join(pkg, 'strato_wasm_bg.wasm'));
initSync({ module: wasmBytes });

const cli = (law, m) => JSON.parse(fs.readFileSync(path.join(out, `cli-${law}-${m}.json`), 'utf8'));
/** The CLI's "observer" field of the same run (null when it reports none). */
const cliObserver = (law, m) => JSON.parse(fs.readFileSync(path.join(out, `cli-${law}-${m}.observer.json`), 'utf8'));
const cliText = (name) => fs.readFileSync(path.join(out, `cli-${name}`), 'utf8');
const runToEnd = (sim) => {
  let steps = 0;
  while (!sim.finished) steps += sim.advance(7919);
  return steps;
};
const positionError = (m) => Math.hypot(m.final_error[0], m.final_error[1], m.final_error[2]);
const COLS = columns();
/** Values per sample in a batch: core's Sample::COLUMNS. */
const W = COLS.length;

// 148 KB before issue 17; with its core (sensors, the Kalman gains) and these bindings
// (Controller, observerReport and the poles it links) 163 KB; with core's wind 175 KB
// (wasm/README.md).
test('the optimized .wasm stays under 180 KB gzipped', () => {
  const gz = zlib.gzipSync(wasmBytes, { level: 9 }).length;
  console.log(`strato_wasm_bg.wasm: ${wasmBytes.length} bytes, ${gz} bytes gzipped (budget 180000)`);
  assert.ok(gz < 180_000, `${gz} bytes gzipped`);
});

test('package.json points at the built module and its TypeScript types', () => {
  const meta = JSON.parse(fs.readFileSync(path.join(pkg, 'package.json'), 'utf8'));
  for (const f of [meta.main, meta.types, ...meta.files]) assert.ok(fs.existsSync(path.join(pkg, f)), f);
  const dts = fs.readFileSync(path.join(pkg, meta.types), 'utf8');
  for (const s of [
    'export class Simulation',
    'export interface Metrics',
    'metrics(): Metrics',
    'export function columns(): string[]',
    'setLaw(law: string): void',
    'setObserver(observer: string): void',
    'setOmegaO(omega_o: number | number[]): void',
    'readonly samplingAdvice: string | undefined',
    'setParameter(key: string, values: number | string | number[]): void',
    'parameter(key: string): number | number[]',
    'export function parameters(): Parameter[]',
    'export interface Parameter',
    'rms_pos: number; rms_att: number;',
    'export interface ObserverReport',
    'observerReport(sampleTime?: number | null): ObserverReport | undefined;',
    'readonly measurementStd: number[];',
    'export class Controller',
    'step(t: number, y: Float64Array | number[], h?: number | null): Float64Array;',
    'stepFresh(t: number, y: Float64Array | number[], fresh: number, h?: number | null): Float64Array;',
  ])
    assert.ok(dts.includes(s), `types lack ${s}`);
});

test('the batch has the 83 columns of core, named by columns()', () => {
  assert.equal(COLS.length, 83);
  assert.deepEqual(COLS.slice(0, 4), ['t', 'x', 'y', 'z']);
  assert.ok(COLS.includes('Dhat_psi') && COLS.includes('u_Mz'));
  // The wind at the airship and the airspeed, the last four (strato simulate --csv's).
  assert.deepEqual(COLS.slice(-4), ['wind_north', 'wind_east', 'wind_down', 'airspeed']);
});

for (const law of ['bnftsmc', 'bsmc']) {
  // `sampled` at 1 kHz with the paper's ESO, as before the discrete observer became the default.
  for (const [m, ref, observer] of [
    ['continuous', 'continuous', undefined],
    ['sampled', 'sampled-eso', 'eso'],
  ]) {
    test(`60 s paper run, ${law}, ${ref}: metrics equal strato simulate --json bit for bit`, () => {
      const sim = new Simulation({ duration: 60, measurement: m, controller: { law, ...(observer && { observer }) } });
      assert.equal(sim.totalSteps, 60000);
      assert.equal(runToEnd(sim), 60000);
      assert.deepEqual(sim.metrics(), cli(law, ref));
      sim.free();
    });
  }

  test(`200 s paper run, ${law}, 100 Hz, discrete observer (the default): equals strato simulate bit for bit and tracks`, () => {
    // No observer key: the package's default must be core's (and the CLI's run said discrete).
    const sim = new Simulation({ measurement: 'sampled', dt: 0.01, controller: { law } });
    assert.equal(sim.scenario().controller.observer, 'discrete');
    assert.deepEqual(sim.scenario().controller.omega_o, [20, 20, 20, 20, 20, 20]);
    assert.equal(sim.samplingAdvice, undefined, 'the discrete observer suits 100 Hz');
    assert.equal(runToEnd(sim), 20000);
    const m = sim.metrics();
    assert.deepEqual(m, cli(law, 'discrete-100hz-200s'));
    // Measured 1.7e-4 m (BNFTSMC) and 1.1e-2 m (BSMC, no disturbance feedforward): well inside.
    const limit = law === 'bnftsmc' ? 1e-3 : 0.05;
    assert.ok(positionError(m) < limit, `${law}: final |zeta_e| = ${positionError(m)} m`);
    sim.free();
  });

  test(`200 s paper run, ${law}, 1 kHz, the paper's ESO: equals strato simulate bit for bit`, () => {
    const sim = new Simulation({ measurement: 'sampled', dt: 1e-3, controller: { law, observer: 'eso' } });
    assert.equal(runToEnd(sim), 200000);
    assert.deepEqual(sim.metrics(), cli(law, 'eso-1khz-200s'));
    sim.free();
  });

  test(`200 s paper run, ${law}, 100 Hz, the paper's ESO: equals strato simulate, the airship is lost, core advises`, () => {
    const sim = new Simulation({ measurement: 'sampled', dt: 0.01, controller: { law, observer: 'eso' } });
    // The advice is core's text, the same the CLI prints as its warning.
    assert.match(sim.samplingAdvice, /h\*l\*T = 5 > 0\.1.*use observer = discrete/);
    assert.equal(cliText(`${law}-eso-100hz-200s.stderr`).trim(), `warning: ${sim.samplingAdvice}`);
    assert.equal(runToEnd(sim), 20000);
    const m = sim.metrics();
    assert.deepEqual(m, cli(law, 'eso-100hz-200s'));
    // The biased ESO at h l T = 5 does not hold the airship: measured 17.8 m / 15.1 m at 200 s.
    assert.ok(positionError(m) > 10, `${law}: final |zeta_e| = ${positionError(m)} m`);
    sim.free();
  });
}

test('plant_max_step: the plant stepped at 10 ms equals strato simulate with that scenario key', () => {
  const sim = new Simulation({ measurement: 'sampled', dt: 0.01, plant_max_step: 0.01 });
  assert.equal(sim.scenario().plant_max_step, 0.01);
  runToEnd(sim);
  const m = sim.metrics();
  assert.deepEqual(m, cli('bnftsmc', 'discrete-100hz-plant10ms-200s'));
  assert.notEqual(m.iae_pos, cli('bnftsmc', 'discrete-100hz-200s').iae_pos, 'the plant step is used');
  sim.free();
});

test("BNFTSMC at 5 Hz diverges: the run ends with core's reason (as the CLI, which exits 2), no NaN is returned", () => {
  const sim = new Simulation({ measurement: 'sampled', dt: 0.2 });
  assert.match(sim.samplingAdvice, /sample time 0\.2 s is longer than 0\.1 s/);
  const batch = sim.run(1000);
  const taken = sim.stepIndex;
  assert.ok(taken > 0 && taken < sim.totalSteps && !sim.finished, `refused at step ${taken}`);
  assert.equal(batch.length, taken * W, 'the samples before the refused step');
  assert.ok(batch.every(Number.isFinite), 'no NaN reaches a sample');
  let reason;
  assert.throws(
    () => sim.run(10),
    (e) => ((reason = e.message), /^diverged: /.test(e.message)),
  );
  assert.throws(
    () => sim.advance(10),
    (e) => e.message === reason,
    'the same step, the same refusal',
  );
  assert.equal(sim.stepIndex, taken, 'a refused step changes nothing');
  assert.equal(cliText('bnftsmc-5hz.rc').trim(), '2');
  const cliErr = cliText('bnftsmc-5hz.stderr');
  assert.ok(cliErr.includes(reason.replace(/^diverged: /, '')), `CLI: ${cliErr}\nwasm: ${reason}`);
  assert.ok(cliErr.includes(`t = ${sim.time.toFixed(3)} s`), `the CLI stops at the same time: ${cliErr}`);
  sim.free();
});

test('run(n) returns n samples of 83 values with time accumulated by dt', () => {
  const sim = new Simulation(JSON.stringify({ duration: 1 }));
  const b = sim.run(10);
  assert.ok(b instanceof Float64Array);
  assert.equal(b.length, 10 * W);
  let t = 0;
  for (let k = 0; k < 10; k++) {
    assert.equal(b[k * W], t, `t at sample ${k}`);
    t += 1e-3;
  }
  // Initial state of the scenario, reference and error are consistent within each row.
  const at = (k, name) => b[k * W + COLS.indexOf(name)];
  assert.deepEqual([at(0, 'x'), at(0, 'y'), at(0, 'z')], [-40, 460, -19960]);
  assert.equal(at(3, 'e_x'), at(3, 'x') - at(3, 'x_d'));
  // Decimated batches keep every k-th sample counted from t = 0; the run ends at the duration.
  const d = sim.run(100000, 100);
  assert.equal(d.length, 9 * W, 'steps 10..999 keep 100, 200, ..., 900 and stop at the end');
  assert.ok(Math.abs(d[0] - 0.1) < 1e-12 && Math.abs(d[8 * W] - 0.9) < 1e-12);
  // 10 + 990 = 1000 steps: finished, further batches are empty.
  assert.ok(sim.finished);
  assert.equal(sim.run(10).length, 0);
  sim.free();
});

test('batch size does not change the result; reset reproduces it exactly', () => {
  const whole = new Simulation({ duration: 5 });
  whole.advance(1e9);
  const chunked = new Simulation({ duration: 5 });
  while (!chunked.finished) chunked.run(333, 17);
  assert.deepEqual(chunked.metrics(), whole.metrics());
  chunked.reset();
  assert.equal(chunked.stepIndex, 0);
  assert.equal(chunked.time, 0);
  chunked.advance(1e9);
  assert.deepEqual(chunked.metrics(), whole.metrics());
});

test('setters change the scenario and the metrics, and restart the run', () => {
  const sim = new Simulation({ duration: 20 });
  sim.advance(1e9);
  const base = sim.metrics();
  sim.setLaw('bsmc');
  assert.equal(sim.stepIndex, 0);
  assert.equal(sim.scenario().controller.law, 'bsmc');
  sim.advance(1e9);
  assert.notEqual(sim.metrics().iae_pos, base.iae_pos, 'the law changes the metrics');
  sim.setLaw('bnftsmc');
  sim.setDisturbanceScale(3);
  assert.deepEqual(sim.scenario().disturbance, { kind: 'paper', scale: 3, frequency_scale: 1 });
  sim.advance(1e9);
  assert.notEqual(sim.metrics().iae_pos, base.iae_pos, 'the disturbance changes the metrics');
  sim.setDisturbanceScale(1);
  sim.setLimitScale(0.5);
  assert.deepEqual(sim.scenario().controller.u_max, [25000, 25000, 25000, 250000, 250000, 250000]);
  sim.setLimitScale(1);
  sim.setGains({ k1: 1.3 });
  assert.equal(sim.scenario().controller.k1, 1.3);
  sim.setGains({ k1: 1.2 });
  sim.setPreset('haa230');
  assert.notEqual(sim.scenario().model.m, new Simulation().scenario().model.m);
  sim.setPreset('strato80');
  sim.setMeasurement('sampled');
  sim.setDt(0.01);
  assert.equal(sim.totalSteps, 2000);
  sim.setDt(0.01);
  sim.advance(1e9);
  const discrete = sim.metrics();
  sim.setObserver('eso');
  assert.equal(sim.scenario().controller.observer, 'eso');
  sim.advance(1e9);
  assert.notEqual(sim.metrics().iae_pos, discrete.iae_pos, 'the observer changes the metrics');
  sim.setObserver('discrete');
  sim.setOmegaO(5);
  assert.deepEqual(sim.scenario().controller.omega_o, [5, 5, 5, 5, 5, 5]);
  sim.advance(1e9);
  assert.notEqual(sim.metrics().iae_pos, discrete.iae_pos, 'omega_o changes the metrics');
  sim.setOmegaO([20, 20, 20, 20, 20, 20]);
  sim.advance(1e9);
  assert.deepEqual(sim.metrics(), discrete, 'back at omega_o = 20, the same run');
  sim.setOmegaO([5, 5, 5, 20, 20, 20]);
  assert.deepEqual(sim.scenario().controller.omega_o, [5, 5, 5, 20, 20, 20]);
  sim.setOmegaO(20);
  sim.setMeasurement('continuous');
  sim.setDt(1e-3);
  sim.patch({ duration: 20 });
  sim.advance(1e9);
  assert.deepEqual(sim.metrics(), base, 'back at the original scenario, the original metrics');
});

test("bad input throws an Error with core's message and leaves the simulation usable", () => {
  const throwsWith = (fn, ...parts) =>
    assert.throws(fn, (e) => e instanceof Error && parts.every((p) => e.message.includes(p)), parts.join(' / '));
  throwsWith(() => new Simulation({ controller: { k2: 2.5 } }), 'k2 = 2.5', 'allowed 1 < k2 < 2');
  throwsWith(() => new Simulation('{"dt": -1}'), 'dt = -1', '0 < dt <= 1 s');
  throwsWith(() => new Simulation({ controler: {} }), 'unknown field `controler`');
  throwsWith(() => new Simulation('{not json'), 'scenario:');
  throwsWith(() => new Simulation(42), 'expected a JSON string or a plain object');
  const sim = new Simulation({ duration: 2 });
  sim.advance(500);
  const before = [sim.stepIndex, JSON.stringify(sim.scenario()), JSON.stringify(sim.metrics())];
  throwsWith(() => sim.setGains({ k2: 2.5 }), 'k2 = 2.5', '1 < k2 < 2');
  throwsWith(() => sim.setDt(0), 'dt = 0');
  throwsWith(() => sim.setLimitScale(0), 'u_max[1] = 0: allowed finite, u_min < u_max');
  throwsWith(() => sim.setLimitScale(NaN), 'u_max[1] = NaN');
  throwsWith(() => sim.setLaw('pid'), 'invalid controller.law = "pid": allowed 1 (bnftsmc) or 2 (bsmc)');
  throwsWith(() => sim.setPreset('zeppelin'), 'preset', '`haa230`');
  throwsWith(() => sim.setMeasurement('often'), 'measurement', '`sampled`');
  throwsWith(() => sim.patch({ initial: { attitude: [0, 1.5707963, 0] } }), 'theta');
  // The observer keys: core's range check, or core's serde refusal, always naming the key.
  for (const [w, shown] of [
    [0, '0'],
    [-1, '-1'],
    [NaN, 'NaN'],
  ]) {
    throwsWith(() => sim.setOmegaO(w), `invalid controller.omega_o[1] = ${shown}: allowed omega_o > 0 rad/s`);
    throwsWith(
      () => sim.setOmegaO([20, 20, w, 20, 20, 20]),
      `invalid controller.omega_o[3] = ${shown}: allowed omega_o > 0 rad/s`,
    );
    throwsWith(() => sim.setGains({ omega_o: w }), 'controller.omega_o', shown);
    throwsWith(() => new Simulation({ controller: { omega_o: w } }), 'controller.omega_o', shown);
  }
  throwsWith(
    () => sim.patch('{"controller": {"omega_o": -1}}'),
    'invalid controller.omega_o[1] = -1: allowed omega_o > 0 rad/s',
  );
  throwsWith(() => sim.setOmegaO([20, 20]), 'invalid controller.omega_o: expected one number or 6, got 2');
  throwsWith(() => sim.setOmegaO('fast'), 'invalid controller.omega_o: expected a number or an array of 6 numbers');
  throwsWith(
    () => sim.patch({ controller: { omega_o: [1, 2, 3] } }),
    'invalid controller.omega_o = [1,2,3]',
    'expected a number or an array of six numbers',
  );
  throwsWith(() => sim.setObserver('x'), 'invalid controller.observer = "x": allowed 1 (eso) or 2 (discrete)');
  throwsWith(
    () => new Simulation({ controller: { observer: 'x' } }),
    'invalid controller.observer = "x": unknown variant `x`, expected `eso` or `discrete`',
  );
  throwsWith(() => sim.patch({ controller: { observer: 3 } }), 'invalid controller.observer = 3');
  throwsWith(() => sim.patch({ plant_max_step: -1 }), 'plant_max_step = -1', 'plant_max_step >= 0');
  throwsWith(() => sim.patch({ plant_max_step: NaN }), 'invalid plant_max_step = NaN: allowed a finite number');
  assert.deepEqual(
    [sim.stepIndex, JSON.stringify(sim.scenario()), JSON.stringify(sim.metrics())],
    before,
    'refusals change nothing',
  );
  sim.advance(1e9);
  assert.ok(sim.finished, 'still runs after every refusal');
});

test("samplingAdvice is core's advice on the sample time for the observer of a sampled run", () => {
  const sim = new Simulation({ measurement: 'sampled', dt: 1e-3, controller: { observer: 'eso' } });
  // The paper's gains at 1 kHz: h l dt = 0.5 > 0.1; they need dt <= 0.1 / (h l) = 0.2 ms.
  assert.match(sim.samplingAdvice, /sample time 0\.001 s is too long for the paper's ESO gains: h\*l\*T = 0\.5 > 0\.1/);
  assert.match(sim.samplingAdvice, /sample time <= 0\.0002 s \(h\*l = 500 rad\/s\)/);
  assert.equal(cliText('bnftsmc-eso-1khz-200s.stderr').trim(), `warning: ${sim.samplingAdvice}`);
  sim.setDt(1e-4);
  assert.equal(sim.samplingAdvice, undefined, 'h l dt = 0.05');
  sim.setDt(1e-3);
  sim.setObserver('discrete');
  assert.equal(sim.samplingAdvice, undefined, 'the discrete observer has no bias at 1 kHz');
  sim.setDt(0.1);
  assert.equal(sim.samplingAdvice, undefined, 'nor at 10 Hz');
  sim.setDt(0.2);
  assert.match(sim.samplingAdvice, /^sample time 0\.2 s is longer than 0\.1 s/);
  sim.setMeasurement('continuous');
  sim.setDt(1e-3);
  sim.setObserver('eso');
  assert.equal(sim.samplingAdvice, undefined, 'continuous mode takes no samples');
  assert.equal(new Simulation().samplingAdvice, undefined);
});

test("referencePath samples core's helix over the duration", () => {
  const sim = new Simulation({ duration: 100 });
  const p = sim.referencePath(3);
  assert.equal(p.length, 9);
  const b = sim.run(1);
  assert.deepEqual([p[0], p[1], p[2]], [b[COLS.indexOf('x_d')], b[COLS.indexOf('y_d')], b[COLS.indexOf('z_d')]]);
  assert.ok(Math.abs(p[8] - (-100 - 20000)) < 1e-9, 'z_d climbs 1 m/s from 20 km');
});

// The parameter tables of core (strato_core::schema), through the binding.
const LISTED = parameters();
/** The controller and model entries (the wind's have tests of their own, below). */
const PARAMS = LISTED.filter((p) => p.section !== 'wind');
const channelName = (p, i) => (p.channels === 1 ? p.key : `${p.key}[${i + 1}]`);
/** The value of a parameter as core's serde writes it in the scenario (codes by name). */
const inScenario = (sim, p) => sim.scenario()[p.section][p.key];
/** A value core accepts, other than v (a code: another code). */
const changed = (p, v) => (p.kind === 'code' ? p.codes.find((c) => c.code !== v).code : v === 0 ? 0.5 : v * 1.01);

test("parameters() lists every key of the scenario's controller and model sections, with units, meaning, range and codes", () => {
  // The scenario object is core's serde: an independent list of the same keys.
  const s = new Simulation().scenario();
  for (const section of ['controller', 'model']) {
    const listed = PARAMS.filter((p) => p.section === section)
      .map((p) => p.key)
      .sort();
    assert.deepEqual(listed, Object.keys(s[section]).sort(), section);
  }
  assert.equal(new Set(LISTED.map((p) => p.key)).size, LISTED.length, 'a key names one entry');
  for (const p of PARAMS) {
    assert.ok([1, 6].includes(p.channels), p.key);
    assert.equal(p.units.length, p.channels, p.key);
    assert.ok(p.description.length > 0 && p.allowed.length > 0, p.key);
    assert.ok(['fixed', 'tunable'].includes(p.variability), p.key);
    assert.equal(p.kind === 'code', Array.isArray(p.codes), p.key);
    if (p.kind === 'code')
      for (const c of p.codes) assert.ok(Number.isInteger(c.code) && /^[a-z]+$/.test(c.name), `${p.key} ${c.name}`);
  }
  const byKey = Object.fromEntries(PARAMS.map((p) => [p.key, p]));
  assert.deepEqual(byKey.law.codes, [
    { code: 1, name: 'bnftsmc' },
    { code: 2, name: 'bsmc' },
  ]);
  assert.deepEqual(byKey.observer.codes.map((c) => c.name).sort(), ['discrete', 'eso']);
  assert.deepEqual(byKey.omega_o.units, Array(6).fill('rad/s'));
  assert.equal(byKey.Jx.section, 'model');
});

test('every parameter and channel is set and read back by key, and the scenario follows', () => {
  const sim = new Simulation({ duration: 1 });
  const original = JSON.stringify(sim.scenario());
  for (const p of PARAMS) {
    const now = sim.parameter(p.key);
    const channels = p.channels === 1 ? [now] : now;
    assert.equal(channels.length, p.channels, p.key);
    for (let i = 0; i < p.channels; i++) {
      const values = [...channels];
      values[i] = changed(p, channels[i]);
      sim.advance(3);
      sim.setParameter(p.key, p.channels === 1 ? values[0] : values);
      assert.equal(sim.stepIndex, 0, `${channelName(p, i)}: restarted`);
      assert.deepEqual(sim.parameter(p.key), p.channels === 1 ? values[0] : values, channelName(p, i));
      const shown = inScenario(sim, p);
      const expect =
        p.kind === 'code' ? p.codes.find((c) => c.code === values[0]).name : p.channels === 1 ? values[0] : values;
      assert.deepEqual(shown, expect, `${channelName(p, i)} in the scenario`);
      sim.setParameter(p.key, now);
      assert.equal(JSON.stringify(sim.scenario()), original, `${p.key} set back`);
    }
    if (p.kind === 'code') {
      for (const c of p.codes) {
        sim.setParameter(p.key, c.name);
        assert.equal(sim.parameter(p.key), c.code, `${p.key} = ${c.name}`);
        assert.equal(inScenario(sim, p), c.name, `${p.key}: the scenario file's name`);
        sim.setParameter(p.key, c.code);
        assert.equal(inScenario(sim, p), c.name);
      }
      sim.setParameter(p.key, now);
    } else if (p.channels === 6) {
      sim.setParameter(p.key, changed(p, channels[0]));
      assert.deepEqual(
        sim.parameter(p.key),
        Array(6).fill(changed(p, channels[0])),
        `${p.key}: one number sets all six`,
      );
      sim.setParameter(p.key, now);
    }
  }
  assert.equal(JSON.stringify(sim.scenario()), original);
  // The named setters are the same calls.
  sim.setLaw('bsmc');
  assert.equal(sim.parameter('law'), PARAMS.find((p) => p.key === 'law').codes.find((c) => c.name === 'bsmc').code);
  sim.setObserver('eso');
  assert.equal(sim.scenario().controller.observer, 'eso');
  sim.setOmegaO(7);
  assert.deepEqual(sim.parameter('omega_o'), Array(6).fill(7));
});

test('a parameter set by key changes the run as the same scenario key does', () => {
  const a = new Simulation({ duration: 5 });
  a.setParameter('k1', 1.3);
  a.setParameter('m', 1500);
  a.advance(1e9);
  const b = new Simulation({ duration: 5, controller: { k1: 1.3 }, model: { m: 1500 } });
  b.advance(1e9);
  assert.deepEqual(a.metrics(), b.metrics());
  assert.notDeepEqual(a.metrics(), new Simulation({ duration: 5 }).metrics());
});

test("an unknown key is refused naming it; bad values are refused in core's words; nothing changes", () => {
  const sim = new Simulation({ duration: 1 });
  sim.advance(11);
  const before = () => [sim.stepIndex, JSON.stringify(sim.scenario())];
  const state = before();
  const refused = (fn, want) => {
    assert.throws(fn, (e) => e instanceof Error && e.message === want, want);
    assert.deepEqual(before(), state, `${want}: nothing changed`);
  };
  const unknown =
    /^unknown parameter `kk`, expected one of `law`, `observer`, .*`omega_o`.*`Cnr`, `mean`.*`speed`, `direction`$/;
  assert.throws(
    () => sim.setParameter('kk', 1),
    (e) => unknown.test(e.message),
  );
  assert.throws(
    () => sim.parameter('kk'),
    (e) => unknown.test(e.message),
  );
  assert.throws(
    () => sim.setParameter('controller.k2', 1.1),
    (e) => e.message.startsWith('unknown parameter `controller.k2`'),
  );
  assert.deepEqual(before(), state);
  const u_max = sim.parameter('u_max');
  for (const p of PARAMS) {
    if (p.kind === 'code') {
      for (const bad of [NaN, 1.5, 0, 99])
        refused(() => sim.setParameter(p.key, bad), `invalid ${p.section}.${p.key} = ${bad}: allowed ${p.allowed}`);
      refused(() => sim.setParameter(p.key, 'x'), `invalid ${p.section}.${p.key} = "x": allowed ${p.allowed}`);
      refused(
        () => sim.setParameter(p.key, [p.codes[0].code, p.codes[0].code]),
        `invalid ${p.section}.${p.key}: expected one code, got 2`,
      );
      continue;
    }
    const now = sim.parameter(p.key);
    refused(
      () => sim.setParameter(p.key, 'fast'),
      `invalid ${p.section}.${p.key}: expected ${p.channels === 1 ? 'a number' : 'a number or an array of 6 numbers'}`,
    );
    refused(
      () => sim.setParameter(p.key, {}),
      `invalid ${p.section}.${p.key}: expected ${p.channels === 1 ? 'a number' : 'a number or an array of 6 numbers'}`,
    );
    if (p.channels === 6)
      refused(() => sim.setParameter(p.key, [1, 2]), `invalid ${p.section}.${p.key}: expected one number or 6, got 2`);
    for (let i = 0; i < p.channels; i++) {
      const values = p.channels === 1 ? NaN : now.map((v, j) => (j === i ? NaN : v));
      // A bad u_min breaks the pair u_min < u_max, which core checks at u_max first (its table's order).
      const want =
        p.key === 'u_min'
          ? `invalid controller.u_max[${i + 1}] = ${u_max[i]}: allowed ${PARAMS.find((q) => q.key === 'u_max').allowed}`
          : `invalid ${p.section}.${channelName(p, i)} = NaN: allowed ${p.allowed}`;
      refused(() => sim.setParameter(p.key, values), want);
    }
  }
  // Ranges, in core's words.
  refused(() => sim.setParameter('k2', 2.5), 'invalid controller.k2 = 2.5: allowed 1 < k2 < 2');
  refused(
    () => sim.setParameter('omega_o', [20, 20, 20, -1, 20, 20]),
    'invalid controller.omega_o[4] = -1: allowed omega_o > 0 rad/s (and finite)',
  );
  refused(
    () => sim.setParameter('omega_o', [20, 20, 'x', 20, 20, 20]),
    'invalid controller.omega_o[3] = NaN: allowed omega_o > 0 rad/s (and finite)',
  );
  refused(() => sim.setParameter('Jx', -1), 'invalid model.Jx = -1: allowed Jx > 0');
  refused(() => sim.setParameter('h', 5), 'invalid controller.h = 5: allowed h > l');
  sim.advance(1e9);
  assert.ok(sim.finished, 'still runs after every refusal');
});

// Issue 20: the wind, by key through core's wind table (the page's wind control).
const WIND = LISTED.filter((p) => p.section === 'wind');

test("parameters() lists every key of the scenario's wind table, and the mean wind's speed and direction", () => {
  // The scenario object is core's serde (a calm wind is not written: give it a mean).
  const s = new Simulation({ wind: { mean: [1, 0, 0] } }).scenario();
  assert.deepEqual(
    WIND.filter((p) => !p.derived)
      .map((p) => p.key)
      .sort(),
    Object.keys(s.wind).sort(),
  );
  assert.deepEqual(
    WIND.filter((p) => p.derived).map((p) => [p.key, p.units[0]]),
    [
      ['speed', 'm/s'],
      ['direction', 'rad'],
    ],
  );
  for (const p of WIND) {
    assert.ok([1, 3].includes(p.channels) && p.units.length === p.channels, p.key);
    assert.ok(p.description.length > 0 && p.allowed.length > 0 && p.kind === 'real', p.key);
  }
});

test('the wind set by key (speed, direction, turbulence) is the scenario wind: same samples, same metrics', () => {
  // direction 0 (north): the mean is exactly [10, 0, 0], the CLI's wind-10.toml.
  const byKey = new Simulation({ measurement: 'sampled', dt: 0.01, duration: 60 });
  byKey.setParameter('speed', 10);
  byKey.setParameter('direction', 0);
  assert.deepEqual(byKey.scenario().wind.mean, [10, 0, 0]);
  assert.equal(byKey.turbulenceSigma, 0);
  const b = byKey.run(1e9);
  const at = (k, name) => b[k * W + COLS.indexOf(name)];
  for (const k of [0, 1000, 5999]) {
    // No field but the mean: the wind at the airship is the mean, exactly.
    assert.deepEqual(
      ['wind_north', 'wind_east', 'wind_down'].map((c) => at(k, c)),
      [10, 0, 0],
      `sample ${k}`,
    );
    assert.ok(at(k, 'airspeed') > 0);
  }
  for (const law of ['bnftsmc', 'bsmc']) {
    const sim = new Simulation({ measurement: 'sampled', dt: 0.01, duration: 60, controller: { law } });
    sim.setParameter('speed', 10);
    runToEnd(sim);
    assert.deepEqual(sim.metrics(), cli(law, 'wind-10'), `${law}: bit for bit`);
    sim.setParameter('turbulence_probability', 1e-4);
    // MIL-F-8785C's figure at 20 km, 1e-4: 4.8 ft/s (linear between 65 000 and 75 000 ft).
    assert.ok(Math.abs(sim.turbulenceSigma - 1.46) < 0.01, `sigma ${sim.turbulenceSigma}`);
    runToEnd(sim);
    assert.deepEqual(sim.metrics(), cli(law, 'wind-10-turbulent'), `${law} in turbulence: bit for bit`);
    assert.notDeepEqual(sim.metrics(), cli(law, 'wind-10'), 'the turbulence changes the run');
    sim.free();
  }
  // Blowing east (pi/2 from north, clockwise): the mean's east component.
  byKey.setParameter('direction', Math.PI / 2);
  const [n, e, d] = byKey.scenario().wind.mean;
  assert.ok(Math.abs(n) < 1e-12 && e === 10 && d === 0, `${[n, e, d]}`);
  byKey.free();
});

test("a bad wind value is refused in core's words at its key, and nothing changes", () => {
  const sim = new Simulation({ duration: 1 });
  sim.advance(5);
  const state = () => [sim.stepIndex, JSON.stringify(sim.scenario())];
  const before = state();
  const refused = (fn, want) => {
    assert.throws(fn, (e) => e instanceof Error && e.message.startsWith(want), want);
    assert.deepEqual(state(), before, `${want}: nothing changed`);
  };
  refused(() => sim.setParameter('speed', -1), 'invalid wind.speed = -1: allowed >= 0 and finite');
  refused(() => sim.setParameter('speed', NaN), 'invalid wind.speed = NaN: allowed >= 0 and finite');
  refused(() => sim.setParameter('direction', 'east'), 'invalid wind.direction: expected a number');
  refused(
    () => sim.setParameter('turbulence_probability', 0.5),
    'invalid wind.turbulence_probability = 0.5: allowed 0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6',
  );
  refused(() => sim.setParameter('seed', 1.5), 'invalid wind.seed = 1.5: allowed a whole number 0 <= seed < 2^53');
  refused(() => sim.setParameter('mean', [1, 2]), 'invalid wind.mean: expected one number or 3, got 2');
  // Turbulence in still air is crossed at no airspeed: core refuses it (the page shows this).
  refused(
    () => sim.setParameter('turbulence_probability', 1e-4),
    'invalid wind.turbulence_airspeed = 0: allowed > 0 m/s',
  );
});

// Issue 17: real sensors. The datasheet std of core's sensor classes (docs/scenario.md, "Sensors").
const AHRS = [0.0035, 0.0035, 0.017];
const declared = (position) => [position, position, position, ...AHRS];
const SENSOR_RUNS = [
  // [CLI reference, scenario keys over the 100 Hz paper scenario]
  ['sbas', { sensors: { position: 'sbas', attitude: 'ahrs' } }],
  [
    'sbas-declared',
    { sensors: { position: 'sbas', attitude: 'ahrs' }, controller: { measurement_noise: declared(0.4) } },
  ],
  [
    'sbas-declared-10hz',
    {
      sensors: { position: 'sbas', attitude: 'ahrs', position_rate: 10 },
      controller: { measurement_noise: declared(0.4) },
    },
  ],
];

for (const law of ['bnftsmc', 'bsmc']) {
  for (const [ref, keys] of SENSOR_RUNS) {
    test(`200 s at 100 Hz with sensors (${ref}), ${law}: metrics and observer report equal strato simulate bit for bit`, () => {
      const sim = new Simulation({
        measurement: 'sampled',
        dt: 0.01,
        ...keys,
        controller: { law, ...keys.controller },
      });
      assert.deepEqual(sim.measurementStd, declared(0.4), "core's SBAS and AHRS figures");
      assert.equal(runToEnd(sim), 20000);
      const m = sim.metrics();
      assert.deepEqual(m, cli(law, ref));
      assert.deepEqual(sim.observerReport(), cliObserver(law, ref), 'the observer field of --json');
      sim.free();
    });
  }

  test(`SBAS at 100 Hz, ${law}: declaring the noise lowers the RMS error (as measured by the CLI)`, () => {
    const [off, on] = [cli(law, 'sbas'), cli(law, 'sbas-declared')];
    assert.ok(on.rms_pos < off.rms_pos, `${law}: RMS |zeta_e| ${on.rms_pos} m declared, ${off.rms_pos} m not`);
    // Measured: 0.083 m (BNFTSMC) and 0.16 m (BSMC) declared; BNFTSMC at the default is lost (85 m).
    assert.ok(on.rms_pos < 0.2 && on.rms_att < 5e-3, `${law}: ${on.rms_pos} m, ${on.rms_att} rad`);
    if (law === 'bnftsmc') assert.ok(off.rms_pos > 10, `BNFTSMC at omega_o = 20: ${off.rms_pos} m`);
  });
}

test("observerReport: the Kalman gains where noise is declared, omega_o's poles elsewhere, none for the paper's ESO", () => {
  const sim = new Simulation({
    measurement: 'sampled',
    dt: 0.01,
    controller: { measurement_noise: [0.4, 0.4, 0.4, 0, 0, 0] },
  });
  const r = sim.observerReport();
  assert.equal(r.sample_time, 0.01);
  assert.deepEqual(
    r.channels.map((c) => [c.axis, c.declared_noise]),
    [
      ['x', true],
      ['y', true],
      ['z', true],
      ['phi', false],
      ['theta', false],
      ['psi', false],
    ],
  );
  // Undeclared: the triple pole exp(-omega_o T) (rate 20 rad/s up to the cubic formula's eps^(1/3)).
  for (const x of r.channels[3].rates) assert.ok(Math.abs(x - 20) < 0.02, `${x}`);
  // Declared 0.4 m at q = 0.04: far slower poles (about 0.5-1 rad/s, docs/control.md).
  for (const x of r.channels[0].rates) assert.ok(x > 0.1 && x < 2, `${x}`);
  // At another sample time (a 10 Hz GNSS corrects after 0.1 s): core's report at that time.
  assert.equal(sim.observerReport(0.1).sample_time, 0.1);
  assert.notDeepEqual(sim.observerReport(0.1).channels[0], r.channels[0]);
  assert.throws(
    () => sim.observerReport(0),
    (e) => e.message === 'invalid sample time 0: allowed > 0 s and finite',
  );
  sim.setObserver('eso');
  assert.equal(sim.observerReport(), undefined, "the paper's ESO does not use these gains");
  assert.equal(new Simulation().observerReport(), undefined, "continuous measurement: the paper's ESO");
  assert.equal(cliObserver('bnftsmc', 'continuous'), null, 'the CLI reports none either');
  assert.deepEqual(new Simulation().measurementStd, [0, 0, 0, 0, 0, 0], 'no sensors: exact y');
});

test("bad sensor keys are refused with core's words, as the CLI refuses them", () => {
  const refusal = (keys) => {
    try {
      new Simulation({ measurement: 'sampled', dt: 0.01, ...keys });
    } catch (e) {
      return e.message;
    }
    assert.fail(`accepted ${JSON.stringify(keys)}`);
  };
  // Core's validation: the same message the CLI prints after its file name, and exit code 2.
  const cliErr = cliText('sensors-bad-rate.stderr').trim();
  const rate = refusal({ sensors: { position: 'sbas', attitude: 'ahrs', position_rate: 30 } });
  assert.match(rate, /^invalid sensors\.position_rate = 30: allowed 0 \(every sample\) or a rate > 0 Hz/);
  assert.ok(cliErr.endsWith(`: ${rate}`), `CLI: ${cliErr}\nwasm: ${rate}`);
  assert.equal(cliText('sensors-bad-rate.rc').trim(), '2');
  // Core's serde: its message, at the key.
  assert.match(
    refusal({ sensors: { positon: 'gps' } }),
    /^invalid sensors\.positon = "gps": unknown field `positon`, expected one of `position`, `attitude`/,
  );
  assert.equal(
    refusal({ sensors: { position: 'glonass' } }),
    'invalid sensors.position = "glonass": unknown variant `glonass`, expected one of `rtk`, `sbas`, `gps`',
  );
  assert.match(
    refusal({ sensors: { attitude_std: [0, -1, 0] } }),
    /^invalid sensors\.attitude_std\[2\] = -1: allowed >= 0/,
  );
  assert.match(
    refusal({ sensors: { outages: [[130, 120]] } }),
    /^invalid sensors\.outages\[1\] = 120: allowed t1 >= t0/,
  );
  assert.equal(
    refusal({ controller: { measurement_noise: [0, 0, 0, 0, 0, -0.1] } }),
    'invalid controller.measurement_noise[6] = -0.1: allowed >= 0 and finite',
  );
  assert.match(
    refusal({ controller: { disturbance_rate: 0 } }),
    /^invalid controller\.disturbance_rate\[1\] = 0: allowed/,
  );
  // [sensors] and [noise] both giving noise: core's rule (one place for the noise).
  assert.match(
    refusal({ sensors: { position: 'rtk' }, noise: { std: [0.1, 0, 0, 0, 0, 0] } }),
    /^invalid noise\.std\[1\] = 0\.1: allowed 0 when \[sensors\]/,
  );
});

test('Controller: a JS loop stepping with the freshness mask reproduces the 10 Hz GNSS simulation bit for bit', () => {
  // Noiseless sensors, so that y is the sampled truth the batch records; the loop holds the
  // last fix between position measurements and says which groups are new, as core's simulation does.
  const scenario = { measurement: 'sampled', dt: 0.01, duration: 30, sensors: { position_rate: 10 } };
  const sim = new Simulation(scenario);
  const batch = sim.run(1e9);
  const c = new Controller(sim.scenario());
  assert.equal(c.sampleTime, 0.01);
  assert.equal(c.dHat, undefined, 'no step yet');
  const col = (name) => COLS.indexOf(name);
  const yCols = ['x', 'y', 'z', 'phi', 'theta', 'psi'].map(col);
  const uCols = ['u_Fx', 'u_Fy', 'u_Fz', 'u_Mx', 'u_My', 'u_Mz'].map(col);
  const held = new Float64Array(6);
  const rows = batch.length / W;
  assert.equal(rows, 3000);
  for (let k = 0; k < rows; k++) {
    const row = batch.subarray(k * W, (k + 1) * W);
    const fix = k % 10 === 0;
    for (let i = 0; i < 6; i++) if (fix || i >= 3) held[i] = row[yCols[i]];
    const u = c.stepFresh(row[col('t')], held, fix ? 3 : 2);
    assert.deepEqual(
      [...u],
      uCols.map((j) => row[j]),
      `u at step ${k}`,
    );
    assert.deepEqual(
      [...c.dHat],
      ['Dhat_x', 'Dhat_y', 'Dhat_z', 'Dhat_phi', 'Dhat_theta', 'Dhat_psi'].map((n) => row[col(n)]),
    );
  }
  c.free();
  sim.free();
});

test('Controller: step is stepFresh with both groups; bad masks, y and intervals are refused and change nothing', () => {
  const scenario = { dt: 0.01, sensors: { position: 'sbas' }, controller: { measurement_noise: declared(0.4) } };
  const a = new Controller(scenario);
  const b = new Controller(JSON.stringify(scenario));
  const y0 = [-40, 460, -19960, 0, 0, 0];
  const y1 = [-39.9, 460.05, -19960.1, 0.001, 0, 0.002];
  assert.deepEqual([...a.step(0, y0)], [...b.stepFresh(0, y0, 3)]);
  const fresh = [...a.step(0.01, y1)];
  assert.deepEqual(fresh, [...b.stepFresh(0.01, y1, 3)]);
  // A stale position is predicted, not corrected (its y not used): another command.
  const c = new Controller(scenario);
  c.step(0, y0);
  assert.notDeepEqual([...c.stepFresh(0.01, y1, 2)], fresh);
  const before = [...a.dHat];
  const throwsWith = (fn, want) => assert.throws(fn, (e) => e instanceof Error && e.message.startsWith(want), want);
  for (const bad of [4, -1, 1.5, NaN])
    throwsWith(
      () => a.stepFresh(0.02, y1, bad),
      `invalid fresh = ${bad}: allowed 0, 1 (position), 2 (attitude) or 3 (both)`,
    );
  throwsWith(
    () => a.step(0.02, [1, 2, 3]),
    'invalid y: expected 6 numbers (x, y, z [m], phi, theta, psi [rad]), got 3',
  );
  throwsWith(() => a.step(0.02, [NaN, 0, 0, 0, 0, 0]), 'non-finite');
  throwsWith(() => a.step(0.02, y1, 0), 'invalid');
  assert.deepEqual([...a.dHat], before, 'refused steps change nothing');
  // The same next step on both: the refusals left a where b is.
  assert.deepEqual([...a.step(0.02, y1)], [...b.step(0.02, y1)]);
  // Its report: core's, with the noise declared on every channel the scenario declares.
  const r = a.observerReport();
  assert.deepEqual(
    r.channels.map((ch) => ch.declared_noise),
    [true, true, true, true, true, true],
  );
  assert.deepEqual(r, new Simulation({ measurement: 'sampled', ...scenario }).observerReport());
  a.reset();
  assert.equal(a.dHat, undefined, 'reset: as built');
  assert.throws(
    () => new Controller({ controller: { measurement_noise: -1 } }),
    (e) => e.message.startsWith('invalid controller.measurement_noise[1] = -1: allowed >= 0'),
  );
  for (const x of [a, b, c]) x.free();
});
