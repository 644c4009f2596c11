//! Generates `tuned(paper) -> ControllerParams` from `presets/tuned.json`, the file that
//! `export tune` writes: the tuned preset is the paper's values with these in place.

use std::{env, fs, path::Path};

/// Parameter name (as in the FMU) → how its value is assigned to `p`.
const FIELDS: &[(&str, &str)] = &[
    ("strategy", "p.strategy = choose({v});"),
    ("omega_c", "p.omega_c = {v};"),
    ("omega_o", "p.omega_o = {v};"),
    ("xi", "p.xi = {v};"),
    ("k_p", "p.k_p = Some({v});"),
    ("k_d", "p.k_d = Some({v});"),
    ("disturbance_gain", "p.disturbance_gain = {v};"),
    ("reference", "p.reference = choose({v});"),
    ("washout_cutoff", "p.washout_cutoff = {v};"),
    ("saturation_aware", "p.saturation_aware = {v} != 0.0;"),
    ("I_max", "p.i_max = {v};"),
    ("sh_add_crossover", "p.sh_add_crossover = {v};"),
    ("q", "p.kalman.q = {v};"),
    ("lqr_q_stroke", "p.lqr.q_stroke = {v};"),
    ("lqr_r_force", "p.lqr.r_force = {v};"),
];

fn main() {
    let src = Path::new("presets/tuned.json");
    println!("cargo::rerun-if-changed={}", src.display());
    let text = fs::read_to_string(src).expect("presets/tuned.json is readable");
    let json: serde_json::Value = serde_json::from_str(&text).expect("presets/tuned.json is JSON");
    let values = json["values"]
        .as_object()
        .expect("presets/tuned.json has an object \"values\"");
    let mut body = String::new();
    let mut table = String::new();
    for (name, value) in values {
        let v = value
            .as_f64()
            .unwrap_or_else(|| panic!("tuned value {name} is not a number"));
        assert!(v.is_finite(), "tuned value {name} is not finite");
        let (_, assign) = FIELDS
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("presets/tuned.json: {name} is not a tunable parameter"));
        body.push_str("    ");
        body.push_str(&assign.replace("{v}", &format!("{v:?}")));
        body.push('\n');
        table.push_str(&format!("    ({name:?}, {v:?}),\n"));
    }
    let code = format!(
        "/// The tuned preset: `paper` with the values of presets/tuned.json.\n\
         #[allow(clippy::float_cmp)]\n\
         fn tuned(paper: ControllerParams) -> ControllerParams {{\n\
         \x20   let mut p = paper;\n{body}    p\n}}\n\n\
         /// The variant of an enumerated setting with the tuned code (checked by validation).\n\
         #[allow(dead_code)]\n\
         fn choose<C: Choice>(code: f64) -> C {{\n\
         \x20   C::from_code(code as i32).expect(\"presets/tuned.json holds a valid code\")\n}}\n\n\
         /// The tuned preset's values by FMU parameter name, as in presets/tuned.json.\n\
         pub const TUNED_VALUES: &[(&str, f64)] = &[\n{table}];\n"
    );
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("tuned.rs");
    fs::write(out, code).expect("OUT_DIR is writable");
}
