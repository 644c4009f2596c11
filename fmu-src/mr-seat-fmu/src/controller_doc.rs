//! The controller FMU's `documentation/index.html` text, generated from the strategy table and the
//! parameter rows, so that it says what every strategy and the defaults actually do.

use seat_controller::{Choice, ControllerParams, Kind, Paper, ROWS, SENSOR_MODES, STRATEGIES};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A parameter's value as a user writes it.
fn shown(kind: Kind, v: f64) -> String {
    match kind {
        Kind::Enumeration { items, .. } => items
            .iter()
            .find(|i| f64::from(i.code) == v)
            .map_or(v.to_string(), |i| i.name.to_owned()),
        Kind::Boolean => (v != 0.0).to_string(),
        Kind::Real | Kind::Integer => v.to_string(),
    }
}

pub fn html() -> String {
    let start = ControllerParams::start();
    let default = start.strategy.facts();
    let mut h = String::from(
        "<h2>Controller</h2>\n<p>A sampled controller: at each communication point it reads the seat and damper \
measurements and commands the coil current for the coming step. Every strategy shares one observation \
layer and one ADRC layer, so that all of them act on the same estimates:</p>\n<ol>\n\
<li><b>Observation layer.</b> Ideal sensors: a Kalman filter on seat displacement, velocity and acceleration \
(white-jerk model, intensity <code>q</code>; variances <code>r_x</code>, <code>r_v</code>, <code>r_a</code>; all 0: \
the measurements pass through). Realistic sensors: only the seat accelerometer and the stroke sensor (and a cab \
accelerometer with <code>cab_accelerometer</code>); the accelerometers are high-passed against bias and Kalman \
filters estimate the velocities.</li>\n\
<li><b>ADRC layer.</b> Linear extended state observer (Eq. 20) with &beta; = (3&omega;<sub>o</sub>, \
3&omega;<sub>o</sub>&sup2;, &omega;<sub>o</sub>&sup3;) (Eq. 25), discretised exactly; PD law \
u<sub>0</sub> = k<sub>p</sub>(r &minus; z<sub>1</sub>) &minus; k<sub>d</sub>z<sub>2</sub> (Eq. 22) and force \
command u = (u<sub>0</sub> &minus; g z<sub>3</sub>)/b<sub>0</sub> (Eqs. 21&ndash;22), limited to the damper's \
quasi-static force band at the estimated stroke and stroke velocity (the semi-active constraint: a demand that would \
need active power maps to the force at 0 A). Its output is <code>force_command</code> and \
<code>disturbance_estimate</code> in every strategy.</li>\n\
<li><b>Strategy.</b> The law that turns the estimates (and, for ADRC, the limited demand) into a current in \
[0, I_max]:</li>\n</ol>\n<table>\n<tr><th>strategy</th><th>code</th><th>label</th><th>family</th>\
<th>what it does</th><th>model file</th></tr>\n",
    );
    for f in STRATEGIES {
        let p = ControllerParams {
            strategy: seat_controller::Strategy::ALL[f.code as usize],
            ..start
        };
        // The model file; one per sensor configuration where it depends on it.
        let per_mode = f.model_file_per_mode(&p);
        let file = |m: &str| format!("<code>resources/{m}</code>");
        let files = if per_mode.iter().all(|m| *m == per_mode[0]) {
            per_mode[0].map_or("&mdash;".to_owned(), file)
        } else {
            per_mode
                .iter()
                .zip(SENSOR_MODES)
                .map(|(m, mode)| {
                    m.map_or(format!("&mdash; ({mode})"), |m| {
                        format!("{} ({mode})", file(m))
                    })
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            f.name,
            f.code,
            escape(f.label),
            f.family.name(),
            escape(f.description),
            files
        ));
    }
    h.push_str("</table>\n<h3>What the defaults do</h3>\n");
    h.push_str(&format!(
        "<p>The FMU starts with strategy <code>{}</code> ({}) and <code>preset = {}</code>: the parameters a \
preset overrides take the values tuned for the sensor configuration; the start values shown are those for \
ideal sensors. <code>preset = none</code> uses every parameter as written; <code>preset = paper</code> the \
paper's reading (with <code>strategy = adrc_icsa_anfis</code>, the paper's controller). Writing a parameter's \
start value never changes anything; the calculated parameters <code>&lt;name&gt;_in_use</code> show the values \
in use after initialisation.</p>\n<table>\n<tr><th>parameter</th><th>preset = paper</th>",
        default.name,
        escape(default.description),
        start.preset.item().name
    ));
    for m in SENSOR_MODES {
        h.push_str(&format!("<th>preset = tuned, {m}</th>"));
    }
    h.push_str("</tr>\n");
    for r in ROWS.iter().filter(|r| r.overridden()) {
        let paper = match r.paper {
            Paper::AsWritten => "as written".to_owned(),
            Paper::Default => shown(r.kind, r.default()),
            Paper::Derived(_, formula) => formula.to_owned(),
        };
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td>",
            r.name,
            escape(&paper)
        ));
        for k in 0..SENSOR_MODES.len() {
            let t = r
                .tuned(k)
                .map_or("as written".to_owned(), |v| shown(r.kind, v));
            h.push_str(&format!("<td>{t}</td>"));
        }
        h.push_str("</tr>\n");
    }
    h.push_str(
        "</table>\n<p>Non-finite measurements hold the last good estimates and command, with one warning per run \
of bad samples (fmi2Warning); <code>warning_count</code> and <code>fallback_count</code> count them.</p>\n",
    );
    h
}
