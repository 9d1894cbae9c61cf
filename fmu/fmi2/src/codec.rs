//! The one codec of serialised FMU states: typed values to little-endian bytes and back, with a
//! reason for every refusal. Numbers are IEEE-754 bits (bit-exact round trip), flags are one
//! byte that must be 0 or 1, optional parts carry a one-byte tag, strings a length. Each model's
//! saved state is a struct made of these ([`crate::model::Model::Saved`]); [`crate::snapshot`]
//! frames it with the magic, format version, model identifier, GUID and checksum.
use strato_core::schema::{controller_parameters, MODEL};
use strato_core::{ControllerConfig, ControllerState, Freshness, ModelParams, PlantState, ReferencePoint, Vector6};

/// Bytes being written.
#[derive(Debug, Default)]
pub struct Writer {
    /// What has been written.
    pub bytes: Vec<u8>,
}

/// Bytes being read; every read is bounds-checked.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// Reads `bytes` from the start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or("serialized state is truncated")?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
}

/// A value the codec can write and read back exactly.
pub trait Codec: Sized {
    /// Appends the value.
    fn put(&self, w: &mut Writer);
    /// Reads one value; `Err` says what is wrong with the bytes.
    fn take(r: &mut Reader) -> Result<Self, String>;
}

impl Codec for () {
    fn put(&self, _: &mut Writer) {}
    fn take(_: &mut Reader) -> Result<Self, String> {
        Ok(())
    }
}

impl Codec for u8 {
    fn put(&self, w: &mut Writer) {
        w.bytes.push(*self);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        Ok(r.take(1)?[0])
    }
}

/// Little-endian fixed-width integers.
macro_rules! codec_le {
    ($($t:ty),*) => {$(
        impl Codec for $t {
            fn put(&self, w: &mut Writer) {
                w.bytes.extend_from_slice(&self.to_le_bytes());
            }
            fn take(r: &mut Reader) -> Result<Self, String> {
                const N: usize = core::mem::size_of::<$t>();
                Ok(<$t>::from_le_bytes(r.take(N)?.try_into().expect("N bytes")))
            }
        }
    )*};
}
codec_le!(u32, i32, u64);

/// A struct encoded as its fields in the order listed (the order is the layout; keep it the
/// declaration order so that reading the struct tells the format).
#[macro_export]
macro_rules! codec_struct {
    ($t:ty { $($field:ident: $ft:ty),* $(,)? }) => {
        impl $crate::codec::Codec for $t {
            fn put(&self, w: &mut $crate::codec::Writer) {
                $($crate::codec::Codec::put(&self.$field, w);)*
            }
            fn take(r: &mut $crate::codec::Reader) -> Result<Self, String> {
                Ok(Self { $($field: <$ft as $crate::codec::Codec>::take(r)?),* })
            }
        }
    };
}

impl Codec for f64 {
    fn put(&self, w: &mut Writer) {
        self.to_bits().put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        Ok(f64::from_bits(u64::take(r)?))
    }
}

impl Codec for bool {
    fn put(&self, w: &mut Writer) {
        (*self as u8).put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        match u8::take(r)? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!("serialized state has a flag byte {x}, not 0 or 1")),
        }
    }
}

impl<T: Codec> Codec for Option<T> {
    fn put(&self, w: &mut Writer) {
        self.is_some().put(w);
        if let Some(v) = self {
            v.put(w);
        }
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        Ok(if bool::take(r)? { Some(T::take(r)?) } else { None })
    }
}

impl<T: Codec, const N: usize> Codec for [T; N] {
    fn put(&self, w: &mut Writer) {
        for v in self {
            v.put(w);
        }
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        let mut out = Vec::with_capacity(N);
        for _ in 0..N {
            out.push(T::take(r)?);
        }
        Ok(out.try_into().unwrap_or_else(|_| unreachable!("exactly N values")))
    }
}

impl Codec for String {
    fn put(&self, w: &mut Writer) {
        (self.len() as u32).put(w);
        w.bytes.extend_from_slice(self.as_bytes());
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        let n = u32::take(r)? as usize;
        if n > 256 {
            return Err("serialized state has an implausible string length".into());
        }
        String::from_utf8(r.take(n)?.to_vec()).map_err(|_| "serialized state has a non-UTF-8 string".into())
    }
}

