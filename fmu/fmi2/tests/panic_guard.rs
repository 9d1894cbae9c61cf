//! A panic inside a model never unwinds into the importer: the call returns fmi2Fatal, the
//! logger is told, and from then on the instance only accepts fmi2FreeInstance.
mod common;

use std::ffi::{c_char, c_void, CStr};
use strato_fmi2::api;
use strato_fmi2::model::{Model, ModelError};
use strato_fmi2::sys::*;
use strato_fmi2::variable::{Causality, Table, Unit, Value, Variability};

/// A model whose step panics (a stand-in for a bug anywhere below the FMI layer).
#[derive(Clone)]
struct Faulty;

impl Model for Faulty {
    type Role = ();
    const IDENTIFIER: &'static str = "Faulty";
    const DESCRIPTION: &'static str = "panics in doStep";
    const STEP_SIZE: f64 = 1e-3;
    const STOP_TIME: f64 = 1.0;
    fn table() -> Table<()> {
        let mut t = Table::new();
        t.push("u", Causality::Input, Variability::Continuous, Unit::One, Value::Real(0.0), "", "", ());
        t
    }
    fn new() -> Self {
        Faulty
    }
    fn get(&mut self, _: (), _: f64) -> Result<Value, ModelError> {
        Ok(Value::Real(0.0))
    }
    fn set(&mut self, _: (), _: Value) {}
    fn parameters_changed(&mut self) {}
    fn initialize(&mut self, _: f64) -> Result<(), ModelError> {
        Ok(())
    }
    fn retune(&mut self) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<Option<String>, ModelError> {
        panic!("deliberate fault in the model")
    }
    type Saved = ();
    fn save(&self) {}
    fn load(_: ()) -> Result<Self, String> {
        Ok(Faulty)
    }
}

/// Collects (status, message) into the Vec behind the component environment. The FMU always
/// passes "%s" and one string, which on x86-64 arrives as a sixth fixed argument.
unsafe extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: fmi2Status,
    _cat: *const c_char,
    fmt: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &mut *(env as *mut Vec<(fmi2Status, String)>) };
    assert_eq!(unsafe { CStr::from_ptr(fmt) }.to_bytes(), b"%s");
    log.push((status, unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned()));
}

#[test]
fn a_panic_becomes_fatal_and_only_free_is_allowed_afterwards() {
    let mut log: Vec<(fmi2Status, String)> = Vec::new();
    let callbacks = common::callbacks(record, &mut log);
    let guid = std::ffi::CString::new(Faulty::table().guid("Faulty")).unwrap();
    unsafe {
        let c = api::instantiate::<Faulty>(
            c"faulty".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<Faulty>(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!(api::enter_initialization_mode::<Faulty>(c), fmi2Status_fmi2OK);
        assert_eq!(api::exit_initialization_mode::<Faulty>(c), fmi2Status_fmi2OK);
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {})); // keep the test output clean
        let s = api::do_step::<Faulty>(c, 0.0, 1e-3, 1);
        std::panic::set_hook(prev);
        assert_eq!(s, fmi2Status_fmi2Fatal);
        let (status, msg) = log.last().cloned().unwrap();
        assert_eq!(status, fmi2Status_fmi2Fatal);
        assert!(msg.contains("fmi2DoStep") && msg.contains("deliberate fault"), "{msg}");
        assert_eq!(api::reset::<Faulty>(c), fmi2Status_fmi2Error, "after Fatal only free is legal");
        api::free_instance::<Faulty>(c);
    }
}
