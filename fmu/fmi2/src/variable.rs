//! The variable table of an FMU: one row per FMI variable (name, value reference, causality,
//! variability, initial, unit, start, description, allowed range) plus the model's own `role`
//! that says which core quantity the row stands for. `modelDescription.xml`, the HTML
//! documentation, the README table and every get/set derive from this one table.
pub use crate::unit::Unit;
use std::fmt::Write as _;

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

impl Kind {
    /// Position in per-kind arrays.
    pub fn slot(self) -> usize {
        match self {
            Kind::Real => 0,
            Kind::Integer => 1,
            Kind::Boolean => 2,
        }
    }
    /// `Real` / `Integer` / `Boolean` (the XML element).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        }
    }
}

/// FMI causality (the subset these FMUs use).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before the run (and, if tunable, between steps).
    Parameter,
    /// Set by the importer at each communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

impl Causality {
    /// The XML spelling.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI variability (the subset these FMUs use).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation.
    Fixed,
    /// May change between communication points (re-validated when it does).
    Tunable,
    /// Changes only at communication points (sampled-data outputs).
    Discrete,
    /// Continuous-time quantity.
    Continuous,
}

impl Variability {
    /// The XML spelling.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI `initial` attribute; inputs have none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// Computed by the FMU.
    Calculated,
}

impl Initial {
    /// The XML spelling.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// A value of one of the three kinds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
}

impl Value {
    /// The kind of this value.
    pub fn kind(self) -> Kind {
        match self {
            Value::Real(_) => Kind::Real,
            Value::Integer(_) => Kind::Integer,
            Value::Boolean(_) => Kind::Boolean,
        }
    }
    /// As text for documentation (shortest round-trip form for reals).
    pub fn text(self) -> String {
        match self {
            Value::Real(x) => format!("{x:?}"),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone)]
pub struct Variable<R> {
    /// FMI name, e.g. `y.x`, `r1[4]`.
    pub name: String,
    /// Value reference (dense per kind, from 0, in table order).
    pub vr: u32,
    /// Base type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Physical unit.
    pub unit: Unit,
    /// Start value (none for calculated outputs).
    pub start: Option<Value>,
    /// What the variable means.
    pub description: String,
    /// The allowed range in words ("" when any finite value is allowed).
    pub allowed: &'static str,
    /// Integer variables: the allowed closed range.
    pub int_range: Option<(i32, i32)>,
    /// Integer codes with names: an Enumeration in modelDescription.xml, its type's name first.
    pub items: Option<(String, &'static [(i32, &'static str)])>,
    /// The model quantity behind the row.
    pub role: R,
}

impl<R> Variable<R> {
    /// `initial`, implied by the causality (parameters exact, outputs calculated, inputs none).
    pub fn initial(&self) -> Option<Initial> {
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Output => Some(Initial::Calculated),
            Causality::Input => None,
        }
    }

    /// Makes this Integer variable an enumeration of `codes`, its type named `type_name`.
    pub fn enumeration(&mut self, type_name: impl Into<String>, codes: &'static [(i32, &'static str)]) -> &mut Self {
        let lo = codes.iter().map(|c| c.0).min().expect("codes");
        let hi = codes.iter().map(|c| c.0).max().expect("codes");
        self.int_range = Some((lo, hi));
        self.items = Some((type_name.into(), codes));
        self
    }

    /// Description with the allowed range appended, as written to the XML.
    pub fn full_description(&self) -> String {
        if self.allowed.is_empty() {
            self.description.clone()
        } else {
            format!("{} (allowed: {})", self.description, self.allowed)
        }
    }
}

/// Six Real variables of one vector quantity, one per channel (axis or input): the shape most
/// rows of both FMUs share. Channel i indexes the name, unit, start and role alike.
#[derive(Debug, Clone, Copy)]
pub struct Channels<R> {
    /// The variable name of channel i.
    pub name: fn(usize) -> String,
    /// Input or output.
    pub causality: Causality,
    /// Continuous or discrete.
    pub variability: Variability,
    /// Unit per channel.
    pub units: [Unit; 6],
    /// Start value per channel.
    pub start: [f64; 6],
    /// The description of channel i.
    pub description: fn(usize) -> String,
    /// The role of channel i.
    pub role: fn(usize) -> R,
}

/// All variables of one model, with O(1) lookup by (kind, value reference).
#[derive(Debug, Clone)]
pub struct Table<R> {
    rows: Vec<Variable<R>>,
    by_kind: [Vec<usize>; 3],
}

