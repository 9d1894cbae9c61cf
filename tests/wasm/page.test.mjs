// Playwright test of the demo page in Debian's Chromium (playwright-core, fresh profile), served
// over http by python's http.server on a free port, driven through the test hook page-hooks.js
// (injected by demo-page.mjs; the page ships none): the page opens running, without console errors,
// in its default state (sampled at 100 Hz, discrete observer), which tracks; the metrics it shows
// equal `strato simulate --json` for both laws (continuous, the paper's ESO at 1 kHz, 200 Hz and
// 100 Hz, the discrete observer at 100 Hz); with the paper's ESO at 100 Hz it shows the airship
// lost; a diverged run (5 Hz) ends with core's reason on the page and no NaN in the plots; the
// controls change the metrics, the plots and the 3-D view get data, bad input is shown as core's
// message, the parameter controls are labelled, explained and filled from core's parameter table;
// from 360 to 2560 px wide nothing overlaps and nothing scrolls sideways; with GPS + AHRS noise
// (issue 17) the page shows the airship lost with the default gains and held once the noise is
// declared, with the CLI's numbers; a 10 m/s wind set in the Wind controls (issue 20) keeps the
// page running, its arrow and readout show it, and the run equals the CLI's; screenshots are saved.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch, routeHooks, installHooks } from './demo-page.mjs';

const root = process.env.STRATO_ROOT ?? path.resolve(import.meta.dirname, '../..');
const out = process.env.STRATO_WASM_TEST_OUT ?? path.join(root, 'target/wasm-test');
// Core's parameter table and defaults, read here through the package itself (not the page).
const pkg = path.join(root, 'wasm/pkg');
const wasm = await import(path.join(pkg, 'strato_wasm.js'));
wasm.initSync({ module: fs.readFileSync(path.join(pkg, 'strato_wasm_bg.wasm')) });
const PARAMS = Object.fromEntries(wasm.parameters().map((p) => [p.key, p]));
const cli = (law, m) => JSON.parse(fs.readFileSync(path.join(out, `cli-${law}-${m}.json`), 'utf8'));
const cliObserver = (law, m) => JSON.parse(fs.readFileSync(path.join(out, `cli-${law}-${m}.observer.json`), 'utf8'));
const LAWS = ['bnftsmc', 'bsmc'];
const SHOWN = ['iae_pos', 'iae_att', 'itae_pos', 'itae_att', 'ise_force', 'ise_torque', 'settle_1m', 'settle_0p1m'];
const VIEWPORT = { width: 1300, height: 1000 };

let server, context, page;
const problems = []; // console errors and uncaught page errors, over the whole session

const positionError = (m) => Math.hypot(m.final_error[0], m.final_error[1], m.final_error[2]);
const verdict = async (law) => page.getAttribute(`#m-${law}-verdict`, 'data-state');
/** Both runs of the test hook as the 1 kHz continuous paper analysis, whatever the controls say. */
const CONTINUOUS = { measurement: 'continuous', dt: 1e-3 };

/** The metrics the page shows for a law: the table's text, parsed. */
async function shownMetrics(law) {
  const m = {};
  for (const key of SHOWN) {
    const text = (await page.textContent(`#m-${law}-${key}`)).trim();
    m[key] = text === '—' ? null : Number(text);
  }
  return m;
}

function assertClose(actual, expected, what) {
  for (const key of SHOWN) {
    const [a, e] = [actual[key], expected[key]];
    if (e === null) {
      assert.equal(a, null, `${what} ${key}`);
      continue;
    }
    assert.ok(Number.isFinite(a), `${what} ${key}: page shows ${a}`);
    assert.ok(Math.abs(a - e) <= 1e-9 * Math.abs(e), `${what} ${key}: page ${a} vs CLI ${e}`);
  }
}

before(async () => {
  server = await serve(path.join(root, 'wasm/www'));
  context = await launch(VIEWPORT);
  page = context.pages()[0] ?? (await context.newPage());
  page.on('console', (msg) => msg.type() === 'error' && problems.push(`console: ${msg.text()}`));
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  await routeHooks(page, server.url);
  await page.addInitScript(() => {
    window.statusSeen = [];
    document.addEventListener('DOMContentLoaded', () => {
      const status = document.getElementById('status');
      const note = () => {
        const m = /^t = ([\d.]+) \/ [\d.]+ s · (\w+)/.exec(status.textContent);
        const play = document.getElementById('play').textContent.trim();
        if (m) window.statusSeen.push({ t: Number(m[1]), running: m[2] === 'running', play });
      };
      new MutationObserver(note).observe(status, { childList: true, characterData: true, subtree: true });
    });
  });
  await page.goto(`${server.url}index.html`);
  await installHooks(page);
});

after(async () => {
  await context?.close();
  server?.close();
});

