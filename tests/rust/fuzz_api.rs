//! Random sequences of FMI calls with random arguments on every packed FMU at once (proptest):
//! NaN, infinities, huge and tiny values, random value references, random state transitions, FMU
//! states got, set, freed, serialized and deserialized (also across the models), and random or
//! edited byte buffers into fmi2DeSerializeFMUstate. Required of every call: no crash, no panic
//! escaping (the runtime turns a caught panic into fmi2Fatal, so any fmi2Fatal fails), a status
//! that is fmi2OK, fmi2Warning, fmi2Discard or fmi2Error; and whenever the outputs can be read they
//! are finite (and within the bounds `integration_tests::FACTS` gives, e.g. the controller's
//! current within [0, I_max in use]).
//!
//! A call that does not return within `CALL_DEADLINE` ends the test process with the call and its
//! case printed (a hang inside an FMU fails at once instead of running into CI's timeout).
//!
//! CI budget: 256 cases of up to 20 calls per FMU, interleaved over one instance of each (and 256
//! checksummed garbage states per FMU). A longer run:
//! `PROPTEST_CASES=20000 cargo test --release -p integration-tests --test fuzz_api`.

#[path = "abi.rs"]
mod abi;

use std::collections::HashMap;
use std::ffi::CString;
use std::io::Write;
use std::ptr::null_mut;
use std::sync::{Mutex, Once, OnceLock};
use std::thread::ThreadId;
use std::time::{Duration, Instant};

use abi::{CStrings, ERROR, FATAL, Fmu, Instance, OK, Status, Ty, status_name};
use fmi::fmi2::binding::{self as sys, fmi2FMUstate};
use integration_tests::facts;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

const SLOTS: usize = 4;
/// Random calls per case and FMU (at most).
const CALLS_PER_FMU: usize = 20;
/// Values of one `Op::SetInputs`, given to the inputs in turn (repeated when an FMU has more).
const INPUT_VALUES: usize = 8;

#[derive(Clone, Debug)]
enum Edit {
    None,
    /// XOR one byte (the checksum then refuses it).
    Flip {
        at: usize,
        mask: u8,
    },
    Truncate {
        len: usize,
    },
    Append(Vec<u8>),
    /// Overwrite one byte and recompute the checksum, so that the decoder parses the result.
    Rewrite {
        at: usize,
        byte: u8,
    },
}

#[derive(Clone, Debug)]
enum Bytes {
    /// One of the states serialized earlier in the case (any model), edited.
    Pool {
        index: usize,
        edit: Edit,
    },
    Random(Vec<u8>),
}

#[derive(Clone, Debug)]
enum Op {
    /// Every Real input of the FMU, in value-reference order, the values in turn.
    SetInputs(Vec<f64>),
    SetReal(Vec<(u32, f64)>),
    SetInteger(Vec<(u32, i32)>),
    SetBoolean(Vec<(u32, i32)>),
    SetString(u32, Vec<u8>),
    Get(Ty, Vec<u32>),
    Setup {
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    /// At the FMU's time plus `skew`.
    Step {
        h: f64,
        skew: f64,
        no_set_prior: bool,
    },
    GetState(usize),
    SetState(usize),
    FreeState(usize),
    Serialize(usize),
    Deserialize {
        bytes: Bytes,
        slot: usize,
    },
    /// fmi2Get<func>Status with a kind, valid or not.
    Status {
        func: u8,
        kind: u32,
    },
    DebugLogging {
        on: bool,
        categories: Vec<&'static str>,
    },
    CancelStep,
}

fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -0.05f64..0.05,
        2 => -20.0f64..20.0,
        2 => prop::sample::select(vec![
            0.0,
            -0.0,
            1.0,
            3.0,
            3.1,
            1e3,
            -1e3,
            1e-300,
            -1e-300,
            5e-324,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]),
        1 => any::<f64>(),
    ]
}

/// A value reference: mostly small, often one of some variable (`end` is one past the largest
/// value reference of any type of any FMU), sometimes any.
fn vr(end: u32) -> impl Strategy<Value = u32> {
    prop_oneof![6 => 0u32..6, 3 => 0u32..end, 1 => any::<u32>()]
}

