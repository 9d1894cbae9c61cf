// Benchmark (not a test): the 200 s paper run, native CLI vs wasm in Chromium (through Playwright),
// continuous at 1 kHz, sampled at 1 kHz with the paper's ESO and at 100 Hz with the discrete
// observer (the page's default); then the speed of the live page (both laws, with drawing).
// Usage, after tests/wasm/run.sh (or ./wasm/build.sh and cargo build --release -p strato-cli):
//   node tests/wasm/bench.mjs
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { serve, launch, routeHooks, installHooks } from './demo-page.mjs';

const root = path.resolve(import.meta.dirname, '../..');
const strato = path.join(root, 'target/release/strato');
const REPEAT = 3;
const CASES = [
  {
    label: 'continuous (paper), 1 kHz',
    args: ['--measurement', 'continuous'],
    scenario: { measurement: 'continuous' },
    samples: 200_000,
  },
  {
    label: "sampled 1 kHz, paper's ESO",
    args: ['--measurement', 'sampled', '--observer', 'eso'],
    scenario: { measurement: 'sampled', controller: { observer: 'eso' } },
    samples: 200_000,
  },
  {
    label: 'sampled 100 Hz, discrete observer',
    args: ['--measurement', 'sampled', '--dt', '0.01'],
    scenario: { measurement: 'sampled', dt: 0.01 },
    samples: 20_000,
  },
  {
    label: 'the same, plant_max_step = 10 ms',
    args: [plantFile(), '--measurement', 'sampled', '--dt', '0.01'],
    scenario: { measurement: 'sampled', dt: 0.01, plant_max_step: 0.01 },
    samples: 20_000,
  },
];

/** A scenario file with the plant stepped at 10 ms (the CLI has no flag for plant_max_step). */
function plantFile() {
  const f = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'strato-bench-')), 'plant10ms.toml');
  fs.writeFileSync(f, 'plant_max_step = 0.01\n');
  return f;
}

/** Seconds of the best of REPEAT whole `strato simulate` processes. */
function native(args) {
  let best = Infinity;
  for (let i = 0; i < REPEAT; i++) {
    const t0 = process.hrtime.bigint();
    execFileSync(strato, ['simulate', ...args, '--duration', '200', '--json'], {
      stdio: ['ignore', 'ignore', 'ignore'],
    });
    best = Math.min(best, Number(process.hrtime.bigint() - t0) / 1e9);
  }
  return best;
}

const server = await serve(path.join(root, 'wasm/www'));
const context = await launch();
const page = context.pages()[0] ?? (await context.newPage());
await routeHooks(page, server.url);
await page.goto(`${server.url}index.html`);
await installHooks(page);

const rows = [];
for (const c of CASES) {
  const wasm = await page.evaluate(
    async ({ scenario, repeat }) => {
      const { Simulation } = await import('./pkg/strato_wasm.js');
      let best = Infinity;
      for (let i = 0; i < repeat; i++) {
        const sim = new Simulation({ duration: 200, ...scenario });
        const t0 = performance.now();
        sim.advance(1e9);
        best = Math.min(best, (performance.now() - t0) / 1000);
        sim.free();
      }
      return best;
    },
    { scenario: c.scenario, repeat: REPEAT },
  );
  rows.push({ ...c, nat: native(c.args), wasm });
}
const live = [];
for (const [label, patch] of [
  ['default state: sampled 100 Hz, discrete observer', {}],
  ['continuous 1 kHz', { measurement: 'continuous', dt: 1e-3 }],
]) {
  const t0 = Date.now();
  await page.evaluate((p) => window.strato.runToEnd({ duration: 200, ...p }), patch);
  live.push(
    `live page, ${label}, both laws with plots and 3-D view, max speed: ${(200 / ((Date.now() - t0) / 1000)).toFixed(0)}x real time`,
  );
}
await context.close();
server.close();

console.log(
  `machine: ${os.cpus().length} x ${os.cpus()[0].model}, load average ${os.loadavg()[0].toFixed(1)}; chromium ${execFileSync('/usr/bin/chromium', ['--version']).toString().trim()}`,
);
console.log(
  '| 200 s paper run | samples | native (strato simulate, whole process) | wasm in Chromium | wasm / native speed |',
);
console.log('|---|---|---|---|---|');
const ms = (s) => `${(s * 1000).toFixed(0)} ms`;
for (const { label, samples, nat, wasm } of rows)
  console.log(`| ${label} | ${samples.toLocaleString('en')} | ${ms(nat)} | ${ms(wasm)} | ${(nat / wasm).toFixed(2)} |`);
for (const line of live) console.log(line);
