//! The entry points that exchange variable values: fmi2Get/SetReal, Integer, Boolean through one
//! generic pair over the [`Scalar`] kinds, and fmi2Get/SetString (these models have no String
//! variables).
use super::*;

/// An FMI 2 scalar type: its C type, its kind in the variable table, its get/set functions.
pub trait Scalar {
    /// The C type of the values array.
    type C: Copy;
    /// The table kind.
    const KIND: Kind;
    /// `fmi2Get<type>`.
    const GET: Function;
    /// `fmi2Set<type>`.
    const SET: Function;
    /// The C value of a table value of this kind.
    fn to_c(v: Value) -> Option<Self::C>;
    /// The table value of a C value.
    fn from_c(x: Self::C) -> Value;
}

/// A `Scalar` type `$name` for the C type `$c`, stored as `Value::$variant`, with the value
/// conversions `|x| to C` and `|x| from C`.
macro_rules! scalar {
    ($name:ident, $c:ty, $variant:ident, $get:ident, $set:ident, |$x:ident| $to:expr, |$y:ident| $from:expr) => {
        #[doc = concat!("fmi2", stringify!($name), " values.")]
        pub enum $name {}
        impl Scalar for $name {
            type C = $c;
            const KIND: Kind = Kind::$variant;
            const GET: Function = Function::$get;
            const SET: Function = Function::$set;
            fn to_c(v: Value) -> Option<$c> {
                if let Value::$variant($x) = v {
                    Some($to)
                } else {
                    None
                }
            }
            fn from_c($y: $c) -> Value {
                Value::$variant($from)
            }
        }
    };
}

scalar!(Real, fmi2Real, Real, GetReal, SetReal, |x| x, |x| x);
scalar!(Integer, fmi2Integer, Integer, GetInteger, SetInteger, |x| x, |x| x);
scalar!(Boolean, fmi2Boolean, Boolean, GetBoolean, SetBoolean, |b| b as fmi2Boolean, |x| x != 0);

/// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get<M: Model, S: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut S::C,
) -> fmi2Status {
    let f = S::GET;
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        let vrs = unsafe { slice(vr, n) };
        i.get(f, S::KIND, vrs, |k, v| {
            if let Some(x) = S::to_c(v) {
                unsafe { *value.add(k) = x };
            }
        })
    })
}

/// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set<M: Model, S: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const S::C,
) -> fmi2Status {
    let f = S::SET;
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        let (vrs, vals) = unsafe { (slice(vr, n), slice(value, n)) };
        i.set(f, S::KIND, vrs, |k| S::from_c(vals[k]))
    })
}

/// fmi2GetString and fmi2SetString (`f`): these models have no String variables, so any value
/// reference is unknown.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn strings<M: Model, T>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        match unsafe { slice(vr, n) }.first() {
            None => OK,
            Some(v) => i.refuse(f, &format!("unknown value reference {v}: {} has no String variables", M::IDENTIFIER)),
        }
    })
}
