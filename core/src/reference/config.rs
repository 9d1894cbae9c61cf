//! The scenario file's `[reference]` table (docs/scenario.md, "Reference"): `kind` (default
//! "helix") and the keys of that kind only. Every numeric key is a row of
//! [`crate::schema::REFERENCE`] (range, unit, campaign `vary`); the waypoint list and the table's
//! file are checked here. [`ReferenceConfig::source`] turns it into what the controller follows.
//!
//! | kind    | keys (default)                                                        |
//! |---------|-----------------------------------------------------------------------|
//! | helix   | radius (500), omega (0.01), climb_rate (1), altitude (20 000)          |
//! | hold    | point (required), heading (0; or "into_wind")                          |
//! | route   | waypoints (required, 2 to 8), speed (5), blend_time (60)               |
//! | table   | file (required, a CSV beside the scenario), smoothing (1)              |
use super::{HeadingSetting, Helix, Hold, ReferenceKind, ReferenceSource, Route, TableReference, MAX_WAYPOINTS};
use crate::error::ConfigError;
use crate::wind::WindConfig;
use alloc::string::String;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// The longest path of a table's CSV file, in bytes (a fixed buffer: scenarios stay `Copy`).
pub const MAX_TABLE_PATH: usize = 240;

/// A route's waypoints as a scenario gives them (at most [`MAX_WAYPOINTS`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Waypoints {
    points: [[f64; 3]; MAX_WAYPOINTS],
    len: usize,
}

impl Waypoints {
    /// From a list (None when longer than [`MAX_WAYPOINTS`]).
    pub fn from_slice(points: &[[f64; 3]]) -> Option<Self> {
        (points.len() <= MAX_WAYPOINTS).then(|| {
            let mut w = Self::default();
            w.points[..points.len()].copy_from_slice(points);
            w.len = points.len();
            w
        })
    }
    /// The points.
    pub fn as_slice(&self) -> &[[f64; 3]] {
        &self.points[..self.len]
    }
}

/// The path of a table's CSV file as the scenario wrote it (relative to the scenario file).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TableFile {
    bytes: [u8; MAX_TABLE_PATH],
    len: usize,
}

impl Default for TableFile {
    fn default() -> Self {
        Self { bytes: [0; MAX_TABLE_PATH], len: 0 }
    }
}

impl TableFile {
    /// From a path (None when longer than [`MAX_TABLE_PATH`] bytes).
    pub fn new(path: &str) -> Option<Self> {
        (path.len() <= MAX_TABLE_PATH).then(|| {
            let mut f = Self::default();
            f.bytes[..path.len()].copy_from_slice(path.as_bytes());
            f.len = path.len();
            f
        })
    }
    /// The path.
    pub fn as_str(&self) -> &str {
        // Only ever filled from a &str whole.
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

/// The `[reference]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceConfig {
    /// Which reference (default: the helix).
    pub kind: ReferenceKind,
    /// kind = helix: its parameters.
    pub helix: Helix,
    /// kind = hold: the point (north, east, down) \[m\].
    pub point: [f64; 3],
    /// kind = hold: the heading.
    pub heading: HeadingSetting,
    /// kind = route: the waypoints (NED \[m\]).
    pub waypoints: Waypoints,
    /// kind = route: cruise speed [m/s].
    pub speed: f64,
    /// kind = route: blend time of each corner \[s\].
    pub blend_time: f64,
    /// kind = table: the CSV file, relative to the scenario file.
    pub file: TableFile,
    /// kind = table: the smoothing parameter p of the cubic smoothing spline (1 = interpolate).
    pub smoothing: f64,
    /// kind = table: the fitted spline, set by whoever reads the file (the CLI).
    pub table: Option<TableReference>,
}

impl Default for ReferenceConfig {
    fn default() -> Self {
        let route = Route::default();
        Self {
            kind: ReferenceKind::Helix,
            helix: Helix::default(),
            point: Hold::default().point,
            heading: HeadingSetting::default(),
            waypoints: Waypoints::default(),
            speed: route.speed(),
            blend_time: route.blend_time(),
            file: TableFile::default(),
            smoothing: 1.0,
            table: None,
        }
    }
}

impl From<Helix> for ReferenceConfig {
    fn from(helix: Helix) -> Self {
        Self { helix, ..Self::default() }
    }
}

impl ReferenceConfig {
    /// Every key of the kind in range ([`crate::schema::REFERENCE`]), then what depends on the
    /// rest of the scenario: "into_wind" needs a horizontal mean wind, a route must be flyable
    /// ([`Route::new`]), a table must be loaded and cover [0, duration]. Errors unlocated (the
    /// scenario adds `reference.`).
    pub fn validate(&self, duration: f64, wind: &WindConfig) -> Result<(), ConfigError> {
        self.validate_keys()?;
        if let ReferenceKind::Table = self.kind {
            let Some(t) = &self.table else {
                return Err(ConfigError::new(
                    "kind",
                    ReferenceKind::Table.code() as f64,
                    "\"table\" once its file is read (strato simulate reads it beside the scenario file)",
                ));
            };
            if !(t.start() <= 0.0 && t.end() >= duration) {
                let (key, v) = if t.start() > 0.0 { ("t", t.start()) } else { ("t", t.end()) };
                return Err(ConfigError::new(key, v, "a table covering the run: first t <= 0 and last t >= duration"));
            }
        }
        self.source(wind).map(|_| ())
    }

