//! Call-sequence fuzzing of the FMI entry points (the functions the export macro gives their
//! standard names): random sequences of every fmi2 function with random arguments (NaN, inf,
//! huge and negative values, unknown value references, steps off the FMU's time, FMU states
//! got, set, serialised, corrupted and freed in any order, freed instances and made-up pointers,
//! resets anywhere), for both models, with a fixed seed. After every call the status must be one
//! the FMI state table and the function's documented statuses allow (fmu/README.md); the test
//! tracks the state the FMU must be in from the statuses. At the end of a sequence every live
//! instance is reset and must then run exactly like a fresh one, and nothing stays allocated.
//!
//! `STRATO_FUZZ_CASES` sets the number of sequences (default 10 000; tests/fmu/run.sh runs a
//! sample under valgrind with fewer).
mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::ffi::{c_char, c_void, CString};
use strato_airship::AirshipModel;
use strato_controller::ControllerModel;
use strato_fmi2::api;
use strato_fmi2::instance::TIME_TOLERANCE;
use strato_fmi2::machine::{Function, Phase};
use strato_fmi2::model::Model;
use strato_fmi2::registry;
use strato_fmi2::sys::*;
use strato_fmi2::variable::{Causality, Kind, Table, Variability};

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// One FMI call with its (random) arguments. Indices pick an instance or state slot modulo the
/// number of slots, so freed ones are picked again too.
#[derive(Debug, Clone)]
enum Op {
    Instantiate { name: u8, kind: u8, guid_ok: bool },
    Free(usize),
    Logging(usize, bool, u8),
    Setup(usize, f64, Option<f64>),
    Enter(usize),
    Exit(usize),
    Terminate(usize),
    Reset(usize),
    GetReal(usize, Vec<u32>),
    GetInteger(usize, Vec<u32>),
    GetBoolean(usize, Vec<u32>),
    GetString(usize, Vec<u32>),
    SetReal(usize, Vec<(u32, f64)>),
    SetInteger(usize, Vec<(u32, i32)>),
    SetBoolean(usize, Vec<(u32, bool)>),
    SetString(usize, usize),
    DoStep(usize, f64, f64),
    Status(usize, u8, u32),
    Unsupported(usize, u8),
    GetState(usize, usize),
    SetState(usize, usize),
    FreeState(usize, usize),
    Serialize(usize, usize, i8, Option<usize>),
    MadeUpPointer(u8),
}

impl Op {
    /// The index of the instance the call is on (None: the calls that make or fake one).
    fn instance(&self) -> Option<usize> {
        match *self {
            Op::Instantiate { .. } | Op::MadeUpPointer(_) => None,
            Op::Free(i)
            | Op::Logging(i, ..)
            | Op::Setup(i, ..)
            | Op::Enter(i)
            | Op::Exit(i)
            | Op::Terminate(i)
            | Op::Reset(i)
            | Op::GetReal(i, _)
            | Op::GetInteger(i, _)
            | Op::GetBoolean(i, _)
            | Op::GetString(i, _)
            | Op::SetReal(i, _)
            | Op::SetInteger(i, _)
            | Op::SetBoolean(i, _)
            | Op::SetString(i, _)
            | Op::DoStep(i, ..)
            | Op::Status(i, ..)
            | Op::Unsupported(i, _)
            | Op::GetState(i, _)
            | Op::SetState(i, _)
            | Op::FreeState(i, _)
            | Op::Serialize(i, ..) => Some(i),
        }
    }
}

fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0e4..2.0e4f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(0.0), Just(-0.0), Just(5e-324), Just(1e-12)],
        2 => -3.0..3.0f64,
    ]
}

fn step() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(0.01),
        2 => 1e-4..0.2f64,
        1 => Just(0.0),
        1 => Just(-0.01),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(5.0),
    ]
}

/// Value references: mostly valid ones of the kind, sometimes just past the end or absurd.
fn vr(n: u32) -> impl Strategy<Value = u32> {
    prop_oneof![8 => 0..n.max(1), 1 => n..n + 3, 1 => Just(u32::MAX)]
}

