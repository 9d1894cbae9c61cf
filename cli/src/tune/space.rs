//! The search space of a tune: which controller parameters move, per channel group (position
//! x, y, z and attitude phi, theta, psi), and how a candidate's internal coordinates z map to
//! values. Positive scales move in log space: value = start * exp(z), so one internal unit is a
//! factor e and the channels of a group keep their ratios. The exponent k2 moves linearly:
//! value = start + 0.25 z, within 1.01 <= k2 <= 1.99 (core: 1 < k2 < 2); k1 moves as its margin over k2 (core requires
//! k1 >= k2), in log space: k1 = k2 + (k1_0 - k2_0) exp(z). Internal boxes keep log coordinates
//! within a factor 1000 of the start; whatever else core's parameter table refuses (h <= l,
//! a3 >= a1 a2, a k2 above an untuned k1) is refused by core's validation and penalized.
use strato_core::schema::{self, Kind, Parameter};
use strato_core::{ControllerConfig, Law};

/// One internal coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Dim {
    /// `r1.position`, `k2`, ...
    pub name: String,
    /// Core's parameter key.
    pub key: &'static str,
    /// Channels this coordinate sets (0..6), or \[0\] for a scalar.
    pub channels: Vec<usize>,
    /// Start values per channel.
    pub start: Vec<f64>,
    /// Log (positive scale) or linear.
    pub log: bool,
    /// Internal box.
    pub lo: f64,
    /// Internal box.
    pub hi: f64,
}

/// Internal units of a linear coordinate.
const LINEAR_STEP: f64 = 0.25;
/// ln(1000): log coordinates stay within a factor 1000 of the start.
const LOG_BOX: f64 = 6.907_755_278_982_137;

/// Groups of a six-channel parameter.
const GROUPS: [(&str, [usize; 3]); 2] = [("position", [0, 1, 2]), ("attitude", [3, 4, 5])];

/// Real parameters a tune may move (codes, limits, initial states and the RK4 step are not gains).
const TUNABLE: [&str; 17] = [
    "omega_o",
    "measurement_noise",
    "disturbance_rate",
    "l",
    "h",
    "a1",
    "a2",
    "a3",
    "k2",
    "k1",
    "r1",
    "r2",
    "c1",
    "c2",
    "rho_s",
    "eta",
    "boundary_layer",
];

/// The gains each law uses (docs/control.md): BNFTSMC's surface, reaching law and auxiliary
/// system; BSMC's c1, rho_s, eta.
pub fn law_gains(law: Law) -> &'static [&'static str] {
    match law {
        Law::Bnftsmc => &["r1", "r2", "k1", "k2", "c1", "c2", "rho_s", "eta"],
        Law::Bsmc => &["c1", "rho_s", "eta"],
    }
}

fn linear_box(key: &str) -> Option<(f64, f64)> {
    match key {
        // Core allows 1 < k2 < 2: the clamp stays inside, so the box edge itself runs.
        "k2" => Some((1.01, 1.99)),
        _ => None,
    }
}

fn entry(key: &str) -> Option<&'static Parameter<ControllerConfig>> {
    schema::find(&schema::CONTROLLER, key)
}

fn unknown(name: &str) -> String {
    format!(
        "unknown --params name `{name}`: allowed {} (a six-channel one alone or as NAME.position / NAME.attitude)",
        TUNABLE.join(", ")
    )
}