test('the page opens running: the time advances, Pause is offered and the table fills', async () => {
  // Nothing was clicked: the run started on load, at the default 100x. Every status line since
  // the page's first script is recorded (statusSeen), so a run that already ended counts too.
  await page.waitForFunction(() => window.statusSeen.some((s) => s.running && s.t > 1), null, { timeout: 60_000 });
  const seen = await page.evaluate(() => window.statusSeen.find((s) => s.running && s.t > 1));
  assert.equal(seen.play, 'Pause', 'while it runs, the button offers Pause');
  for (const law of LAWS) {
    const iae = Number(await page.textContent(`#m-${law}-iae_pos`));
    assert.ok(iae > 0, `${law}: IAE so far ${iae}`);
  }
});

test('the page loads with no console errors, sampled at 100 Hz with the discrete observer', async () => {
  assert.deepEqual(problems, []);
  assert.equal(await page.evaluate(() => typeof window.strato.runToEnd), 'function');
  assert.equal(await page.inputValue('#measurement'), 'sampled');
  assert.equal(await page.inputValue('#rate'), '100');
  assert.equal(await page.inputValue('#observer'), 'discrete');
  assert.equal(await page.inputValue('#omega-o'), '20', "core's default bandwidth");
  for (const id of ['#rate', '#observer', '#omega-o']) assert.equal(await page.isDisabled(id), false, id);
  assert.equal((await page.textContent('#observer-note')).trim(), '', 'core has no advice for this observer at 100 Hz');
});

test("the parameter controls take their labels, units, tooltips, options and values from core's table", async () => {
  const controls = await page.$$eval('[data-parameter]', (els) =>
    els.map((el) => ({
      key: el.dataset.parameter,
      label: el.closest('label').firstChild.textContent.trim(),
      title: el.closest('label').title,
      value: el.value,
      options: el.tagName === 'SELECT' ? [...el.options].map((o) => o.value) : null,
    })),
  );
  assert.deepEqual(
    controls.map((c) => c.key),
    ['observer', 'omega_o', 'error_source', 'k1', 'k2', 'l', 'h'],
  );
  const defaults = new wasm.Simulation();
  for (const c of controls) {
    const p = PARAMS[c.key];
    assert.equal(c.title, `${p.description}; allowed ${p.allowed}`, c.key);
    const units = [...new Set(p.units)].filter((u) => u !== '1');
    assert.equal(c.label, units.length ? `${p.key} [${units.join(', ')}]` : p.key);
    const value = defaults.parameter(p.key);
    if (p.kind === 'code') {
      assert.deepEqual(
        c.options,
        p.codes.map((x) => x.name),
        `${c.key}: the code table's names`,
      );
      assert.equal(c.value, p.codes.find((x) => x.code === value).name, `${c.key}: core's default`);
    } else {
      assert.equal(Number(c.value), Array.isArray(value) ? value[0] : value, `${c.key}: core's default`);
    }
  }
  defaults.free();
  assert.equal(await page.getAttribute('#omega-o', 'min'), null, "the range is core's, in the tooltip");
  // The laws run side by side are the law codes of the table.
  const laws = PARAMS.law.codes.map((c) => c.name);
  assert.deepEqual(laws, LAWS);
  assert.deepEqual(await page.$$eval('#law option', (os) => os.map((o) => o.value)), laws);
  assert.deepEqual(
    await page.$$eval('#metrics-table thead th', (ths) => ths.slice(1).map((t) => t.textContent)),
    laws.map((l) => l.toUpperCase()),
  );
  assert.deepEqual(await page.$$eval('#legend span', (ss) => ss.slice(1).map((x) => x.className)), laws);
  assert.deepEqual(Object.keys(await page.evaluate(() => window.strato.errors())), laws);
});

test("the default page state (200 s, 100 Hz, discrete observer) tracks, with the CLI's metrics", async () => {
  const t0 = Date.now();
  const returned = await page.evaluate(() => window.strato.runToEnd());
  console.log(`default state: both laws, 200 s simulated in ${((Date.now() - t0) / 1000).toFixed(2)} s wall`);
  assert.match(await page.textContent('#status'), /t = 200\.00 \/ 200 s · finished/);
  for (const law of LAWS) {
    const scenario = await page.evaluate((l) => window.strato.scenario(l), law);
    assert.deepEqual([scenario.measurement, scenario.dt, scenario.controller.observer], ['sampled', 0.01, 'discrete']);
    assert.deepEqual(returned[law], cli(law, 'discrete-100hz-200s'), `${law}: bit for bit`);
    assertClose(await shownMetrics(law), cli(law, 'discrete-100hz-200s'), `${law} default`);
    // Measured 1.7e-4 m (BNFTSMC; 1 mm is the as-deployed goal at 100 Hz) and 1.1e-2 m (BSMC,
    // which has no disturbance feedforward); the paper's ESO at this rate ends 15-18 m off.
    const limit = law === 'bnftsmc' ? 1e-3 : 0.05;
    assert.ok(positionError(returned[law]) < limit, `${law}: final |zeta_e| = ${positionError(returned[law])} m`);
    assert.equal(await verdict(law), 'tracking');
    assert.match(await page.textContent(`#m-${law}-verdict`), /^tracking: within 1 m since t = \d+\.\d s$/);
  }
  assert.deepEqual(await page.evaluate(() => window.strato.errors()), { bnftsmc: null, bsmc: null });
});