impl<R> Channels<R> {
    /// A group with start 0 on every channel.
    pub fn new(
        causality: Causality,
        variability: Variability,
        units: [Unit; 6],
        name: fn(usize) -> String,
        description: fn(usize) -> String,
        role: fn(usize) -> R,
    ) -> Self {
        Self { name, causality, variability, units, start: [0.0; 6], description, role }
    }

    /// The same group starting at `start`.
    pub fn starting_at(self, start: [f64; 6]) -> Self {
        Self { start, ..self }
    }
}

impl<R: Copy> Table<R> {
    /// An empty table.
    pub fn new() -> Self {
        Self { rows: Vec::new(), by_kind: [Vec::new(), Vec::new(), Vec::new()] }
    }

    /// Appends the six rows of `group`, channel by channel.
    pub fn push_channels(&mut self, group: Channels<R>) {
        for i in 0..6 {
            self.push(
                (group.name)(i),
                group.causality,
                group.variability,
                group.units[i],
                Value::Real(group.start[i]),
                (group.description)(i),
                "",
                (group.role)(i),
            );
        }
    }

    /// Appends a row; its value reference is the next free one of its kind.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        name: impl Into<String>,
        causality: Causality,
        variability: Variability,
        unit: Unit,
        start: Value,
        description: impl Into<String>,
        allowed: &'static str,
        role: R,
    ) -> &mut Variable<R> {
        let kind = start.kind();
        let list = &mut self.by_kind[kind.slot()];
        let vr = list.len() as u32;
        list.push(self.rows.len());
        self.rows.push(Variable {
            name: name.into(),
            vr,
            kind,
            causality,
            variability,
            unit,
            start: if causality == Causality::Output { None } else { Some(start) },
            description: description.into(),
            allowed,
            int_range: None,
            items: None,
            role,
        });
        self.rows.last_mut().expect("just pushed")
    }

    /// The row of (kind, vr).
    #[inline]
    pub fn get(&self, kind: Kind, vr: u32) -> Option<&Variable<R>> {
        self.by_kind[kind.slot()].get(vr as usize).map(|&i| &self.rows[i])
    }

    /// All rows in table (and XML) order.
    pub fn rows(&self) -> &[Variable<R>] {
        &self.rows
    }

    /// A row by name.
    pub fn by_name(&self, name: &str) -> Option<&Variable<R>> {
        self.rows.iter().find(|v| v.name == name)
    }

    /// 1-based XML index of a row (ModelStructure refers to variables by index).
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.rows.iter().position(|v| v.name == name).map(|i| i + 1)
    }

    /// A GUID that changes whenever any row changes (FNV-1a over every column), so that an
    /// importer holding a stale modelDescription.xml is refused at instantiation.
    pub fn guid(&self, model_identifier: &str) -> String {
        let mut text = String::from(model_identifier);
        for v in &self.rows {
            let _ = write!(
                text,
                "|{}:{}:{}:{}:{}:{}:{:?}:{}:{}:{:?}",
                v.name,
                v.vr,
                v.kind.name(),
                v.causality.name(),
                v.variability.name(),
                v.unit.name(),
                v.start,
                v.description,
                v.allowed,
                v.items
            );
        }
        let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
        for b in text.bytes() {
            h ^= b as u128;
            h = h.wrapping_mul(0x0000000001000000000000000000013B);
        }
        let x = format!("{h:032x}");
        format!("{{{}-{}-{}-{}-{}}}", &x[0..8], &x[8..12], &x[12..16], &x[16..20], &x[20..32])
    }
}

impl<R: Copy> Default for Table<R> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_dense_per_kind() {
        // Lookup by value reference is an index: VRs must count up from 0 within each kind.
        let mut t = Table::new();
        t.push("a", Causality::Input, Variability::Continuous, Unit::Metre, Value::Real(0.0), "", "", 0);
        t.push("b", Causality::Parameter, Variability::Fixed, Unit::One, Value::Integer(1), "", "", 1);
        t.push("c", Causality::Output, Variability::Discrete, Unit::Newton, Value::Real(0.0), "", "", 2);
        assert_eq!(t.get(Kind::Real, 1).unwrap().name, "c");
        assert_eq!(t.get(Kind::Integer, 0).unwrap().name, "b");
        assert!(t.get(Kind::Real, 2).is_none() && t.get(Kind::Boolean, 0).is_none());
        assert_eq!(t.get(Kind::Real, 1).unwrap().start, None, "outputs have no start");
        let g = t.guid("X");
        assert_eq!(g.len(), 38);
        t.push("d", Causality::Input, Variability::Continuous, Unit::Metre, Value::Real(0.0), "", "", 3);
        assert_ne!(t.guid("X"), g, "a changed table must change the GUID");
    }
}