impl Codec for Vector6 {
    fn put(&self, w: &mut Writer) {
        for x in self.iter() {
            x.put(w);
        }
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        Ok(Vector6::from(<[f64; 6]>::take(r)?))
    }
}

/// A real that must be finite (a value that passed fmi2SetReal, a state that passed core's
/// checks): anything else is a corrupt or forged state.
pub fn take_finite(r: &mut Reader, what: &str) -> Result<f64, String> {
    let x = f64::take(r)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("non-finite {what} = {x} in serialized state"))
    }
}

/// Every setting of core's parameter table, channel by channel, in table order (so the layout
/// follows the one table that defines the parameters; a new parameter changes the GUID too).
impl Codec for ControllerConfig {
    fn put(&self, w: &mut Writer) {
        for p in controller_parameters() {
            for i in 0..p.channels {
                (p.get)(self, i).put(w);
            }
        }
        self.nominal.put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        let mut c = ControllerConfig::default();
        for p in controller_parameters() {
            for i in 0..p.channels {
                let v = take_finite(r, &p.channel_name(i))?;
                (p.set)(&mut c, i, v);
            }
        }
        c.nominal = ModelParams::take(r)?;
        Ok(c)
    }
}

/// Every model parameter of core's table, in table order.
impl Codec for ModelParams {
    fn put(&self, w: &mut Writer) {
        for p in MODEL.iter() {
            (p.get)(self, 0).put(w);
        }
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        let mut m = ModelParams::strato80();
        for p in MODEL.iter() {
            let v = take_finite(r, p.key)?;
            (p.set)(&mut m, 0, v);
        }
        Ok(m)
    }
}

codec_struct!(ReferencePoint { pos: Vector6, vel: Vector6, acc: Vector6 });
codec_struct!(ControllerState {
    x1_hat: Vector6,
    x2_hat: Vector6,
    d_hat: Vector6,
    lambda1: Vector6,
    lambda2: Vector6,
    interval: [f64; 2],
    d_rate_hat: Vector6,
});
codec_struct!(PlantState { x1: Vector6, nu: Vector6 });

/// Which measurement groups are fresh: one byte, core's bit mask (bit 0 position, bit 1
/// attitude); any other bit is a corrupt state.
impl Codec for Freshness {
    fn put(&self, w: &mut Writer) {
        (self.bits() as u8).put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        match u8::take(r)? {
            b @ 0..=3 => Ok(Freshness::from_bits(u32::from(b))),
            b => Err(format!("serialized state has a freshness byte {b}, not 0 to 3")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip<T: Codec + PartialEq + std::fmt::Debug>(v: T) {
        let mut w = Writer::default();
        v.put(&mut w);
        let mut r = Reader::new(&w.bytes);
        assert_eq!(T::take(&mut r).unwrap(), v);
        assert_eq!(r.remaining(), 0);
    }

    #[test]
    fn values_round_trip_bit_for_bit_and_bad_bytes_are_refused() {
        round_trip(-1e-310f64);
        round_trip(Some(1.5e-300f64));
        round_trip(None::<f64>);
        round_trip([true, false]);
        round_trip(String::from("StratoController"));
        let mut c = ControllerConfig::default();
        c.omega_o[3] = 7.25;
        c.nominal.m = 1234.5;
        round_trip(c);
        round_trip(ControllerState { interval: [0.015, 0.1], ..Default::default() });
        c.measurement_noise = [0.02, 0.02, 0.02, 0.0035, 0.0035, 0.017];
        c.disturbance_rate[5] = 1e-3;
        round_trip(c);
        for bits in 0..4 {
            round_trip(Freshness::from_bits(bits));
        }
        assert!(Freshness::take(&mut Reader::new(&[4])).unwrap_err().contains("freshness byte 4"));
        // A flag that is not 0 or 1, a truncated value, a non-finite parameter: refused, named.
        assert!(bool::take(&mut Reader::new(&[2])).unwrap_err().contains("flag byte 2"));
        assert!(f64::take(&mut Reader::new(&[0; 7])).unwrap_err().contains("truncated"));
        let mut w = Writer::default();
        ControllerConfig::default().put(&mut w);
        w.bytes[0..8].copy_from_slice(&f64::NAN.to_le_bytes());
        let e = ControllerConfig::take(&mut Reader::new(&w.bytes)).unwrap_err();
        assert!(e.contains("non-finite law"), "{e}");
    }
}
