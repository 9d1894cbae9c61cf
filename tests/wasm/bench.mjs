// Benchmark (not a test): steps per second of the 200 s paper run, native CLI vs wasm in Chromium
// (through Playwright), and the speed of the live page (both laws, with drawing).
// Usage, after tests/wasm/run.sh (or ./wasm/build.sh and cargo build --release -p strato-cli):
//   node tests/wasm/bench.mjs
import fs from 'node:fs';
import os from 'node:os';
import net from 'node:net';
import path from 'node:path';
import { spawn, execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';

const root = path.resolve(import.meta.dirname, '../..');
const strato = path.join(root, 'target/release/strato');
const STEPS = 200_000;
const REPEAT = 3;

function native(measurement) {
  let best = Infinity;
  for (let i = 0; i < REPEAT; i++) {
    const t0 = process.hrtime.bigint();
    execFileSync(strato, ['simulate', '--duration', '200', '--measurement', measurement, '--json'], { stdio: ['ignore', 'ignore', 'ignore'] });
    best = Math.min(best, Number(process.hrtime.bigint() - t0) / 1e9);
  }
  return STEPS / best;
}

const port = await new Promise((resolve) => {
  const s = net.createServer().listen(0, '127.0.0.1', () => {
    const p = s.address().port;
    s.close(() => resolve(p));
  });
});
const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1'], { cwd: path.join(root, 'wasm/www'), stdio: 'ignore' });
await new Promise((r) => setTimeout(r, 700));
const context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(os.tmpdir(), 'strato-bench-')), {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = context.pages()[0] ?? (await context.newPage());
await page.goto(`http://127.0.0.1:${port}/index.html`);
await page.waitForFunction(() => window.strato?.ready === true);

const rows = [];
for (const m of ['continuous', 'sampled']) {
  const wasm = await page.evaluate(async ({ m, REPEAT }) => {
    const { Simulation } = await import('./pkg/strato_wasm.js');
    let best = Infinity;
    for (let i = 0; i < REPEAT; i++) {
      const sim = new Simulation({ duration: 200, measurement: m });
      const t0 = performance.now();
      sim.advance(1e9);
      best = Math.min(best, (performance.now() - t0) / 1000);
      sim.free();
    }
    return 200_000 / best;
  }, { m, REPEAT });
  const nat = native(m);
  rows.push({ m, nat, wasm });
}
const t0 = Date.now();
await page.evaluate(() => window.strato.runToEnd({ duration: 200 }));
const pageFactor = 200 / ((Date.now() - t0) / 1000);
await context.close();
server.kill();

console.log(`machine: ${os.cpus().length} x ${os.cpus()[0].model}, load average ${os.loadavg()[0].toFixed(1)}; chromium ${execFileSync('/usr/bin/chromium', ['--version']).toString().trim()}`);
console.log('| 200 s paper run (200 000 steps) | native (strato simulate) | wasm in Chromium | wasm / native |');
console.log('|---|---|---|---|');
for (const { m, nat, wasm } of rows)
  console.log(`| ${m} | ${Math.round(nat).toLocaleString('en')} steps/s | ${Math.round(wasm).toLocaleString('en')} steps/s | ${(wasm / nat).toFixed(2)} |`);
console.log(`live page, both laws with plots and 3-D view, max speed: ${pageFactor.toFixed(0)}x real time`);
