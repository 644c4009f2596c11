//! Generates the tuned preset from `presets/tuned.json` (written by the preset-tuning command):
//! `DEFAULT_STRATEGY` (the strategy the FMU starts with) and `TUNED`, every tuned parameter by FMU
//! name with its value per sensor configuration (`SENSOR_MODES` order). The parameter rows check
//! the names and values (a test).

use std::{env, fs, path::Path};

const MODES: [&str; 3] = ["ideal", "realistic", "realistic_cab_accelerometer"];

fn main() {
    let src = Path::new("presets/tuned.json");
    println!("cargo::rerun-if-changed={}", src.display());
    let text = fs::read_to_string(src).expect("presets/tuned.json is readable");
    let json: serde_json::Value = serde_json::from_str(&text).expect("presets/tuned.json is JSON");
    let strategy = json["default_strategy"]
        .as_str()
        .expect("presets/tuned.json has a string \"default_strategy\"");
    let sets: Vec<&serde_json::Map<String, serde_json::Value>> = MODES
        .iter()
        .map(|m| {
            json["values"][m]
                .as_object()
                .unwrap_or_else(|| panic!("presets/tuned.json has no object values.{m}"))
        })
        .collect();
    let mut table = String::new();
    for name in sets[0].keys() {
        let values: Vec<String> = sets
            .iter()
            .zip(MODES)
            .map(|(set, mode)| {
                let v = set
                    .get(name)
                    .and_then(serde_json::Value::as_f64)
                    .unwrap_or_else(|| panic!("values.{mode}.{name} is missing or not a number"));
                assert!(v.is_finite(), "values.{mode}.{name} is not finite");
                format!("{v:?}")
            })
            .collect();
        table.push_str(&format!("    ({name:?}, [{}]),\n", values.join(", ")));
    }
    for (set, mode) in sets.iter().zip(MODES) {
        assert_eq!(
            set.len(),
            sets[0].len(),
            "values.{mode} tunes other parameters than values.ideal"
        );
    }
    let code = format!(
        "/// The strategy the FMU starts with (presets/tuned.json `default_strategy`).\n\
         pub const DEFAULT_STRATEGY: &str = {strategy:?};\n\n\
         /// The tuned preset: parameter (FMU name) and its value per sensor configuration.\n\
         pub const TUNED: &[(&str, [f64; 3])] = &[\n{table}];\n"
    );
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("tuned.rs");
    fs::write(out, code).expect("OUT_DIR is writable");
}