fn op(reals: u32, ints: u32, bools: u32) -> impl Strategy<Value = Op> {
    let i = 0usize..4;
    let s = 0usize..4;
    prop_oneof![
        1 => (0u8..4, 0u8..3, prop::bool::weighted(0.9)).prop_map(|(name, kind, guid_ok)| Op::Instantiate { name, kind, guid_ok }),
        1 => i.clone().prop_map(Op::Free),
        1 => (i.clone(), any::<bool>(), 0u8..4).prop_map(|(c, on, k)| Op::Logging(c, on, k)),
        3 => (i.clone(), prop_oneof![4 => Just(0.0), 1 => real()], prop::option::weighted(0.3, prop_oneof![Just(1.0), Just(100.0), real()]))
            .prop_map(|(c, t, stop)| Op::Setup(c, t, stop)),
        4 => i.clone().prop_map(Op::Enter),
        4 => i.clone().prop_map(Op::Exit),
        1 => i.clone().prop_map(Op::Terminate),
        2 => i.clone().prop_map(Op::Reset),
        4 => (i.clone(), prop::collection::vec(vr(reals), 0..6)).prop_map(|(c, v)| Op::GetReal(c, v)),
        1 => (i.clone(), prop::collection::vec(vr(ints), 0..3)).prop_map(|(c, v)| Op::GetInteger(c, v)),
        1 => (i.clone(), prop::collection::vec(vr(bools), 0..2)).prop_map(|(c, v)| Op::GetBoolean(c, v)),
        1 => (i.clone(), prop::collection::vec(vr(1), 0..2)).prop_map(|(c, v)| Op::GetString(c, v)),
        5 => (i.clone(), prop::collection::vec((vr(reals), real()), 0..4)).prop_map(|(c, v)| Op::SetReal(c, v)),
        2 => (i.clone(), prop::collection::vec((vr(ints), prop_oneof![0i32..5, any::<i32>()]), 0..3)).prop_map(|(c, v)| Op::SetInteger(c, v)),
        1 => (i.clone(), prop::collection::vec((vr(bools), any::<bool>()), 0..2)).prop_map(|(c, v)| Op::SetBoolean(c, v)),
        1 => (i.clone(), 0usize..2).prop_map(|(c, n)| Op::SetString(c, n)),
        10 => (i.clone(), prop_oneof![8 => Just(0.0), 1 => Just(1e-3), 1 => Just(-1e-3), 1 => Just(f64::NAN)], step())
            .prop_map(|(c, dt, h)| Op::DoStep(c, dt, h)),
        2 => (i.clone(), 0u8..5, 0u32..5).prop_map(|(c, f, k)| Op::Status(c, f, k)),
        1 => (i.clone(), 0u8..4).prop_map(|(c, f)| Op::Unsupported(c, f)),
        3 => (i.clone(), s.clone()).prop_map(|(c, k)| Op::GetState(c, k)),
        3 => (i.clone(), s.clone()).prop_map(|(c, k)| Op::SetState(c, k)),
        2 => (i.clone(), s.clone()).prop_map(|(c, k)| Op::FreeState(c, k)),
        2 => (i.clone(), s, prop_oneof![6 => Just(0i8), 1 => -2i8..3], prop::option::weighted(0.3, 0usize..4096))
            .prop_map(|(c, k, d, x)| Op::Serialize(c, k, d, x)),
        1 => (0u8..3).prop_map(Op::MadeUpPointer),
    ]
}

/// Collects the statuses of logged messages into the Vec behind the environment pointer. The
/// FMU always passes "%s" and one string, which on x86-64 arrives as a sixth fixed argument.
unsafe extern "C" fn record(
    env: *mut c_void,
    _: *const c_char,
    status: fmi2Status,
    _: *const c_char,
    fmt: *const c_char,
    _: *const c_char,
) {
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(fmt) }.to_bytes(), b"%s", "messages never go through the format");
    unsafe { &mut *(env as *mut Vec<fmi2Status>) }.push(status);
}

/// What the test knows an instance must be.
struct Inst {
    c: fmi2Component,
    alive: bool,
    phase: Phase,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// Status logging switched off by a random fmi2SetDebugLogging.
    quiet: bool,
    // Boxed: the FMU holds a pointer to the Vec itself, which must not move with the Inst.
    #[allow(clippy::box_collection)]
    log: Box<Vec<fmi2Status>>,
}

/// A state handle the importer holds: what it recorded, and whether it is still live.
struct State {
    ptr: fmi2FMUstate,
    alive: bool,
    owner: usize,
    phase: Phase,
    time: f64,
    start: f64,
    stop: Option<f64>,
}

impl State {
    /// A live state of instance `owner`, recording what the instance was when it was got.
    fn live(ptr: fmi2FMUstate, owner: usize, phase: Phase, time: f64, start: f64, stop: Option<f64>) -> Self {
        State { ptr, alive: true, owner, phase, time, start, stop }
    }
}

