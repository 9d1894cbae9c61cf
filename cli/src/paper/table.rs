//! The comparison table of `strato paper`: the paper's Table 2 beside our runs, and the extra
//! metrics of docs/scenario.md.
use strato_core::Metrics;

/// The paper's Table 2 (its own airship; docs/scenario.md): (metric, BSMC, BNFTSMC).
pub const PAPER_TABLE2: [(&str, f64, f64); 6] = [
    ("IAE zeta_e [m s]", 2.1518e3, 1.5368e3),
    ("IAE gamma_e [rad s]", 3.1345, 1.2536),
    ("ITAE zeta_e [m s^2]", 2.2756e4, 1.2484e4),
    ("ITAE gamma_e [rad s^2]", 63.948, 18.5927),
    ("ISE u_v [N^2 s]", 1.5467e11, 1.3042e11),
    ("ISE u_w [N^2 m^2 s]", 1.8409e13, 1.0087e13),
];

/// The six Table 2 values of a run, in the order of [`PAPER_TABLE2`].
pub fn table2(m: &Metrics) -> [f64; 6] {
    [m.iae_pos, m.iae_att, m.itae_pos, m.itae_att, m.ise_force, m.ise_torque]
}

/// The input metrics per group, (peak |u_v|, peak |u_w|, TV(u_v), TV(u_w)): the largest channel
/// peak and the summed channel variation of the forces and of the torques, for the table and
/// the campaign rows alike.
pub fn input_groups(m: &Metrics) -> [f64; 4] {
    let peak = |c: &[f64]| c.iter().cloned().fold(0.0, f64::max);
    let tv = |c: &[f64]| c.iter().sum::<f64>();
    [peak(&m.peak_u[..3]), peak(&m.peak_u[3..]), tv(&m.tv_u[..3]), tv(&m.tv_u[3..])]
}

fn settle(t: Option<f64>) -> String {
    t.map_or("never".into(), |t| format!("{t:.3}"))
}

/// Extra rows: (name, BSMC, BNFTSMC) as text.
pub fn extra_rows(bsmc: &Metrics, bnft: &Metrics) -> Vec<(String, String, String)> {
    let row = |name: &str, f: &dyn Fn(&Metrics) -> String| (name.to_string(), f(bsmc), f(bnft));
    vec![
        row("final |zeta_e| [m]", &|m| format!("{:.4e}", m.final_position_error())),
        row("final |gamma_e| [rad]", &|m| format!("{:.4e}", m.final_attitude_error())),
        row("|zeta_e| < 1 m after [s]", &|m| settle(m.settle_1m)),
        row("|zeta_e| < 0.1 m after [s]", &|m| settle(m.settle_0p1m)),
        row("peak |u_v| [N]", &|m| format!("{:.4e}", input_groups(m)[0])),
        row("peak |u_w| [N m]", &|m| format!("{:.4e}", input_groups(m)[1])),
        row("TV(u_v) per s [N/s]", &|m| format!("{:.4e}", input_groups(m)[2])),
        row("TV(u_w) per s [N m/s]", &|m| format!("{:.4e}", input_groups(m)[3])),
    ]
}

/// Plain-text table with the paper's numbers beside ours.
pub fn render(title: &str, bsmc: &Metrics, bnft: &Metrics, with_paper: bool) -> String {
    let mut s = format!("{title}\n");
    if with_paper {
        s += &format!("{:<28}{:>14}{:>14}{:>14}{:>14}\n", "metric", "paper BSMC", "paper BNFTSMC", "BSMC", "BNFTSMC");
    } else {
        s += &format!("{:<28}{:>14}{:>14}\n", "metric", "BSMC", "BNFTSMC");
    }
    let (a, b) = (table2(bsmc), table2(bnft));
    for (i, (name, pb, pn)) in PAPER_TABLE2.iter().enumerate() {
        if with_paper {
            s += &format!("{:<28}{:>14.4e}{:>14.4e}{:>14.4e}{:>14.4e}\n", name, pb, pn, a[i], b[i]);
        } else {
            s += &format!("{:<28}{:>14.4e}{:>14.4e}\n", name, a[i], b[i]);
        }
    }
    for (name, x, y) in extra_rows(bsmc, bnft) {
        if with_paper {
            s += &format!("{:<28}{:>14}{:>14}{:>14}{:>14}\n", name, "-", "-", x, y);
        } else {
            s += &format!("{:<28}{:>14}{:>14}\n", name, x, y);
        }
    }
    s
}
