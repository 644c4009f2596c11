//! SeatController.fmu through the `fmi` importer: every strategy closed around a simple seat plant
//! (seat mass on its spring and the MR damper model, on a moving base), bad input, state round trip.

use std::ffi::CString;

use fmi::CS;
use fmi::fmi2::Fmi2Res;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::traits::{FmiImport, FmiStatus};
use integration_tests::{capture_logs, import, messages};
use mr_damper::{DamperParams, MrDamper, SolverSettings};
use seat_controller::{Family, STRATEGIES};

const H: f64 = 1e-3;
const M_S: f64 = 10.0;
const K_S: f64 = 13_160.0;
const MEASUREMENTS: [&str; 5] = [
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "stroke_velocity",
];

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap()
        .value_reference
}

fn controller(import: &Fmi2Import, name: &str, strategy: i32) -> Instance<CS> {
    controller_with(import, name, strategy, &[])
}

/// A controller with Real (or Integer, by value) parameters set before initialisation.
fn controller_with(
    import: &Fmi2Import,
    name: &str,
    strategy: i32,
    reals: &[(&str, f64)],
) -> Instance<CS> {
    let mut c = import.instantiate_cs(name, false, true).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.set_integer(&[vr(import, "strategy")], &[strategy])
        .unwrap();
    for &(n, v) in reals {
        if ["mpc_max_iterations", "preset", "sensors"].contains(&n) {
            c.set_integer(&[vr(import, n)], &[v as i32]).unwrap();
        } else {
            c.set_real(&[vr(import, n)], &[v]).unwrap();
        }
    }
    Common::enter_initialization_mode(&mut c).unwrap();
    Common::exit_initialization_mode(&mut c).unwrap();
    c
}

/// Seat (mass on spring to the cab) with the damper between seat and cab; the cab moves as `base`.
struct Plant {
    z: f64,
    v: f64,
    a: f64,
    damper: MrDamper,
}

fn base(t: f64) -> (f64, f64) {
    let (w1, w2) = (
        2.0 * std::f64::consts::PI * 1.8,
        2.0 * std::f64::consts::PI * 4.7,
    );
    (
        0.01 * (w1 * t).sin() + 0.004 * (w2 * t).sin(),
        0.01 * w1 * (w1 * t).cos() + 0.004 * w2 * (w2 * t).cos(),
    )
}

impl Plant {
    fn new() -> Plant {
        let mut damper = MrDamper::new(DamperParams::PAPER, SolverSettings::default()).unwrap();
        damper.initialize(0.0, 0.0);
        Plant {
            z: 0.0,
            v: 0.0,
            a: 0.0,
            damper,
        }
    }
    fn measurements(&self, t: f64) -> [f64; 5] {
        let (zc, vc) = base(t);
        [self.z, self.v, self.a, self.z - zc, self.v - vc]
    }
    /// Semi-implicit Euler in 10 substeps with the damper force of `current` held.
    fn step(&mut self, t: f64, current: f64) {
        let (zc, vc) = base(t);
        let f = self.damper.force(self.z - zc, self.v - vc, current);
        self.damper
            .step(self.z - zc, self.v - vc, current, H)
            .unwrap();
        let n = 10;
        for k in 0..n {
            let (zc, _) = base(t + k as f64 * H / n as f64);
            self.a = (-K_S * (self.z - zc) - f) / M_S;
            self.v += self.a * H / n as f64;
            self.z += self.v * H / n as f64;
        }
    }
}

/// Close the loop for `steps` steps; the commanded currents.
fn run(
    import: &Fmi2Import,
    c: &mut Instance<CS>,
    plant: &mut Plant,
    k0: usize,
    steps: usize,
) -> Vec<f64> {
    let inputs: Vec<u32> = MEASUREMENTS.iter().map(|n| vr(import, n)).collect();
    let current = [vr(import, "current")];
    let mut out = Vec::with_capacity(steps);
    for k in k0..k0 + steps {
        let t = k as f64 * H;
        c.set_real(&inputs, &plant.measurements(t)).unwrap();
        let mut i = [0.0];
        c.get_real(&current, &mut i).unwrap();
        c.do_step(t, H, true).unwrap();
        plant.step(t, i[0]);
        out.push(i[0]);
    }
    out
}

