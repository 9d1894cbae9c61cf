//! What the controller FMU logs at initialisation (fmu/README.md, "The observer's gains at
//! initialisation"): core's `observer_report` (the discrete observer's effective gains and
//! closed-loop poles per channel, docs/control.md) as one message per channel, or one line naming
//! the paper's ESO gains. Numbers are written to six significant digits.
use strato_core::{ControllerConfig, ObserverKind, TrackingController, AXES};

/// The report lines of a built controller at sample time `t` (`which` says where t comes from).
pub fn initialization_lines(c: &TrackingController, config: &ControllerConfig, t: f64, which: &str) -> Vec<String> {
    if c.config().observer != ObserverKind::Discrete {
        return vec![format!(
            "observer = eso: the paper's ESO (l = {}, h = {}, a1 = {}, a2 = {}, a3 = {}); measurement_noise and \
             disturbance_rate are not used",
            config.l, config.h, config.a1, config.a2, config.a3
        )];
    }
    observer_report_lines(c, t, which)
}

/// x to six significant digits, trailing zeros dropped (exponent form far from 1).
pub fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{x:.5e}");
    }
    let text = format!("{x:.*}", (5 - e).max(0) as usize);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The log lines of core's observer report at sample time `t` (`which` says where t comes from):
/// a header, then per channel where its gains come from, L1, L2, L3, the three closed-loop poles
/// of its error system, |z| and the equivalent continuous rates -ln|z| / T. One message per
/// channel keeps each under the 1 kB some importers' loggers buffer.
pub fn observer_report_lines(c: &TrackingController, t: f64, which: &str) -> Vec<String> {
    let r = c.observer_report(t);
    let cfg = c.config();
    let mut lines = vec![format!(
        "discrete observer gains and closed-loop poles at the sample time T = {} s ({which}; each correction uses \
         the gains of the interval since that group's last fresh measurement), per channel:",
        r.sample_time
    )];
    let noise_unit = ["m", "m", "m", "rad", "rad", "rad"];
    let rate_unit = ["m/s2.5", "m/s2.5", "m/s2.5", "rad/s2.5", "rad/s2.5", "rad/s2.5"];
    for (i, axis) in AXES.iter().enumerate() {
        let source = if r.declared[i] {
            format!(
                "measurement_noise[{n}] = {} {}, disturbance_rate[{n}] = {} {} (steady-state Kalman gains)",
                cfg.measurement_noise[i],
                noise_unit[i],
                cfg.disturbance_rate[i],
                rate_unit[i],
                n = i + 1
            )
        } else {
            format!("omega_o[{}] = {} rad/s (no measurement noise declared: triple pole)", i + 1, cfg.omega_o[i])
        };
        let poles = r.poles[i];
        let z: Vec<String> = poles
            .iter()
            .map(|p| {
                if p.im == 0.0 {
                    sig(p.re)
                } else if p.im > 0.0 {
                    format!("{}+{}i", sig(p.re), sig(p.im))
                } else {
                    format!("{}-{}i", sig(p.re), sig(-p.im))
                }
            })
            .collect();
        let mags: Vec<String> = poles.iter().map(|p| sig(p.magnitude())).collect();
        let rates: Vec<String> = poles.iter().map(|p| sig(p.rate(r.sample_time))).collect();
        lines.push(format!(
            "channel {axis}: {source}; L1 = {}, L2 = {} 1/s, L3 = {} 1/s2; poles z = {} (|z| = {}; equivalent rates \
             -ln|z|/T = {} rad/s)",
            sig(r.gains.l1[i]),
            sig(r.gains.l2[i]),
            sig(r.gains.l3[i]),
            z.join(", "),
            mags.join(", "),
            rates.join(", ")
        ));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{setting, Role, SETTINGS};
    use crate::ControllerModel;
    use strato_fmi2::model::Model;
    use strato_fmi2::variable::Value;

    fn code(key: &str) -> Role {
        Role::Code((0..SETTINGS).find(|&k| setting(k).key == key).expect("a code setting"))
    }

    #[test]
    fn the_initialization_report_is_core_s_observer_report() {
        let mut m = ControllerModel::new();
        assert!(m.initialization_report().is_empty(), "nothing before the controller is built");
        m.initialize(0.0).unwrap();
        let lines = m.initialization_report();
        assert_eq!(lines.len(), 7, "{lines:#?}");
        assert!(lines[0].contains("T = 0.01 s (the DefaultExperiment's stepSize;"), "{}", lines[0]);
        let r = m.controller.as_ref().unwrap().observer_report(0.01);
        // The default: triple pole at exp(-omega_o T) = exp(-0.2) on every channel.
        assert!(
            lines[1].starts_with("channel x: omega_o[1] = 20 rad/s (no measurement noise declared"),
            "{}",
            lines[1]
        );
        assert!(lines[1].contains(&format!("L1 = {},", sig(r.gains.l1[0]))), "{}", lines[1]);
        // A triple root comes out of the cubic to about eps^(1/3) (1e-5): core's numbers as they are.
        for p in r.poles[0] {
            assert!((p.magnitude() - (-0.2f64).exp()).abs() < 1e-4 && (p.rate(0.01) - 20.0).abs() < 0.01, "{p:?}");
        }
        let z = r.poles[0].iter().map(|p| sig(p.magnitude())).collect::<Vec<_>>().join(", ");
        assert!(lines[1].contains(&format!("(|z| = {z};")), "{}", lines[1]);
        // A declared noise on x: Kalman gains, named with their parameters, other than the default.
        let noise = (0..SETTINGS).find(|&k| setting(k).key == "measurement_noise").unwrap();
        let mut d = ControllerModel::new();
        d.set(Role::Setting(noise, 0), Value::Real(0.02));
        d.initialize(0.0).unwrap();
        let declared = d.initialization_report();
        let rd = d.controller.as_ref().unwrap().observer_report(0.01);
        assert!(rd.declared[0] && !rd.declared[1]);
        assert_ne!(rd.gains.l1[0], r.gains.l1[0]);
        assert!(declared[1].starts_with(
            "channel x: measurement_noise[1] = 0.02 m, disturbance_rate[1] = 0.04 m/s2.5 (steady-state Kalman gains)"
        ));
        assert!(declared[1].contains(&format!("L1 = {},", sig(rd.gains.l1[0]))), "{}", declared[1]);
        assert_eq!(declared[2], lines[2], "the other channels keep omega_o");
        // Each message stays under the 1 kB an importer's logger may buffer.
        assert!(declared.iter().chain(&lines).all(|l| l.len() < 1000));
        let mut eso = ControllerModel::new();
        eso.set(code("observer"), Value::Integer(1));
        eso.initialize(0.0).unwrap();
        assert_eq!(eso.initialization_report().len(), 1);
        assert_eq!(
            (sig(0.818730753), sig(596.2361), sig(1e-7), sig(20.0)),
            ("0.818731".into(), "596.236".into(), "1.00000e-7".into(), "20".into())
        );
    }
}
