//! The handles this library gave out and has not freed: instances (fmi2Instantiate) and FMU
//! states (fmi2GetFMUstate, fmi2DeSerializeFMUstate). Every entry point looks its pointer up here
//! before touching it, by address only, so a freed, foreign or stale pointer is refused with
//! fmi2Error without reading the memory it points to. FMU states are owned by the instance that
//! made them: fmi2FreeInstance frees those the importer did not.
//!
//! Each entry carries the model's tag, so that in a process holding both models' code (the
//! runtime's own tests) a controller handle given to the airship's functions is refused too.
use std::collections::BTreeMap;
use std::sync::{Mutex, RwLock};

/// Live instances: address -> model tag.
static INSTANCES: RwLock<BTreeMap<usize, u64>> = RwLock::new(BTreeMap::new());
/// Live FMU states: address -> (model tag, owning instance).
static STATES: Mutex<BTreeMap<usize, (u64, usize)>> = Mutex::new(BTreeMap::new());

/// A tag per model (FNV-1a of its identifier).
pub fn tag(identifier: &str) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in identifier.as_bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

// A panic never happens while a lock is held (the maps only insert, look up and remove), so a
// poisoned lock still holds consistent data.
fn instances_read() -> std::sync::RwLockReadGuard<'static, BTreeMap<usize, u64>> {
    INSTANCES.read().unwrap_or_else(|e| e.into_inner())
}
fn instances_write() -> std::sync::RwLockWriteGuard<'static, BTreeMap<usize, u64>> {
    INSTANCES.write().unwrap_or_else(|e| e.into_inner())
}
fn states() -> std::sync::MutexGuard<'static, BTreeMap<usize, (u64, usize)>> {
    STATES.lock().unwrap_or_else(|e| e.into_inner())
}

/// An empty map gives its node back: an importer that unloads the library after freeing
/// everything (dlclose, FreeLibrary) must not lose the memory the static map held.
fn release_if_empty<V>(map: &mut BTreeMap<usize, V>) {
    if map.is_empty() {
        drop(std::mem::take(map));
    }
}

/// Records a new instance.
pub fn add_instance(addr: usize, tag: u64) {
    instances_write().insert(addr, tag);
}

/// Whether `addr` is a live instance of the model with `tag`.
#[inline]
pub fn is_instance(addr: usize, tag: u64) -> bool {
    instances_read().get(&addr) == Some(&tag)
}

/// Forgets an instance; returns false if it was not live (nothing to free), else the states it
/// still owned, which the caller frees.
pub fn remove_instance(addr: usize, tag: u64) -> Option<Vec<usize>> {
    {
        let mut live = instances_write();
        if live.get(&addr) != Some(&tag) {
            return None;
        }
        live.remove(&addr);
        release_if_empty(&mut live);
    }
    let mut s = states();
    let owned: Vec<usize> = s.iter().filter(|(_, (_, owner))| *owner == addr).map(|(a, _)| *a).collect();
    for a in &owned {
        s.remove(a);
    }
    release_if_empty(&mut s);
    Some(owned)
}

/// Records a new FMU state made by instance `owner`.
pub fn add_state(addr: usize, tag: u64, owner: usize) {
    states().insert(addr, (tag, owner));
}

/// Whether `addr` is a live FMU state of the model with `tag`.
pub fn is_state(addr: usize, tag: u64) -> bool {
    states().get(&addr).is_some_and(|(t, _)| *t == tag)
}

/// Forgets an FMU state; false if it was not live.
pub fn remove_state(addr: usize, tag: u64) -> bool {
    let mut s = states();
    if s.get(&addr).is_some_and(|(t, _)| *t == tag) {
        s.remove(&addr);
        release_if_empty(&mut s);
        true
    } else {
        false
    }
}

/// (live instances, live FMU states) of the model with `tag` in this process: what a leak check
/// needs.
pub fn counts(tag: u64) -> (usize, usize) {
    (instances_read().values().filter(|t| **t == tag).count(), states().values().filter(|(t, _)| *t == tag).count())
}