struct Run<M: Model> {
    table: Table<M::Role>,
    guid: CString,
    insts: Vec<Inst>,
    states: Vec<State>,
    calls: usize,
    /// How many calls returned each status on a live instance in a state that allows them, and
    /// how many were refused as illegal or on a freed instance (the run's coverage).
    seen: [usize; 5],
}

impl<M: Model> Run<M> {
    fn new() -> Self {
        let table = M::table();
        let guid = CString::new(table.guid(M::IDENTIFIER)).unwrap();
        Self { table, guid, insts: Vec::new(), states: Vec::new(), calls: 0, seen: [0; 5] }
    }

    fn count(&self, kind: Kind) -> u32 {
        self.table.rows().iter().filter(|v| v.kind == kind).count() as u32
    }

    /// Instantiates; `valid` arguments must give an instance, anything else NULL.
    fn instantiate(&mut self, name: u8, kind: u8, guid_ok: bool) {
        let mut log = Box::new(Vec::new());
        let cb = common::callbacks(record, &mut *log);
        let names: [Option<&std::ffi::CStr>; 4] = [None, Some(c""), Some(c"fuzz"), Some(c"with % sign")];
        let name_ptr = names[name as usize].map_or(std::ptr::null(), |s| s.as_ptr());
        let kinds = [fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange, 7];
        let guid = if guid_ok { self.guid.as_ptr() } else { c"{00000000-0000-0000-0000-000000000000}".as_ptr() };
        // The FMU copies the callback struct; only the log it points to must outlive the instance.
        let c = unsafe { api::instantiate::<M>(name_ptr, kinds[kind as usize], guid, c"".as_ptr(), &cb, 0, 0) };
        self.calls += 1;
        let valid = name >= 2 && kind == 0 && guid_ok;
        assert_eq!(!c.is_null(), valid, "fmi2Instantiate(name {name}, kind {kind}, guid ok {guid_ok})");
        if !valid && name >= 1 {
            assert!(!log.is_empty(), "a refused instantiation says why");
        }
        if valid {
            self.forget_address(c as usize);
            self.insts.push(Inst {
                c,
                alive: true,
                phase: Phase::Instantiated,
                time: 0.0,
                start: 0.0,
                stop: None,
                quiet: false,
                log,
            });
        }
    }

    /// A new handle may reuse the address of a freed one; the test's stale copies of that address
    /// then become made-up pointers (which the FMU never gave out), so that they stay stale.
    fn forget_address(&mut self, addr: usize) {
        let mut fake = 0x1000 + 16 * (self.insts.len() + self.states.len());
        for i in self.insts.iter_mut().filter(|i| !i.alive && i.c as usize == addr) {
            i.c = fake as fmi2Component;
            fake += 8;
        }
        for s in self.states.iter_mut().filter(|s| !s.alive && s.ptr as usize == addr) {
            s.ptr = fake as fmi2FMUstate;
            fake += 8;
        }
    }

    fn new_state(&mut self, rec: State) {
        self.forget_address(rec.ptr as usize);
        self.states.push(rec);
    }

    fn free_instance(&mut self, k: usize) {
        let inst = &mut self.insts[k];
        unsafe { api::free_instance::<M>(inst.c) };
        self.calls += 1;
        if inst.alive {
            inst.alive = false;
            // The instance's states went with it.
            for s in self.states.iter_mut().filter(|s| s.owner == k) {
                s.alive = false;
            }
        }
    }

    /// Checks one call's status: illegal calls and dead instances get Error and change nothing;
    /// legal calls get one of `allowed`; a refusal of a live instance is logged.
    fn check(
        &mut self,
        k: usize,
        f: Function,
        status: fmi2Status,
        allowed: &[fmi2Status],
        before: usize,
        what: &str,
    ) -> bool {
        self.calls += 1;
        let inst = &self.insts[k];
        assert!(status <= fmi2Status_fmi2Error, "{what}: status {status} (never Warning, Fatal, Pending)");
        if !inst.alive {
            assert_eq!(status, ERROR, "{what} on a freed instance");
            self.seen[4] += 1;
            return false;
        }
        if !f.allowed_in(inst.phase) {
            assert_eq!(status, ERROR, "{what} is illegal in {}", inst.phase.name());
            assert!(inst.quiet || inst.log.len() > before, "{what}: an illegal call is logged");
            self.seen[3] += 1;
            return false;
        }
        self.seen[[0, 0, 1, 2][status as usize]] += 1;
        assert!(allowed.contains(&status), "{what} in {}: status {status}, allowed {allowed:?}", inst.phase.name());
        if status != OK && !inst.quiet {
            assert!(inst.log.len() > before, "{what}: status {status} without a logged reason");
        }
        true
    }

