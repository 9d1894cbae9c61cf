//! The C config structs that mirror a core struct (`strato_controller_config` its
//! `ControllerConfig` settings, `strato_model_params` all of `ModelParams`, `strato_wind` the
//! `[wind]` table's `WindConfig`) name their fields as
//! the keys of core's parameter table (`strato_core::schema`). The conversion both ways is written
//! once, here, over that table and its accessors: each struct only lists its field names (in
//! [`mirror!`]), so no field is copied by hand anywhere.
use strato_core::schema::{Kind, Parameter};
use strato_core::ConfigError;

/// A C field that holds one parameter: a double, three or six doubles (one per channel), a
/// whole number or an int code.
pub(crate) trait Field {
    /// The value of channel i (a code as a double).
    fn get(&self, i: usize) -> f64;
    /// Sets channel i (a code from its double, which core's accessor gave exactly).
    fn set(&mut self, i: usize, v: f64);
}

impl Field for f64 {
    fn get(&self, _: usize) -> f64 {
        *self
    }
    fn set(&mut self, _: usize, v: f64) {
        *self = v;
    }
}

impl Field for [f64; 6] {
    fn get(&self, i: usize) -> f64 {
        self[i]
    }
    fn set(&mut self, i: usize, v: f64) {
        self[i] = v;
    }
}

impl Field for [f64; 3] {
    fn get(&self, i: usize) -> f64 {
        self[i]
    }
    fn set(&mut self, i: usize, v: f64) {
        self[i] = v;
    }
}

/// A whole number (the wind's seed), exchanged as a real by core's table (exact below 2^53;
/// the table refuses larger ones).
impl Field for u64 {
    fn get(&self, _: usize) -> f64 {
        *self as f64
    }
    fn set(&mut self, _: usize, v: f64) {
        *self = v as u64;
    }
}

impl Field for i32 {
    fn get(&self, _: usize) -> f64 {
        f64::from(*self)
    }
    fn set(&mut self, _: usize, v: f64) {
        *self = v as i32;
    }
}

/// A C struct whose fields named by [`mirror!`] are the parameters of `Core` in core's table.
pub(crate) trait Mirror {
    /// The core struct.
    type Core: 'static;
    /// Core's table of its parameters.
    fn table() -> impl Iterator<Item = &'static Parameter<Self::Core>>;
    /// The C field of table key `key`.
    fn field(&self, key: &str) -> Option<&dyn Field>;
    /// The C field of table key `key`, mutably.
    fn field_mut(&mut self, key: &str) -> Option<&mut dyn Field>;
}

/// Implements [`Mirror`] for C struct `$c` of core struct `$core` (table `$table`): the listed
/// fields are named as their table keys (the round-trip tests check that every key has one).
macro_rules! mirror {
    ($c:ty, $core:ty, $table:expr, [$($field:ident),* $(,)?]) => {
        impl $crate::mirror::Mirror for $c {
            type Core = $core;
            fn table() -> impl Iterator<Item = &'static strato_core::schema::Parameter<$core>> {
                $table
            }
            fn field(&self, key: &str) -> Option<&dyn $crate::mirror::Field> {
                match key { $(stringify!($field) => Some(&self.$field),)* _ => None }
            }
            fn field_mut(&mut self, key: &str) -> Option<&mut dyn $crate::mirror::Field> {
                match key { $(stringify!($field) => Some(&mut self.$field),)* _ => None }
            }
        }
    };
}
pub(crate) use mirror;

/// Writes every parameter of `core` into the C struct `out` (its other fields stay as they are).
pub(crate) fn export<M: Mirror>(core: &M::Core, out: &mut M) {
    for p in M::table() {
        if let Some(field) = out.field_mut(p.key) {
            (0..p.channels).for_each(|i| field.set(i, (p.get)(core, i)));
        }
    }
}

/// Sets every parameter of the C struct `c` in `core`: real values as given (core validates them
/// as a whole when it builds), codes only when they are codes, else core's refusal naming the
/// field, the value and the codes.
pub(crate) fn import<M: Mirror>(c: &M, core: &mut M::Core) -> Result<(), ConfigError> {
    for p in M::table() {
        let Some(field) = c.field(p.key) else { continue };
        for i in 0..p.channels {
            match p.kind {
                Kind::Code(_) => p.assign(core, i, field.get(i))?,
                Kind::Real => (p.set)(core, i, field.get(i)),
            }
        }
    }
    Ok(())
}

/// Sets every parameter of the C struct `c` in `core`, each value checked by its table entry
/// first (core's refusal naming the field, the channel, the value and the range): for tables
/// whose checks do not depend on the other fields (the wind's), so that no value is dropped or
/// rounded by its accessor unseen.
pub(crate) fn import_checked<M: Mirror>(c: &M, core: &mut M::Core) -> Result<(), ConfigError> {
    for p in M::table() {
        let Some(field) = c.field(p.key) else { continue };
        for i in 0..p.channels {
            p.assign(core, i, field.get(i))?;
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A core struct whose every channel differs from `base` and from every other channel (a
    /// code takes the first of its codes that is not base's).
    pub(crate) fn all_changed<M: Mirror>(base: &M::Core) -> M::Core
    where
        M::Core: Clone,
    {
        let mut changed = base.clone();
        for (k, p) in M::table().enumerate() {
            for i in 0..p.channels {
                let v = match p.kind {
                    Kind::Code(codes) => {
                        codes.iter().map(|(c, _)| f64::from(*c)).find(|c| *c != (p.get)(base, 0)).unwrap()
                    }
                    Kind::Real => 1.0 + (10 * k + i) as f64,
                };
                (p.set)(&mut changed, i, v);
                assert_eq!((p.get)(&changed, i), v, "{}", p.key);
            }
        }
        changed
    }

    /// Every parameter survives core -> C -> core: a key without its C field would keep base's
    /// value and fail here (a C user would silently run other settings).
    pub(crate) fn round_trips<M: Mirror + Default>(base: M::Core)
    where
        M::Core: Clone + PartialEq + core::fmt::Debug,
    {
        let changed = all_changed::<M>(&base);
        assert_ne!(changed, base);
        let mut c = M::default();
        export(&changed, &mut c);
        let mut back = base;
        import(&c, &mut back).unwrap();
        assert_eq!(back, changed);
    }
}
