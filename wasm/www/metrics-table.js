// The live metrics table: IAE/ITAE/ISE of both laws side by side like the paper's Table 2, plus
// settling time and final error. Values are printed to 10 significant digits so that the page
// shows the same numbers as `strato simulate --json` (the browser test compares them).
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
];

export function formatValue(v) {
  return v === null || v === undefined ? '—' : Number(v).toPrecision(10);
}

export class MetricsTable {
  constructor(table, laws) {
    this.laws = laws;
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
  }

  /** metrics: { law: Metrics object }. */
  update(metrics) {
    for (const law of this.laws) {
      const m = metrics[law];
      if (!m) continue;
      const e = m.final_error;
      const values = { ...m, final_pos: Math.hypot(e[0], e[1], e[2]) };
      for (const [key] of ROWS) this.cells[`${law}.${key}`].textContent = formatValue(values[key]);
    }
  }
}
