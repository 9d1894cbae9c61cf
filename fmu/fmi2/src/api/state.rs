//! The FMU-state entry points: fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the three
//! of serialization. A state pointer is used only after the registry knows it as a live state of
//! this model, owned by the instance that made it (fmu/README.md, "FMU state").
use super::*;

/// The FMU state behind `s`, if the registry knows it as a live state of model M.
fn snapshot_ref<'a, M: Model>(s: fmi2FMUstate) -> Option<&'a mut Snapshot<M>> {
    let p = s as *mut Snapshot<M>;
    // SAFETY: registered states are Box<Snapshot<M>> from get_fmu_state / de_serialize, not
    // yet freed; calls on one instance are serialised by the FMI contract.
    (!p.is_null() && registry::is_state(p as usize, tag::<M>())).then(|| unsafe { &mut *p })
}

/// A new FMU state owned by instance `owner`.
fn new_snapshot<M: Model>(s: Snapshot<M>, owner: *const Instance<M>) -> fmi2FMUstate {
    let p = Box::into_raw(Box::new(s));
    registry::add_state(p as usize, tag::<M>(), owner as usize);
    p as fmi2FMUstate
}

/// fmi2GetFMUstate: a new state, or the given one updated in place.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::GetFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, state);
        let snap = i.snapshot();
        let existing = unsafe { *state };
        if existing.is_null() {
            unsafe { *state = new_snapshot(snap, i) };
        } else if let Some(old) = snapshot_ref::<M>(existing) {
            *old = snap;
        } else {
            return i.refuse(f, "*FMUstate is neither NULL nor a state of this model");
        }
        i.logger.event(&format!("FMU state saved at t = {} s", i.time()));
        OK
    })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let f = Function::SetFMUstate;
    guarded!(c, M, f, |i| {
        match snapshot_ref::<M>(state) {
            Some(s) => {
                i.restore(s);
                OK
            }
            None => i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER)),
        }
    })
}

/// fmi2FreeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::FreeFMUstate;
    guarded!(c, M, f, |i| {
        if state.is_null() || unsafe { *state }.is_null() {
            return OK;
        }
        let p = unsafe { *state } as *mut Snapshot<M>;
        if !registry::remove_state(p as usize, tag::<M>()) {
            return i.refuse(f, &format!("FMUstate is not a live state of {}", M::IDENTIFIER));
        }
        // SAFETY: the registry knew it as live: created by Box::into_raw in new_snapshot.
        drop(unsafe { Box::from_raw(p) });
        unsafe { *state = std::ptr::null_mut() };
        OK
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialized_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    let f = Function::SerializedFMUstateSize;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, size);
        match snapshot_ref::<M>(state) {
            Some(s) => {
                unsafe { *size = s.encode(i.table()).len() };
                OK
            }
            None => i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER)),
        }
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialize<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Function::SerializeFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, size, buffer);
        let Some(s) = snapshot_ref::<M>(state) else {
            return i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER));
        };
        let bytes = s.encode(i.table());
        if bytes.len() != size {
            return i.refuse(
                f,
                &format!(
                    "buffer of {size} bytes; the state needs exactly {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                ),
            );
        }
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer as *mut u8, size) };
        OK
    })
}

/// fmi2DeSerializeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn de_serialize<M: Model>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::DeSerializeFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, state);
        require!(i, f, size, buffer);
        let bytes = unsafe { slice(buffer as *const u8, size) };
        match Snapshot::<M>::decode(bytes, i.table()) {
            Ok(s) => {
                let existing = unsafe { *state };
                match snapshot_ref::<M>(existing) {
                    Some(old) => *old = s,
                    None => unsafe { *state = new_snapshot(s, i) },
                }
                OK
            }
            Err(why) => i.refuse(f, &why),
        }
    })
}