fn int() -> impl Strategy<Value = i32> {
    prop_oneof![4 => -2i32..9, 1 => any::<i32>()]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => Just(1e-3),
        2 => 1e-6f64..0.05,
        1 => prop::sample::select(vec![0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-300, 2.0, 1e3]),
    ]
}

fn skew() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => Just(0.0),
        1 => prop::sample::select(vec![1e-3, -1e-3, 1e-12, f64::NAN, f64::INFINITY, 1e300]),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        2 => Just(Edit::None),
        1 => (any::<usize>(), 1u8..=255).prop_map(|(at, mask)| Edit::Flip { at, mask }),
        1 => any::<usize>().prop_map(|len| Edit::Truncate { len }),
        1 => prop::collection::vec(any::<u8>(), 1..16).prop_map(Edit::Append),
        4 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Edit::Rewrite { at, byte }),
    ]
}

fn bytes() -> impl Strategy<Value = Bytes> {
    prop_oneof![
        3 => (any::<usize>(), edit()).prop_map(|(index, edit)| Bytes::Pool { index, edit }),
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(Bytes::Random),
    ]
}

fn op(vr_end: u32) -> impl Strategy<Value = Op> {
    let vr = move || vr(vr_end);
    let slot = 0..SLOTS;
    let categories = prop::collection::vec(
        prop::sample::select(vec![
            "logEvents",
            "logCalls",
            "logStatusWarning",
            "logStatusError",
            "logNoSuchCategory",
        ]),
        0..3,
    );
    prop_oneof![
        8 => prop::collection::vec(real(), INPUT_VALUES).prop_map(Op::SetInputs),
        4 => prop::collection::vec((vr(), real()), 0..6).prop_map(Op::SetReal),
        1 => prop::collection::vec((vr(), int()), 0..3).prop_map(Op::SetInteger),
        1 => prop::collection::vec((vr(), int()), 0..3).prop_map(Op::SetBoolean),
        1 => (
            vr(),
            prop_oneof![
                Just(b"icsa_anfis.json".to_vec()),
                Just(b"/no/such/model.json".to_vec()),
                prop::collection::vec(1u8..=255, 0..12),
            ]
        )
            .prop_map(|(v, s)| Op::SetString(v, s)),
        3 => (
            prop::sample::select(vec![Ty::Real, Ty::Integer, Ty::Boolean, Ty::String]),
            prop::collection::vec(vr(), 0..6)
        )
            .prop_map(|(t, v)| Op::Get(t, v)),
        1 => (
            prop::option::of(real()),
            prop_oneof![4 => Just(0.0), 1 => real()],
            prop::option::of(real())
        )
            .prop_map(|(tolerance, start, stop)| Op::Setup { tolerance, start, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        10 => (step_size(), skew(), any::<bool>())
            .prop_map(|(h, skew, no_set_prior)| Op::Step { h, skew, no_set_prior }),
        3 => slot.clone().prop_map(Op::GetState),
        3 => slot.clone().prop_map(Op::SetState),
        1 => slot.clone().prop_map(Op::FreeState),
        2 => slot.clone().prop_map(Op::Serialize),
        3 => (bytes(), slot).prop_map(|(bytes, slot)| Op::Deserialize { bytes, slot }),
        1 => (0u8..5, prop_oneof![4 => 0u32..4, 1 => any::<u32>()])
            .prop_map(|(func, kind)| Op::Status { func, kind }),
        1 => (any::<bool>(), categories)
            .prop_map(|(on, categories)| Op::DebugLogging { on, categories }),
        1 => Just(Op::CancelStep),
    ]
}

/// How far each of the `n` instances (one per FMU) gets through the ordinary calling sequence
/// before the random calls (0 instantiated, 1 initializationMode, 2 stepComplete), which FMU each
/// call goes to (its index in `Fmu::all()`), and the call.
fn program(n: usize, vr_end: u32) -> impl Strategy<Value = (Vec<u8>, Vec<(usize, Op)>)> {
    (
        prop::collection::vec(lead_in(), n),
        prop::collection::vec((0..n, op(vr_end)), 1..CALLS_PER_FMU * n),
    )
}

fn lead_in() -> impl Strategy<Value = u8> {
    prop_oneof![1 => Just(0u8), 1 => Just(1), 4 => Just(2)]
}

/// The name of an op's kind, for the tally.
fn kind(op: &Op) -> &'static str {
    match op {
        Op::SetInputs(_) => "fmi2SetReal (inputs)",
        Op::SetReal(_) => "fmi2SetReal",
        Op::SetInteger(_) => "fmi2SetInteger",
        Op::SetBoolean(_) => "fmi2SetBoolean",
        Op::SetString(..) => "fmi2SetString",
        Op::Get(..) => "fmi2Get*",
        Op::Setup { .. } => "fmi2SetupExperiment",
        Op::Enter => "fmi2EnterInitializationMode",
        Op::Exit => "fmi2ExitInitializationMode",
        Op::Terminate => "fmi2Terminate",
        Op::Reset => "fmi2Reset",
        Op::Step { .. } => "fmi2DoStep",
        Op::GetState(_) => "fmi2GetFMUstate",
        Op::SetState(_) => "fmi2SetFMUstate",
        Op::FreeState(_) => "fmi2FreeFMUstate",
        Op::Serialize(_) => "fmi2SerializeFMUstate",
        Op::Deserialize { .. } => "fmi2DeSerializeFMUstate",
        Op::Status { .. } => "fmi2Get*Status",
        Op::DebugLogging { .. } => "fmi2SetDebugLogging",
        Op::CancelStep => "fmi2CancelStep",
    }
}

/// The fixed seed of the regression corpus that every run replays.
const CORPUS_SEED: u64 = 0x4d52_5345_4154;

/// The runs of a fuzz test: the regression corpus (fixed seed, 256 cases), then an exploring run
/// with `PROPTEST_RNG_SEED` or a seed drawn now, printed first, and `PROPTEST_CASES` cases (256
/// unless set). A failure names the seed that reproduces it.
fn runs() -> [(u64, Config); 2] {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(256);
    let default = Config::default();
    static DRAWN: OnceLock<u64> = OnceLock::new();
    let explore = match default.rng_seed {
        RngSeed::Fixed(seed) => seed,
        RngSeed::Random => *DRAWN.get_or_init(|| {
            let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH);
            now.map_or(1, |d| d.as_nanos() as u64) ^ u64::from(std::process::id())
        }),
    };
    println!("fuzz: exploring seed {explore} (PROPTEST_RNG_SEED={explore} replays it)");
    let run = |seed, cases| Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..default.clone()
    };
    [
        (CORPUS_SEED, run(CORPUS_SEED, 256)),
        (explore, run(explore, cases)),
    ]
}