for (const [ref, patch] of [
  ['continuous', CONTINUOUS],
  // 1 kHz with the paper's ESO, as the sampled page ran before the discrete observer.
  ['sampled-eso', { measurement: 'sampled', dt: 1e-3, controller: { observer: 'eso' } }],
]) {
  test(`60 s paper run (${ref}): the page shows the CLI's metrics for both laws`, async () => {
    const t0 = Date.now();
    const returned = await page.evaluate((p) => window.strato.runToEnd(p), { duration: 60, ...patch });
    console.log(`${ref}: both laws, 60 s simulated in ${((Date.now() - t0) / 1000).toFixed(2)} s wall`);
    assert.match(await page.textContent('#status'), /t = 60\.00 \/ 60 s · finished/);
    for (const law of LAWS) {
      assert.deepEqual(returned[law], cli(law, ref), `${law}: the wasm metrics are the native ones bit for bit`);
      assertClose(await shownMetrics(law), cli(law, ref), `${law} ${ref}`);
    }
    // The two laws give different metrics: the law matters (paper Table 2).
    assert.notEqual((await shownMetrics('bnftsmc')).iae_pos, (await shownMetrics('bsmc')).iae_pos);
  });
}

test('the plots and the 3-D trajectory have the data of the run', async () => {
  const points = await page.evaluate(() => window.strato.plotPoints());
  assert.equal(Object.keys(points).length, 9);
  // 60 s at 1 kHz, one plotted sample per 0.05 s.
  for (const [id, n] of Object.entries(points)) assert.equal(n, 1200, `panel ${id}`);
  assert.equal(await page.evaluate(() => window.strato.webgl()), true, 'WebGL (software) is available');
  assert.deepEqual(await page.evaluate(() => window.strato.trajectoryPoints()), { bnftsmc: 1200, bsmc: 1200 });
  // The plots are drawn: each panel has a canvas with something on it.
  const inked = await page.evaluate(() =>
    [...document.querySelectorAll('#plots canvas')].map((c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i] > 0) n++;
      return n;
    }),
  );
  assert.equal(inked.length, 9);
  for (const n of inked) assert.ok(n > 1000, `a panel has only ${n} painted pixels`);
  // "Plots show" switches the plotted law without changing the run.
  const shownBefore = await page.evaluate(() => window.strato.plotLast());
  await page.selectOption('#law', 'bsmc');
  const afterSwitch = await page.evaluate(() => window.strato.plotLast());
  assert.notEqual(afterSwitch['forces'], shownBefore['forces']);
  await page.selectOption('#law', 'bnftsmc');
  fs.mkdirSync(out, { recursive: true });
  await page.screenshot({ path: path.join(out, 'demo.png'), fullPage: true });
  assert.ok(fs.statSync(path.join(out, 'demo.png')).size > 20_000);
});

/** Boxes of what must not overlap, and what must hold inside each plot panel, measured in the page. */
function measureLayout() {
  const box = (el) => {
    const r = el.getBoundingClientRect();
    return { left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width, height: r.height };
  };
  const named = (sel) => [...document.querySelectorAll(sel)].map((el) => ({ name: el.id || sel, ...box(el) }));
  const panels = [...document.querySelectorAll('#plots .panel')].map((p) => ({
    name: p.id,
    panel: box(p),
    root: box(p.querySelector('.uplot')),
    title: box(p.querySelector('.u-title')),
    plot: box(p.querySelector('.u-wrap')),
    legend: box(p.querySelector('.u-legend')),
    canvasWidth: p.querySelector('.u-wrap canvas').getBoundingClientRect().width,
  }));
  const tableBox = document.querySelector('.table-box');
  const view = document.querySelector('#trajectory');
  return {
    innerWidth: window.innerWidth,
    scrollWidth: document.scrollingElement.scrollWidth,
    sections: named('main > section'),
    fieldsets: [...document.querySelectorAll('#controls fieldset')].map((f) => ({
      name: f.querySelector('legend').textContent,
      ...box(f),
    })),
    panels,
    table: { scrollWidth: tableBox.scrollWidth, clientWidth: tableBox.clientWidth },
    view: { box: box(view), canvas: box(view.querySelector('canvas')) },
  };
}

const overlap = (a, b) =>
  Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5 &&
  Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5;
const inside = (inner, outer) =>
  inner.left >= outer.left - 0.5 &&
  inner.right <= outer.right + 0.5 &&
  inner.top >= outer.top - 0.5 &&
  inner.bottom <= outer.bottom + 0.5;

function assertDisjoint(boxes, what) {
  for (let i = 0; i < boxes.length; i++)
    for (let j = i + 1; j < boxes.length; j++)
      assert.ok(
        !overlap(boxes[i], boxes[j]),
        `${what}: ${boxes[i].name} and ${boxes[j].name} overlap: ${JSON.stringify([boxes[i], boxes[j]])}`,
      );
}

