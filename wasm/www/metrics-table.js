// The live metrics table: IAE/ITAE/ISE of both laws side by side like the paper's Table 2, plus
// settling time, final error and the RMS errors over the second half. Values are printed to 10
// significant digits so that the page shows the same numbers as `strato simulate --json` (the
// browser test compares them).
// The last row says in words what the numbers mean: tracking, approaching, not tracking, lost,
// or stopped by core (a refused step, e.g. a diverged run).
export const ROWS = [
  ['iae_pos', 'IAE position [m s]'],
  ['iae_att', 'IAE attitude [rad s]'],
  ['itae_pos', 'ITAE position [m s²]'],
  ['itae_att', 'ITAE attitude [rad s²]'],
  ['ise_force', 'ISE force [N² s]'],
  ['ise_torque', 'ISE torque [N² m² s]'],
  ['settle_1m', 'settles within 1 m [s]'],
  ['settle_0p1m', 'settles within 0.1 m [s]'],
  ['final_pos', 'final |e_ζ| [m]'],
  // With sensor noise the final error is one noisy sample: core's RMS over the second half says more.
  ['rms_pos', 'RMS |e_ζ|, 2nd half [m]'],
  ['rms_att', 'RMS |e_γ|, 2nd half [rad]'],
];

// The paper scenario starts 69 m off the helix; the runs that track it (both laws: continuous,
// the paper's ESO at 5 kHz, the discrete observer at 100 Hz and 10 Hz) are inside 1 m by 44 s
// (measured). So from 60 s on, a run outside 1 m does not track, and one that has been more than
// 10 m off (the paper's ESO at 100 Hz: 15-48 m; at 1 kHz it stays biased at 1.45 m) has lost
// the airship.
export const SETTLED_BY_S = 60;
const BAND_M = 1;
const LOST_M = 10;

/** The verdict of one law from core's metrics so far and its run: { time, error, worst } with
 *  worst the largest |e_ζ| of the plotted samples from SETTLED_BY_S on. */
export function verdict(m, run) {
  if (run.error) return { state: 'stopped', text: 'stopped by core (see the message above)' };
  if (!m) return { state: 'none', text: '—' };
  const pos = m.final_position_error;
  const now = `|e_ζ| = ${pos.toPrecision(3)} m`;
  if (run.worst > LOST_M)
    return {
      state: 'lost',
      text: `airship lost: |e_ζ| reached ${run.worst.toPrecision(3)} m after ${SETTLED_BY_S} s, now ${pos.toPrecision(3)} m`,
    };
  if (pos < BAND_M && m.settle_1m !== null)
    return { state: 'tracking', text: `tracking: within 1 m since t = ${m.settle_1m.toFixed(1)} s` };
  if (run.time < SETTLED_BY_S) return { state: 'approaching', text: `approaching: ${now}` };
  return { state: 'off', text: `not tracking: ${now}, outside 1 m after ${SETTLED_BY_S} s` };
}

export function formatValue(v) {
  return v === null || v === undefined ? '—' : Number(v).toPrecision(10);
}

export class MetricsTable {
  constructor(table, laws) {
    this.laws = laws;
    const head = table.tHead.rows[0];
    for (const law of laws) head.appendChild(document.createElement('th')).textContent = law.toUpperCase();
    const body = table.tBodies[0];
    this.cells = {};
    for (const [key, label] of ROWS) {
      const tr = body.insertRow();
      tr.insertCell().textContent = label;
      for (const law of laws) {
        const td = tr.insertCell();
        td.id = `m-${law}-${key}`;
        td.textContent = '—';
        this.cells[`${law}.${key}`] = td;
      }
    }
    const tr = body.insertRow();
    tr.insertCell().textContent = 'verdict';
    for (const law of laws) {
      const td = tr.insertCell();
      td.id = `m-${law}-verdict`;
      td.className = 'verdict';
      td.textContent = '—';
      this.cells[`${law}.verdict`] = td;
    }
  }

  /** metrics: { law: Metrics object }; runs: { law: { time, error, worst } } (see verdict). */
  update(metrics, runs = {}) {
    for (const law of this.laws) {
      const m = metrics[law];
      const v = verdict(m, runs[law] ?? { time: 0, error: null, worst: 0 });
      const cell = this.cells[`${law}.verdict`];
      cell.textContent = v.text;
      cell.dataset.state = v.state;
      if (!m) continue;
      const values = { ...m, final_pos: m.final_position_error };
      for (const [key] of ROWS) this.cells[`${law}.${key}`].textContent = formatValue(values[key]);
    }
  }
}
