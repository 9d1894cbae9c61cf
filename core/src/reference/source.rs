//! What a controller follows ([`ReferenceSource`]) and the one table of the reference kinds'
//! FMU/C codes and scenario names ([`ReferenceKind`]; docs/scenario.md, "Reference"). Boundaries
//! resolve an integer `reference_source` with [`ReferenceSource::from_code`] and report its
//! error as it is: the allowed codes and names come from here.
use super::{Helix, Hold, Reference, ReferencePoint, Route, TableReference};
use crate::error::ConfigError;

/// Declares [`ReferenceKind`] with its codes, names and the allowed-values text, written once.
macro_rules! reference_kinds {
    ($fv:ident => ($fc:literal, $fname:literal, $fdoc:literal)
     $(, $v:ident => ($c:literal, $name:literal, $doc:literal $(, $note:literal)?))* $(,)?) => {
        /// The kinds of reference, with their integer code (FMU `reference_source`, C
        /// `reference_source`) and their scenario name (`[reference] kind`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum ReferenceKind {
            #[doc = $fdoc]
            #[default]
            $fv,
            $(#[doc = $doc] $v,)*
        }

        impl ReferenceKind {
            /// The integer code and name of each kind, in code order.
            pub const CODES: &'static [(i32, &'static str)] = &[($fc, $fname) $(, ($c, $name))*];
            /// The allowed values of `reference_source`, in words.
            pub const ALLOWED: &'static str =
                concat!($fc, " (", $fname, ")" $(, ", ", $c, " (", $name $(, ", ", $note)?, ")")*);

            /// The FMU/C code.
            pub fn code(self) -> i32 {
                match self {
                    ReferenceKind::$fv => $fc,
                    $(ReferenceKind::$v => $c,)*
                }
            }
            /// The scenario name.
            pub fn name(self) -> &'static str {
                match self {
                    ReferenceKind::$fv => $fname,
                    $(ReferenceKind::$v => $name,)*
                }
            }
            /// The kind of a code; the error (key `reference_source`) lists every code with
            /// its name.
            pub fn from_code(code: i32) -> Result<Self, ConfigError> {
                match code {
                    $fc => Ok(ReferenceKind::$fv),
                    $($c => Ok(ReferenceKind::$v),)*
                    _ => Err(ConfigError::new("reference_source", code as f64, Self::ALLOWED)),
                }
            }
            /// The kind of a scenario name.
            pub fn from_name(name: &str) -> Option<Self> {
                match name {
                    $fname => Some(ReferenceKind::$fv),
                    $($name => Some(ReferenceKind::$v),)*
                    _ => None,
                }
            }
        }
    };
}

reference_kinds! {
    Helix => (1, "helix", "The paper's climbing helix (the default)."),
    External => (2, "external", "Points given by the caller at each sample (FMU inputs, a C array)."),
    Hold => (3, "hold", "Station keeping at a point and heading."),
    Route => (4, "route", "Waypoints flown at a cruise speed."),
    Table => (5, "table", "A CSV table smoothed by a cubic spline.", "scenario files only"),
}

impl ReferenceKind {
    /// The kinds a parameter (FMU, C) can select: every kind but the file-based table.
    pub const PARAMETRIC: &'static [(i32, &'static str)] = Self::CODES.split_at(4).0;
}

/// A reference given point by point by the caller (an FMU input, a C array, a JS object).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SampledReference {
    /// The most recent point; held until the caller sets another.
    pub point: ReferencePoint,
}

impl Reference for SampledReference {
    fn at(&self, _t: f64) -> ReferencePoint {
        self.point
    }
}

/// The reference a controller follows.
// The route's fixed arrays make it the largest variant (536 B): boxing it would cost `Copy`,
// no_std without alloc in the step, and a heap allocation per controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceSource {
    /// The paper's helix (code 1).
    Helix(Helix),
    /// Points given by the caller (code 2).
    External(SampledReference),
    /// Station keeping (code 3).
    Hold(Hold),
    /// A waypoint route (code 4).
    Route(Route),
    /// A smoothed table from a scenario file (code 5; not selectable by a parameter).
    Table(TableReference),
}

impl Default for ReferenceSource {
    fn default() -> Self {
        ReferenceSource::Helix(Helix::default())
    }
}

impl ReferenceSource {
    /// The default source of a parametric kind (FMU/C `reference_source`): the paper's helix,
    /// an external point at the origin, [`Hold::default`] or [`Route::default`]; the caller then
    /// sets its parameters. Unknown codes and 5 (table, a file) are refused with the allowed
    /// codes and names.
    pub fn from_code(code: i32) -> Result<Self, ConfigError> {
        Ok(match ReferenceKind::from_code(code)? {
            ReferenceKind::Helix => ReferenceSource::Helix(Helix::default()),
            ReferenceKind::External => ReferenceSource::External(SampledReference::default()),
            ReferenceKind::Hold => ReferenceSource::Hold(Hold::default()),
            ReferenceKind::Route => ReferenceSource::Route(Route::default()),
            ReferenceKind::Table => {
                return Err(ConfigError::new("reference_source", code as f64, ReferenceKind::ALLOWED))
            }
        })
    }

    /// Its kind.
    pub fn kind(&self) -> ReferenceKind {
        match self {
            ReferenceSource::Helix(_) => ReferenceKind::Helix,
            ReferenceSource::External(_) => ReferenceKind::External,
            ReferenceSource::Hold(_) => ReferenceKind::Hold,
            ReferenceSource::Route(_) => ReferenceKind::Route,
            ReferenceSource::Table(_) => ReferenceKind::Table,
        }
    }
    /// The FMU/C code of its kind.
    pub fn code(&self) -> i32 {
        self.kind().code()
    }
    /// The scenario name of its kind.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
}

impl Reference for ReferenceSource {
    fn at(&self, t: f64) -> ReferencePoint {
        match self {
            ReferenceSource::Helix(h) => h.at(t),
            ReferenceSource::External(s) => s.at(t),
            ReferenceSource::Hold(h) => h.at(t),
            ReferenceSource::Route(r) => r.at(t),
            ReferenceSource::Table(r) => r.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_names_and_text_agree() {
        // The table, code(), name(), from_code() and the allowed text are one declaration:
        // a boundary's error must list exactly the codes core accepts.
        for (c, n) in ReferenceKind::CODES {
            let k = ReferenceKind::from_code(*c).unwrap();
            assert_eq!((k.code(), k.name(), ReferenceKind::from_name(n)), (*c, *n, Some(k)));
        }
        assert_eq!(
            ReferenceKind::ALLOWED,
            "1 (helix), 2 (external), 3 (hold), 4 (route), 5 (table, scenario files only)"
        );
        let e = ReferenceKind::from_code(0).unwrap_err();
        assert_eq!((e.field, e.value, e.allowed), ("reference_source", 0.0, ReferenceKind::ALLOWED));
        assert_eq!(ReferenceKind::PARAMETRIC.len(), 4);
        assert_eq!(ReferenceKind::default(), ReferenceKind::Helix);
    }

    #[test]
    fn from_code_gives_each_parametric_kind_and_refuses_the_table() {
        // A parameter can select helix, external, hold and route; a table needs a file.
        for (c, _) in ReferenceKind::PARAMETRIC {
            assert_eq!(ReferenceSource::from_code(*c).unwrap().code(), *c);
        }
        assert_eq!(ReferenceSource::from_code(1).unwrap(), ReferenceSource::default());
        assert_eq!(ReferenceSource::from_code(5).unwrap_err().field, "reference_source");
        assert_eq!(ReferenceSource::from_code(-3).unwrap_err().value, -3.0);
    }
}
