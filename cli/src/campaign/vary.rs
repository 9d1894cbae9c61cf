//! What a campaign can vary: the `[vary]` keys and how a drawn value reaches the case's scenario
//! (docs/scenario.md, "Campaigns"): plant mismatch, disturbance, noise, initial offsets,
//! actuator limits, sensors, core's controller, wind and reference settings.
use strato_core::{Disturbance, Scenario};

/// Parameters a campaign can vary, with what they mean.
pub const PARAMETERS: &[(&str, &str)] = &[
    ("mismatch.<model key>", "relative plant mismatch of that parameter (plant = model (1 + value))"),
    ("disturbance.scale", "amplitude factor of the paper's D(t)"),
    ("disturbance.frequency_scale", "frequency factor of the paper's D(t)"),
    ("noise.x | noise.y | noise.z | noise.phi | noise.theta | noise.psi", "std of white noise on y [m, rad]"),
    ("offset.x ... offset.psi", "initial position [m] / attitude [rad] offset"),
    ("offset.u ... offset.r", "initial body velocity offset [m/s, rad/s]"),
    ("limits.scale", "actuator limit factor (1 = nominal)"),
    (
        "sensors.position_std | sensors.attitude_std",
        "white-noise std of the position [m] / attitude [rad] sensor, all three axes",
    ),
    (
        "sensors.position_scale | sensors.attitude_scale",
        "factor on the sensor's std (its class or explicit std): the true noise around a datasheet value",
    ),
    (
        "sensors.position_rate | sensors.attitude_rate",
        "measurement rate [Hz], rounded to the nearest rate whose period is a whole number of samples",
    ),
    ("sensors.outage_start | sensors.outage_duration", "one position outage: its start and length [s]"),
    (
        "controller.<real key> | controller.<key>.position | controller.<key>.attitude",
        "a controller setting of core's table (docs/control.md): every channel, or channels x-z / phi-psi",
    ),
    (
        "wind.<key> | wind.<key>.north | wind.<key>.east | wind.<key>.down",
        "a [wind] key of core's table (docs/model.md, e.g. turbulence_sigma, gust_start): every channel or one of \
         mean / gust_amplitude; wind.speed, wind.direction: the mean wind's horizontal speed [m/s] and the \
         direction it blows to [rad from north]",
    ),
    (
        "reference.<key> | reference.point.north | reference.point.east | reference.point.down",
        "a numeric [reference] key of core's table (docs/scenario.md): radius, omega, climb_rate, altitude (helix), \
         point [m], heading [rad] (hold), speed [m/s], blend_time [s] (route), smoothing (table)",
    ),
];

const CHANNELS: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const VEL: [&str; 6] = ["u", "v", "w", "p", "q", "r"];
/// A drawn `sensors.<key>`; None for an unknown key.
fn apply_sensors(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let sensors = &mut s.sensors;
    let std = sensors.std();
    let (position, attitude) = ([std[0], std[1], std[2]], [std[3], std[4], std[5]]);
    match key {
        "position_std" => sensors.position_std = Some([v.abs(); 3]),
        "attitude_std" => sensors.attitude_std = Some([v.abs(); 3]),
        "position_scale" => sensors.position_std = Some(position.map(|x| x * v.abs())),
        "attitude_scale" => sensors.attitude_std = Some(attitude.map(|x| x * v.abs())),
        "position_rate" | "attitude_rate" => {
            // A drawn rate rarely divides the sample rate: take the nearest one that does.
            let n = (1.0 / (v.abs() * s.dt)).round().max(1.0);
            let rate = if v == 0.0 { 0.0 } else { 1.0 / (n * s.dt) };
            if key == "position_rate" {
                sensors.position_rate = rate;
            } else {
                sensors.attitude_rate = rate;
            }
        }
        "outage_start" | "outage_duration" => {
            let [mut t0, mut t1] = sensors.outages.as_slice().first().copied().unwrap_or([0.0, 0.0]);
            if key == "outage_start" {
                (t0, t1) = (v, v + (t1 - t0));
            } else {
                t1 = t0 + v.abs();
            }
            let mut spans = sensors.outages.as_slice().to_vec();
            match spans.first_mut() {
                Some(first) => *first = [t0, t1],
                None => spans.push([t0, t1]),
            }
            sensors.outages = strato_core::sensors::Outages::from_slice(&spans)?;
        }
        _ => return None,
    }
    Some(())
}

/// A drawn `controller.<key>[.position|.attitude]` of core's table (real settings only); None
/// for an unknown key. Out-of-range draws are refused by the case's validation, with the key.
fn apply_controller(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let (name, channels) = match key.rsplit_once('.') {
        Some((n, "position")) => (n, 0..3),
        Some((n, "attitude")) => (n, 3..6),
        _ => (key, 0..6),
    };
    let p = strato_core::schema::controller_parameters()
        .find(|p| p.key == name && p.kind == strato_core::schema::Kind::Real)?;
    if p.channels == 1 && channels != (0..6) {
        return None;
    }
    for i in channels.filter(|i| *i < p.channels) {
        (p.set)(&mut s.controller, i, v);
    }
    Some(())
}

/// A drawn `wind.<key>[.north|.east|.down]` of core's \[wind\] table or `wind.speed` /
/// `wind.direction`; None for an unknown key. Out-of-range draws are refused by the case's
/// validation, with the key.
fn apply_wind(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let (name, channel) = match key.rsplit_once('.') {
        Some((n, c)) => (n, Some(["north", "east", "down"].iter().position(|x| *x == c)?)),
        None => (key, None),
    };
    let p = strato_core::schema::find(&strato_core::schema::WIND, name)
        .or_else(|| strato_core::schema::find(&strato_core::schema::WIND_DERIVED, name))?;
    match channel {
        Some(i) if i < p.channels && p.channels > 1 => (p.set)(&mut s.wind, i, v),
        Some(_) => return None,
        None => (0..p.channels).for_each(|i| (p.set)(&mut s.wind, i, v)),
    }
    Some(())
}

