//! `tune` on today's packed FMUs: a CI-sized tuning run, and the bad-input cases (each a clear
//! error that leaves the output file untouched).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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

/// A road file (`time,z0`, 1 kHz) of two sines whose phases depend on `seed`.
fn road(dir: &Path, seed: u32, duration: f64) -> PathBuf {
    let path = dir.join(format!("road{seed}.csv"));
    let mut text = String::from("time,z0\n");
    let phase = f64::from(seed);
    for k in 0..=(duration * 1000.0).round() as usize {
        let t = k as f64 * 1e-3;
        let z = 0.02 * (2.0 * std::f64::consts::PI * 1.3 * t + phase).sin()
            + 0.008 * (2.0 * std::f64::consts::PI * 4.1 * t + 2.0 * phase).sin();
        text.push_str(&format!("{t:?},{z:?}\n"));
    }
    std::fs::write(&path, text).unwrap();
    path
}

fn tune(args: &[&str], controller: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tune"))
        .args(args)
        .arg("--damper")
        .arg(dist("MRDamper.fmu"))
        .arg("--controller")
        .arg(controller)
        .arg("--out")
        .arg(out)
        .args(["--duration", "2", "--drop-first", "0.5"])
        .output()
        .unwrap()
}

#[test]
fn a_tiny_tuning_run_writes_the_result_with_its_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let (r0, r1, r2) = (
        road(dir.path(), 0, 2.0),
        road(dir.path(), 1, 2.0),
        road(dir.path(), 2, 2.0),
    );
    let out = dir.path().join("tuned.json");
    let args = [
        "--param",
        "k_d=20..3000",
        "--set",
        "strategy=6",
        "--train-road",
        r0.to_str().unwrap(),
        "--train-road",
        r1.to_str().unwrap(),
        "--held-out-road",
        r2.to_str().unwrap(),
        "--population",
        "4",
        "--iterations",
        "2",
        "--seed",
        "3",
    ];
    let run = tune(&args, &dist("SeatController.fmu"), &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let w = j["tuned"]["k_d"].as_f64().unwrap();
    assert!((20.0..=3000.0).contains(&w), "{w}");
    let history = j["history"].as_array().unwrap();
    assert_eq!(history.len(), 3);
    let costs: Vec<f64> = history
        .iter()
        .map(|g| g["best_cost"].as_f64().unwrap())
        .collect();
    assert!(costs.windows(2).all(|c| c[1] <= c[0]));
    // The tuned values re-run on the training roads give the search's best cost exactly.
    assert_eq!(j["train"]["mean"], j["search"]["best_cost"]);
    assert_eq!(j["train"]["rms_driver_acc"].as_array().unwrap().len(), 2);
    assert!(j["held_out"]["mean"].as_f64().unwrap() > 0.0);
    assert_eq!(j["fixed"]["strategy"], "6");
    assert!(
        j["fmus"]["controller"]["guid"]
            .as_str()
            .unwrap()
            .starts_with('{')
    );
    assert!(j["command"][0].as_str().unwrap().ends_with("tune"));
}

/// A copy of the controller FMU whose modelDescription carries another GUID and version.
fn other_version(dir: &Path) -> PathBuf {
    let mut src =
        zip::ZipArchive::new(std::fs::File::open(dist("SeatController.fmu")).unwrap()).unwrap();
    let path = dir.join("SeatController.fmu");
    let mut dst = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..src.len() {
        let mut f = src.by_index(i).unwrap();
        let name = f.name().to_owned();
        if f.is_dir() {
            dst.add_directory(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            continue;
        }
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            let text = String::from_utf8(bytes).unwrap();
            let start = text.find("guid=\"").unwrap() + 6;
            let end = start + text[start..].find('"').unwrap();
            let text = format!(
                "{}{{00000000-0000-0000-0000-000000000000}}{}",
                &text[..start],
                &text[end..]
            )
            .replace("version=\"1.0.0\"", "version=\"0.0.1\"");
            bytes = text.into_bytes();
        }
        dst.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        dst.write_all(&bytes).unwrap();
    }
    dst.finish().unwrap();
    path
}

#[test]
fn bad_input_is_a_clear_error_and_overwrites_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let r0 = road(dir.path(), 0, 2.0);
    let r1 = road(dir.path(), 1, 2.0);
    let (r0, r1) = (r0.to_str().unwrap(), r1.to_str().unwrap());
    let out = dir.path().join("tuned.json");
    std::fs::write(&out, "keep").unwrap();
    let controller = dist("SeatController.fmu");
    let stale = other_version(dir.path());
    let roads = ["--train-road", r0, "--held-out-road", r1];
    let cases: Vec<(Vec<&str>, &Path, &str)> = vec![
        (
            vec!["--param", "k_d=20..3000", "--held-out-road", r1],
            &controller,
            "training set is empty",
        ),
        (
            vec!["--param", "k_d=20..3000", "--train-road", r0],
            &controller,
            "held-out set is empty",
        ),
        (
            [
                &["--param", "k_d=20..3000", "--population", "0"][..],
                &roads,
            ]
            .concat(),
            &controller,
            "budget must be positive",
        ),
        (
            [
                &["--param", "k_d=20..3000", "--iterations", "0"][..],
                &roads,
            ]
            .concat(),
            &controller,
            "budget must be positive",
        ),
        (
            [&["--param", "no_such_parameter=1..2"][..], &roads].concat(),
            &controller,
            "no variable \"no_such_parameter\"",
        ),
        (
            [&["--param", "current=0..1"][..], &roads].concat(),
            &controller,
            "not a parameter",
        ),
        (
            [&["--param", "strategy=0..6"][..], &roads].concat(),
            &controller,
            "not Real",
        ),
        (
            [&["--param", "k_d=3000..20"][..], &roads].concat(),
            &controller,
            "not an interval",
        ),
        (
            [
                &["--param", "k_d=20..3000", "--set", "strategy=seven"][..],
                &roads,
            ]
            .concat(),
            &controller,
            "strategy = \"seven\"",
        ),
        (
            [&["--param", "k_d=20..3000"][..], &roads].concat(),
            &stale,
            "another version",
        ),
        (
            [
                &["--param", "k_d=20..3000", "--set", "preset=paper"][..],
                &roads,
            ]
            .concat(),
            &controller,
            "tune with preset = none",
        ),
    ];
    for (args, fmu, message) in cases {
        let run = tune(&args, fmu, &out);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep", "{args:?}");
    }
}
