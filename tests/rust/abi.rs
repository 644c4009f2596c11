//! Shared by the conformance and robustness tests of the packed FMUs: one FMU's C ABI with its
//! variables read from its modelDescription.xml, an instance handle whose helpers return raw
//! statuses, the serialized FMU-state layout (to read or forge the state-machine phase), and the
//! closed loop of every packed FMU (plant → controller → damper → plant, as `SeatSuspension.ssp`
//! wires them) that several tests run.

#![allow(dead_code)] // each test binary uses a different part of this module

use std::collections::HashMap;
use std::ffi::CString;
use std::io::Read;
use std::ops::Range;

use export::ssp::{CONNECTIONS, NOMINAL, Value};
use fmi::fmi2::binding::{self as sys, Fmi2Binding, fmi2Component, fmi2FMUstate};
use fmi::traits::FmiImport;
use fmi_schema::fmi2::{Causality, ScalarVariableElement, Variability};
use integration_tests::{Raw, messages};

pub type Status = sys::fmi2Status;
pub const OK: Status = sys::fmi2Status_fmi2OK;
pub const WARNING: Status = sys::fmi2Status_fmi2Warning;
pub const DISCARD: Status = sys::fmi2Status_fmi2Discard;
pub const ERROR: Status = sys::fmi2Status_fmi2Error;
pub const FATAL: Status = sys::fmi2Status_fmi2Fatal;

pub fn status_name(s: Status) -> String {
    match s {
        OK => "fmi2OK".into(),
        WARNING => "fmi2Warning".into(),
        DISCARD => "fmi2Discard".into(),
        ERROR => "fmi2Error".into(),
        FATAL => "fmi2Fatal".into(),
        sys::fmi2Status_fmi2Pending => "fmi2Pending".into(),
        other => format!("status {other} (not an fmi2Status)"),
    }
}

/// The states of the FMI 2.0 Co-Simulation state machine an instance of these FMUs can be in.
/// The discriminants are the runtime's encoding of the phase in a serialized FMU state
/// (`fmu-src/fmi2-slave/src/snapshot.rs`, format version 2: the postcard variant index).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    StepFailed = 3,
    Terminated = 4,
    Error = 5,
    Fatal = 6,
}

impl Phase {
    pub const REACHABLE: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initializationMode",
            Phase::StepComplete => "stepComplete",
            Phase::StepFailed => "stepFailed",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
            Phase::Fatal => "fatal",
        }
    }

    fn from_code(code: u8) -> Phase {
        match code {
            0 => Phase::Instantiated,
            1 => Phase::InitializationMode,
            2 => Phase::StepComplete,
            3 => Phase::StepFailed,
            4 => Phase::Terminated,
            5 => Phase::Error,
            6 => Phase::Fatal,
            other => panic!("phase code {other} in a serialized FMU state"),
        }
    }
}

/// CRC-32 (IEEE 802.3, reflected 0xEDB88320), the checksum that ends a serialized FMU state.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Offset of the phase byte: magic (8) · version (2) · GUID length (2) · GUID · frame length (4).
fn phase_offset(bytes: &[u8]) -> usize {
    let guid_len = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    12 + guid_len + 4
}

/// The phase recorded in a serialized FMU state.
pub fn serialized_phase(bytes: &[u8]) -> Phase {
    Phase::from_code(bytes[phase_offset(bytes)])
}

/// The GUID of the model a serialized FMU state belongs to.
pub fn serialized_guid(bytes: &[u8]) -> &str {
    let guid_len = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    std::str::from_utf8(&bytes[12..12 + guid_len]).expect("the GUID is UTF-8")
}