/// The coordinate(s) of one `--params` name, from the start configuration.
fn dims_of(name: &str, start: &ControllerConfig) -> Result<Vec<Dim>, String> {
    let (key, group) = match name.split_once('.') {
        Some((k, g)) => (k, Some(g)),
        None => (name, None),
    };
    let p = match entry(key) {
        Some(p) if TUNABLE.contains(&key) && matches!(p.kind, Kind::Real) => p,
        Some(_) => {
            return Err(format!(
                "--params name `{name}`: core's `{key}` is not a tunable gain; allowed {}",
                TUNABLE.join(", ")
            ))
        }
        None => return Err(unknown(name)),
    };
    let groups: Vec<(String, Vec<usize>)> = match (p.channels, group) {
        (1, None) => vec![(key.to_string(), vec![0])],
        (1, Some(_)) => return Err(format!("--params name `{name}`: `{key}` has one channel (give `{key}`)")),
        (_, None) => GROUPS.iter().map(|(g, c)| (format!("{key}.{g}"), c.to_vec())).collect(),
        (_, Some(g)) => match GROUPS.iter().find(|(n, _)| *n == g) {
            Some((n, c)) => vec![(format!("{key}.{n}"), c.to_vec())],
            None => return Err(unknown(name)),
        },
    };
    groups
        .into_iter()
        .map(|(name, channels)| {
            let mut start_v: Vec<f64> = channels.iter().map(|&i| (p.get)(start, i)).collect();
            if key == "k1" {
                // k1's coordinate is its margin over k2.
                start_v[0] -= start.k2;
            }
            let (log, lo, hi) = match linear_box(key) {
                Some((a, b)) => (false, (a - start_v[0]) / LINEAR_STEP, (b - start_v[0]) / LINEAR_STEP),
                None => (true, -LOG_BOX, LOG_BOX),
            };
            if log && start_v.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
                return Err(format!(
                    "--params `{name}` moves in log space and needs a start value > 0 in the campaign's \
                     [scenario.controller] (it is {start_v:?})"
                ));
            }
            if !log && (lo > 0.0 || hi < 0.0) {
                return Err(format!("--params `{name}`: start {} is outside [{}, {}]", start_v[0], lo, hi));
            }
            Ok(Dim { name, key: p.key, channels, start: start_v, log, lo, hi })
        })
        .collect()
}

/// The space of a tune.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// Coordinates in order.
    pub dims: Vec<Dim>,
}

impl Space {
    /// From `--params` (comma-separated names) or the default of the law: its gains, and the
    /// discrete observer's omega_o per group, or disturbance_rate for a group whose measurement
    /// noise is declared (the Kalman gains then ignore omega_o). `discrete` says whether any case
    /// runs the discrete observer (the paper's ESO has neither).
    pub fn new(params: Option<&str>, law: Law, start: &ControllerConfig, discrete: bool) -> Result<Self, String> {
        let mut names: Vec<String> = match params {
            Some(list) => list.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect(),
            None => {
                let mut v: Vec<String> = law_gains(law).iter().map(|s| s.to_string()).collect();
                if start.switching != strato_core::Switching::Sign {
                    v.push("boundary_layer".into());
                }
                if discrete {
                    for (g, ch) in GROUPS {
                        let declared = ch.iter().any(|&i| start.measurement_noise[i] > 0.0);
                        v.push(format!("{}.{g}", if declared { "disturbance_rate" } else { "omega_o" }));
                    }
                }
                v
            }
        };
        if names.is_empty() {
            return Err("--params: no names given".into());
        }
        let mut dims: Vec<Dim> = Vec::new();
        for n in names.drain(..) {
            for d in dims_of(&n, start)? {
                if dims.iter().any(|e| e.name == d.name) {
                    return Err(format!("--params: `{}` given twice", d.name));
                }
                dims.push(d);
            }
        }
        Ok(Self { dims })
    }

    /// The names, comma-separated.
    pub fn names(&self) -> Vec<String> {
        self.dims.iter().map(|d| d.name.clone()).collect()
    }

    /// z clamped to the boxes, and the squared distance it was moved.
    pub fn clamp(&self, z: &[f64]) -> (Vec<f64>, f64) {
        let mut excess = 0.0;
        let c = self
            .dims
            .iter()
            .zip(z)
            .map(|(d, &v)| {
                let c = v.clamp(d.lo, d.hi);
                excess += (v - c) * (v - c);
                c
            })
            .collect();
        (c, excess)
    }