#[test]
fn every_strategy_closes_the_loop_for_10_s() {
    capture_logs();
    let import = import("SeatController");
    for f in STRATEGIES {
        let strategy = f.code;
        let mut c = controller(&import, &format!("strategy-{}", f.name), strategy);
        let mut plant = Plant::new();
        let currents = run(&import, &mut c, &mut plant, 0, 10_000);
        assert!(
            currents
                .iter()
                .all(|i| i.is_finite() && (0.0..=3.0).contains(i)),
            "strategy {}",
            f.name
        );
        assert!(
            plant.z.abs() < 0.1 && plant.z.is_finite(),
            "strategy {}: seat at {} m",
            f.name,
            plant.z
        );
        let varies = currents.iter().any(|&i| i != currents[0]);
        assert_eq!(
            varies,
            f.family != Family::Passive,
            "strategy {}: the current varies only when controlled",
            f.name
        );
        assert_eq!(integer(&import, &mut c, "fallback_count"), 0, "{}", f.name);
    }
}

fn integer(import: &Fmi2Import, c: &mut Instance<CS>, name: &str) -> i32 {
    let mut v = [0];
    c.get_integer(&[vr(import, name)], &mut v).unwrap();
    v[0]
}

const MPC: i32 = 10;
/// `preset = none`: the fault's setting is used as written (the tuned preset overrides the MPC's
/// weights and noise intensities).
const PRESET_NONE: f64 = 2.0;

/// Forces an MPC fault by a parameter: every faulty sample falls back to `sh_add` (counted in
/// `fallback_count`), one warning names the cause, the damper never gets a non-finite current.
fn mpc_fault(name: &str, setting: (&str, f64), cause: &str) {
    capture_logs();
    let import = import("SeatController");
    assert_eq!(
        STRATEGIES.iter().find(|f| f.name == "mpc").map(|f| f.code),
        Some(MPC)
    );
    let mut c = controller_with(&import, name, MPC, &[("preset", PRESET_NONE), setting]);
    let mut plant = Plant::new();
    let currents = run(&import, &mut c, &mut plant, 0, 2000);
    assert!(
        currents
            .iter()
            .all(|i| i.is_finite() && (0.0..=3.0).contains(i))
    );
    assert!(plant.z.is_finite() && plant.z.abs() < 0.1);
    let fallbacks = integer(&import, &mut c, "fallback_count");
    assert!(fallbacks > 0, "{name}: no fallback");
    let warnings: Vec<String> = messages(name)
        .into_iter()
        .filter(|m| m.contains("fell back"))
        .collect();
    assert_eq!(
        warnings.len(),
        1,
        "{name}: one warning per run: {warnings:?}"
    );
    assert!(warnings[0].contains(cause), "{name}: {warnings:?}");
    assert!(
        warnings[0].contains("samples so far"),
        "{name}: {warnings:?}"
    );
}

#[test]
fn a_policy_trained_for_other_filter_variances_is_a_warning_that_names_them() {
    capture_logs();
    let import = import("SeatController");
    let code = |n: &str| STRATEGIES.iter().find(|f| f.name == n).unwrap().code;
    let realistic = [("sensors", 1.0), ("r_a", 1.234e-3)];
    let _c = controller_with(&import, "trained-for", code("mpc_anfis"), &realistic);
    let warned: Vec<String> = messages("trained-for")
        .into_iter()
        .filter(|m| m.contains("was trained for"))
        .collect();
    assert_eq!(warned.len(), 1, "{:?}", messages("trained-for"));
    assert!(
        warned[0].contains("mpc_anfis_realistic.json")
            && warned[0].contains("(this instance: 0.001234)"),
        "{warned:?}"
    );
    // Another strategy reads no policy: nothing to say.
    let _c = controller_with(&import, "no-policy", code("sh_add"), &realistic);
    assert!(
        !messages("no-policy")
            .iter()
            .any(|m| m.contains("was trained for")),
        "{:?}",
        messages("no-policy")
    );
}

#[test]
fn a_non_finite_mpc_estimate_falls_back_to_sh_add() {
    // A road intensity at the edge of f64: the filter's covariance overflows at the first step.
    mpc_fault(
        "mpc-nan",
        ("mpc_road_intensity", 1e308),
        "state estimate is not finite",
    );
}

#[test]
fn an_mpc_qp_at_its_iteration_cap_falls_back_to_sh_add() {
    mpc_fault(
        "mpc-cap",
        ("mpc_max_iterations", 1.0),
        "QP reached the iteration cap",
    );
}

