//! A small FMI 2.0 co-simulation importer, the calls a campaign master needs: unpack an FMU,
//! read the variables of its modelDescription.xml, load its binary and drive instances
//! (instantiate, parameters, initialisation, set/get Real, doStep, terminate, free). A status
//! above fmi2Warning is an error carrying what the FMU logged.
use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

type Component = *mut c_void;
type Status = c_int;
type ValueReference = c_uint;

const WARNING: Status = 1;
const DISCARD: Status = 2;
const CO_SIMULATION: c_int = 1;

fn status_name(s: Status) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "an unknown status",
    }
}

type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

#[repr(C)]
struct Callbacks {
    logger: Logger,
    allocate: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    environment: *mut c_void,
}

extern "C" {
    fn strato_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Messages an instance logged with a status above fmi2Warning (its reasons for refusing).
#[derive(Default)]
struct LogSink {
    errors: Mutex<Vec<String>>,
}

/// Called by the C shim with the formatted message.
#[no_mangle]
extern "C" fn strato_fmi2_log(
    env: *mut c_void,
    _instance: *const c_char,
    status: Status,
    _category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() || message.is_null() || status < DISCARD {
        return;
    }
    // SAFETY: env is the LogSink this importer passed as componentEnvironment (it outlives the
    // instance), and message a NUL-terminated string the shim formatted.
    let (sink, text) = unsafe { (&*(env as *const LogSink), CStr::from_ptr(message).to_string_lossy().into_owned()) };
    if let Ok(mut e) = sink.errors.lock() {
        e.push(text);
    }
}

/// The type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// fmi2Real.
    Real,
    /// fmi2Integer (and enumerations).
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String (not settable here).
    String,
}

/// One ScalarVariable.
#[derive(Debug, Clone)]
pub struct Variable {
    /// valueReference.
    pub vr: ValueReference,
    /// Its type.
    pub ty: Type,
    /// causality (input, output, parameter, ...).
    pub causality: String,
}

/// What the importer reads from modelDescription.xml.
#[derive(Debug, Clone)]
pub struct Description {
    /// The GUID fmi2Instantiate must be given.
    pub guid: String,
    /// The co-simulation model identifier (the binary's name).
    pub model_identifier: String,
    /// Variables by name.
    pub variables: HashMap<String, Variable>,
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// Parses the parts of modelDescription.xml the importer uses.
pub fn parse_description(xml: &str) -> Result<Description, String> {
    use xmlparser::{ElementEnd, Token, Tokenizer};
    let (mut guid, mut model_identifier) = (None, None);
    let mut variables = HashMap::new();
    let mut element = String::new();
    // The ScalarVariable being read: (name, valueReference, causality, type).
    let mut current: Option<(String, Option<ValueReference>, String, Option<Type>)> = None;
    for token in Tokenizer::from(xml) {
        let token = token.map_err(|e| format!("modelDescription.xml: {e}"))?;
        match token {
            Token::ElementStart { local, .. } => {
                element = local.as_str().to_string();
                if element == "ScalarVariable" {
                    current = Some((String::new(), None, "local".into(), None));
                } else if let Some(c) = current.as_mut() {
                    let ty = match element.as_str() {
                        "Real" => Some(Type::Real),
                        "Integer" | "Enumeration" => Some(Type::Integer),
                        "Boolean" => Some(Type::Boolean),
                        "String" => Some(Type::String),
                        _ => None,
                    };
                    if ty.is_some() {
                        c.3 = ty;
                    }
                }
            }
            Token::Attribute { local, value, .. } => {
                let (key, value) = (local.as_str(), unescape(value.as_str()));
                match (element.as_str(), key) {
                    ("fmiModelDescription", "guid") => guid = Some(value),
                    ("CoSimulation", "modelIdentifier") => model_identifier = Some(value),
                    ("ScalarVariable", k) => {
                        if let Some(c) = current.as_mut() {
                            match k {
                                "name" => c.0 = value,
                                "valueReference" => c.1 = value.parse().ok(),
                                "causality" => c.2 = value,
                                _ => {}
                            }
                        }
                    }
                    _ => {}
                }
            }
            Token::ElementEnd { end, .. } => {
                let closes_variable = match end {
                    ElementEnd::Close(_, local) => local.as_str() == "ScalarVariable",
                    ElementEnd::Empty => element == "ScalarVariable",
                    ElementEnd::Open => false,
                };
                if closes_variable {
                    if let Some((name, vr, causality, ty)) = current.take() {
                        let (Some(vr), Some(ty)) = (vr, ty) else {
                            return Err(format!(
                                "modelDescription.xml: variable `{name}` lacks a valueReference or a type"
                            ));
                        };
                        variables.insert(name, Variable { vr, ty, causality });
                    }
                }
            }
            _ => {}
        }
    }
    Ok(Description {
        guid: guid.ok_or("modelDescription.xml: no guid")?,
        model_identifier: model_identifier
            .ok_or("modelDescription.xml: no <CoSimulation modelIdentifier=...> (not a co-simulation FMU)")?,
        variables,
    })
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> Component;
type FreeInstance = unsafe extern "C" fn(Component);
type SetupExperiment = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status;
type NoArgs = unsafe extern "C" fn(Component) -> Status;
type SetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *const f64) -> Status;
type GetReal = unsafe extern "C" fn(Component, *const ValueReference, usize, *mut f64) -> Status;
type SetInt = unsafe extern "C" fn(Component, *const ValueReference, usize, *const c_int) -> Status;
type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> Status;

struct Api {
    instantiate: Instantiate,
    free_instance: FreeInstance,
    setup_experiment: SetupExperiment,
    enter_initialization: NoArgs,
    exit_initialization: NoArgs,
    terminate: NoArgs,
    set_real: SetReal,
    get_real: GetReal,
    set_integer: SetInt,
    set_boolean: SetInt,
    do_step: DoStep,
}

/// An unpacked FMU with its binary loaded; instances borrow it.
pub struct Fmu {
    /// Its model description.
    pub description: Description,
    /// Where the FMU was given (for messages).
    pub origin: String,
    dir: PathBuf,
    resources: CString,
    guid: CString,
    api: Api,
    _library: libloading::Library,
}

fn platform() -> (&'static str, &'static str) {
    if cfg!(target_os = "windows") {
        ("win64", "dll")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "dylib")
    } else {
        ("linux64", "so")
    }
}