    /// The value of channel k of dimension d at internal coordinate v (k1: its margin over k2).
    fn value(d: &Dim, k: usize, v: f64) -> f64 {
        if d.log {
            d.start[k] * v.exp()
        } else {
            d.start[k] + LINEAR_STEP * v
        }
    }

    /// The controller of a (clamped) point: `base` with every coordinate's channels set. Not
    /// validated here: core's validation of the scenario judges it.
    pub fn apply(&self, z: &[f64], base: &ControllerConfig) -> ControllerConfig {
        let mut c = *base;
        let mut margin = None;
        for (d, &v) in self.dims.iter().zip(z) {
            if d.key == "k1" {
                margin = Some(Self::value(d, 0, v));
                continue;
            }
            let p = entry(d.key).expect("a known key");
            for (k, &ch) in d.channels.iter().enumerate() {
                (p.set)(&mut c, ch, Self::value(d, k, v));
            }
        }
        // After k2, whose value it builds on. An untuned k1 stays (a k2 above it is refused by core).
        if let Some(m) = margin {
            c.k1 = c.k2 + m;
        }
        c
    }

    /// One value per coordinate (its first channel), for tables and the CSV.
    pub fn values(&self, z: &[f64], base: &ControllerConfig) -> Vec<f64> {
        let c = self.apply(z, base);
        self.dims.iter().map(|d| (entry(d.key).expect("a known key").get)(&c, d.channels[0])).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_spaces_per_law_and_observer() {
        let c = ControllerConfig::default();
        let s = Space::new(None, Law::Bsmc, &c, true).unwrap();
        assert_eq!(
            s.names(),
            [
                "c1.position",
                "c1.attitude",
                "rho_s.position",
                "rho_s.attitude",
                "eta.position",
                "eta.attitude",
                "omega_o.position",
                "omega_o.attitude"
            ]
        );
        let mut declared = c;
        declared.measurement_noise = [2.5, 2.5, 2.5, 0.0, 0.0, 0.0];
        let s = Space::new(None, Law::Bnftsmc, &declared, true).unwrap();
        assert_eq!(s.dims.len(), 16);
        assert!(s.names().contains(&"disturbance_rate.position".to_string()));
        assert!(s.names().contains(&"omega_o.attitude".to_string()));
        assert_eq!(Space::new(None, Law::Bsmc, &c, false).unwrap().dims.len(), 6);
    }

    #[test]
    fn bad_names_are_refused_with_the_name() {
        let c = ControllerConfig::default();
        for (list, key) in
            [("r1,bogus", "`bogus`"), ("law", "`law`"), ("u_max", "`u_max`"), ("r1.middle", "`r1.middle`")]
        {
            let e = Space::new(Some(list), Law::Bnftsmc, &c, true).unwrap_err();
            assert!(e.contains(key), "{e}");
        }
        assert!(Space::new(Some("k2.position"), Law::Bnftsmc, &c, true).unwrap_err().contains("one channel"));
        assert!(Space::new(Some("r1,r1.position"), Law::Bnftsmc, &c, true).unwrap_err().contains("twice"));
    }

    #[test]
    fn log_coordinates_keep_channel_ratios_and_the_box_holds() {
        let c = ControllerConfig::default();
        let s = Space::new(Some("r1.attitude,k2,k1"), Law::Bnftsmc, &c, true).unwrap();
        let (z, excess) = s.clamp(&[1.0, 10.0, -1.0]);
        assert_eq!(z[1], s.dims[1].hi);
        assert!(excess > 0.0);
        let t = s.apply(&z, &c);
        assert!((t.r1[3] - 0.03 * 1f64.exp()).abs() < 1e-15 && t.r1[0] == c.r1[0]);
        assert_eq!(t.k2, 1.99);
        // k1 keeps its margin over k2 (scaled by e^-1): never below k2, whatever k2 does.
        assert!((t.k1 - (1.99 + (c.k1 - c.k2) * (-1f64).exp())).abs() < 1e-15);
        assert_eq!(s.values(&[0.0; 3], &c), vec![c.r1[3], c.k2, c.k1]);
    }
}