#[test]
fn non_finite_measurements_hold_the_command_with_one_warning() {
    capture_logs();
    let import = import("SeatController");
    let mut c = controller(&import, "nan", 6);
    let mut plant = Plant::new();
    let last = *run(&import, &mut c, &mut plant, 0, 500).last().unwrap();
    let inputs: Vec<u32> = MEASUREMENTS.iter().map(|n| vr(&import, n)).collect();
    let before = messages("nan").len();
    for k in 500..510 {
        let mut m = plant.measurements(k as f64 * H);
        m[0] = f64::NAN;
        m[2] = f64::INFINITY;
        c.set_real(&inputs, &m).unwrap();
        assert!(matches!(
            c.do_step(k as f64 * H, H, true),
            Ok(Fmi2Res::Warning)
        ));
        let mut i = [0.0];
        c.get_real(&[vr(&import, "current")], &mut i).unwrap();
        assert_eq!(i[0], last, "the command is held");
    }
    let warnings: Vec<String> = messages("nan")[before..]
        .iter()
        .filter(|m| m.contains("not finite"))
        .cloned()
        .collect();
    assert_eq!(warnings.len(), 1, "one warning per burst: {warnings:?}");
    assert!(warnings[0].contains("seat_displacement"), "{warnings:?}");
    let currents = run(&import, &mut c, &mut plant, 510, 500);
    assert!(
        currents
            .iter()
            .all(|i| i.is_finite() && (0.0..=3.0).contains(i))
    );
}

#[test]
fn bad_parameters_are_refused_with_a_message() {
    capture_logs();
    let import = import("SeatController");
    let mut c = import.instantiate_cs("bad-params", false, true).unwrap();
    for (name, bad) in [
        ("strategy", 99),
        ("preset", 3),
        ("sensors", -1),
        ("reference", 7),
    ] {
        assert!(
            c.set_integer(&[vr(&import, name)], &[bad]).is_err(),
            "{name} = {bad}"
        );
        let last = messages("bad-params").last().cloned().unwrap();
        assert!(last.contains(&format!("'{name}'")), "{last}");
    }
    for (name, bad) in [
        ("k_p", -1.0),
        ("k_d", -1.0),
        ("r_a", -1e-6),
        ("q_stroke", -1.0),
    ] {
        assert!(
            c.set_real(&[vr(&import, name)], &[bad]).is_err(),
            "{name} = {bad}"
        );
        let last = messages("bad-params").last().cloned().unwrap();
        assert!(last.contains(&format!("'{name}'")), "{last}");
    }
    for name in [
        "omega_c",
        "omega_o",
        "m_s",
        "washout_cutoff",
        "sh_add_crossover",
    ] {
        assert!(
            c.set_real(&[vr(&import, name)], &[0.0]).is_err(),
            "{name} = 0"
        );
        assert!(
            messages("bad-params")
                .last()
                .unwrap()
                .contains(&format!("'{name}'"))
        );
        assert!(
            c.set_real(&[vr(&import, name)], &[-1.0]).is_err(),
            "{name} < 0"
        );
    }
}

/// Initialise the ICSA-ANFIS-ADRC (a strategy that loads the model) with `inverse_model = path`.
fn init_with_model(import: &Fmi2Import, name: &str, path: &str) -> Result<(), String> {
    let mut c = import.instantiate_cs(name, false, true).unwrap();
    c.set_integer(&[vr(import, "strategy")], &[5]).unwrap();
    c.set_string(
        &[vr(import, "inverse_model")],
        &[CString::new(path).unwrap()],
    )
    .unwrap();
    Common::enter_initialization_mode(&mut c).unwrap();
    match Common::exit_initialization_mode(&mut c) {
        Ok(_) => Ok(()),
        Err(_) => Err(messages(name).last().cloned().unwrap_or_default()),
    }
}