function assertLayout(m, width) {
  const at = `at ${width} px`;
  assert.equal(m.innerWidth, width);
  assert.ok(m.scrollWidth <= m.innerWidth, `${at}: the page is ${m.scrollWidth} px wide (horizontal scrolling)`);
  assertDisjoint(m.sections, `${at}, sections`);
  assertDisjoint(m.fieldsets, `${at}, control groups`);
  assertDisjoint(
    m.panels.map((p) => ({ name: p.name, ...p.panel })),
    `${at}, plot panels`,
  );
  for (const b of [...m.sections, ...m.fieldsets, ...m.panels.map((p) => ({ name: p.name, ...p.panel }))])
    assert.ok(
      b.left >= -0.5 && b.right <= m.innerWidth + 0.5,
      `${at}: ${b.name} runs off the screen (${b.left}..${b.right})`,
    );
  assert.equal(m.panels.length, 9);
  for (const p of m.panels) {
    // The plot is sized from its panel, and its title, plotting area (axes included) and legend
    // stay inside the panel without running into each other.
    assert.ok(
      Math.abs(p.canvasWidth - p.panel.width) <= 1,
      `${at}: ${p.name} plot ${p.canvasWidth} px in a ${p.panel.width} px panel`,
    );
    for (const part of ['root', 'title', 'plot', 'legend'])
      assert.ok(inside(p[part], p.panel), `${at}: ${p.name} ${part} outside its panel`);
    assert.ok(
      !overlap(p.title, p.plot) && !overlap(p.legend, p.plot) && !overlap(p.title, p.legend),
      `${at}: ${p.name} title, axes or legend overlap`,
    );
    assert.ok(p.panel.width >= 300, `${at}: ${p.name} is only ${p.panel.width} px wide`);
  }
  assert.ok(
    m.table.scrollWidth <= m.table.clientWidth,
    `${at}: the metrics table needs ${m.table.scrollWidth} px in ${m.table.clientWidth}`,
  );
  assert.ok(
    Math.abs(m.view.canvas.width - m.view.box.width) <= 1 && inside(m.view.canvas, m.view.box),
    `${at}: the 3-D view's canvas does not fit its box`,
  );
}

/** Resizes the window and waits until every plot and the 3-D view have followed it. */
async function resizeTo(width, height = 900) {
  await page.setViewportSize({ width, height });
  await page.waitForFunction(
    () => {
      const fits = (p) =>
        Math.abs(p.querySelector('.u-wrap canvas').getBoundingClientRect().width - p.getBoundingClientRect().width) <=
        1;
      const view = document.querySelector('#trajectory');
      const canvas = view.querySelector('canvas').getBoundingClientRect().width;
      return (
        [...document.querySelectorAll('#plots .panel')].every(fits) &&
        Math.abs(canvas - view.getBoundingClientRect().width) <= 1
      );
    },
    null,
    { timeout: 10_000 },
  );
}

test('the layout: no horizontal scrolling and nothing overlaps from 360 to 2560 px; plots follow the window', async () => {
  const pointsBefore = await page.evaluate(() => window.strato.plotPoints());
  for (const width of [360, 390, 1280, 1500, 1920, 2560, 390]) {
    await resizeTo(width);
    const m = await page.evaluate(measureLayout);
    assertLayout(m, width);
    // A "Sensors" group (a select of four classes and a switch, as issue 17 plans) fits too.
    await page.evaluate(() => {
      const f = document.createElement('fieldset');
      f.id = 'probe-sensors';
      f.innerHTML =
        '<legend>Sensors</legend><label>Sensor <select><option>none</option><option>RTK</option><option>SBAS</option>' +
        '<option>GPS with AHRS</option></select></label><label><input type="checkbox"> declared noise sets the observer</label>';
      document.querySelector('#controls .note').before(f);
    });
    assertLayout(await page.evaluate(measureLayout), width);
    await page.evaluate(() => document.getElementById('probe-sensors').remove());
    if ([390, 1280, 1920].includes(width))
      await page.screenshot({ path: path.join(out, `layout-${width}.png`), fullPage: true });
  }
  // The measured layouts differ: one column of plots on the phone, four on the wide screen.
  await resizeTo(390);
  const phone = await page.evaluate(measureLayout);
  await resizeTo(1920);
  const wide = await page.evaluate(measureLayout);
  const columns = (m) => new Set(m.panels.map((p) => Math.round(p.panel.left))).size;
  assert.deepEqual([columns(phone), columns(wide)], [1, 4]);
  await resizeTo(VIEWPORT.width, VIEWPORT.height);
  assert.deepEqual(await page.evaluate(() => window.strato.plotPoints()), pointsBefore, 'resizing keeps the data');
  for (const w of [390, 1280, 1920]) assert.ok(fs.statSync(path.join(out, `layout-${w}.png`)).size > 20_000);
});