/// A copy of `bytes` with its checksum recomputed after `edit` changed it.
pub fn with_checksum(mut bytes: Vec<u8>, edit: impl FnOnce(&mut [u8])) -> Vec<u8> {
    let body = bytes.len() - 4;
    edit(&mut bytes[..body]);
    let crc = crc32(&bytes[..body]);
    bytes[body..].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// A serialized state forged to record `phase`, with a valid checksum.
pub fn forge_phase(bytes: &[u8], phase: Phase) -> Vec<u8> {
    let at = phase_offset(bytes);
    with_checksum(bytes.to_vec(), |b| b[at] = phase as u8)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

/// A model variable as the modelDescription.xml declares it.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: Ty,
    pub causality: Causality,
    pub variability: Option<Variability>,
    /// The start value as f64 (Real, Integer, Enumeration, Boolean as 0/1); strings start empty
    /// here.
    pub start: Option<f64>,
    /// The items of an Enumeration, `(name, value)` (empty for the other types).
    pub items: Vec<(String, i32)>,
}

impl Var {
    /// May the master set it in `phase`? (FMI 2.0 §4.2.4, the footnotes on fmi2SetXXX:
    /// parameters before initialisation ends, inputs and tunable parameters also in stepComplete.)
    pub fn settable_in(&self, phase: Phase) -> bool {
        let tunable = self.variability == Some(Variability::Tunable);
        match (&self.causality, phase) {
            (Causality::Input, Phase::Instantiated)
            | (Causality::Input, Phase::InitializationMode)
            | (Causality::Input, Phase::StepComplete) => true,
            (Causality::Parameter, Phase::Instantiated)
            | (Causality::Parameter, Phase::InitializationMode) => true,
            (Causality::Parameter, Phase::StepComplete) => tunable,
            _ => false,
        }
    }
}

/// One packed FMU: its shared library and its variables.
pub struct Fmu {
    pub id: &'static str,
    pub raw: Raw,
    pub vars: Vec<Var>,
}

impl Fmu {
    /// Loads `dist/<id>.fmu`; fails with the command that packs it when it is missing.
    pub fn load(id: &'static str) -> Fmu {
        let import = integration_tests::import(id);
        let enums = Enumerations::of(id);
        let vars = import
            .model_description()
            .get_model_variables()
            .map(|v| {
                let (ty, start, items) = match &v.elem {
                    ScalarVariableElement::Real(r) => (Ty::Real, r.start, Vec::new()),
                    ScalarVariableElement::Integer(i) => {
                        (Ty::Integer, i.start.map(f64::from), Vec::new())
                    }
                    ScalarVariableElement::Boolean(b) => (
                        Ty::Boolean,
                        b.start.map(|b| f64::from(u8::from(b))),
                        Vec::new(),
                    ),
                    ScalarVariableElement::String => (Ty::String, None, Vec::new()),
                    // Integer-valued; fmi-schema 0.8 parses neither its start nor its items.
                    ScalarVariableElement::Enumeration => {
                        let (start, items) = enums.of_variable(id, &v.name);
                        (Ty::Integer, start.map(f64::from), items)
                    }
                };
                Var {
                    name: v.name.clone(),
                    vr: v.value_reference,
                    ty,
                    causality: v.causality.clone(),
                    variability: v.variability,
                    start,
                    items,
                }
            })
            .collect();
        Fmu {
            id,
            raw: Raw::load(id),
            vars,
        }
    }

    /// Every packed FMU (`integration_tests::fmus`), in that order.
    pub fn all() -> Vec<Fmu> {
        integration_tests::fmus()
            .into_iter()
            .map(Fmu::load)
            .collect()
    }

    pub fn lib(&self) -> &Fmi2Binding {
        &self.raw.lib
    }

    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.id))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    pub fn of_type(&self, ty: Ty) -> impl Iterator<Item = &Var> {
        self.vars.iter().filter(move |v| v.ty == ty)
    }

    /// Value references of the Real outputs.
    pub fn outputs(&self) -> Vec<u32> {
        self.of_type(Ty::Real)
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect()
    }

    /// Value references of the Real inputs.
    pub fn inputs(&self) -> Vec<u32> {
        self.of_type(Ty::Real)
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect()
    }

    /// One past the largest value reference of type `ty` (0 when there is none).
    pub fn vr_end(&self, ty: Ty) -> u32 {
        self.of_type(ty).map(|v| v.vr + 1).max().unwrap_or(0)
    }

    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        let c = self.raw.instantiate(name);
        assert!(!c.is_null(), "{}: {:?}", self.id, messages(name));
        Instance {
            fmu: self,
            c,
            name: name.to_owned(),
        }
    }

    /// An instance in stepComplete at t = 0 (start 0, no stop time), after `configure` set its
    /// parameters in the instantiated state.
    pub fn running(&self, name: &str, configure: impl FnOnce(&Instance)) -> Instance<'_> {
        let i = self.instantiate(name);
        i.ok(i.setup(0.0, None), "fmi2SetupExperiment");
        configure(&i);
        i.ok(i.enter(), "fmi2EnterInitializationMode");
        i.ok(i.exit(), "fmi2ExitInitializationMode");
        i
    }
}