/// A drawn `reference.<key>[.north|.east|.down]` of core's \[reference\] table (numeric keys);
/// None for an unknown key or the kind. Out-of-range draws are refused by the case's validation.
fn apply_reference(s: &mut Scenario, key: &str, v: f64) -> Option<()> {
    let (name, channel) = match key.rsplit_once('.') {
        Some((n, c)) => (n, Some(["north", "east", "down"].iter().position(|x| *x == c)?)),
        None => (key, None),
    };
    let p = strato_core::schema::find(&strato_core::schema::REFERENCE, name)
        .filter(|p| p.kind == strato_core::schema::Kind::Real)?;
    match channel {
        Some(i) if i < p.channels && p.channels > 1 => (p.set)(&mut s.reference, i, v),
        Some(_) => return None,
        None => (0..p.channels).for_each(|i| (p.set)(&mut s.reference, i, v)),
    }
    Some(())
}

/// Applies one drawn value to a scenario.
pub fn apply(s: &mut Scenario, name: &str, v: f64) -> Result<(), String> {
    let unknown = || {
        format!("unknown vary key `{name}`; allowed: {}", PARAMETERS.iter().map(|p| p.0).collect::<Vec<_>>().join(", "))
    };
    let (group, key) = name.split_once('.').ok_or_else(unknown)?;
    match group {
        "mismatch" => *s.mismatch.0.field_mut(key).ok_or_else(unknown)? = v,
        "disturbance" => {
            let (mut scale, mut freq) = match s.disturbance {
                Disturbance::Paper { scale, frequency_scale } => (scale, frequency_scale),
                _ => (1.0, 1.0),
            };
            match key {
                "scale" => scale = v,
                "frequency_scale" => freq = v,
                _ => return Err(unknown()),
            }
            s.disturbance = Disturbance::Paper { scale, frequency_scale: freq };
        }
        "noise" => {
            let i = CHANNELS.iter().position(|c| *c == key).ok_or_else(unknown)?;
            s.noise.std[i] = v.abs();
        }
        "offset" => {
            if let Some(i) = CHANNELS.iter().position(|c| *c == key) {
                if i < 3 {
                    s.initial.position[i] += v;
                } else {
                    s.initial.attitude[i - 3] += v;
                }
            } else if let Some(i) = VEL.iter().position(|c| *c == key) {
                if i < 3 {
                    s.initial.velocity[i] += v;
                } else {
                    s.initial.angular_velocity[i - 3] += v;
                }
            } else {
                return Err(unknown());
            }
        }
        "sensors" => apply_sensors(s, key, v).ok_or_else(unknown)?,
        "controller" => apply_controller(s, key, v).ok_or_else(unknown)?,
        "wind" => apply_wind(s, key, v).ok_or_else(unknown)?,
        "reference" => apply_reference(s, key, v).ok_or_else(unknown)?,
        "limits" if key == "scale" => {
            let sat = s.controller.saturation().scaled(v.abs());
            s.controller.u_max = sat.u_max;
            s.controller.u_min = sat.u_min;
        }
        _ => return Err(unknown()),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_keys_reach_the_scenario() {
        // Every [wind] key of core's table, per channel, and the derived speed and direction.
        let mut s = Scenario::default();
        apply(&mut s, "wind.speed", 5.0).unwrap();
        apply(&mut s, "wind.direction", std::f64::consts::FRAC_PI_2).unwrap();
        assert!(s.wind.mean[0].abs() < 1e-12 && (s.wind.mean[1] - 5.0).abs() < 1e-12);
        apply(&mut s, "wind.mean.down", 0.5).unwrap();
        apply(&mut s, "wind.turbulence_sigma", 1.2).unwrap();
        apply(&mut s, "wind.gust_amplitude", 2.0).unwrap();
        apply(&mut s, "wind.gust_duration", 10.0).unwrap();
        assert_eq!((s.wind.mean[2], s.wind.turbulence_sigma, s.wind.gust_amplitude), (0.5, 1.2, [2.0; 3]));
        s.validate().unwrap();
        assert!(apply(&mut s, "wind.gust_start.north", 1.0).is_err(), "a scalar has no channels");
        assert!(apply(&mut s, "wind.gusts", 1.0).is_err());
        apply(&mut s, "wind.turbulence_sigma", -1.0).unwrap();
        assert_eq!(s.validate().unwrap_err().field, "turbulence_sigma");
    }

    #[test]
    fn reference_keys_reach_the_scenario() {
        // The numeric [reference] keys of core's table, the hold point per channel; the kind
        // and unknown keys are not drawable.
        let mut s = Scenario::default();
        apply(&mut s, "reference.radius", 300.0).unwrap();
        assert_eq!(s.reference.helix.radius, 300.0);
        apply(&mut s, "reference.point.east", 40.0).unwrap();
        apply(&mut s, "reference.heading", 1.0).unwrap();
        apply(&mut s, "reference.speed", 7.0).unwrap();
        assert_eq!((s.reference.point[1], s.reference.speed), (40.0, 7.0));
        assert_eq!(s.reference.heading, strato_core::reference::HeadingSetting::Angle(1.0));
        assert!(apply(&mut s, "reference.kind", 3.0).is_err());
        assert!(apply(&mut s, "reference.speed.north", 1.0).is_err(), "a scalar has no channels");
        assert!(apply(&mut s, "reference.bogus", 1.0).is_err());
        apply(&mut s, "reference.omega", f64::NAN).unwrap();
        assert_eq!(s.validate().unwrap_err().field, "omega");
    }
}