/// One instance of each FMU, and the FMU states in the case's slots, each with the index of the
/// instance that made it.
struct Run<'a> {
    fmus: &'a [Fmu],
    inst: Vec<Instance<'a>>,
    slots: [Option<(usize, fmi2FMUstate)>; SLOTS],
    pool: Vec<Vec<u8>>,
}

/// How long one FMI call (or output check) may take before the watchdog ends the process.
const CALL_DEADLINE: Duration = Duration::from_secs(60);

/// The call each test thread is in: when it started and what it is.
static CALLS: Mutex<Option<HashMap<ThreadId, (Instant, String)>>> = Mutex::new(None);

/// Runs `call` (described by `what`) under the watchdog: a thread that ends the process, naming
/// the call, when a call has not returned within `CALL_DEADLINE` (an FMU call cannot be
/// interrupted, and a hang would otherwise hold the test until CI times out).
fn watched<T>(what: impl FnOnce() -> String, call: impl FnOnce() -> T) -> T {
    static WATCHDOG: Once = Once::new();
    WATCHDOG.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(Duration::from_secs(1));
                let calls = CALLS.lock().unwrap();
                let late = calls
                    .iter()
                    .flatten()
                    .find(|c| c.1.0.elapsed() > CALL_DEADLINE);
                if let Some((_, (_, what))) = late {
                    // Past the test harness's capture of eprintln!, which exit would discard.
                    let _ = writeln!(
                        std::io::stderr(),
                        "fuzz_api: no return within {CALL_DEADLINE:?} (a hang in the FMU): {what}"
                    );
                    std::process::exit(101);
                }
            }
        });
    });
    let me = std::thread::current().id();
    let entry = (Instant::now(), what());
    CALLS
        .lock()
        .unwrap()
        .get_or_insert_with(HashMap::new)
        .insert(me, entry);
    let out = call();
    CALLS.lock().unwrap().as_mut().unwrap().remove(&me);
    out
}