/// What fmi-schema 0.8 does not parse of the Enumeration variables, read from the packed
/// modelDescription.xml: the `start` of each Enumeration variable and its `declaredType`, and the
/// item values of each type (the exporter writes one element per tag, attributes in quotes).
struct Enumerations {
    variables: HashMap<String, (Option<i32>, String)>,
    types: HashMap<String, Vec<(String, i32)>>,
}

/// The value of attribute `name` of the start tag that `tag` begins (after its element name).
fn attribute<'x>(tag: &'x str, name: &str) -> Option<&'x str> {
    let tag = &tag[..tag.find('>')?];
    let at = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    tag[at..].split('"').next()
}

impl Enumerations {
    fn of(id: &str) -> Enumerations {
        let file = std::fs::File::open(integration_tests::fmu_path(id)).unwrap();
        let mut xml = String::new();
        zip::ZipArchive::new(file)
            .unwrap()
            .by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        let mut variables = HashMap::new();
        for v in xml.split("<ScalarVariable").skip(1) {
            let v = &v[..v.find("</ScalarVariable>").unwrap_or(v.len())];
            if let (Some(name), Some(at)) = (attribute(v, "name"), v.find("<Enumeration")) {
                let e = &v[at + "<Enumeration".len()..];
                let start = attribute(e, "start").map(|s| s.parse().unwrap());
                let ty = attribute(e, "declaredType").unwrap_or_default().to_owned();
                variables.insert(name.to_owned(), (start, ty));
            }
        }
        let mut types = HashMap::new();
        for t in xml.split("<SimpleType").skip(1) {
            let t = &t[..t.find("</SimpleType>").unwrap_or(t.len())];
            let items = t
                .split("<Item")
                .skip(1)
                .map(|i| {
                    let name = attribute(i, "name").unwrap().to_owned();
                    (name, attribute(i, "value").unwrap().parse().unwrap())
                })
                .collect();
            types.insert(attribute(t, "name").unwrap().to_owned(), items);
        }
        Enumerations { variables, types }
    }

    /// The start value and the item values of the Enumeration variable `name`.
    fn of_variable(&self, id: &str, name: &str) -> (Option<i32>, Vec<(String, i32)>) {
        let (start, ty) = &self.variables[name];
        let items = self.types.get(ty).cloned().unwrap_or_default();
        assert!(
            !items.is_empty(),
            "{id}: {name} is of type '{ty}', which has no items"
        );
        (*start, items)
    }
}

/// An instance; freed on drop unless a test freed it.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: fmi2Component,
    pub name: String,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { self.lib().fmi2FreeInstance(self.c) };
        }
    }
}

