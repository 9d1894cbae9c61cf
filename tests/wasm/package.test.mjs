// Node test of the npm package in wasm/pkg (the --target web output, loaded with initSync):
// the package runs the paper scenario headlessly and reproduces `strato simulate` bit for bit;
// bad input is a thrown Error with core's message, never an abort; the size budget holds.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const root = process.env.STRATO_ROOT ?? path.resolve(import.meta.dirname, '../..');
const out = process.env.STRATO_WASM_TEST_OUT ?? path.join(root, 'target/wasm-test');
const pkg = path.join(root, 'wasm/pkg');
const { initSync, Simulation, columns } = await import(path.join(pkg, 'strato_wasm.js'));
const wasmBytes = fs.readFileSync(path.join(pkg, 'strato_wasm_bg.wasm'));
initSync({ module: wasmBytes });

const cli = (law, m) => JSON.parse(fs.readFileSync(path.join(out, `cli-${law}-${m}.json`), 'utf8'));
const COLS = columns();

test('the optimized .wasm stays under 150 KB gzipped', () => {
  const gz = zlib.gzipSync(wasmBytes, { level: 9 }).length;
  console.log(`strato_wasm_bg.wasm: ${wasmBytes.length} bytes, ${gz} bytes gzipped (budget 150000)`);
  assert.ok(gz < 150_000, `${gz} bytes gzipped`);
});

test('package.json points at the built module and its TypeScript types', () => {
  const meta = JSON.parse(fs.readFileSync(path.join(pkg, 'package.json'), 'utf8'));
  for (const f of [meta.main, meta.types, ...meta.files]) assert.ok(fs.existsSync(path.join(pkg, f)), f);
  const dts = fs.readFileSync(path.join(pkg, meta.types), 'utf8');
  for (const s of ['export class Simulation', 'export interface Metrics', 'metrics(): Metrics', 'export function columns(): string[]', 'setLaw(law: string): void'])
    assert.ok(dts.includes(s), `types lack ${s}`);
});

test('the batch has the 79 columns of core, named by columns()', () => {
  assert.equal(COLS.length, 79);
  assert.deepEqual(COLS.slice(0, 4), ['t', 'x', 'y', 'z']);
  assert.ok(COLS.includes('Dhat_psi') && COLS.includes('u_Mz'));
});

for (const law of ['bnftsmc', 'bsmc']) {
  for (const m of ['continuous', 'sampled']) {
    test(`60 s paper run, ${law}, ${m}: metrics equal strato simulate --json bit for bit`, () => {
      const sim = new Simulation({ duration: 60, measurement: m, controller: { law } });
      assert.equal(sim.totalSteps, 60000);
      let steps = 0;
      while (!sim.finished) steps += sim.advance(7919);
      assert.equal(steps, 60000);
      assert.deepEqual(sim.metrics(), cli(law, m));
      sim.free();
    });
  }
}

test('run(n) returns n samples of 79 values with time accumulated by dt', () => {
  const sim = new Simulation(JSON.stringify({ duration: 1 }));
  const b = sim.run(10);
  assert.ok(b instanceof Float64Array);
  assert.equal(b.length, 10 * 79);
  let t = 0;
  for (let k = 0; k < 10; k++) {
    assert.equal(b[k * 79], t, `t at sample ${k}`);
    t += 1e-3;
  }
  // Initial state of the scenario, reference and error are consistent within each row.
  const at = (k, name) => b[k * 79 + COLS.indexOf(name)];
  assert.deepEqual([at(0, 'x'), at(0, 'y'), at(0, 'z')], [-40, 460, -19960]);
  assert.equal(at(3, 'e_x'), at(3, 'x') - at(3, 'x_d'));
  // Decimated batches keep every k-th sample counted from t = 0; the run ends at the duration.
  const d = sim.run(100000, 100);
  assert.equal(d.length, 9 * 79, 'steps 10..999 keep 100, 200, ..., 900 and stop at the end');
  assert.ok(Math.abs(d[0] - 0.1) < 1e-12 && Math.abs(d[8 * 79] - 0.9) < 1e-12);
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
  sim.setMeasurement('continuous');
  sim.setDt(1e-3);
  sim.patch({ duration: 20 });
  sim.advance(1e9);
  assert.deepEqual(sim.metrics(), base, 'back at the original scenario, the original metrics');
});

test('bad input throws an Error with core\'s message and leaves the simulation usable', () => {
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
  throwsWith(() => sim.setLimitScale(0), 'u_max[1] = 0', 'u_max > u_min');
  throwsWith(() => sim.setLimitScale(NaN), 'u_max[1] = NaN');
  throwsWith(() => sim.setLaw('pid'), 'law', '`bnftsmc`');
  throwsWith(() => sim.setPreset('zeppelin'), 'preset', '`haa230`');
  throwsWith(() => sim.setMeasurement('often'), 'measurement', '`sampled`');
  throwsWith(() => sim.patch({ initial: { attitude: [0, 1.5707963, 0] } }), 'theta');
  assert.deepEqual([sim.stepIndex, JSON.stringify(sim.scenario()), JSON.stringify(sim.metrics())], before, 'refusals change nothing');
  sim.advance(1e9);
  assert.ok(sim.finished, 'still runs after every refusal');
});

test('observerBiased is core\'s verdict on the sample time (h l dt > 0.1 in sampled mode)', () => {
  const sim = new Simulation({ measurement: 'sampled', dt: 1e-3 });
  assert.equal(sim.observerMaxSampleTime, 0.1 / (10 * 50));
  assert.equal(sim.observerBiased, true, 'the paper gains at 1 kHz: h l dt = 0.5');
  sim.setDt(1e-4);
  assert.equal(sim.observerBiased, false);
  sim.setMeasurement('continuous');
  sim.setDt(1e-3);
  assert.equal(sim.observerBiased, false, 'continuous mode is not sampled');
  assert.equal(new Simulation().observerBiased, false);
});

test('referencePath samples core\'s helix over the duration', () => {
  const sim = new Simulation({ duration: 100 });
  const p = sim.referencePath(3);
  assert.equal(p.length, 9);
  const b = sim.run(1);
  assert.deepEqual([p[0], p[1], p[2]], [b[COLS.indexOf('x_d')], b[COLS.indexOf('y_d')], b[COLS.indexOf('z_d')]]);
  assert.ok(Math.abs(p[8] - (-100 - 20000)) < 1e-9, 'z_d climbs 1 m/s from 20 km');
});