test('changing the disturbance scale in the controls changes the metrics', async () => {
  const base = { bnftsmc: cli('bnftsmc', 'continuous'), bsmc: cli('bsmc', 'continuous') };
  await page.fill('#dist-scale', '3');
  await page.dispatchEvent('#dist-scale', 'change');
  const m = await page.evaluate((p) => window.strato.runToEnd(p), { duration: 60, ...CONTINUOUS });
  for (const law of LAWS) {
    assert.equal(await page.evaluate((l) => window.strato.scenario(l).disturbance.scale, law), 3);
    assert.notEqual(m[law].iae_pos, base[law].iae_pos, law);
    assert.notEqual((await shownMetrics(law)).iae_pos, base[law].iae_pos, `${law}: the table follows`);
  }
  await page.fill('#dist-scale', '1');
  await page.dispatchEvent('#dist-scale', 'change');
});

test("a refused value is shown with core's message and the run goes on", async () => {
  await page.fill('#k2', '2.5');
  await page.dispatchEvent('#k2', 'change');
  const msg = await page.textContent('#error');
  assert.match(msg, /k2 = 2\.5: allowed 1 < k2 < 2/);
  await page.fill('#k2', '1.0885');
  await page.dispatchEvent('#k2', 'change');
  assert.equal((await page.textContent('#error')).trim(), '');
  const m = await page.evaluate((p) => window.strato.runToEnd(p), { duration: 60, ...CONTINUOUS });
  assert.deepEqual(m.bnftsmc, cli('bnftsmc', 'continuous'), 'back to the paper run');
  // The observer's bandwidth: 0, -1 and an empty field (NaN) are refused with the key named.
  for (const [typed, shown] of [
    ['0', '0'],
    ['-1', '-1'],
    ['', 'NaN'],
  ]) {
    await page.fill('#omega-o', typed);
    await page.dispatchEvent('#omega-o', 'change');
    const refused = await page.textContent('#error');
    // A number reaches core's range check; an empty field (NaN) is refused before JSON drops it.
    const want =
      shown === 'NaN'
        ? 'invalid controller.omega_o = NaN: allowed a finite number'
        : `invalid controller.omega_o[1] = ${shown}: allowed omega_o > 0 rad/s`;
    assert.ok(refused.includes(want), `${refused} should include ${want}`);
  }
  await page.fill('#omega-o', '20');
  await page.dispatchEvent('#omega-o', 'change');
  assert.equal((await page.textContent('#error')).trim(), '');
});

test("the paper's ESO sampled at 200 Hz: the page reproduces the CLI and shows core's advice", async () => {
  // From here on the controls decide everything but the duration.
  await page.evaluate(() => window.strato.override({ duration: 60 }));
  await page.selectOption('#measurement', 'sampled');
  assert.equal(await page.isDisabled('#rate'), false, 'the rate control is enabled for sampled mode');
  await page.selectOption('#observer', 'eso');
  assert.equal(await page.isDisabled('#omega-o'), true, "omega_o is the discrete observer's");
  await page.selectOption('#rate', '200');
  assert.match(
    await page.textContent('#observer-note'),
    /^sample time 0\.005 s is too long for the paper's ESO gains: h\*l\*T = 2\.5 > 0\.1.*or use observer = discrete$/,
  );
  const m = await page.evaluate(() => window.strato.runToEnd({ duration: 60 }));
  for (const law of LAWS) {
    const scenario = await page.evaluate((l) => window.strato.scenario(l), law);
    assert.deepEqual([scenario.measurement, scenario.dt, scenario.controller.observer], ['sampled', 0.005, 'eso']);
    assert.deepEqual(m[law], cli(`${law}`, 'sampled-eso-200hz'), `${law} at 200 Hz, bit for bit`);
    assertClose(await shownMetrics(law), cli(law, 'sampled-eso-200hz'), `${law} 200 Hz`);
    assert.ok(m[law].iae_pos > cli(law, 'sampled-eso').iae_pos, `${law}: 200 Hz tracks worse than 1 kHz`);
  }
  await page.selectOption('#measurement', 'continuous');
  for (const id of ['#rate', '#observer', '#omega-o']) assert.equal(await page.isDisabled(id), true, id);
  assert.equal((await page.textContent('#observer-note')).trim(), '', 'continuous mode takes no samples: no advice');
  await page.selectOption('#measurement', 'sampled');
  await page.selectOption('#rate', '100');
  await page.selectOption('#observer', 'discrete');
});

test("switching to the paper's ESO at 100 Hz: the page shows the airship lost, and core's advice", async () => {
  assert.equal((await page.textContent('#observer-note')).trim(), '', 'the discrete observer at 100 Hz: no advice');
  await page.selectOption('#observer', 'eso');
  assert.match(await page.textContent('#observer-note'), /h\*l\*T = 5 > 0\.1.*or use observer = discrete$/);
  const m = await page.evaluate(() => window.strato.runToEnd());
  assert.match(await page.textContent('#status'), /t = 200\.00 \/ 200 s · finished/);
  assert.deepEqual(
    await page.evaluate(() => window.strato.errors()),
    { bnftsmc: null, bsmc: null },
    'lost, not diverged',
  );
  for (const law of LAWS) {
    assert.deepEqual(m[law], cli(law, 'eso-100hz-200s'), `${law}: bit for bit`);
    // Measured: 17.8 m (BNFTSMC) and 15.1 m (BSMC) at 200 s, after peaks of 48 m and 15 m.
    assert.ok(positionError(m[law]) > 10, `${law}: final |zeta_e| = ${positionError(m[law])} m`);
    assert.equal(await verdict(law), 'lost');
    assert.match(
      await page.textContent(`#m-${law}-verdict`),
      /^airship lost: \|e_ζ\| reached \d+(\.\d+)? m after 60 s/,
    );
  }
  await page.screenshot({ path: path.join(out, 'demo-eso-100hz.png'), fullPage: true });
  await page.selectOption('#observer', 'discrete');
  assert.equal((await page.textContent('#observer-note')).trim(), '');
});