impl Fmu {
    /// Unpacks `path` into a private temporary folder and loads its co-simulation binary.
    pub fn load(path: &Path) -> Result<Self, String> {
        let origin = path.display().to_string();
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir().join(format!(
            "strato-fmu-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let unpack = || -> Result<(), String> {
            let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
            let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("not an FMU (zip): {e}"))?;
            zip.extract(&dir).map_err(|e| e.to_string())
        };
        let fail = |e: String| {
            let _ = std::fs::remove_dir_all(&dir);
            format!("{origin}: {e}")
        };
        unpack().map_err(fail)?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
        let description = parse_description(&xml).map_err(fail)?;
        let (folder, ext) = platform();
        let binary = dir.join("binaries").join(folder).join(format!("{}.{ext}", description.model_identifier));
        // SAFETY: loading a shared library runs its initialisers; an FMU's binary is meant to be
        // loaded by its importer.
        let library = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| fail(format!("cannot load binaries/{folder}/{}.{ext}: {e}", description.model_identifier)))?;
        macro_rules! symbol {
            ($name:literal) => {
                // SAFETY: the symbol is the FMI 2 function of that name, with the declared type.
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }.map_err(|e| fail(format!("{}: {e}", $name)))?
            };
        }
        let api = Api {
            instantiate: symbol!("fmi2Instantiate"),
            free_instance: symbol!("fmi2FreeInstance"),
            setup_experiment: symbol!("fmi2SetupExperiment"),
            enter_initialization: symbol!("fmi2EnterInitializationMode"),
            exit_initialization: symbol!("fmi2ExitInitializationMode"),
            terminate: symbol!("fmi2Terminate"),
            set_real: symbol!("fmi2SetReal"),
            get_real: symbol!("fmi2GetReal"),
            set_integer: symbol!("fmi2SetInteger"),
            set_boolean: symbol!("fmi2SetBoolean"),
            do_step: symbol!("fmi2DoStep"),
        };
        let resources =
            CString::new(format!("file://{}", dir.join("resources").display())).map_err(|e| fail(e.to_string()))?;
        let guid = CString::new(description.guid.clone()).map_err(|e| fail(e.to_string()))?;
        Ok(Self { description, origin, dir, resources, guid, api, _library: library })
    }

    /// The variable `name`, if the FMU declares it.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.description.variables.get(name)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// One co-simulation instance.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: Component,
    name: String,
    _callbacks: Box<Callbacks>,
    log: Box<LogSink>,
    initialised: bool,
}

