//! The native master on today's packed FMUs: road evaluation, the sensor noise stream of
//! `mrseat.sensors`, parallel runs equal to sequential ones, chunks, and bad input.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use native_master::spec::{ChunkSpec, run_chunk};
use native_master::{
    Drive, Fmu, ForceHold, Master, NoiseSpec, PlantParams, RoadSource, Run, Samples, Scenario,
    SensorNoise,
};

fn dist(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../dist")
        .join(name);
    assert!(
        p.is_file(),
        "{} is missing: run `cargo run --release -p export` first",
        p.display()
    );
    p
}

fn sine_road(duration: f64, phase: f64) -> RoadSource {
    let n = (duration * 1000.0).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 1e-3).collect();
    let z = t
        .iter()
        .map(|&t| 0.02 * (2.0 * std::f64::consts::PI * 1.7 * t + phase).sin())
        .collect();
    RoadSource::Samples(Samples::new(t, z).unwrap())
}

fn run(name: &str, road: RoadSource, duration: f64, drive: Drive) -> Run {
    Run {
        name: name.into(),
        road: Arc::new(road),
        duration,
        step: 1e-3,
        force_hold: ForceHold::Trapezoid,
        plant: PlantParams::PAPER,
        damper: Vec::new(),
        drive,
        noise: None,
    }
}

#[test]
fn the_road_is_linear_between_samples_and_bounded() {
    let road = Samples::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, -2.0]).unwrap();
    assert_eq!(road.at(1.0).unwrap(), 2.0);
    assert_eq!(road.at(0.5).unwrap(), 1.0);
    assert_eq!(road.at(2.0).unwrap(), 0.0);
    assert_eq!(road.at(3.0).unwrap(), -2.0);
    assert!(road.at(3.1).unwrap_err().to_string().contains("span"));
    assert!(Samples::new(vec![0.0, 0.0], vec![1.0, 1.0]).is_err());
    assert!(Samples::new(vec![0.0, 1.0], vec![1.0, f64::NAN]).is_err());
}

/// Reference: `mrseat.sensors.SensorNoise.draw(3, 3, 1e-3)` (NumPy 2.4.6).
#[test]
fn the_noise_is_the_stream_of_mrseat_sensors() {
    let spec = NoiseSpec {
        seed: 3,
        acceleration_sigma: 0.016446252023661234,
        acceleration_bias: 0.14709975,
        stroke_sigma: 1e-05,
    };
    let n = SensorNoise::draw(&spec, 3);
    let want = [
        [
            -0.1461287007478233,
            -0.14828112711215186,
            -0.1666440059302735,
        ],
        [0.08362079153767475, 0.1433415304387835, 0.15237370810443226],
        [
            -4.062648108900314e-06,
            4.4583720414846636e-08,
            -3.3656014636802673e-06,
        ],
    ];
    for (got, want) in [&n.seat_acceleration, &n.cab_acceleration, &n.stroke]
        .iter()
        .zip(want)
    {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-15 * w.abs().max(1e-12), "{g} vs {w}");
        }
    }
}

#[test]
fn parallel_runs_equal_sequential_ones_and_settings_change_the_result() {
    let damper = Fmu::load(&dist("MRDamper.fmu")).unwrap();
    let controller = Fmu::load(&dist("SeatController.fmu")).unwrap();
    let skyhook = vec![controller.assignment("strategy", "skyhook").unwrap()];
    let passive = vec![
        controller
            .assignment("strategy", "passive_constant")
            .unwrap(),
        controller.assignment("i_passive", "2.5").unwrap(),
    ];
    let master = Master::new(damper, Some(controller)).unwrap();
    let scenarios: Vec<Scenario> = (0..4)
        .map(|i| Scenario {
            run: run(
                &format!("sine{i}"),
                sine_road(2.0, i as f64),
                2.0,
                Drive::Controller(if i % 2 == 0 {
                    skyhook.clone()
                } else {
                    passive.clone()
                }),
            ),
            drop_first: 0.5,
        })
        .collect();
    let parallel = master.evaluate_all(&scenarios).unwrap();
    let sequential: Vec<_> = scenarios
        .iter()
        .map(|s| master.evaluate(s).unwrap())
        .collect();
    assert_eq!(parallel, sequential);
    let table = master.simulate(&scenarios[1].run).unwrap();
    let current = table.column("current").unwrap();
    assert!(
        current.iter().all(|&i| i == 2.5),
        "strategy passive_constant holds i_passive"
    );
    // passive_constant at i_passive = 2.5 A drives the plant exactly as a constant 2.5 A.
    let constant = master
        .simulate(&Run {
            drive: Drive::Current(2.5),
            ..scenarios[1].run.clone()
        })
        .unwrap();
    assert_eq!(
        table.column("driver_acceleration").unwrap(),
        constant.column("driver_acceleration").unwrap()
    );
    assert!(
        parallel[0].rms_driver_acc > 0.0
            && parallel[0].rms_driver_acc != parallel[1].rms_driver_acc
    );
}