/** The RMS errors the page shows for a law (core's, over the second half), parsed. */
const shownRms = async (law) =>
  Object.fromEntries(
    await Promise.all(['rms_pos', 'rms_att'].map(async (k) => [k, Number(await page.textContent(`#m-${law}-${k}`))])),
  );
/** The range of a group's pole rates as the sensor note prints it, from the CLI's report. */
const rateRange = (report, channels) => {
  const r = channels.flatMap((i) => report.channels[i].rates);
  const [lo, hi] = [Math.min(...r), Math.max(...r)].map((x) => x.toPrecision(2));
  return lo === hi ? `${lo} rad/s` : `${lo}–${hi} rad/s`;
};

test('GPS + AHRS at 100 Hz: the airship is lost with the default gains and held once the noise is declared', async () => {
  // The controls as the tests before left them: 200 s, sampled at 100 Hz, the discrete observer.
  assert.equal(await page.inputValue('#sensor'), 'none');
  assert.equal(await page.isDisabled('#declared-noise'), true, 'no sensor: no noise to declare');
  assert.equal((await page.textContent('#sensor-note')).trim(), '');
  const p = PARAMS.measurement_noise;
  assert.equal(
    await page.getAttribute('label:has(#declared-noise)', 'title'),
    `${p.description}; allowed ${p.allowed}`,
  );
  assert.match(await page.textContent('label:has(#declared-noise)'), /measurement_noise/);
  await page.selectOption('#sensor', 'gps');
  assert.equal(await page.isDisabled('#declared-noise'), false);
  assert.equal(await page.isChecked('#declared-noise'), false, 'off by default: the paper gains');
  const note = await page.textContent('#sensor-note');
  assert.ok(
    note.includes("y noise std (core's sensor classes): x, y, z 2.5 m; φ, θ, ψ 0.0035, 0.0035, 0.017 rad."),
    note,
  );
  assert.ok(note.includes("Not declared: the observer's poles stay at ω_o (20 rad/s)."), note);
  const rms = {};
  const off = await page.evaluate(() => window.strato.runToEnd());
  for (const law of LAWS) {
    const scenario = await page.evaluate((l) => window.strato.scenario(l), law);
    assert.deepEqual([scenario.sensors.position, scenario.sensors.attitude], ['gps', 'ahrs']);
    assert.deepEqual(scenario.controller.measurement_noise, [0, 0, 0, 0, 0, 0]);
    assert.deepEqual(off[law], cli(law, 'gps'), `${law}: bit for bit`);
    rms[`${law} default`] = await shownRms(law);
    assert.equal(rms[`${law} default`].rms_pos, Number(cli(law, 'gps').rms_pos.toPrecision(10)));
    // Measured: RMS |zeta_e| 346 m (BNFTSMC) and 11 m (BSMC) over the second half.
    assert.ok(off[law].rms_pos > 5, `${law}: RMS ${off[law].rms_pos} m`);
    assert.equal(await verdict(law), 'lost', law);
  }

  await page.check('#declared-noise');
  const declaredNote = await page.textContent('#sensor-note');
  const report = cliObserver('bsmc', 'gps-declared');
  const poles = `poles at ${rateRange(report, [0, 1, 2])} (position) and ${rateRange(report, [3, 4, 5])} (attitude)`;
  assert.ok(
    declaredNote.includes(`Declared: the observer's gains are core's steady-state Kalman gains, ${poles}.`),
    declaredNote,
  );
  const on = await page.evaluate(() => window.strato.runToEnd());
  for (const law of LAWS) {
    const scenario = await page.evaluate((l) => window.strato.scenario(l), law);
    assert.deepEqual(scenario.controller.measurement_noise, [2.5, 2.5, 2.5, 0.0035, 0.0035, 0.017], "core's figures");
    assert.deepEqual(on[law], cli(law, 'gps-declared'), `${law}: bit for bit`);
    rms[`${law} declared`] = await shownRms(law);
  }
  // BSMC is held: measured 0.51 m RMS, within 1 m since 171 s. BNFTSMC forms its error e1 from
  // the noisy y and its law amplifies that noise (docs/control.md): 11 m RMS, still lost.
  assert.ok(on.bsmc.rms_pos < 1 && on.bsmc.rms_att < 5e-3, `BSMC: ${on.bsmc.rms_pos} m, ${on.bsmc.rms_att} rad`);
  assert.equal(await verdict('bsmc'), 'tracking');
  assert.ok(on.bnftsmc.rms_pos > 5, `BNFTSMC: ${on.bnftsmc.rms_pos} m`);
  assert.equal(await verdict('bnftsmc'), 'lost');
  await page.screenshot({ path: path.join(out, 'demo-gps-declared.png'), fullPage: true });

  // The error from the observer's estimate (core's controller.error_source) holds BNFTSMC too.
  await page.selectOption('#error-source', 'estimate');
  const estimate = await page.evaluate(() => window.strato.runToEnd());
  for (const law of LAWS) {
    assert.deepEqual(estimate[law], cli(law, 'gps-declared-estimate'), `${law}: bit for bit`);
    rms[`${law} declared, estimate`] = await shownRms(law);
    // Measured: 0.42 m (BNFTSMC) and 0.49 m (BSMC) RMS.
    assert.ok(estimate[law].rms_pos < 1, `${law}: RMS ${estimate[law].rms_pos} m`);
    assert.equal(await verdict(law), 'tracking', law);
  }
  console.log('GPS + AHRS, 100 Hz, RMS over t >= 100 s as the page shows it:', JSON.stringify(rms));
  await page.selectOption('#error-source', 'measurement');
  await page.uncheck('#declared-noise');
  await page.selectOption('#sensor', 'none');
  assert.equal((await page.textContent('#sensor-note')).trim(), '');
  assert.equal(await page.isDisabled('#declared-noise'), true);
});

