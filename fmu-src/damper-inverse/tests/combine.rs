//! A protocol trained run by run (`train --only-run K`, as the dask tasks of
//! `python -m mrseat.table2_cluster` do) and merged by `train combine` gives what one
//! `train` of the whole protocol gives: the same kept models (bit for bit), stamps,
//! histories, predictions and runs, up to the wall times.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

const BUDGET: [&str; 8] = [
    "--runs",
    "3",
    "--population",
    "4",
    "--iterations",
    "3",
    "--trainer",
    "all",
];

fn train(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_train"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A JSON value with every wall-time field (`seconds`, `mean_seconds`) removed.
fn timeless(mut v: Value) -> Value {
    match &mut v {
        Value::Object(m) => {
            m.remove("seconds");
            m.remove("mean_seconds");
            for x in m.values_mut() {
                *x = timeless(x.take());
            }
        }
        Value::Array(a) => {
            for x in a.iter_mut() {
                *x = timeless(x.take());
            }
        }
        _ => {}
    }
    v
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn runs_trained_apart_and_combined_equal_the_whole_protocol() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    let budget = BUDGET.to_vec();
    ok(&train(&budget, &whole));
    let mut parts = Vec::new();
    // Out of order, one trainer per folder for the first run (as tasks return).
    for (trainer, k) in [
        ("icsa", "2"),
        ("all", "1"),
        ("hybrid", "0"),
        ("csa", "0"),
        ("icsa", "0"),
    ] {
        let part = dir.path().join(format!("{trainer}_{k}"));
        let mut args = budget.clone();
        args.extend(["--only-run", k]);
        *args.iter_mut().find(|a| **a == "all").unwrap() = trainer;
        ok(&train(&args, &part));
        parts.push(part);
    }
    let mut part2 = budget.clone();
    part2.extend(["--only-run", "2"]);
    *part2.iter_mut().find(|a| **a == "all").unwrap() = "hybrid";
    let p = dir.path().join("hybrid_2");
    ok(&train(&part2, &p));
    parts.push(p);
    *part2.iter_mut().find(|a| **a == "hybrid").unwrap() = "csa";
    let p = dir.path().join("csa_2");
    ok(&train(&part2, &p));
    parts.push(p);

    let merged = dir.path().join("merged");
    let mut combine = vec!["combine", "--wall-seconds", "12.5"];
    let names: Vec<String> = parts.iter().map(|p| p.display().to_string()).collect();
    combine.extend(names.iter().map(String::as_str));
    ok(&train(&combine, &merged));

    for stem in ["anfis", "csa_anfis", "icsa_anfis"] {
        for f in [
            format!("{stem}.json"),
            format!("{stem}.stamp.json"),
            format!("{stem}_history.csv"),
            format!("{stem}_predictions.csv"),
        ] {
            assert_eq!(
                std::fs::read(whole.join(&f)).unwrap(),
                std::fs::read(merged.join(&f)).unwrap(),
                "{f}"
            );
        }
        let runs = format!("{stem}_runs.json");
        assert_eq!(
            timeless(json(&whole.join(&runs))),
            timeless(json(&merged.join(&runs))),
            "{runs}"
        );
    }
    let (a, b) = (
        json(&whole.join("table2.json")),
        json(&merged.join("table2.json")),
    );
    assert_eq!(timeless(a), timeless(b.clone()));
    assert_eq!(b["seconds"], 12.5);
}

#[test]
fn combine_refuses_mixed_plans_duplicates_and_whole_protocols() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec!["--trainer", "hybrid", "--population", "2"];
        args.extend(["--iterations", "2", "--runs", "2"]);
        args.extend(extra);
        ok(&train(&args, &out));
        out.display().to_string()
    };
    let a = run("a", &["--only-run", "0"]);
    let b = run("b", &["--only-run", "1", "--seed", "7"]);
    let c = run("c", &["--only-run", "0"]);
    let whole = run("whole", &[]);
    let out = dir.path().join("merged");
    for (parts, says) in [
        (vec![a.clone(), b], "another plan"),
        (vec![a.clone(), c], "is in both"),
        (vec![a, whole], "whole protocol"),
    ] {
        let mut args = vec!["combine", "--wall-seconds", "1"];
        args.extend(parts.iter().map(String::as_str));
        let o = train(&args, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(says), "{err}");
    }
    let o = train(&["--runs", "2", "--only-run", "2"], &out);
    assert!(String::from_utf8_lossy(&o.stderr).contains("the runs are 0..2"));
    assert!(!out.exists(), "nothing written on a refused command");
}