    /// For a call on the state in slot `slot`: the slot's index and what the call must return (OK
    /// on a live state, Error on a freed one). None while the importer holds no state.
    fn on_state(&self, slot: usize) -> Option<(usize, &'static [fmi2Status])> {
        if self.states.is_empty() {
            return None;
        }
        let j = slot % self.states.len();
        Some((j, if self.states[j].alive { &[OK] } else { &[ERROR] }))
    }

    fn settable(&self, phase: Phase, causality: Causality, variability: Variability) -> bool {
        use Phase::*;
        match (causality, variability) {
            (Causality::Output, _) => false,
            (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => {
                matches!(phase, Instantiated | InitializationMode | StepComplete)
            }
            (Causality::Parameter, _) => matches!(phase, Instantiated | InitializationMode),
        }
    }

    fn exec(&mut self, op: &Op) {
        let n = self.insts.len();
        let pick = |i: usize| i % n.max(1);
        match *op {
            Op::Instantiate { name, kind, guid_ok } => return self.instantiate(name, kind, guid_ok),
            Op::MadeUpPointer(which) => {
                // Pointers this library never gave out: refused without being read.
                let fake = [0x10usize, 0xdead_beef_0000, usize::MAX & !7][which as usize] as fmi2Component;
                let mut v = [0.0];
                assert_eq!(unsafe { api::get::<M, api::Real>(fake, [0].as_ptr(), 1, v.as_mut_ptr()) }, ERROR);
                assert_eq!(unsafe { api::do_step::<M>(fake, 0.0, 0.01, 1) }, ERROR);
                assert_eq!(unsafe { api::set_fmu_state::<M>(fake, fake) }, ERROR);
                unsafe { api::free_instance::<M>(fake) };
                if n > 0 && self.insts[0].alive {
                    let c = self.insts[0].c;
                    assert_eq!(unsafe { api::set_fmu_state::<M>(c, fake) }, ERROR, "a made-up FMU state");
                    let mut p = fake;
                    assert_eq!(unsafe { api::free_fmu_state::<M>(c, &mut p) }, ERROR);
                    assert_eq!(p, fake, "nothing written on refusal");
                }
                self.calls += 5;
                return;
            }
            _ => {}
        }
        if n == 0 {
            return self.instantiate(2, 0, true);
        }
        // Every other call is on an instance: the one its index picks.
        let k = pick(op.instance().expect("a call on an instance"));
        let (c, before) = (self.insts[k].c, self.insts[k].log.len());
        match op {
            Op::Instantiate { .. } | Op::MadeUpPointer(_) => unreachable!(),
            Op::Free(_) => self.free_instance(k),
            Op::Logging(_, on, which) => {
                let cats: Vec<&std::ffi::CStr> = match which {
                    0 => vec![],
                    1 => vec![c"logEvents"],
                    2 => vec![c"logStatusError", c"logStatusWarning"],
                    _ => vec![c"noSuchCategory"],
                };
                let ptrs: Vec<*const c_char> = cats.iter().map(|c| c.as_ptr()).collect();
                let s = unsafe { api::set_debug_logging::<M>(c, *on as i32, ptrs.len(), ptrs.as_ptr()) };
                let want: &[fmi2Status] = if *which == 3 { &[ERROR] } else { &[OK] };
                if self.check(k, Function::SetDebugLogging, s, want, before, "fmi2SetDebugLogging")
                    && !on
                    && *which != 1
                    && s == OK
                {
                    self.insts[k].quiet = true;
                }
            }
            Op::Setup(_, start, stop) => {
                let s = unsafe {
                    api::setup_experiment::<M>(c, 0, 0.0, *start, stop.is_some() as i32, stop.unwrap_or(0.0))
                };
                let valid = start.is_finite() && stop.is_none_or(|t| t.is_finite() && t >= *start);
                let want: &[fmi2Status] = if valid { &[OK] } else { &[ERROR] };
                if self.check(k, Function::SetupExperiment, s, want, before, "fmi2SetupExperiment") && s == OK {
                    let inst = &mut self.insts[k];
                    (inst.start, inst.time, inst.stop) = (*start, *start, *stop);
                }
            }
            Op::Enter(_) => {
                let s = unsafe { api::enter_initialization_mode::<M>(c) };
                if self.check(k, Function::EnterInitializationMode, s, &[OK], before, "fmi2EnterInitializationMode") {
                    let inst = &mut self.insts[k];
                    (inst.phase, inst.time) = (Phase::InitializationMode, inst.start);
                }
            }
            Op::Exit(_) => {
                let s = unsafe { api::exit_initialization_mode::<M>(c) };
                if self.check(
                    k,
                    Function::ExitInitializationMode,
                    s,
                    &[OK, ERROR],
                    before,
                    "fmi2ExitInitializationMode",
                ) {
                    self.insts[k].phase = if s == OK { Phase::StepComplete } else { Phase::Error };
                }
            }
            Op::Terminate(_) => {
                let s = unsafe { api::terminate::<M>(c) };
                if self.check(k, Function::Terminate, s, &[OK], before, "fmi2Terminate") {
                    self.insts[k].phase = Phase::Terminated;
                }
            }
            Op::Reset(_) => {
                let s = unsafe { api::reset::<M>(c) };
                if self.check(k, Function::Reset, s, &[OK], before, "fmi2Reset") {
                    let inst = &mut self.insts[k];
                    (inst.phase, inst.time, inst.start, inst.stop, inst.quiet) =
                        (Phase::Instantiated, 0.0, 0.0, None, false);
                }
            }
            Op::GetReal(_, vrs) | Op::GetInteger(_, vrs) | Op::GetBoolean(_, vrs) | Op::GetString(_, vrs) => {
                let (f, kind) = match op {
                    Op::GetReal(..) => (Function::GetReal, Some(Kind::Real)),
                    Op::GetInteger(..) => (Function::GetInteger, Some(Kind::Integer)),
                    Op::GetBoolean(..) => (Function::GetBoolean, Some(Kind::Boolean)),
                    _ => (Function::GetString, None),
                };
                let known = kind.is_some_and(|kind| vrs.iter().all(|&v| self.table.get(kind, v).is_some()));
                let sentinel = -7.25;
                let mut reals = vec![sentinel; vrs.len()];
                let mut ints = vec![-7i32; vrs.len()];
                let mut strs = vec![std::ptr::null::<c_char>(); vrs.len()];
                let s = unsafe {
                    match f {
                        Function::GetReal => api::get::<M, api::Real>(c, vrs.as_ptr(), vrs.len(), reals.as_mut_ptr()),
                        Function::GetInteger => {
                            api::get::<M, api::Integer>(c, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr())
                        }
                        Function::GetBoolean => {
                            api::get::<M, api::Boolean>(c, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr())
                        }
                        _ => api::strings::<M, _>(c, Function::GetString, vrs.as_ptr(), vrs.len(), strs.as_mut_ptr()),
                    }
                };
                let want: &[fmi2Status] = match (kind, known || vrs.is_empty()) {
                    (_, false) => &[ERROR],
                    (None, true) => &[OK],
                    (Some(Kind::Real), true) => &[OK, DISCARD, ERROR],
                    (Some(_), true) => &[OK],
                };
                self.check(k, f, s, want, before, f.name());
                if s != OK {
                    // Out-parameters are written only on success.
                    assert!(reals.iter().all(|&x| x.to_bits() == sentinel.to_bits()) && ints.iter().all(|&x| x == -7));
                }
            }
            Op::SetReal(_, pairs) => {
                self.set(k, Function::SetReal, Kind::Real, pairs.iter().map(|(v, x)| (*v, Some(*x))).collect())
            }
            Op::SetInteger(_, pairs) => self.set(
                k,
                Function::SetInteger,
                Kind::Integer,
                pairs.iter().map(|(v, x)| (*v, Some(*x as f64))).collect(),
            ),
            Op::SetBoolean(_, pairs) => self.set(
                k,
                Function::SetBoolean,
                Kind::Boolean,
                pairs.iter().map(|(v, x)| (*v, Some(*x as u8 as f64))).collect(),
            ),
            Op::SetString(_, count) => {
                let vrs = vec![0u32; *count];
                let vals = vec![c"text".as_ptr(); *count];
                let s = unsafe { api::strings::<M, _>(c, Function::SetString, vrs.as_ptr(), *count, vals.as_ptr()) };
                self.check(
                    k,
                    Function::SetString,
                    s,
                    if *count == 0 { &[OK] } else { &[ERROR] },
                    before,
                    "fmi2SetString",
                );
            }
            Op::DoStep(_, offset, h) => {
                let (time, stop) = (self.insts[k].time, self.insts[k].stop);
                let t = time + offset;
                let s = unsafe { api::do_step::<M>(c, t, *h, 1) };
                let on_time = (t - time).abs() <= TIME_TOLERANCE * time.abs().max(1.0);
                let in_stop = stop.is_none_or(|stop| t + h <= stop + TIME_TOLERANCE * stop.abs().max(1.0));
                let valid = *h > 0.0 && h.is_finite() && on_time && in_stop;
                let want: &[fmi2Status] = if valid { &[OK, DISCARD, ERROR] } else { &[ERROR] };
                if self.check(k, Function::DoStep, s, want, before, "fmi2DoStep") {
                    let inst = &mut self.insts[k];
                    match s {
                        OK => inst.time = t + h,
                        DISCARD => inst.phase = Phase::StepFailed,
                        // A valid step refused with Error: parameters that no longer build the model.
                        _ if valid => inst.phase = Phase::Error,
                        _ => {}
                    }
                }
                if s == OK || s == DISCARD {
                    // The FMU time is honest: the end of an accepted step, the start of a refused one.
                    let mut last = f64::NAN;
                    assert_eq!(
                        unsafe { api::get_real_status::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) },
                        OK
                    );
                    assert_eq!(last.to_bits(), self.insts[k].time.to_bits(), "fmi2LastSuccessfulTime");
                    self.calls += 1;
                }
            }
            Op::Status(_, which, kind) => {
                let (f, s, want): (Function, fmi2Status, &[fmi2Status]) = unsafe {
                    match which {
                        0 => {
                            let mut v = 99;
                            (Function::GetStatus, api::get_status::<M>(c, *kind, &mut v), &[DISCARD])
                        }
                        1 => {
                            let mut v = f64::NAN;
                            let s = api::get_real_status::<M>(c, *kind, &mut v);
                            if s == OK {
                                assert_eq!(v.to_bits(), self.insts[k].time.to_bits());
                            }
                            (
                                Function::GetRealStatus,
                                s,
                                if *kind == fmi2StatusKind_fmi2LastSuccessfulTime { &[OK] } else { &[DISCARD] },
                            )
                        }
                        2 => {
                            let mut v = 99;
                            (Function::GetIntegerStatus, api::get_integer_status::<M>(c, *kind, &mut v), &[DISCARD])
                        }
                        3 => {
                            let mut v = 99;
                            let s = api::get_boolean_status::<M>(c, *kind, &mut v);
                            if s == OK {
                                assert_eq!(v, 0, "the FMU never terminates a run itself");
                            }
                            (
                                Function::GetBooleanStatus,
                                s,
                                if *kind == fmi2StatusKind_fmi2Terminated { &[OK] } else { &[DISCARD] },
                            )
                        }
                        _ => {
                            let mut v = std::ptr::null();
                            (Function::GetStringStatus, api::get_string_status::<M>(c, *kind, &mut v), &[DISCARD])
                        }
                    }
                };
                self.check(k, f, s, want, before, f.name());
            }
            Op::Unsupported(_, which) => {
                let f = [
                    Function::GetDirectionalDerivative,
                    Function::SetRealInputDerivatives,
                    Function::GetRealOutputDerivatives,
                    Function::CancelStep,
                ][*which as usize];
                let s = unsafe { api::unsupported::<M>(c, f, "not provided") };
                self.check(k, f, s, &[ERROR], before, f.name());
            }
            Op::GetState(_, slot) => {
                // An existing slot is updated in place; one past the end asks for a new state.
                let j = slot % (self.states.len() + 1);
                let mut p = self.states.get(j).map_or(std::ptr::null_mut(), |s| s.ptr);
                let live = j < self.states.len() && self.states[j].alive;
                let want: &[fmi2Status] = if j == self.states.len() || live { &[OK] } else { &[ERROR] };
                let s = unsafe { api::get_fmu_state::<M>(c, &mut p) };
                if self.check(k, Function::GetFMUstate, s, want, before, "fmi2GetFMUstate") && s == OK {
                    let inst = &self.insts[k];
                    let rec = State::live(p, k, inst.phase, inst.time, inst.start, inst.stop);
                    if j == self.states.len() {
                        self.new_state(rec);
                    } else {
                        assert_eq!(p, self.states[j].ptr, "updated in place");
                        self.states[j] = State { owner: self.states[j].owner, ..rec };
                    }
                }
            }
            Op::SetState(_, slot) => {
                let Some((j, want)) = self.on_state(*slot) else { return };
                let s = unsafe { api::set_fmu_state::<M>(c, self.states[j].ptr) };
                if self.check(k, Function::SetFMUstate, s, want, before, "fmi2SetFMUstate") && s == OK {
                    let st = &self.states[j];
                    let inst = &mut self.insts[k];
                    (inst.phase, inst.time, inst.start, inst.stop) = (st.phase, st.time, st.start, st.stop);
                }
            }
            Op::FreeState(_, slot) => {
                let Some((j, want)) = self.on_state(*slot) else { return };
                let mut p = self.states[j].ptr;
                let s = unsafe { api::free_fmu_state::<M>(c, &mut p) };
                if self.check(k, Function::FreeFMUstate, s, want, before, "fmi2FreeFMUstate") && s == OK {
                    assert!(p.is_null(), "a freed state's handle is cleared");
                    self.states[j].alive = false;
                }
            }
            Op::Serialize(_, slot, delta, corrupt) => {
                let Some((j, want)) = self.on_state(*slot) else { return };
                let ptr = self.states[j].ptr;
                let mut size = usize::MAX;
                let s = unsafe { api::serialized_size::<M>(c, ptr, &mut size) };
                if !self.check(k, Function::SerializedFMUstateSize, s, want, before, "fmi2SerializedFMUstateSize")
                    || s != OK
                {
                    assert_eq!(size, usize::MAX, "nothing written on refusal");
                    return;
                }
                let len = (size as i64 + *delta as i64).max(0) as usize;
                let mut buf = vec![0 as fmi2Byte; len];
                let before = self.insts[k].log.len();
                let s = unsafe { api::serialize::<M>(c, ptr, buf.as_mut_ptr(), len) };
                self.check(
                    k,
                    Function::SerializeFMUstate,
                    s,
                    if *delta == 0 { &[OK] } else { &[ERROR] },
                    before,
                    "fmi2SerializeFMUstate",
                );
                if s != OK {
                    return;
                }
                if let Some(at) = corrupt {
                    let at = at % buf.len();
                    buf[at] ^= 0x10;
                }
                let mut p: fmi2FMUstate = std::ptr::null_mut();
                let before = self.insts[k].log.len();
                let s = unsafe { api::de_serialize::<M>(c, buf.as_ptr(), buf.len(), &mut p) };
                let want: &[fmi2Status] = if corrupt.is_some() { &[ERROR] } else { &[OK] };
                if self.check(k, Function::DeSerializeFMUstate, s, want, before, "fmi2DeSerializeFMUstate") && s == OK {
                    let st = &self.states[j];
                    self.new_state(State::live(p, k, st.phase, st.time, st.start, st.stop));
                } else {
                    assert!(p.is_null(), "nothing written on refusal");
                }
            }
        }
    }