test("BNFTSMC at 5 Hz diverges: the page stops it with core's reason, BSMC goes on, no NaN is plotted", async () => {
  await page.selectOption('#rate', '5');
  assert.match(await page.textContent('#observer-note'), /^sample time 0\.2 s is longer than 0\.1 s/);
  const m = await page.evaluate(() => window.strato.runToEnd());
  const errors = await page.evaluate(() => window.strato.errors());
  assert.match(errors.bnftsmc ?? '', /^diverged: /);
  assert.equal(errors.bsmc, null, 'BSMC holds at 5 Hz');
  assert.equal(await verdict('bnftsmc'), 'stopped');
  const shown = await page.textContent('#error');
  assert.ok(shown.startsWith('BNFTSMC stopped at t = ') && shown.includes(errors.bnftsmc), shown);
  assert.match(await page.textContent('#status'), /· stopped/);
  // The CLI stops at the same sample with the same reason.
  const cliErr = fs.readFileSync(path.join(out, 'cli-bnftsmc-5hz.stderr'), 'utf8');
  assert.ok(cliErr.includes(errors.bnftsmc.replace(/^diverged: /, '')), `CLI: ${cliErr} / page: ${errors.bnftsmc}`);
  const t = (await page.textContent('#error')).match(/t = ([\d.]+) s/)[1];
  assert.ok(cliErr.includes(`t = ${Number(t).toFixed(3)} s`), `${cliErr} vs t = ${t}`);
  // The plots hold the samples up to the refusal, every one finite.
  await page.selectOption('#law', 'bnftsmc');
  const points = await page.evaluate(() => window.strato.plotPoints());
  assert.ok(points['pos-err'] > 0, 'the samples before the refusal are plotted');
  assert.equal(await page.evaluate(() => window.strato.plotNonFinite()), 0, 'no NaN or infinity on any panel');
  assert.ok(Number.isFinite(m.bnftsmc.iae_pos), 'the metrics up to the refusal');
  await page.screenshot({ path: path.join(out, 'demo-5hz-diverged.png'), fullPage: true });
  await page.selectOption('#rate', '100');
});