#[test]
fn bad_settings_and_runs_are_refused_with_a_message() {
    let controller = Fmu::load(&dist("SeatController.fmu")).unwrap();
    let err = |r: anyhow::Result<native_master::Assignment>| r.unwrap_err().to_string();
    assert!(err(controller.assignment("no_such", "1")).contains("no variable \"no_such\""));
    let unknown = err(controller.assignment("strategy", "six"));
    assert!(
        unknown.contains("one of its items") && unknown.contains("skyhook (2)"),
        "{unknown}"
    );
    assert!(err(controller.assignment("strategy", "99")).contains("one of its items"));
    assert!(err(controller.assignment("k_p", "fast")).contains("not a number"));
    assert!(err(controller.assignment("current", "1")).contains("not a parameter"));
    assert!(err(controller.real_assignment("strategy", 1.0)).contains("not Real"));
    let damper = Fmu::load(&dist("MRDamper.fmu")).unwrap();
    let master = Master::new(damper, None).unwrap();
    let fails = |duration: f64, drive: Drive| {
        master
            .simulate(&run("bad", sine_road(1.0, 0.0), duration, drive))
            .map(drop)
            .unwrap_err()
            .to_string()
    };
    assert!(fails(2.0, Drive::Current(1.0)).contains("road"));
    assert!(fails(0.0005, Drive::Current(1.0)).contains("whole number of steps"));
    assert!(fails(1.0, Drive::Current(-1.0)).contains("current"));
    assert!(fails(1.0, Drive::Controller(Vec::new())).contains("has none"));
    assert!(Fmu::load(Path::new("/nonexistent/x.fmu")).is_err());
}

fn chunk(runs: serde_json::Value, out: &Path) -> ChunkSpec {
    serde_json::from_value(serde_json::json!({
        "damper": dist("MRDamper.fmu"),
        "controller": dist("SeatController.fmu"),
        "out": out,
        "runs": runs,
    }))
    .unwrap()
}

fn run_json(name: &str, extra: serde_json::Value) -> serde_json::Value {
    let mut r = serde_json::json!({
        "name": name,
        "road": {"generated": {"class": 4, "speed": 1.0, "seed": 0, "duration": 1.0,
                               "rate": 1000.0, "bump": null}},
        "duration": 1.0, "step": 0.001,
        "plant": PlantParams::PAPER,
        "controller": {"strategy": "sh_add"}, "current": null, "noise": null,
        "table": format!("{name}.npy"),
    });
    for (k, v) in extra.as_object().unwrap() {
        r[k] = v.clone();
    }
    r
}

#[test]
fn a_chunk_runs_every_run_and_a_failing_run_fails_alone() {
    let dir = tempfile::tempdir().unwrap();
    let spec = chunk(
        serde_json::json!([
            run_json("good", serde_json::json!({})),
            run_json("refused", serde_json::json!({"damper": {"tau": -1.0}})),
            run_json(
                "constant",
                serde_json::json!({"controller": null, "current": 1.0})
            ),
        ]),
        dir.path(),
    );
    let outcomes = run_chunk(&spec, &|_| {}).unwrap();
    let status: Vec<(&str, &str)> = outcomes
        .iter()
        .map(|o| (o.name.as_str(), o.status))
        .collect();
    assert_eq!(
        status,
        [("good", "ok"), ("refused", "failed"), ("constant", "ok")]
    );
    let refused = outcomes[1].error.as_deref().unwrap();
    assert!(refused.contains("tau"), "{refused}");
    let npy = std::fs::read(outcomes[0].table.as_ref().unwrap()).unwrap();
    assert!(npy.starts_with(b"\x93NUMPY\x01\x00"));
    let header = 10 + usize::from(u16::from_le_bytes([npy[8], npy[9]]));
    assert_eq!(header % 64, 0, "the data is aligned");
    let columns = native_master::columns().unwrap().len();
    assert_eq!(
        npy.len() - header,
        1000 * columns * 8,
        "1000 rows of f64 after the header"
    );
    assert!(
        std::str::from_utf8(&npy[10..header])
            .unwrap()
            .contains(&format!("(1000, {columns})"))
    );
    // A parameter the FMU does not have fails the whole chunk at once, naming the run.
    let bad = chunk(
        serde_json::json!([run_json(
            "unknown",
            serde_json::json!({"controller": {"strategy": "sh_add", "no_such": 1}})
        )]),
        dir.path(),
    );
    let e = run_chunk(&bad, &|_| {}).unwrap_err().to_string();
    assert!(e.contains("run \"unknown\""), "{e}");
}