impl Instance<'_> {
    pub fn lib(&self) -> &Fmi2Binding {
        self.fmu.lib()
    }

    /// The last message this instance logged.
    pub fn last_message(&self) -> String {
        messages(&self.name).pop().unwrap_or_default()
    }

    /// Asserts `status` is fmi2OK, with the instance's last message otherwise.
    pub fn ok(&self, status: Status, what: &str) {
        assert_eq!(
            status,
            OK,
            "{} {what}: {} ({})",
            self.fmu.id,
            status_name(status),
            self.last_message()
        );
    }

    pub fn free(&mut self) {
        unsafe { self.lib().fmi2FreeInstance(self.c) };
        self.c = std::ptr::null_mut();
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        let (defined, stop) = stop.map_or((0, 0.0), |s| (1, s));
        unsafe {
            self.lib()
                .fmi2SetupExperiment(self.c, 0, 0.0, start, defined, stop)
        }
    }

    pub fn enter(&self) -> Status {
        unsafe { self.lib().fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit(&self) -> Status {
        unsafe { self.lib().fmi2ExitInitializationMode(self.c) }
    }

    pub fn terminate(&self) -> Status {
        unsafe { self.lib().fmi2Terminate(self.c) }
    }

    pub fn reset(&self) -> Status {
        unsafe { self.lib().fmi2Reset(self.c) }
    }

    pub fn step(&self, t: f64, h: f64) -> Status {
        unsafe { self.lib().fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.lib()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    pub fn get_real(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe {
            self.lib()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.lib()
                .fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.lib()
                .fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    /// Sets the variable `name` to `value` (of its type), asserting fmi2OK.
    pub fn set_value(&self, name: &str, value: Value) {
        let var = self.fmu.var(name);
        let what = format!("{name} = {}", value_text(value));
        let s = match (var.ty, value) {
            (Ty::Real, Value::Real(x)) => self.set_real(&[var.vr], &[x]),
            (Ty::Integer, Value::Integer(n)) => self.set_integer(&[var.vr], &[n]),
            (Ty::Integer, Value::Enumeration(item)) => {
                let n = var
                    .items
                    .iter()
                    .find(|i| i.0 == item)
                    .unwrap_or_else(|| panic!("{}: {what}: no such item", self.fmu.id))
                    .1;
                self.set_integer(&[var.vr], &[n])
            }
            (Ty::Boolean, Value::Boolean(b)) => self.set_boolean(&[var.vr], &[i32::from(b)]),
            (Ty::String, Value::String(text)) => {
                let text = CStrings::new(&[text]);
                unsafe {
                    self.lib()
                        .fmi2SetString(self.c, &var.vr, 1, text.ptrs.as_ptr())
                }
            }
            (ty, _) => panic!("{}: {what}: {name} is {ty:?}", self.fmu.id),
        };
        self.ok(s, &what);
    }

    /// The outputs, asserting fmi2OK.
    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&self.fmu.outputs());
        self.ok(s, "fmi2GetReal(outputs)");
        v
    }

    /// `fmi2LastSuccessfulTime` (fmi2GetRealStatus), asserting fmi2OK.
    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe {
            self.lib()
                .fmi2GetRealStatus(self.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        self.ok(s, "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        t
    }

    /// `fmi2GetFMUstate` into a new state, asserting fmi2OK.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        self.ok(
            unsafe { self.lib().fmi2GetFMUstate(self.c, &mut s) },
            "fmi2GetFMUstate",
        );
        assert!(!s.is_null());
        s
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> Status {
        unsafe { self.lib().fmi2SetFMUstate(self.c, s) }
    }

    pub fn free_state(&self, s: &mut fmi2FMUstate) -> Status {
        unsafe { self.lib().fmi2FreeFMUstate(self.c, s) }
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`, asserting fmi2OK.
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        self.ok(
            unsafe { self.lib().fmi2SerializedFMUstateSize(self.c, s, &mut n) },
            "fmi2SerializedFMUstateSize",
        );
        let mut bytes = vec![0u8; n];
        self.ok(
            unsafe {
                self.lib()
                    .fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr().cast(), n)
            },
            "fmi2SerializeFMUstate",
        );
        bytes
    }

    /// `fmi2DeSerializeFMUstate` into a new state (NULL unless the status is fmi2OK).
    pub fn deserialize(&self, bytes: &[u8]) -> (Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            self.lib()
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (status, s)
    }

    /// The present FMU state serialized (get, serialize, free).
    pub fn snapshot(&self) -> Vec<u8> {
        let mut s = self.get_state();
        let bytes = self.serialize(s);
        self.ok(self.free_state(&mut s), "fmi2FreeFMUstate");
        bytes
    }

    /// The state-machine phase the instance is in, as its own FMU state records it.
    pub fn phase(&self) -> Phase {
        serialized_phase(&self.snapshot())
    }

    /// Puts the instance into `phase` through a forged (checksummed) serialized state of itself:
    /// for the states the models never enter through the API (see api_misuse.rs).
    pub fn force_phase(&self, phase: Phase) {
        let forged = forge_phase(&self.snapshot(), phase);
        let (s, mut state) = self.deserialize(&forged);
        self.ok(s, "fmi2DeSerializeFMUstate(forged)");
        self.ok(self.set_state(state), "fmi2SetFMUstate(forged)");
        self.ok(self.free_state(&mut state), "fmi2FreeFMUstate");
    }
}

/// A C string array that outlives the call it is passed to.
pub struct CStrings {
    _owned: Vec<CString>,
    pub ptrs: Vec<sys::fmi2String>,
}

impl CStrings {
    pub fn new(items: &[&str]) -> CStrings {
        let owned: Vec<CString> = items.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ptrs = owned.iter().map(|s| s.as_ptr()).collect();
        CStrings {
            _owned: owned,
            ptrs,
        }
    }
}

fn value_text(v: Value) -> String {
    match v {
        Value::Real(x) => format!("{x}"),
        Value::Integer(n) => format!("{n}"),
        Value::Boolean(b) => format!("{b}"),
        Value::String(s) => format!("'{s}'"),
        Value::Enumeration(item) => item.to_owned(),
    }
}

pub const H: f64 = 1e-3;

/// A parameter of a run: `(FMU, variable, value)`, set in the instantiated state.
pub type Setting = (&'static str, &'static str, Value);

/// The closed loop of every packed FMU, one instance each: wired as `SeatSuspension.ssp` wires
/// them (`export::ssp::CONNECTIONS`: the plant's seat and stroke to the controller and the damper,
/// the controller's current to the damper, the damper's force to the plant), with the nominal
/// scenario's parameters (`export::ssp::NOMINAL`: the plant's seeded ISO 8608 class D road) and
/// then the run's own settings. An FMU the system does not wire steps along with its inputs at
/// their start values.
pub struct Loop<'a> {
    pub insts: Vec<Instance<'a>>,
    pub k: usize,
    /// `(from instance, output, to instance, input)`, in the order of `CONNECTIONS`, which
    /// follows the signal (the plant's outputs depend on its state only).
    wires: Vec<(usize, u32, usize, u32)>,
}

/// What one loop step produced: every Real output of every FMU, in the order of `Loop::insts`.
pub type Sample = Vec<f64>;

impl<'a> Loop<'a> {
    /// A loop of `fmus` (`Fmu::all()`) whose instances are called `<name>-<id>`.
    pub fn new(fmus: &'a [Fmu], name: &str, settings: &[Setting]) -> Loop<'a> {
        let index = |id: &str| {
            fmus.iter()
                .position(|f| f.id == id)
                .unwrap_or_else(|| panic!("the system names {id}, which is not packed"))
        };
        for &(id, ..) in NOMINAL.iter().chain(settings) {
            index(id);
        }
        let insts = fmus
            .iter()
            .map(|f| {
                f.running(&format!("{name}-{}", f.id), |i| {
                    for &(id, var, value) in NOMINAL.iter().chain(settings) {
                        if id == f.id {
                            i.set_value(var, value);
                        }
                    }
                })
            })
            .collect();
        let real = |f: &Fmu, name: &str, causality: Causality| {
            let v = f.var(name);
            assert!(
                v.ty == Ty::Real && v.causality == causality,
                "{}.{name} is wired as a Real {causality:?}",
                f.id
            );
            v.vr
        };
        let wires = CONNECTIONS
            .iter()
            .map(|&(a, out, b, inp)| {
                let (from, to) = (index(a), index(b));
                (
                    from,
                    real(&fmus[from], out, Causality::Output),
                    to,
                    real(&fmus[to], inp, Causality::Input),
                )
            })
            .collect();
        Loop { insts, k: 0, wires }
    }

    /// One communication step: each connection (output read, input set), then every FMU steps.
    pub fn step(&mut self) -> Sample {
        let t = self.k as f64 * H;
        for &(from, out, to, inp) in &self.wires {
            let (a, b) = (&self.insts[from], &self.insts[to]);
            let (s, x) = a.get_real(&[out]);
            a.ok(s, "fmi2GetReal (a wired output)");
            b.ok(b.set_real(&[inp], &x), "fmi2SetReal (a wired input)");
        }
        for i in &self.insts {
            let s = i.step(t, H);
            assert!(
                s == OK || s == WARNING,
                "{} step at t = {t} s: {} ({})",
                i.fmu.id,
                status_name(s),
                i.last_message()
            );
        }
        self.k += 1;
        self.insts.iter().flat_map(|i| i.outputs()).collect()
    }

    pub fn run(&mut self, steps: usize) -> Vec<Sample> {
        (0..steps).map(|_| self.step()).collect()
    }

    /// Where each FMU's outputs are in a `Sample`.
    pub fn spans(&self) -> Vec<(&'static str, Range<usize>)> {
        let mut at = 0;
        self.insts
            .iter()
            .map(|i| {
                let n = i.fmu.outputs().len();
                at += n;
                (i.fmu.id, at - n..at)
            })
            .collect()
    }

    /// Every instance's FMU state, taken now (each owned by its instance).
    pub fn get_states(&self) -> Vec<fmi2FMUstate> {
        self.insts.iter().map(|i| i.get_state()).collect()
    }

    /// Restores states of [`Loop::get_states`] and the step count `k`.
    pub fn set_states(&mut self, states: &[fmi2FMUstate], k: usize) {
        for (i, &s) in self.insts.iter().zip(states) {
            i.ok(i.set_state(s), "fmi2SetFMUstate");
        }
        self.k = k;
    }

    pub fn free_states(&self, states: Vec<fmi2FMUstate>) {
        for (i, mut s) in self.insts.iter().zip(states) {
            i.ok(i.free_state(&mut s), "fmi2FreeFMUstate");
        }
    }

    /// Every instance's state serialized now.
    pub fn snapshots(&self) -> Vec<Vec<u8>> {
        self.insts.iter().map(|i| i.snapshot()).collect()
    }

    /// Deserializes `bytes` (of [`Loop::snapshots`]) into the instances and sets the step count.
    pub fn load(&mut self, bytes: &[Vec<u8>], k: usize) {
        for (i, b) in self.insts.iter().zip(bytes) {
            let (s, mut state) = i.deserialize(b);
            i.ok(s, "fmi2DeSerializeFMUstate");
            i.ok(i.set_state(state), "fmi2SetFMUstate");
            i.ok(i.free_state(&mut state), "fmi2FreeFMUstate");
        }
        self.k = k;
    }
}

/// Bit patterns, so that comparisons are exact and NaN-safe.
pub fn bits(samples: &[Sample]) -> Vec<Vec<u64>> {
    samples
        .iter()
        .map(|s| s.iter().map(|x| x.to_bits()).collect())
        .collect()
}
