// The time-series panels (uPlot): tracking errors, applied forces and torques against their dashed
// saturation limits, observer error, the lumped disturbance with its ESO estimate, and the wind at
// the airship with its airspeed.
import uPlot from './vendor/uplot/uPlot.esm.js';

const C = ['#1f6feb', '#2da44e', '#cf222e'];
const line = (col, label, stroke, dash) => ({ col, label, stroke, dash });
const limit = (which, group, label) => ({ limit: which, group, label, stroke: '#555', dash: [6, 4] });

/** Every panel: title, y unit and its series (a column, or a saturation limit of a channel group). */
export const PANELS = [
  {
    id: 'pos-err',
    title: 'Position error e_ζ',
    unit: 'm',
    series: [line('e_x', 'x', C[0]), line('e_y', 'y', C[1]), line('e_z', 'z', C[2])],
  },
  {
    id: 'att-err',
    title: 'Attitude error e_γ',
    unit: 'rad',
    series: [line('e_phi', 'φ', C[0]), line('e_theta', 'θ', C[1]), line('e_psi', 'ψ', C[2])],
  },
  {
    id: 'forces',
    title: 'Forces sat(u)',
    unit: 'N',
    series: [
      line('u_Fx', 'Fx', C[0]),
      line('u_Fy', 'Fy', C[1]),
      line('u_Fz', 'Fz', C[2]),
      limit('u_max', 0, 'u_max'),
      limit('u_min', 0, 'u_min'),
    ],
  },
  {
    id: 'torques',
    title: 'Torques sat(u)',
    unit: 'N m',
    series: [
      line('u_Mx', 'Mx', C[0]),
      line('u_My', 'My', C[1]),
      line('u_Mz', 'Mz', C[2]),
      limit('u_max', 3, 'u_max'),
      limit('u_min', 3, 'u_min'),
    ],
  },
  {
    id: 'obs-lin',
    title: 'Observer error x2 − x̂2 (position rates)',
    unit: 'm/s',
    series: [line('esterr_dx', 'ẋ', C[0]), line('esterr_dy', 'ẏ', C[1]), line('esterr_dz', 'ż', C[2])],
  },
  {
    id: 'obs-ang',
    title: 'Observer error x2 − x̂2 (attitude rates)',
    unit: 'rad/s',
    series: [line('esterr_dphi', 'φ̇', C[0]), line('esterr_dtheta', 'θ̇', C[1]), line('esterr_dpsi', 'ψ̇', C[2])],
  },
  {
    id: 'dist-lin',
    title: 'Disturbance D (solid) and estimate D̂ (dashed), translation',
    unit: 'm/s²',
    series: [
      line('D_x', 'D x', C[0]),
      line('D_y', 'D y', C[1]),
      line('D_z', 'D z', C[2]),
      line('Dhat_x', 'D̂ x', C[0], [4, 3]),
      line('Dhat_y', 'D̂ y', C[1], [4, 3]),
      line('Dhat_z', 'D̂ z', C[2], [4, 3]),
    ],
  },
  {
    id: 'dist-ang',
    title: 'Disturbance D (solid) and estimate D̂ (dashed), rotation',
    unit: 'rad/s²',
    series: [
      line('D_phi', 'D φ', C[0]),
      line('D_theta', 'D θ', C[1]),
      line('D_psi', 'D ψ', C[2]),
      line('Dhat_phi', 'D̂ φ', C[0], [4, 3]),
      line('Dhat_theta', 'D̂ θ', C[1], [4, 3]),
      line('Dhat_psi', 'D̂ ψ', C[2], [4, 3]),
    ],
  },
  {
    id: 'air',
    title: 'Wind at the airship (N, E, D) and airspeed |v_r|',
    unit: 'm/s',
    series: [
      line('wind_north', 'wind N', C[0]),
      line('wind_east', 'wind E', C[1]),
      line('wind_down', 'wind D', C[2]),
      line('airspeed', 'airspeed', '#555'),
    ],
  },
];

/** The columns a Trace must keep for these panels. */
export const PLOTTED_COLUMNS = [
  't',
  ...new Set(PANELS.flatMap((p) => p.series.filter((s) => s.col).map((s) => s.col))),
];

const HEIGHT = 220; // px of each panel's plotting area (the width is the panel's)

export class TimeSeriesPlots {
  constructor(container) {
    this.container = container;
    this.plots = PANELS.map((panel) => {
      const div = document.createElement('div');
      div.className = 'panel';
      div.id = `plot-${panel.id}`;
      container.appendChild(div);
      const opts = {
        title: `${panel.title} [${panel.unit}]`,
        width: div.clientWidth || 400,
        height: HEIGHT,
        scales: { x: { time: false } },
        axes: [{ label: 't [s]' }, { size: 70 }],
        series: [
          { label: 't' },
          ...panel.series.map((s) => ({
            label: s.label,
            stroke: s.stroke,
            width: 1,
            dash: s.dash,
            points: { show: false },
          })),
        ],
      };
      return { panel, div, plot: new uPlot(opts, [[], ...panel.series.map(() => [])], div) };
    });
    // Each plot is as wide as its panel, which the page's grid sizes. Resized on the next frame,
    // not inside the observer: a resize changes the panel's height (the legend re-wraps), which
    // inside the callback would be a ResizeObserver loop.
    const byDiv = new Map(this.plots.map((p) => [p.div, p.plot]));
    this.pending = new Map();
    this.observer = new ResizeObserver((entries) => {
      for (const e of entries) this.pending.set(byDiv.get(e.target), Math.floor(e.contentRect.width));
      requestAnimationFrame(() => this.applyPendingSizes());
    });
    for (const { div } of this.plots) this.observer.observe(div);
  }

  applyPendingSizes() {
    for (const [plot, width] of this.pending)
      if (width > 0 && width !== plot.width) plot.setSize({ width, height: HEIGHT });
    this.pending.clear();
  }

  /** Redraws every panel from a Trace; limits = { u_max: [6], u_min: [6] } of the scenario. */
  update(trace, limits) {
    const t = trace.view('t');
    for (const { panel, plot } of this.plots) {
      const ys = panel.series.map((s) => (s.col ? trace.view(s.col) : groupLimit(limits, s.limit, s.group, t.length)));
      plot.setData([t, ...ys]);
    }
  }

  /** The last value of each panel's first series (the test checks the shown law switches). */
  lastValues() {
    return Object.fromEntries(
      this.plots.map(({ panel, plot }) => [panel.id, plot.data[1][plot.data[1].length - 1] ?? null]),
    );
  }

  /** Non-finite values in the panels' data (a refused step must never put a NaN on a plot). */
  nonFiniteCount() {
    let n = 0;
    for (const { plot } of this.plots)
      for (const series of plot.data) for (const v of series) if (!Number.isFinite(v)) n++;
    return n;
  }

  /** Points in each panel's data (the test checks every panel got data). */
  pointCounts() {
    return Object.fromEntries(this.plots.map(({ panel, plot }) => [panel.id, plot.data[0].length]));
  }
}

// One dashed line per limit and channel group (forces 0-2, torques 3-5): the loosest channel.
function groupLimit(limits, which, group, n) {
  const ch = limits[which].slice(group, group + 3);
  const v = which === 'u_max' ? Math.max(...ch) : Math.min(...ch);
  return new Float64Array(n).fill(v);
}