impl<'a> Instance<'a> {
    /// fmi2Instantiate (co-simulation, not visible, logging off).
    pub fn new(fmu: &'a Fmu, name: &str) -> Result<Self, String> {
        let log = Box::<LogSink>::default();
        let callbacks = Box::new(Callbacks {
            logger: strato_fmi2_logger,
            allocate: calloc,
            free,
            step_finished: None,
            environment: &*log as *const LogSink as *mut c_void,
        });
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: every pointer is valid for the call; callbacks and the log sink live as long
        // as the instance (both are freed after fmi2FreeInstance).
        let c = unsafe {
            (fmu.api.instantiate)(
                cname.as_ptr(),
                CO_SIMULATION,
                fmu.guid.as_ptr(),
                fmu.resources.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        let mut inst = Self { fmu, c, name: name.into(), _callbacks: callbacks, log, initialised: false };
        if c.is_null() {
            return Err(inst.failure("fmi2Instantiate returned NULL"));
        }
        Ok(inst)
    }

    fn failure(&mut self, what: &str) -> String {
        let last = self.log.errors.lock().ok().and_then(|mut e| e.pop());
        match last {
            Some(m) => format!("{}: {m}", self.name),
            None => format!("{}: {what}", self.name),
        }
    }

    fn check(&mut self, function: &str, s: Status) -> Result<(), String> {
        if s > WARNING {
            Err(self.failure(&format!("{function} returned {}", status_name(s))))
        } else {
            Ok(())
        }
    }

    /// fmi2SetupExperiment(start) and fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self, start: f64) -> Result<(), String> {
        // SAFETY: c is a live instance of this FMU.
        let s = unsafe { (self.fmu.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) };
        self.check("fmi2SetupExperiment", s)?;
        // SAFETY: as above.
        let s = unsafe { (self.fmu.api.enter_initialization)(self.c) };
        self.check("fmi2EnterInitializationMode", s)
    }

    /// Sets a parameter or input by name, through the setter of its type.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        let v = self
            .fmu
            .variable(name)
            .ok_or_else(|| format!("{}: no variable `{name}` in {}", self.name, self.fmu.origin))?
            .clone();
        let vr = [v.vr];
        // SAFETY: one value reference and one value, both valid for the call.
        let s = unsafe {
            match v.ty {
                Type::Real => (self.fmu.api.set_real)(self.c, vr.as_ptr(), 1, &value),
                Type::Integer => (self.fmu.api.set_integer)(self.c, vr.as_ptr(), 1, &(value as c_int)),
                Type::Boolean => (self.fmu.api.set_boolean)(self.c, vr.as_ptr(), 1, &c_int::from(value != 0.0)),
                Type::String => return Err(format!("{}: `{name}` is a String variable", self.name)),
            }
        };
        self.check("fmi2Set", s)
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        // SAFETY: c is a live instance of this FMU.
        let s = unsafe { (self.fmu.api.exit_initialization)(self.c) };
        self.check("fmi2ExitInitializationMode", s)?;
        self.initialised = true;
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vr: &[ValueReference], values: &[f64]) -> Result<(), String> {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: both slices hold vr.len() elements.
        let s = unsafe { (self.fmu.api.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vr: &[ValueReference], values: &[bool]) -> Result<(), String> {
        let mut ints: [c_int; 8] = [0; 8];
        if vr.len() != values.len() || vr.len() > ints.len() {
            return Err(format!(
                "{}: fmi2SetBoolean of {} values for {} references",
                self.name,
                values.len(),
                vr.len()
            ));
        }
        for (i, v) in values.iter().enumerate() {
            ints[i] = c_int::from(*v);
        }
        // SAFETY: vr holds vr.len() elements and ints at least as many.
        let s = unsafe { (self.fmu.api.set_boolean)(self.c, vr.as_ptr(), vr.len(), ints.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vr: &[ValueReference], values: &mut [f64]) -> Result<(), String> {
        debug_assert_eq!(vr.len(), values.len());
        // SAFETY: both slices hold vr.len() elements.
        let s = unsafe { (self.fmu.api.get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }

    /// fmi2DoStep(t, h).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        // SAFETY: c is a live instance of this FMU.
        let s = unsafe { (self.fmu.api.do_step)(self.c, t, h, 1) };
        self.check("fmi2DoStep", s)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: c is a live instance; after fmi2FreeInstance it is never used again. An
        // instance in an error state may refuse fmi2Terminate; freeing it is still allowed.
        unsafe {
            if self.initialised {
                (self.fmu.api.terminate)(self.c);
            }
            (self.fmu.api.free_instance)(self.c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_gives_names_references_and_types() {
        let xml = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" guid="{g}" modelName="m">
            <CoSimulation modelIdentifier="Ship"/><ModelVariables>
            <ScalarVariable name="pos&amp;x" valueReference="7" causality="output"><Real/></ScalarVariable>
            <ScalarVariable name="law" valueReference="3" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
            <ScalarVariable name="on" valueReference="4" causality="parameter"><Boolean start="true"/></ScalarVariable>
            </ModelVariables></fmiModelDescription>"#;
        let d = parse_description(xml).unwrap();
        assert_eq!((d.guid.as_str(), d.model_identifier.as_str()), ("{g}", "Ship"));
        let x = &d.variables["pos&x"];
        assert_eq!((x.vr, x.ty, x.causality.as_str()), (7, Type::Real, "output"));
        assert_eq!(d.variables["law"].ty, Type::Integer);
        assert_eq!(d.variables["on"].ty, Type::Boolean);
        assert!(parse_description("<fmiModelDescription guid=\"g\"/>").unwrap_err().contains("co-simulation"));
    }
}
