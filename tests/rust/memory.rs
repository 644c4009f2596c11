//! The program `tests/checks/valgrind.sh` runs under memcheck: for every packed FMU, CYCLES
//! rounds of instantiate / initialise / step / terminate / free (with the parameters of a short
//! run, `integration_tests::FACTS`), each in one of the FMU's
//! configurations (its start values, then each Enumeration parameter at each other item and each
//! Boolean parameter flipped, one at a time, as its modelDescription.xml declares them: e.g. every
//! strategy of the controller, so that every inverse-model file is loaded and dropped, and the
//! plant's road generator), and CYCLES rounds of FMU state get / serialize / deserialize / set /
//! free on a running instance; then the cross-model checks, for every ordered pair of FMUs: a
//! serialized state of one FMU fed to the other is refused, and so is a state pointer of the
//! other model. Any unexpected status panics (non-zero exit).
//!
//! `cargo run --release -p integration-tests --example memory -- [CYCLES]` (default 300);
//! `-- --list` prints the model identifiers it covers, one a line (valgrind.sh checks the dist).

#[path = "abi.rs"]
mod abi;

use abi::{ERROR, Fmu, H, OK, Ty, WARNING};
use fmi_schema::fmi2::Causality;
use integration_tests::facts;

/// One configuration: `(value reference, type, value)` of the parameters it sets.
type Configuration = Vec<(u32, Ty, i32)>;

/// The start values (nothing set), then each Enumeration parameter at each of its other items and
/// each Boolean parameter flipped, one at a time.
fn configurations(fmu: &Fmu) -> Vec<Configuration> {
    let mut out = vec![Vec::new()];
    for v in fmu
        .vars
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let start = v.start.map(|s| s as i32);
        match v.ty {
            Ty::Integer if !v.items.is_empty() => out.extend(
                v.items
                    .iter()
                    .filter(|x| Some(x.1) != start)
                    .map(|x| vec![(v.vr, v.ty, x.1)]),
            ),
            Ty::Boolean => out.push(vec![(v.vr, v.ty, i32::from(start != Some(1)))]),
            _ => {}
        }
    }
    out
}

fn lifecycles(fmu: &Fmu, cycles: usize) -> usize {
    let configurations = configurations(fmu);
    let short_run = facts(fmu.id).short_run;
    let inputs = fmu.inputs();
    for k in 0..cycles {
        let configuration = &configurations[k % configurations.len()];
        let i = fmu.instantiate(&format!("{}-cycle-{k}", fmu.id));
        i.ok(i.setup(0.0, None), "fmi2SetupExperiment");
        for &(name, x) in short_run {
            i.ok(i.set_real(&[fmu.vr(name)], &[x]), name);
        }
        for &(vr, ty, x) in configuration {
            let s = match ty {
                Ty::Boolean => i.set_boolean(&[vr], &[x]),
                _ => i.set_integer(&[vr], &[x]),
            };
            i.ok(s, &format!("configuration {configuration:?}"));
        }
        i.ok(i.enter(), "fmi2EnterInitializationMode");
        // A setting that another overrides (e.g. a preset) is warned about.
        let s = i.exit();
        assert!(
            s == OK || s == WARNING,
            "{} in configuration {configuration:?}: fmi2ExitInitializationMode {s} ({})",
            fmu.id,
            i.last_message()
        );
        for j in 0..5 {
            let x = 0.01 * (j as f64 * 0.3).sin();
            i.ok(i.set_real(&inputs, &vec![x; inputs.len()]), "inputs");
            let s = i.step(j as f64 * H, H);
            assert!(
                s == OK || s == WARNING,
                "{} in configuration {configuration:?}: step {s} ({})",
                fmu.id,
                i.last_message()
            );
        }
        assert!(i.outputs().iter().all(|x| x.is_finite()));
        i.ok(i.terminate(), "fmi2Terminate");
    }
    configurations.len()
}

fn state_cycles(fmu: &Fmu, cycles: usize) {
    let i = fmu.running(&format!("{}-states", fmu.id), |_| {});
    for k in 0..cycles {
        i.ok(i.step(k as f64 * H, H), "fmi2DoStep");
        let mut a = i.get_state();
        // Into the same state again (updated in place), then serialized and read back.
        let mut again = a;
        i.ok(
            unsafe { i.lib().fmi2GetFMUstate(i.c, &mut again) },
            "fmi2GetFMUstate",
        );
        assert_eq!(again, a);
        let bytes = i.serialize(a);
        let (s, mut b) = i.deserialize(&bytes);
        i.ok(s, "fmi2DeSerializeFMUstate");
        let before = b;
        let s = unsafe {
            i.lib()
                .fmi2DeSerializeFMUstate(i.c, bytes.as_ptr().cast(), bytes.len(), &mut b)
        };
        i.ok(s, "fmi2DeSerializeFMUstate into an existing state");
        assert_eq!(b, before, "updated in place");
        i.ok(i.set_state(b), "fmi2SetFMUstate");
        i.ok(i.set_state(a), "fmi2SetFMUstate");
        i.ok(i.free_state(&mut a), "fmi2FreeFMUstate");
        i.ok(i.free_state(&mut b), "fmi2FreeFMUstate");
        assert!(a.is_null() && b.is_null());
    }
}

/// A state of one model is refused by the other, serialized or as a pointer.
fn cross_model(a: &Fmu, b: &Fmu) {
    let ia = a.running(&format!("{}-cross-{}", a.id, b.id), |_| {});
    let ib = b.running(&format!("{}-cross-{}", b.id, a.id), |_| {});
    let mut sa = ia.get_state();
    let bytes = ia.serialize(sa);
    let (s, state) = ib.deserialize(&bytes);
    assert_eq!(s, ERROR, "{} bytes into {}", a.id, b.id);
    assert!(state.is_null());
    let m = ib.last_message();
    assert!(m.contains("another model"), "{m}");
    assert_eq!(ib.set_state(sa), ERROR, "{} state into {}", a.id, b.id);
    assert!(ib.last_message().contains("another model"));
    ia.ok(ia.free_state(&mut sa), "fmi2FreeFMUstate");
    ib.ok(ib.step(0.0, H), "fmi2DoStep after the refusals");
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--list") {
        for id in integration_tests::fmus() {
            println!("{id}");
        }
        return;
    }
    let cycles: usize = match std::env::args().nth(1) {
        None => 300,
        Some(a) => a
            .parse()
            .unwrap_or_else(|_| panic!("CYCLES must be a count, not '{a}'")),
    };
    let fmus = Fmu::all();
    let mut configurations = Vec::new();
    for fmu in &fmus {
        configurations.push(format!("{} {}", fmu.id, lifecycles(fmu, cycles)));
        state_cycles(fmu, cycles);
    }
    for a in &fmus {
        for b in fmus.iter().filter(|b| b.id != a.id) {
            cross_model(a, b);
        }
    }
    println!(
        "memory: {cycles} instance lifecycles (configurations: {}) and {cycles} FMU-state cycles \
         per FMU, cross-model states refused ({} ordered pairs)",
        configurations.join(", "),
        fmus.len() * (fmus.len() - 1)
    );
}