fn accept(status: Status, what: &dyn Fn() -> String) -> Result<(), TestCaseError> {
    prop_assert!(
        status != FATAL,
        "{}: fmi2Fatal, a panic inside the FMU",
        what()
    );
    prop_assert!(status <= ERROR, "{}: {}", what(), status_name(status));
    Ok(())
}

impl Run<'_> {
    fn call(&mut self, target: usize, op: &Op) -> Status {
        let i = &self.inst[target];
        let (l, c) = (i.lib(), i.c);
        unsafe {
            match op {
                Op::SetInputs(x) => {
                    let v = self.fmus[target].inputs();
                    let x: Vec<f64> = (0..v.len()).map(|k| x[k % x.len()]).collect();
                    l.fmi2SetReal(c, v.as_ptr(), v.len(), x.as_ptr())
                }
                Op::SetReal(pairs) => {
                    let (v, x): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
                    l.fmi2SetReal(c, v.as_ptr(), v.len(), x.as_ptr())
                }
                Op::SetInteger(pairs) => {
                    let (v, x): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                    l.fmi2SetInteger(c, v.as_ptr(), v.len(), x.as_ptr())
                }
                Op::SetBoolean(pairs) => {
                    let (v, x): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                    l.fmi2SetBoolean(c, v.as_ptr(), v.len(), x.as_ptr())
                }
                Op::SetString(v, s) => {
                    let s = CString::new(s.clone()).unwrap();
                    let p = [s.as_ptr()];
                    l.fmi2SetString(c, v, 1, p.as_ptr())
                }
                Op::Get(ty, v) => {
                    let n = v.len();
                    match ty {
                        Ty::Real => l.fmi2GetReal(c, v.as_ptr(), n, vec![0.0; n].as_mut_ptr()),
                        Ty::Integer => l.fmi2GetInteger(c, v.as_ptr(), n, vec![0; n].as_mut_ptr()),
                        Ty::Boolean => l.fmi2GetBoolean(c, v.as_ptr(), n, vec![0; n].as_mut_ptr()),
                        Ty::String => {
                            let mut out: Vec<sys::fmi2String> = vec![std::ptr::null(); n];
                            let s = l.fmi2GetString(c, v.as_ptr(), n, out.as_mut_ptr());
                            if s == OK {
                                for p in out {
                                    // The strings must be readable until the next call.
                                    assert!(!p.is_null());
                                    let _ = std::ffi::CStr::from_ptr(p).to_bytes().len();
                                }
                            }
                            s
                        }
                    }
                }
                Op::Setup {
                    tolerance,
                    start,
                    stop,
                } => l.fmi2SetupExperiment(
                    c,
                    tolerance.is_some() as i32,
                    tolerance.unwrap_or(0.0),
                    *start,
                    stop.is_some() as i32,
                    stop.unwrap_or(0.0),
                ),
                Op::Enter => l.fmi2EnterInitializationMode(c),
                Op::Exit => l.fmi2ExitInitializationMode(c),
                Op::Terminate => l.fmi2Terminate(c),
                Op::Reset => l.fmi2Reset(c),
                Op::Step {
                    h,
                    skew,
                    no_set_prior,
                } => {
                    let mut t = 0.0;
                    let s =
                        l.fmi2GetRealStatus(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
                    if s != OK {
                        t = 0.0;
                    }
                    l.fmi2DoStep(c, t + skew, *h, *no_set_prior as i32)
                }
                Op::GetState(k) => {
                    // Into the slot's state when it is this instance's, else a new one.
                    let mut s = match self.slots[*k] {
                        Some((owner, s)) if owner == target => s,
                        _ => null_mut(),
                    };
                    let status = l.fmi2GetFMUstate(c, &mut s);
                    if status == OK {
                        self.replace(*k, target, s);
                    }
                    status
                }
                Op::SetState(k) => match self.slots[*k] {
                    Some((_, s)) => l.fmi2SetFMUstate(c, s),
                    None => l.fmi2SetFMUstate(c, null_mut()),
                },
                Op::FreeState(k) => match self.slots[*k].take() {
                    Some((owner, mut s)) => {
                        // Through the instance that made it, so that no state leaks.
                        let o = &self.inst[owner];
                        let status = o.lib().fmi2FreeFMUstate(o.c, &mut s);
                        assert!(status != OK || s.is_null());
                        if status != OK {
                            self.slots[*k] = Some((owner, s));
                        }
                        status
                    }
                    None => {
                        let mut s: fmi2FMUstate = null_mut();
                        l.fmi2FreeFMUstate(c, &mut s)
                    }
                },
                Op::Serialize(k) => {
                    // The slot's state, or (when the slot is empty) the instance's state now.
                    let own = self.slots[*k].is_none().then(|| i.get_state());
                    let s = own.unwrap_or_else(|| self.slots[*k].unwrap().1);
                    let status = self.serialize(target, s);
                    if let Some(mut s) = own {
                        let i = &self.inst[target];
                        assert_eq!(i.free_state(&mut s), OK);
                    }
                    status
                }
                Op::Deserialize { bytes, slot } => {
                    let data = self.materialize(bytes);
                    let mut s: fmi2FMUstate = null_mut();
                    let status =
                        l.fmi2DeSerializeFMUstate(c, data.as_ptr().cast(), data.len(), &mut s);
                    if status == OK {
                        self.replace(*slot, target, s);
                    } else {
                        assert!(s.is_null(), "no state is made when the bytes are refused");
                    }
                    status
                }
                Op::Status { func, kind } => {
                    let (mut st, mut x, mut n, mut b) = (0u32, 0.0, 0i32, 0i32);
                    let mut p: sys::fmi2String = std::ptr::null();
                    match func {
                        0 => l.fmi2GetStatus(c, *kind, &mut st),
                        1 => l.fmi2GetRealStatus(c, *kind, &mut x),
                        2 => l.fmi2GetIntegerStatus(c, *kind, &mut n),
                        3 => l.fmi2GetBooleanStatus(c, *kind, &mut b),
                        _ => l.fmi2GetStringStatus(c, *kind, &mut p),
                    }
                }
                Op::DebugLogging { on, categories } => {
                    let cats = CStrings::new(categories);
                    l.fmi2SetDebugLogging(c, *on as i32, cats.ptrs.len(), cats.ptrs.as_ptr())
                }
                Op::CancelStep => l.fmi2CancelStep(c),
            }
        }
    }

    /// Serializes `s` through instance `target` into the byte pool.
    fn serialize(&mut self, target: usize, s: fmi2FMUstate) -> Status {
        let i = &self.inst[target];
        let mut n = 0usize;
        let status = unsafe { i.lib().fmi2SerializedFMUstateSize(i.c, s, &mut n) };
        if status != OK {
            return status;
        }
        let mut buf = vec![0u8; n];
        let status = unsafe {
            i.lib()
                .fmi2SerializeFMUstate(i.c, s, buf.as_mut_ptr().cast(), n)
        };
        if status == OK {
            self.pool.push(buf);
        }
        status
    }

    /// Puts `s` (made by instance `owner`) into slot `k`, freeing what was there.
    fn replace(&mut self, k: usize, owner: usize, s: fmi2FMUstate) {
        if let Some((o, mut old)) = self.slots[k]
            && old != s
        {
            let i = &self.inst[o];
            assert_eq!(unsafe { i.lib().fmi2FreeFMUstate(i.c, &mut old) }, OK);
        }
        self.slots[k] = Some((owner, s));
    }

    fn materialize(&self, bytes: &Bytes) -> Vec<u8> {
        match bytes {
            Bytes::Random(b) => b.clone(),
            Bytes::Pool { .. } if self.pool.is_empty() => Vec::new(),
            Bytes::Pool { index, edit } => {
                let mut b = self.pool[index % self.pool.len()].clone();
                match edit {
                    Edit::None => {}
                    Edit::Flip { at, mask } => {
                        let n = b.len();
                        b[at % n] ^= mask;
                    }
                    Edit::Truncate { len } => b.truncate(len % b.len()),
                    Edit::Append(extra) => b.extend_from_slice(extra),
                    Edit::Rewrite { at, byte } => {
                        let n = b.len() - 4;
                        b = abi::with_checksum(b, |body| body[at % n] = *byte);
                    }
                }
                b
            }
        }
    }

    /// The outputs, when they can be read, are finite and within the FMU's bounds (`FACTS`).
    fn check_outputs(&self, target: usize, what: &dyn Fn() -> String) -> Result<(), TestCaseError> {
        let i = &self.inst[target];
        let (s, out) = i.get_real(&self.fmus[target].outputs());
        accept(s, what)?;
        if s != OK {
            return Ok(());
        }
        prop_assert!(
            out.iter().all(|x| x.is_finite()),
            "{}: outputs {:?} read with fmi2OK",
            what(),
            out
        );
        for &(output, low, high) in facts(i.fmu.id).bounded_outputs {
            let (s, v) = i.get_real(&[i.fmu.vr(output), i.fmu.vr(high)]);
            accept(s, what)?;
            if s == OK {
                prop_assert!(
                    (low..=v[1]).contains(&v[0]),
                    "{}: {output} = {} outside [{low}, {high} = {}]",
                    what(),
                    v[0],
                    v[1]
                );
            }
        }
        Ok(())
    }
}