    /// The keys of this kind (the table in the module doc).
    pub fn kind_keys(&self) -> &'static [&'static str] {
        keys_of(self.kind)
    }

    /// What the controller follows: the helix, the hold with its heading resolved in `wind`,
    /// the route, or the table. The error names the key; `kind = "external"` is refused (the
    /// external reference is an FMU/C input, not a scenario's).
    pub fn source(&self, wind: &WindConfig) -> Result<ReferenceSource, ConfigError> {
        Ok(match self.kind {
            ReferenceKind::Helix => {
                self.helix.validate()?;
                ReferenceSource::Helix(self.helix)
            }
            ReferenceKind::Hold => {
                ReferenceSource::Hold(Hold::new(self.point, self.heading.resolve(self.point, wind)?)?)
            }
            ReferenceKind::Route => {
                ReferenceSource::Route(Route::new(self.waypoints.as_slice(), self.speed, self.blend_time)?)
            }
            ReferenceKind::Table => match self.table {
                Some(t) => ReferenceSource::Table(t),
                None => return Err(ConfigError::new("kind", 5.0, "\"table\" once its file is read")),
            },
            ReferenceKind::External => {
                return Err(ConfigError::new(
                    "kind",
                    2.0,
                    "\"helix\", \"hold\", \"route\" or \"table\" (\"external\" is the FMU/C input)",
                ))
            }
        })
    }
}

fn keys_of(kind: ReferenceKind) -> &'static [&'static str] {
    match kind {
        ReferenceKind::Helix => &["radius", "omega", "climb_rate", "altitude"],
        ReferenceKind::Hold => &["point", "heading"],
        ReferenceKind::Route => &["waypoints", "speed", "blend_time"],
        ReferenceKind::Table => &["file", "smoothing"],
        ReferenceKind::External => &[],
    }
}

/// The file form: every key optional, unknown keys refused.
#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceTable {
    #[serde(skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    omega: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    climb_rate: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    altitude: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    point: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    heading: Option<HeadingSetting>,
    #[serde(skip_serializing_if = "Option::is_none")]
    waypoints: Option<Vec<[f64; 3]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    speed: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    blend_time: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    smoothing: Option<f64>,
}

impl ReferenceTable {
    fn given(&self) -> [(&'static str, bool); 11] {
        [
            ("radius", self.radius.is_some()),
            ("omega", self.omega.is_some()),
            ("climb_rate", self.climb_rate.is_some()),
            ("altitude", self.altitude.is_some()),
            ("point", self.point.is_some()),
            ("heading", self.heading.is_some()),
            ("waypoints", self.waypoints.is_some()),
            ("speed", self.speed.is_some()),
            ("blend_time", self.blend_time.is_some()),
            ("file", self.file.is_some()),
            ("smoothing", self.smoothing.is_some()),
        ]
    }
}

impl Serialize for ReferenceConfig {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = ReferenceTable::default();
        match self.kind {
            // The helix writes no kind: a scenario written before the kinds existed reads back.
            ReferenceKind::Helix | ReferenceKind::External => {
                let h = self.helix;
                (t.radius, t.omega, t.climb_rate, t.altitude) =
                    (Some(h.radius), Some(h.omega), Some(h.climb_rate), Some(h.altitude));
            }
            ReferenceKind::Hold => (t.point, t.heading) = (Some(self.point), Some(self.heading)),
            ReferenceKind::Route => {
                t.waypoints = Some(self.waypoints.as_slice().to_vec());
                (t.speed, t.blend_time) = (Some(self.speed), Some(self.blend_time));
            }
            ReferenceKind::Table => (t.file, t.smoothing) = (Some(self.file.as_str().into()), Some(self.smoothing)),
        }
        if self.kind != ReferenceKind::Helix {
            t.kind = Some(self.kind.name().into());
        }
        t.serialize(s)
    }
}