#[test]
fn a_wrong_missing_or_corrupt_model_file_is_an_error_at_initialisation() {
    capture_logs();
    let import = import("SeatController");
    let dir = tempfile::tempdir().unwrap();
    // A valid model with three inputs instead of four.
    let structure = anfis::Structure::new(3, 2).unwrap();
    let scaling = anfis::Scaling::new(vec![
        anfis::InputRange {
            min: -1.0,
            max: 1.0
        };
        3
    ]);
    let ante = anfis::grid_antecedents(&structure);
    let model = anfis::Anfis::new(
        structure.clone(),
        scaling,
        ante,
        vec![0.0; structure.n_consequents()],
    )
    .unwrap();
    let three = dir.path().join("three.json");
    anfis::file::save(&three, &model, None).unwrap();
    let e = init_with_model(&import, "model-3", three.to_str().unwrap()).unwrap_err();
    assert!(
        e.contains("inverse_model") && e.contains('3') && e.contains('4'),
        "{e}"
    );
    let corrupt = dir.path().join("corrupt.json");
    std::fs::write(&corrupt, "{\"format\": \"anfis-sugeno-model\", \"vers").unwrap();
    let e = init_with_model(&import, "model-corrupt", corrupt.to_str().unwrap()).unwrap_err();
    assert!(e.contains("corrupt.json"), "{e}");
    let e = init_with_model(&import, "model-missing", "/nonexistent/m.json").unwrap_err();
    assert!(e.contains("/nonexistent/m.json"), "{e}");
    let e = init_with_model(&import, "model-name", "no_such_model.json").unwrap_err();
    assert!(e.contains("no_such_model.json"), "{e}");
    assert!(init_with_model(&import, "model-shipped", "csa_anfis.json").is_ok());
}

/// Devices, FIFOs, folders and files above anfis' 16 MiB cap are refused before they are read
/// (`/dev/zero` used to be read until memory ran out), with a message naming the variable.
#[test]
fn non_regular_or_oversized_model_files_are_refused() {
    capture_logs();
    let import = import("SeatController");
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.json");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let big = dir.path().join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(anfis::file::MAX_FILE_BYTES + 1)
        .unwrap();
    let cases = [
        ("model-zero", "/dev/zero".to_string(), "not a regular file"),
        (
            "model-fifo",
            fifo.display().to_string(),
            "not a regular file",
        ),
        (
            "model-dir",
            dir.path().display().to_string(),
            "not a regular file",
        ),
        (
            "model-big",
            big.display().to_string(),
            "more than the 16777216 bytes",
        ),
    ];
    for (name, path, why) in cases {
        let e = init_with_model(&import, name, &path).unwrap_err();
        assert!(
            e.contains("inverse_model") && e.contains(&path) && e.contains(why),
            "{e}"
        );
    }
}

#[test]
fn state_round_trip_is_bit_exact() {
    capture_logs();
    let import = import("SeatController");
    let mut c = controller(&import, "state", 5);
    let mut plant = Plant::new();
    run(&import, &mut c, &mut plant, 0, 300);
    let saved = c.get_fmu_state().unwrap();
    let (z, v, a, d) = (plant.z, plant.v, plant.a, plant.damper.state().clone());
    let first = run(&import, &mut c, &mut plant, 300, 300);
    c.set_fmu_state(&saved).ok().unwrap();
    (plant.z, plant.v, plant.a) = (z, v, a);
    plant.damper.set_state(d);
    assert_eq!(run(&import, &mut c, &mut plant, 300, 300), first);
}

#[test]
fn feedthrough_evaluations_are_committed_only_by_do_step() {
    capture_logs();
    let import = import("SeatController");
    let inputs: Vec<u32> = MEASUREMENTS.iter().map(|n| vr(&import, n)).collect();
    let current = [vr(&import, "current")];
    let mut probed = controller(&import, "probed", 5);
    let mut plain = controller(&import, "plain", 5);
    let (mut pa, mut pb) = (Plant::new(), Plant::new());
    for k in 0..400 {
        let t = k as f64 * H;
        // A master that reads the output for a trial sample first, then for the real one.
        let mut trial = pa.measurements(t);
        trial[0] += 0.01;
        probed.set_real(&inputs, &trial).unwrap();
        let mut i = [0.0];
        probed.get_real(&current, &mut i).unwrap();
        probed.set_real(&inputs, &pa.measurements(t)).unwrap();
        probed.get_real(&current, &mut i).unwrap();
        probed.do_step(t, H, true).unwrap();
        pa.step(t, i[0]);
        plain.set_real(&inputs, &pb.measurements(t)).unwrap();
        let mut j = [0.0];
        plain.get_real(&current, &mut j).unwrap();
        plain.do_step(t, H, true).unwrap();
        pb.step(t, j[0]);
        assert_eq!(i[0].to_bits(), j[0].to_bits(), "step {k}");
    }
}