    /// fmi2Set{Real,Integer,Boolean}: the first value reference that is unknown or not settable
    /// now refuses the call (Error), a non-finite real is Discard, otherwise OK; a re-tune that
    /// core refuses is Error and enters the Error state. Nothing is stored unless OK.
    fn set(&mut self, k: usize, f: Function, kind: Kind, pairs: Vec<(u32, Option<f64>)>) {
        let (c, before, phase) = (self.insts[k].c, self.insts[k].log.len(), self.insts[k].phase);
        let vrs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
        let mut expected = OK;
        let mut tunable = false;
        for &(v, x) in &pairs {
            let Some(var) = self.table.get(kind, v) else {
                expected = ERROR;
                break;
            };
            if !self.settable(phase, var.causality, var.variability) {
                expected = ERROR;
                break;
            }
            if kind == Kind::Real && !x.unwrap().is_finite() {
                expected = DISCARD;
                break;
            }
            tunable |= var.causality == Causality::Parameter;
        }
        let s = unsafe {
            match kind {
                Kind::Real => {
                    let vals: Vec<f64> = pairs.iter().map(|p| p.1.unwrap()).collect();
                    api::set::<M, api::Real>(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
                Kind::Integer => {
                    let vals: Vec<i32> = pairs.iter().map(|p| p.1.unwrap() as i32).collect();
                    api::set::<M, api::Integer>(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
                Kind::Boolean => {
                    let vals: Vec<i32> = pairs.iter().map(|p| p.1.unwrap() as i32).collect();
                    api::set::<M, api::Boolean>(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
                }
            }
        };
        let retune = expected == OK && tunable && phase == Phase::StepComplete;
        let want: &[fmi2Status] = if retune { &[OK, ERROR] } else { std::slice::from_ref(&expected) };
        if self.check(k, f, s, want, before, f.name()) && retune && s == ERROR {
            self.insts[k].phase = Phase::Error;
        }
    }

    /// A short standard run: setup, initialise, three 10 ms steps with the start values; the
    /// outputs after each step (bits). Every call must return OK.
    fn standard_run(c: fmi2Component, table: &Table<M::Role>) -> Vec<u64> {
        let outputs: Vec<u32> = table
            .rows()
            .iter()
            .filter(|v| v.kind == Kind::Real && v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect();
        let mut bits = Vec::new();
        unsafe {
            assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(api::enter_initialization_mode::<M>(c), OK);
            assert_eq!(api::exit_initialization_mode::<M>(c), OK);
            for k in 0..3 {
                let mut v = vec![0.0; outputs.len()];
                assert_eq!(api::get::<M, api::Real>(c, outputs.as_ptr(), outputs.len(), v.as_mut_ptr()), OK);
                bits.extend(v.iter().map(|x| x.to_bits()));
                assert_eq!(api::do_step::<M>(c, k as f64 * 0.01, 0.01, 1), OK);
            }
        }
        bits
    }

    /// The end of a sequence: every live instance, reset, runs exactly as a fresh instance does;
    /// then everything is freed and the registry holds nothing of this model.
    fn finish(mut self, fresh: &[u64]) {
        for k in 0..self.insts.len() {
            if self.insts[k].alive {
                let c = self.insts[k].c;
                assert_eq!(unsafe { api::reset::<M>(c) }, OK, "fmi2Reset from {}", self.insts[k].phase.name());
                assert_eq!(
                    Self::standard_run(c, &self.table),
                    fresh,
                    "after fmi2Reset the instance runs as a fresh one"
                );
            }
            // Some states are left for fmi2FreeInstance to free.
            if k % 2 == 0 {
                for s in self.states.iter_mut().filter(|s| s.owner == k && s.alive) {
                    let mut p = s.ptr;
                    assert_eq!(unsafe { api::free_fmu_state::<M>(self.insts[k].c, &mut p) }, OK);
                    s.alive = false;
                }
            }
            self.free_instance(k);
        }
        assert_eq!(registry::counts(registry::tag(M::IDENTIFIER)), (0, 0), "nothing left allocated");
    }
}

fn fresh_run<M: Model>() -> Vec<u64> {
    let mut run = Run::<M>::new();
    run.instantiate(2, 0, true);
    let bits = Run::<M>::standard_run(run.insts[0].c, &run.table);
    run.free_instance(0);
    bits
}

fn cases() -> u32 {
    std::env::var("STRATO_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(10_000)
}

fn fuzz<M: Model>(seed: u64) {
    let fresh = fresh_run::<M>();
    let table = M::table();
    let probe = Run::<M>::new();
    let (reals, ints, bools) = (probe.count(Kind::Real), probe.count(Kind::Integer), probe.count(Kind::Boolean));
    drop(table);
    let config =
        Config { cases: cases(), rng_seed: RngSeed::Fixed(seed), failure_persistence: None, ..Config::default() };
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let total_calls = std::cell::Cell::new(0usize);
    let seen = std::cell::Cell::new([0usize; 5]);
    let result = runner.run(&prop::collection::vec(op(reals, ints, bools), 1..40), |ops| {
        let mut run = Run::<M>::new();
        run.instantiate(2, 0, true);
        for op in &ops {
            run.exec(op);
        }
        total_calls.set(total_calls.get() + run.calls);
        let mut all = seen.get();
        for (a, b) in all.iter_mut().zip(run.seen) {
            *a += b;
        }
        seen.set(all);
        run.finish(&fresh);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let [ok, discard, error, illegal, freed] = seen.get();
    println!(
        "{}: {} sequences, {} calls; legal calls: {ok} OK, {discard} Discard, {error} Error; {illegal} illegal in their state, {freed} on freed instances",
        M::IDENTIFIER,
        cases(),
        total_calls.get()
    );
    // The sequences reach every kind of outcome (a fuzzer that only ever got OK would prove little).
    assert!(cases() < 1000 || [ok, discard, error, illegal, freed].iter().all(|&n| n > 100), "{:?}", seen.get());
}

#[test]
fn random_call_sequences_on_the_controller_get_the_statuses_the_state_table_allows() {
    fuzz::<ControllerModel>(0x5354_5241_544f_0001);
}

#[test]
fn random_call_sequences_on_the_airship_get_the_statuses_the_state_table_allows() {
    fuzz::<AirshipModel>(0x5354_5241_544f_0002);
}
