//! FMU state (fmi2GetFMUstate & co.): an in-memory snapshot of an instance, and its serialised
//! form. The bytes are the magic, the format version, the model identifier and the table's GUID,
//! then the typed state through the one [`crate::codec`] (FMI phase, times, the model's
//! [`Model::Saved`] struct: no pointers, so it restores in another process), then an FNV-1a
//! checksum of all that. A wrong-size, truncated, extended, corrupted or foreign buffer is
//! refused with the reason.
use crate::codec::{Codec, Reader, Writer};
use crate::machine::Phase;
use crate::model::Model;
use crate::variable::Table;

/// First bytes of every serialised state.
pub const MAGIC: [u8; 16] = *b"STRATO-FMU-STATE";
/// Format version (bump when the layout changes). 2: the controller's state carries the last
/// committed interval. 3: typed states through one codec (flags are bytes, optional parts
/// tagged, parameters in the order of core's parameter table). 4: the controller's hold_output
/// and its held sample; the airship's values before its built flag. 5: the controller's state
/// carries the interval since the last correction per measurement group (two reals, core's
/// `ControllerState.interval`), its configuration the parameters measurement_noise[1..6] and
/// disturbance_rate[1..6] (core's table), and the freshness inputs (one byte, core's bit mask).
/// 6: the airship's values carry its wind inputs and wind-field parameters. 7: the
/// controller's values carry the hold and route parameters. 8: the controller's state carries
/// D's rate estimate (`ControllerState.d_rate_hat`, the ramp disturbance model) and its
/// configuration disturbance_model and disturbance_rate_change[1..6] (core's table).
pub const VERSION: u32 = 8;

/// Everything an instance needs to resume: FMI phase, time, the model (variables and state).
#[derive(Debug, Clone)]
pub struct Snapshot<M: Model> {
    /// The FMI state-machine phase.
    pub phase: Phase,
    /// FMU time.
    pub time: f64,
    /// SetupExperiment start time.
    pub start_time: f64,
    /// SetupExperiment stop time.
    pub stop_time: Option<f64>,
    /// The model.
    pub model: M,
}

fn fnv64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

impl Codec for Phase {
    fn put(&self, w: &mut Writer) {
        (*self as u32).put(w);
    }
    fn take(r: &mut Reader) -> Result<Self, String> {
        Phase::from_bits(u32::take(r)?).ok_or_else(|| "invalid FMI phase in serialized state".into())
    }
}

impl<M: Model> Snapshot<M> {
    /// A snapshot of these parts.
    pub fn new(phase: Phase, time: f64, start_time: f64, stop_time: Option<f64>, model: M) -> Self {
        Self { phase, time, start_time, stop_time, model }
    }

    /// The serialised form.
    pub fn encode(&self, table: &Table<M::Role>) -> Vec<u8> {
        let mut w = Writer { bytes: Vec::with_capacity(2048) };
        w.bytes.extend_from_slice(&MAGIC);
        VERSION.put(&mut w);
        M::IDENTIFIER.to_string().put(&mut w);
        table.guid(M::IDENTIFIER).put(&mut w);
        self.phase.put(&mut w);
        self.time.put(&mut w);
        self.start_time.put(&mut w);
        self.stop_time.put(&mut w);
        self.model.save().put(&mut w);
        let sum = fnv64(&w.bytes);
        sum.put(&mut w);
        w.bytes
    }

    /// Parses a serialised state of model M; the error says what is wrong with the bytes.
    pub fn decode(bytes: &[u8], table: &Table<M::Role>) -> Result<Self, String> {
        if bytes.len() < MAGIC.len() + 4 + 8 {
            return Err(format!("{} bytes is too short to be a serialized FMU state", bytes.len()));
        }
        if bytes[..16] != MAGIC {
            return Err("not a serialized Strato FMU state (wrong magic)".into());
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        let mut r = Reader::new(body);
        r.take(MAGIC.len())?;
        let version = u32::take(&mut r)?;
        if version != VERSION {
            return Err(format!("serialized state format version {version}, this FMU reads version {VERSION}"));
        }
        let id = String::take(&mut r)?;
        if id != M::IDENTIFIER {
            return Err(format!("serialized state of model {id:?}, this FMU is {}", M::IDENTIFIER));
        }
        let guid = String::take(&mut r)?;
        if guid != table.guid(M::IDENTIFIER) {
            return Err(format!("serialized state of another version of {} (GUID {guid})", M::IDENTIFIER));
        }
        if u64::from_le_bytes(sum.try_into().expect("8 bytes")) != fnv64(body) {
            return Err("serialized state is corrupted or truncated (checksum mismatch)".into());
        }
        let phase = Phase::take(&mut r)?;
        let (time, start_time) = (f64::take(&mut r)?, f64::take(&mut r)?);
        let stop_time = <Option<f64> as Codec>::take(&mut r)?;
        if !(time.is_finite() && start_time.is_finite() && stop_time.is_none_or(f64::is_finite)) {
            return Err("non-finite time in serialized state".into());
        }
        let model = M::load(M::Saved::take(&mut r)?)?;
        if r.remaining() != 0 {
            return Err(format!("{} unexpected bytes after the serialized state", r.remaining()));
        }
        Ok(Self::new(phase, time, start_time, stop_time, model))
    }
}
