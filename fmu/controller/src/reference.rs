//! Which reference the controller FMU follows (fmu/README.md, "References"): `reference_source`,
//! an integer resolved by core's `ReferenceSource::from_code` (1 helix, 2 the ref.* inputs,
//! 3 hold, 4 route; 5, a table, needs a file and is refused with core's codes and names), and
//! the parameters of hold and route. Their numeric rows are core's reference table
//! (`strato_core::schema::REFERENCE`: `point`, `heading`, `speed`, `blend_time`) under the FMU
//! names `reference.<key>`; the waypoints, a list in a scenario file, are written here as a count
//! and [`MAX_WAYPOINTS`] fixed slots. Every value is kept as set and checked when the controller
//! is built, by core (`Hold::new`, `Route::new`), the error naming the FMU variable.
use strato_core::reference::{HeadingSetting, ReferenceConfig, MAX_WAYPOINTS};
use strato_core::schema::{Parameter, REFERENCE};
use strato_core::{ConfigError, Hold, ReferenceKind, ReferencePoint, ReferenceSource, Route, SampledReference};
use strato_fmi2::codec::{take_finite, Codec, Reader, Writer};

/// The rows of core's reference table the FMU has: the keys of hold and route.
pub fn reference_rows() -> Vec<Parameter<ReferenceConfig>> {
    let keys = [ReferenceKind::Hold, ReferenceKind::Route]
        .map(|kind| ReferenceConfig { kind, ..ReferenceConfig::default() }.kind_keys());
    REFERENCE.iter().filter(|p| keys.iter().any(|k| k.contains(&p.key))).copied().collect()
}

/// The default waypoints: core's default route, then the origin at its altitude.
fn default_waypoints() -> ([[f64; 3]; MAX_WAYPOINTS], i32) {
    let route = Route::default();
    let mut slots = [[0.0, 0.0, -20_000.0]; MAX_WAYPOINTS];
    slots[..route.waypoints().len()].copy_from_slice(route.waypoints());
    (slots, route.waypoints().len() as i32)
}

/// The hold and route parameters as set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceValues {
    /// point, heading, speed, blend_time (core's configuration; kind unused).
    pub config: ReferenceConfig,
    /// How many waypoints of [`ReferenceValues::waypoints`] the route flies, as set.
    pub waypoint_count: i32,
    /// The waypoint slots (north, east, down) \[m\].
    pub waypoints: [[f64; 3]; MAX_WAYPOINTS],
}

impl Default for ReferenceValues {
    fn default() -> Self {
        let (waypoints, waypoint_count) = default_waypoints();
        Self { config: ReferenceConfig::default(), waypoint_count, waypoints }
    }
}

impl ReferenceValues {
    /// Core's reference of `code`; `point` is the external reference as set. The error names
    /// the FMU variable (`reference_source`, `reference.<key>`).
    pub fn source(&self, code: i32, point: ReferencePoint) -> Result<ReferenceSource, ConfigError> {
        let located = |e: ConfigError| e.in_section("reference");
        Ok(match ReferenceSource::from_code(code)? {
            ReferenceSource::External(_) => ReferenceSource::External(SampledReference { point }),
            ReferenceSource::Hold(_) => {
                // A parameter is a number: the heading is always an angle here.
                let heading = match self.config.heading {
                    HeadingSetting::Angle(a) => a,
                    HeadingSetting::IntoWind => 0.0,
                };
                ReferenceSource::Hold(Hold::new(self.config.point, heading).map_err(located)?)
            }
            ReferenceSource::Route(_) => {
                let n = self.waypoint_count;
                if !(2..=MAX_WAYPOINTS as i32).contains(&n) {
                    return Err(located(ConfigError::new(
                        "waypoint_count",
                        n as f64,
                        "2 to 8 waypoints (MAX_WAYPOINTS)",
                    )));
                }
                let route = Route::new(&self.waypoints[..n as usize], self.config.speed, self.config.blend_time);
                ReferenceSource::Route(route.map_err(located)?)
            }
            helix => helix,
        })
    }

    /// Every value finite (what fmi2SetReal lets through; anything else is a corrupt state).
    pub fn is_finite(&self) -> bool {
        let c = &self.config;
        reference_rows().iter().all(|p| (0..p.channels).all(|i| (p.get)(c, i).is_finite()))
            && self.waypoints.iter().flatten().all(|v| v.is_finite())
    }
}

/// The hold and route parameters in the order of core's rows, then the count and the slots.
impl Codec for ReferenceValues {
    fn put(&self, w: &mut Writer) {
        for p in reference_rows() {
            for i in 0..p.channels {
                (p.get)(&self.config, i).put(w);
            }
        }
        self.waypoint_count.put(w);
        self.waypoints.put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        let mut v = ReferenceValues::default();
        for p in reference_rows() {
            for i in 0..p.channels {
                let x = take_finite(r, &format!("reference.{}", p.channel_name(i)))?;
                (p.set)(&mut v.config, i, x);
            }
        }
        v.waypoint_count = i32::take(r)?;
        v.waypoints = <[[f64; 3]; MAX_WAYPOINTS]>::take(r)?;
        if !v.is_finite() {
            return Err("non-finite waypoint in serialized state".into());
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_code_gives_core_s_reference_and_the_values_round_trip() {
        // 3 and 4 build core's Hold and Route from the parameters; 5 and unknown codes are core's
        // error; a bad route value is named with the FMU variable.
        let mut v = ReferenceValues::default();
        v.config.point = [1.0, 2.0, -19_000.0];
        v.config.heading = HeadingSetting::Angle(0.3);
        let hold = v.source(3, ReferencePoint::default()).unwrap();
        assert_eq!(hold, ReferenceSource::Hold(Hold::new([1.0, 2.0, -19_000.0], 0.3).unwrap()));
        assert_eq!(v.source(4, ReferencePoint::default()).unwrap(), ReferenceSource::Route(Route::default()));
        assert_eq!(v.source(1, ReferencePoint::default()).unwrap(), ReferenceSource::default());
        assert_eq!(v.source(5, ReferencePoint::default()).unwrap_err().allowed, ReferenceKind::ALLOWED);
        v.waypoint_count = 1;
        let e = v.source(4, ReferencePoint::default()).unwrap_err().to_string();
        assert_eq!(e, "invalid reference.waypoint_count = 1: allowed 2 to 8 waypoints (MAX_WAYPOINTS)");
        v.waypoint_count = 2;
        v.config.speed = -1.0;
        let e = v.source(4, ReferencePoint::default()).unwrap_err().to_string();
        assert!(e.starts_with("invalid reference.speed = -1: allowed"), "{e}");
        let mut w = Writer::default();
        v.put(&mut w);
        assert_eq!(ReferenceValues::take(&mut Reader::new(&w.bytes)).unwrap(), v);
        let rows: Vec<&str> = reference_rows().iter().map(|p| p.key).collect();
        assert_eq!(rows, ["point", "heading", "speed", "blend_time"]);
    }
}