test("a 10 m/s wind from the controls: the page keeps running, the arrow and the readout show it, the run is the CLI's", async () => {
  // The controls' labels, tooltips and initial values are core's wind table's (speed, direction
  // of the mean wind; the turbulence switch sets turbulence_probability).
  const defaults = new wasm.Simulation();
  for (const [id, key] of [
    ['#wind-speed', 'speed'],
    ['#wind-direction', 'direction'],
  ]) {
    const p = PARAMS[key];
    assert.equal(p.section, 'wind');
    assert.equal(await page.getAttribute(`label:has(${id})`, 'title'), `${p.description}; allowed ${p.allowed}`, key);
    assert.equal((await page.textContent(`label:has(${id})`)).trim(), `wind ${key} [${p.units[0]}]`);
    assert.equal(Number(await page.inputValue(id)), defaults.parameter(key), `${key}: core's default`);
  }
  defaults.free();
  const t = PARAMS.turbulence_probability;
  assert.equal(await page.getAttribute('label:has(#turbulence)', 'title'), `${t.description}; allowed ${t.allowed}`);
  assert.match(await page.textContent('label:has(#turbulence)'), /turbulence \(turbulence_probability = 0\.0001\)/);
  assert.equal(await page.isChecked('#turbulence'), false, 'still air by default');

  // The tests before left overrides and a finished run: back to the controls alone, playing at 100x.
  await page.evaluate(() => window.strato.override({}));
  await page.selectOption('#speed', '100');
  if ((await page.textContent('#play')).trim() === 'Play') await page.click('#play');
  await page.waitForFunction(() => /still air/.test(document.getElementById('wind-readout').textContent), null, {
    timeout: 60_000,
  });
  assert.equal((await page.evaluate(() => window.strato.windArrow())).visible, false, 'no arrow in still air');

  // 10 m/s blowing north, set as a visitor does, while the page runs.
  await page.fill('#wind-speed', '10');
  await page.dispatchEvent('#wind-speed', 'change');
  assert.equal((await page.textContent('#error')).trim(), '', 'core accepts it');
  for (const law of LAWS) {
    assert.deepEqual(await page.evaluate((l) => window.strato.scenario(l).wind.mean, law), [10, 0, 0], law);
  }
  await page.waitForFunction(() => window.statusSeen.at(-1)?.running && window.statusSeen.at(-1).t > 2, null, {
    timeout: 60_000,
  });
  const readout = await page.textContent('#wind-readout');
  assert.match(readout, /wind at the airship 10\.00 m\/s to 0° from north \(N 10\.00, E 0\.00, D 0\.00 m\/s\)/);
  const airspeed = Number(/airspeed ([\d.]+) m\/s/.exec(readout)[1]);
  assert.ok(airspeed > 0, readout);
  const arrow = await page.evaluate(() => window.strato.windArrow());
  assert.equal(arrow.visible, true, 'the 3-D view shows the wind');
  assert.equal(arrow.speed, 10);
  assert.deepEqual(arrow.direction, [1, 0, 0], 'pointing north, where the air moves to');
  assert.ok(
    Math.abs(arrow.length - 0.25 * arrow.span) < 1e-9 * arrow.span,
    `length ${arrow.length} of span ${arrow.span}`,
  );
  assert.ok((await page.evaluate(() => window.strato.plotPoints())).air > 10, 'the wind and airspeed panel fills');
  await page.screenshot({ path: path.join(out, 'demo-wind-10.png'), fullPage: true });

  // The whole run equals the CLI's in that wind (60 s), and turbulence changes it as the CLI's.
  const m = await page.evaluate(() => window.strato.runToEnd({ duration: 60 }));
  for (const law of LAWS) assert.deepEqual(m[law], cli(law, 'wind-10'), `${law} in a 10 m/s wind: bit for bit`);
  await page.check('#turbulence');
  assert.match(
    await page.textContent('#wind-note'),
    /Turbulence: Dryden, σ = 1\.4\d m\/s per component \(core, at 20000 m\)\./,
  );
  const turbulent = await page.evaluate(() => window.strato.runToEnd({ duration: 60 }));
  for (const law of LAWS) assert.deepEqual(turbulent[law], cli(law, 'wind-10-turbulent'), `${law} in turbulence`);
  const gusty = await page.evaluate(() => window.strato.windArrow());
  assert.ok(gusty.visible && gusty.speed !== 10, `the arrow follows the turbulent wind: ${gusty.speed} m/s`);

  // Turbulence in still air has no airspeed to be crossed at: core's message, the run goes on.
  await page.fill('#wind-speed', '0');
  await page.dispatchEvent('#wind-speed', 'change');
  assert.match(await page.textContent('#error'), /invalid wind\.turbulence_airspeed = 0: allowed > 0 m\/s/);
  await page.uncheck('#turbulence');
  assert.equal((await page.textContent('#error')).trim(), '');
  assert.equal(await page.evaluate(() => window.strato.scenario('bnftsmc').wind), undefined, 'still air again');
  await page.evaluate(() => window.strato.override({}));
  assert.equal((await page.evaluate(() => window.strato.windArrow())).visible, false);
});

test('play, pause and reset drive the live run', async () => {
  await page.selectOption('#speed', '10');
  await page.click('#reset');
  assert.match(await page.textContent('#status'), /t = 0\.00 \/ 200 s · paused/);
  await page.click('#play');
  await page.waitForFunction(() => /running/.test(document.querySelector('#status').textContent));
  await page.waitForFunction(() => window.strato.plotPoints()['pos-err'] > 10, null, { timeout: 20_000 });
  await page.click('#play'); // now "Pause"
  await new Promise((r) => setTimeout(r, 200)); // requests already sent come back
  const t1 = await page.evaluate(() => window.strato.metrics().bnftsmc.iae_pos);
  await new Promise((r) => setTimeout(r, 400));
  const t2 = await page.evaluate(() => window.strato.metrics().bnftsmc.iae_pos);
  assert.ok(t1 > 0, 'the run advanced');
  assert.equal(t2, t1, 'paused: nothing advances');
  assert.match(await page.textContent('#status'), /paused/);
  await page.click('#reset');
  assert.equal(await page.evaluate(() => window.strato.plotPoints()['pos-err']), 0, 'reset clears the plots');
});

test('no console errors and no error events over the whole session', async () => {
  assert.deepEqual(problems, []);
  assert.deepEqual(await page.evaluate(() => window.__errorEvents), []);
});
