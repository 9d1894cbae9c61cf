// What the page test and the benchmark share: wasm/www served by python's http.server on a free
// port, Debian's Chromium through playwright-core in a fresh profile, and the demo page opened
// with its test hook (page-hooks.js) imported once the page's own modules run.
import fs from 'node:fs';
import os from 'node:os';
import net from 'node:net';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { chromium } from 'playwright-core';

const HOOKS = path.join(import.meta.dirname, 'page-hooks.js');

async function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function waitForServer(port) {
  for (let i = 0; i < 100; i++) {
    const ok = await new Promise((resolve) => {
      const c = net.connect(port, '127.0.0.1', () => (c.end(), resolve(true)));
      c.on('error', () => resolve(false));
    });
    if (ok) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`http.server on ${port} did not start`);
}

/** Serves `dir` over http; { url, close() }. */
export async function serve(dir) {
  const port = await freePort();
  const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1'], {
    cwd: dir,
    stdio: 'ignore',
  });
  await waitForServer(port);
  return { url: `http://127.0.0.1:${port}/`, close: () => server.kill() };
}

/** A headless Chromium context with a fresh profile. */
export async function launch(viewport = { width: 1300, height: 1000 }) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'strato-chromium-'));
  return chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
}

/** Serves the test hook at `base`test-hooks.js for this page (the page itself has no such file),
 *  and records the page's error events from its first script on (window.__errorEvents): some,
 *  like a ResizeObserver loop, reach window.onerror without a console message. */
export async function routeHooks(page, base) {
  await page.addInitScript(() => {
    window.__errorEvents = [];
    window.addEventListener('error', (e) => window.__errorEvents.push(String(e.message)));
  });
  await page.route(`${base}test-hooks.js`, (route) =>
    route.fulfill({ path: HOOKS, contentType: 'text/javascript; charset=utf-8' }),
  );
}

/** Imports the test hook into the loaded page and waits for its ready promise (the workers). */
export async function installHooks(page) {
  await page.evaluate(async () => {
    const hooks = await import(new URL('test-hooks.js', document.baseURI).href);
    await hooks.ready;
  });
}