impl Drop for Run<'_> {
    fn drop(&mut self) {
        for (owner, mut s) in self.slots.iter_mut().filter_map(|s| s.take()) {
            let i = &self.inst[owner];
            unsafe { i.lib().fmi2FreeFMUstate(i.c, &mut s) };
        }
    }
}

#[test]
fn random_call_sequences() {
    let fmus = Fmu::all();
    let vr_end = fmus
        .iter()
        .flat_map(|f| [Ty::Real, Ty::Integer, Ty::Boolean, Ty::String].map(|t| f.vr_end(t)))
        .max()
        .unwrap();
    let case = std::cell::Cell::new(0usize);
    // Per kind of call: how often each status came back (OK, Warning, Discard, Error).
    let tally = std::cell::RefCell::new(std::collections::BTreeMap::<&str, [usize; 4]>::new());
    for (seed, config) in runs() {
        TestRunner::new(config)
            .run(&program(fmus.len(), vr_end), |(lead_in, prog)| {
                case.set(case.get() + 1);
                let mut run = Run {
                    inst: fmus
                        .iter()
                        .map(|f| f.instantiate(&format!("fuzz-{}-{}", f.id, case.get())))
                        .collect(),
                    fmus: &fmus,
                    slots: [None; SLOTS],
                    pool: Vec::new(),
                };
                for (i, &n) in run.inst.iter().zip(&lead_in) {
                    if n >= 1 {
                        i.ok(i.setup(0.0, None), "lead-in");
                        i.ok(i.enter(), "lead-in");
                    }
                    if n >= 2 {
                        i.ok(i.exit(), "lead-in");
                    }
                }
                for (k, (target, op)) in prog.iter().enumerate() {
                    let call = || {
                        format!(
                            "case {}, call {k} ({} {op:?})",
                            case.get(),
                            fmus[*target].id
                        )
                    };
                    let status = watched(call, || run.call(*target, op));
                    if let Some(n) = tally
                        .borrow_mut()
                        .entry(kind(op))
                        .or_default()
                        .get_mut(status as usize)
                    {
                        *n += 1;
                    }
                    let what = || {
                        format!(
                            "call {k} ({} {op:?}) returned {}; last message: {}",
                            fmus[*target].id,
                            status_name(status),
                            run.inst[*target].last_message()
                        )
                    };
                    accept(status, &what)?;
                    watched(
                        || format!("{}, reading the outputs", call()),
                        || run.check_outputs(*target, &what),
                    )?;
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
    let tally = tally.into_inner();
    let calls: usize = tally.values().flatten().sum();
    println!(
        "fuzz: {} cases, {calls} calls over {:?}; per function [OK, Warning, Discard, Error]:",
        case.get(),
        fmus.iter().map(|f| f.id).collect::<Vec<_>>()
    );
    for (name, n) in &tally {
        println!("  {name:30} {n:?}");
    }
}

/// Serialized states that pass every integrity check (magic, version, this model's GUID,
/// checksum) but carry edited contents: a real mid-run state with 1 to 8 bytes overwritten and
/// the checksum recomputed, or a random body after a valid header. The decoder and the restore
/// must refuse them, or give a state whose outputs are finite (or refused) and that steps or is
/// refused, never fmi2Fatal.
#[test]
fn checksummed_edited_states() {
    let edits = prop::collection::vec((any::<usize>(), any::<u8>()), 1..9);
    let random_body = prop::collection::vec(any::<u8>(), 0..400);
    let input = prop_oneof![
        4 => edits.prop_map(Ok),
        1 => random_body.prop_map(Err),
    ];
    for fmu in Fmu::all() {
        let i = fmu.running(&format!("{}-edited", fmu.id), |_| {});
        for k in 0..5 {
            i.ok(i.step(k as f64 * 1e-3, 1e-3), "fmi2DoStep");
        }
        let original = i.snapshot();
        let header_len = 12 + u16::from_le_bytes([original[10], original[11]]) as usize;
        let outputs = fmu.outputs();
        let restored = std::cell::Cell::new(0usize);
        for (seed, config) in runs() {
            TestRunner::new(config)
                .run(&input, |input| {
                    let bytes = match input {
                        Ok(edits) => abi::with_checksum(original.clone(), |body| {
                            let n = body.len() - header_len;
                            for (at, byte) in &edits {
                                body[header_len + at % n] = *byte;
                            }
                        }),
                        Err(body) => {
                            let mut b = original[..header_len].to_vec();
                            b.extend_from_slice(&body);
                            b.extend_from_slice(&[0; 4]);
                            abi::with_checksum(b, |_| {})
                        }
                    };
                    let shown = |call: &str| {
                        let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
                        format!("{}: {call} of the edited state {hex}", fmu.id)
                    };
                    let (s, mut state) = watched(
                        || shown("fmi2DeSerializeFMUstate"),
                        || i.deserialize(&bytes),
                    );
                    accept(s, &|| {
                        format!("fmi2DeSerializeFMUstate: {}", i.last_message())
                    })?;
                    if s != OK {
                        return Ok(());
                    }
                    let set = watched(|| shown("fmi2SetFMUstate"), || i.set_state(state));
                    accept(set, &|| format!("fmi2SetFMUstate: {}", i.last_message()))?;
                    i.ok(i.free_state(&mut state), "fmi2FreeFMUstate");
                    if set == OK {
                        restored.set(restored.get() + 1);
                        let (g, out) = i.get_real(&outputs);
                        accept(g, &|| "fmi2GetReal".into())?;
                        prop_assert!(
                            g != OK || out.iter().all(|x| x.is_finite()),
                            "{}: outputs {out:?} read with fmi2OK from a restored edited state",
                            fmu.id
                        );
                        let mut t = f64::NAN;
                        let lib = i.lib();
                        let ts = unsafe {
                            lib.fmi2GetRealStatus(
                                i.c,
                                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                                &mut t,
                            )
                        };
                        if ts == OK {
                            let step = watched(
                                || shown("fmi2DoStep after fmi2SetFMUstate"),
                                || i.step(t, 1e-3),
                            );
                            accept(step, &|| format!("fmi2DoStep: {}", i.last_message()))?;
                            let (g, out) = i.get_real(&outputs);
                            prop_assert!(
                                g != OK || out.iter().all(|x| x.is_finite()),
                                "{}: outputs {out:?} after a step from a restored edited state",
                                fmu.id
                            );
                        }
                    }
                    // Back to the original state for the next case.
                    let (s, mut back) = i.deserialize(&original);
                    i.ok(s, "fmi2DeSerializeFMUstate(original)");
                    i.ok(i.set_state(back), "fmi2SetFMUstate(original)");
                    i.ok(i.free_state(&mut back), "fmi2FreeFMUstate");
                    Ok(())
                })
                .unwrap_or_else(|e| panic!("{}, seed {seed}: {e}", fmu.id));
        }
        println!(
            "{}: {} edited states restored by fmi2SetFMUstate",
            fmu.id,
            restored.get()
        );
    }
}