impl<'de> Deserialize<'de> for ReferenceConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let t = ReferenceTable::deserialize(d)?;
        let kind = match t.kind.as_deref() {
            None => ReferenceKind::Helix,
            Some(name) => match ReferenceKind::from_name(name) {
                Some(k) if k != ReferenceKind::External => k,
                _ => {
                    return Err(D::Error::custom(alloc::format!(
                        "invalid reference.kind = \"{name}\": allowed \"helix\" (the default), \"hold\", \"route\" or \"table\""
                    )))
                }
            },
        };
        let own = keys_of(kind);
        if let Some((key, _)) = t.given().iter().find(|(k, given)| *given && !own.contains(k)) {
            return Err(D::Error::custom(alloc::format!(
                "reference.{key} is not a key of kind = \"{}\" (its keys: {})",
                kind.name(),
                own.join(", ")
            )));
        }
        let required = match kind {
            ReferenceKind::Hold if t.point.is_none() => Some("point"),
            ReferenceKind::Route if t.waypoints.is_none() => Some("waypoints"),
            ReferenceKind::Table if t.file.is_none() => Some("file"),
            _ => None,
        };
        if let Some(key) = required {
            return Err(D::Error::custom(alloc::format!("kind = \"{}\" needs reference.{key}", kind.name())));
        }
        let mut c = ReferenceConfig { kind, ..ReferenceConfig::default() };
        let h = &mut c.helix;
        h.radius = t.radius.unwrap_or(h.radius);
        h.omega = t.omega.unwrap_or(h.omega);
        h.climb_rate = t.climb_rate.unwrap_or(h.climb_rate);
        h.altitude = t.altitude.unwrap_or(h.altitude);
        c.point = t.point.unwrap_or(c.point);
        c.heading = t.heading.unwrap_or(c.heading);
        if let Some(w) = &t.waypoints {
            c.waypoints = Waypoints::from_slice(w).ok_or_else(|| {
                D::Error::custom(alloc::format!(
                    "invalid reference.waypoints: {} waypoints, allowed 2 to {MAX_WAYPOINTS}",
                    w.len()
                ))
            })?;
        }
        c.speed = t.speed.unwrap_or(c.speed);
        c.blend_time = t.blend_time.unwrap_or(c.blend_time);
        if let Some(f) = &t.file {
            c.file = TableFile::new(f).ok_or_else(|| {
                D::Error::custom(alloc::format!("invalid reference.file: a path of at most {MAX_TABLE_PATH} bytes"))
            })?;
        }
        c.smoothing = t.smoothing.unwrap_or(c.smoothing);
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::Reference;

    fn parse(json: &str) -> Result<ReferenceConfig, String> {
        serde_json::from_str(json).map_err(|e| e.to_string())
    }

    #[test]
    fn a_helix_table_reads_as_before() {
        // Files written before the kinds existed have helix keys only: same helix, no kind
        // written back, so every existing scenario and its output stay as they were.
        let c = parse(r#"{"radius": 300.0, "omega": 0.02}"#).unwrap();
        assert_eq!(c.kind, ReferenceKind::Helix);
        assert_eq!(c.helix, Helix { radius: 300.0, omega: 0.02, ..Helix::default() });
        let back = serde_json::to_string(&c).unwrap();
        assert_eq!(back, r#"{"radius":300.0,"omega":0.02,"climb_rate":1.0,"altitude":20000.0}"#);
        assert_eq!(parse(&back).unwrap(), c);
        assert_eq!(c.source(&WindConfig::default()).unwrap(), ReferenceSource::Helix(c.helix));
    }

    #[test]
    fn each_kind_takes_its_own_keys_only() {
        let hold = parse(r#"{"kind": "hold", "point": [1.0, 2.0, -20000.0], "heading": "into_wind"}"#).unwrap();
        assert_eq!((hold.kind, hold.heading), (ReferenceKind::Hold, HeadingSetting::IntoWind));
        assert_eq!(parse(&serde_json::to_string(&hold).unwrap()).unwrap(), hold);
        let e = parse(r#"{"kind": "hold", "point": [0.0, 0.0, 0.0], "radius": 5.0}"#).unwrap_err();
        assert!(e.contains("reference.radius is not a key of kind = \"hold\" (its keys: point, heading)"), "{e}");
        let e = parse(r#"{"kind": "hold"}"#).unwrap_err();
        assert!(e.contains("needs reference.point"), "{e}");
        let e = parse(r#"{"kind": "circle"}"#).unwrap_err();
        assert!(e.contains("\"circle\"") && e.contains("\"route\""), "{e}");
        let e = parse(r#"{"kind": "external"}"#).unwrap_err();
        assert!(e.contains("\"external\""), "{e}");
        let route = parse(r#"{"kind": "route", "waypoints": [[0,0,0],[1000,0,0]], "speed": 4.0}"#).unwrap();
        assert_eq!((route.waypoints.as_slice().len(), route.speed, route.blend_time), (2, 4.0, 60.0));
        assert_eq!(parse(&serde_json::to_string(&route).unwrap()).unwrap(), route);
        let nine = r#"{"kind": "route", "waypoints": [[0,0,0],[1,0,0],[2,0,0],[3,0,0],[4,0,0],[5,0,0],[6,0,0],[7,0,0],[8,0,0]]}"#;
        assert!(parse(nine).unwrap_err().contains("9 waypoints, allowed 2 to 8"));
        let table = parse(r#"{"kind": "table", "file": "path.csv"}"#).unwrap();
        assert_eq!((table.file.as_str(), table.smoothing), ("path.csv", 1.0));
    }

    #[test]
    fn validation_names_the_key_and_the_dependency() {
        let wind = WindConfig::default();
        let hold = parse(r#"{"kind": "hold", "point": [0.0, 0.0, -20000.0], "heading": "into_wind"}"#).unwrap();
        let e = hold.validate(300.0, &wind).unwrap_err();
        assert_eq!(e.field, "heading", "into_wind in still air has no direction");
        let windy = WindConfig { mean: [3.0, 4.0, 0.0], ..WindConfig::default() };
        hold.validate(300.0, &windy).unwrap();
        let ReferenceSource::Hold(h) = hold.source(&windy).unwrap() else { panic!("a hold") };
        assert_eq!(h.heading, libm::atan2(-4.0, -3.0));
        let bad = ReferenceConfig { kind: ReferenceKind::Route, speed: -1.0, ..ReferenceConfig::default() };
        assert_eq!(bad.validate(300.0, &wind).unwrap_err().field, "speed");
        let short = parse(r#"{"kind": "route", "waypoints": [[0,0,0],[100,0,0]]}"#).unwrap();
        assert_eq!(short.validate(300.0, &wind).unwrap_err().index, Some(1), "100 m is shorter than 5 m/s x 60 s");
        // The keys of another kind are not checked (they are not used).
        let h = ReferenceConfig { speed: f64::NAN, ..ReferenceConfig::default() };
        h.validate(300.0, &wind).unwrap();
        let t = parse(r#"{"kind": "table", "file": "a.csv"}"#).unwrap();
        assert_eq!(t.validate(300.0, &wind).unwrap_err().field, "kind", "a table must be read first");
    }

    #[test]
    fn a_loaded_table_must_cover_the_run() {
        static BREAKS: [f64; 2] = [0.0, 100.0];
        static COEFFS: [[[f64; 4]; 6]; 1] = [[[0.0, 0.0, 1.0, 0.0], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]]];
        let table = TableReference::new(&BREAKS, &COEFFS).unwrap();
        let c = ReferenceConfig { kind: ReferenceKind::Table, table: Some(table), ..ReferenceConfig::default() };
        c.validate(100.0, &WindConfig::default()).unwrap();
        let e = c.validate(150.0, &WindConfig::default()).unwrap_err();
        assert_eq!((e.field, e.value), ("t", 100.0));
        let ReferenceSource::Table(t) = c.source(&WindConfig::default()).unwrap() else { panic!("a table") };
        assert_eq!(t.at(50.0).pos[0], 50.0);
    }
}
