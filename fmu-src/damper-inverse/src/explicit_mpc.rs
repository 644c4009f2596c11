//! The policies of strategy `mpc_anfis` (the MPC made explicit), one per sensor configuration,
//! each trained by DAgger with that configuration's tuned `mpc` law as the teacher
//! (`seat_controller::teacher`), on the estimates of that configuration's filter. Round 0 lets
//! the teacher drive the closed loop (plant, damper model, generated ISO 8608 class-D roads, each
//! also with a bump in its middle: the shocks take the state far beyond a random road's) and
//! keeps its force at the estimated states; every later round lets the policy of the round before
//! drive and the teacher label the states the policy visits; the policy is trained by the hybrid
//! rule on all labels so far (an ANFIS of the 6 plant states whose output is the force's place in
//! the damper's band, `seat_controller::policy_target`). A policy that only drives the next round
//! gets fewer epochs than the one kept (measured, ideal sensors, Table 4 roads, 5 seeds × 60 s: 20
//! instead of 50 drove as well, 1 m/s shock 0.5126 against 0.5170 m/s², the other roads within
//! 0.0002; the fits' work falls from 86 to 55 million label-epochs, the whole training to 130
//! CPU-s on the 2-core machine). Its closed-loop rms driver acceleration beside the teacher's is
//! recorded per round and on held-out roads. The policy is trained on the MPC's decisions at
//! causally estimated states only, never on the full optimum's currents (which depend on the
//! future road). The closed loop measures without sensor noise: trained with the project's sensor
//! noise, the realistic policies gained nothing beyond the spread of two trainings (2 m/s shock
//! road: 0.6521 and 0.6514 m/s² without and with the cab accelerometer, against 0.6575 and 0.6480
//! noise-free; 1 m/s shock road 0.5108 and 0.5122 against 0.5133 and 0.5107).

use std::path::Path;
use std::time::Instant;

use anfis::{Anfis, Dataset, HybridConfig, Structure, TrainingMetadata, train_hybrid};
use anyhow::{Context, Result, anyhow, bail};
use seat_cab::{Bump, Road, RoadSpec};
use seat_controller::teacher::{self, Mode, Sample};
use seat_controller::{
    ControllerParams, POLICY_FILES, POLICY_INPUTS, Preset, SENSOR_MODES, SeatController, Strategy,
    TRAINED_FOR, in_band, policy_target, row,
};
use serde::{Deserialize, Serialize};

use crate::stamp;

/// The sensor configuration a policy is trained for: an index of `SENSOR_MODES`, and the noise
/// variances its filter is told (the FMU parameters `r_a` and `r_stroke`; the start values unless
/// [`Sensing::with_variances`] gives others, which only a realistic configuration takes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    mode: usize,
    r_a: f64,
    r_stroke: f64,
}

impl Sensing {
    /// Configuration `name` (one of `SENSOR_MODES`) with the start values' noise variances.
    pub fn named(name: &str) -> Result<Sensing> {
        let mode = index_of(&SENSOR_MODES, name).ok_or_else(|| {
            anyhow!(
                "no sensor configuration {name:?} (known: {})",
                SENSOR_MODES.join(", ")
            )
        })?;
        Ok(Self::of_mode(mode))
    }

    fn of_mode(mode: usize) -> Sensing {
        let start = ControllerParams::start();
        Sensing {
            mode,
            r_a: start.kalman.r_a,
            r_stroke: start.sensing.r_stroke,
        }
    }

    /// A realistic configuration whose filter is told the accelerometers' noise variance `r_a`
    /// \[m²/s⁴\] (≥ 0) and the stroke sensor's `r_stroke` \[m²\] (> 0).
    pub fn with_variances(self, r_a: f64, r_stroke: f64) -> Result<Sensing> {
        if self.mode == 0 {
            bail!("the ideal policy's filter keeps the start values of r_a and r_stroke");
        }
        if !(r_a.is_finite() && r_a >= 0.0) {
            bail!("r_a must be a finite variance >= 0 (m2/s4), got {r_a}");
        }
        if !(r_stroke.is_finite() && r_stroke > 0.0) {
            bail!("r_stroke must be a finite variance > 0 (m2), got {r_stroke}");
        }
        Ok(Sensing {
            r_a,
            r_stroke,
            ..self
        })
    }

    /// The configuration's name (of `SENSOR_MODES`).
    pub fn name(self) -> &'static str {
        SENSOR_MODES[self.mode]
    }

    /// The noise variances its filter is told: `(r_a, r_stroke)`.
    pub fn variances(self) -> (f64, f64) {
        (self.r_a, self.r_stroke)
    }

    /// The policy's file (the controller FMU's resource).
    pub fn model_file(self) -> &'static str {
        POLICY_FILES[self.mode]
    }

    /// The training history beside it.
    pub fn history_file(self) -> String {
        format!("mpc_anfis_{}.history.json", SENSOR_MODES[self.mode])
    }

    /// The controller the policy is trained for (and its teacher's parameters): the tuned preset
    /// in this configuration.
    fn controller_params(self) -> ControllerParams {
        let mut p = ControllerParams::with(Preset::Tuned, Strategy::MpcAnfis);
        p.sensing = p.sensing.with_mode(self.mode);
        if self.mode > 0 {
            p.kalman.r_a = self.r_a;
            p.sensing.r_stroke = self.r_stroke;
        }
        p
    }
}

/// Names of the policy's inputs, the plant state of the MPC's model.
pub const STATE_NAMES: [&str; POLICY_INPUTS] = [
    "driver_over_seat",
    "stroke",
    "cab_over_road",
    "driver_velocity",
    "seat_velocity",
    "cab_velocity",
];

/// How the policy is trained.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DaggerPlan {
    /// Road speeds \[m/s\] (class D) and road seeds of the training roads (every pair, each once
    /// random and once with the bump `bump`).
    pub speeds: Vec<f64>,
    pub seeds: Vec<i32>,
    /// Seeds of the held-out roads (the same speeds).
    pub held_out: Vec<i32>,
    /// Height and length of the bump in the middle of a shock road \[m\].
    pub bump: (f64, f64),
    /// Length of a road \[s\] and the time dropped before the rms driver acceleration \[s\].
    pub duration: f64,
    pub drop: f64,
    /// A label every this many samples (1 ms each); on a shock road every sample from 0.5 s
    /// before the bump to 2.5 s after its start (the rare, large states of its transient).
    pub every: usize,
    /// Rounds after the teacher's.
    pub rounds: usize,
    /// Membership functions per input.
    pub mfs: usize,
    /// Hybrid epochs of the last fit (the policy kept).
    pub epochs: usize,
    /// Hybrid epochs of the fits before it (policies that only drive the next round).
    pub round_epochs: usize,
}

impl DaggerPlan {
    /// The main job's plan.
    pub fn default_budget() -> Self {
        DaggerPlan {
            speeds: vec![1.0, 2.0],
            seeds: (10..16).collect(),
            held_out: vec![100, 101],
            bump: (0.05, 0.5),
            duration: 30.0,
            drop: 5.0,
            every: 5,
            rounds: 3,
            mfs: 2,
            epochs: 50,
            round_epochs: 20,
        }
    }

    /// A small plan (CI; what the packer trains a missing policy with).
    pub fn quick() -> Self {
        DaggerPlan {
            seeds: vec![10, 11, 12],
            held_out: vec![100],
            duration: 10.0,
            rounds: 1,
            epochs: 10,
            round_epochs: 10,
            ..Self::default_budget()
        }
    }

    fn validate(&self) -> Result<()> {
        if self.speeds.is_empty() || self.seeds.is_empty() || self.held_out.is_empty() {
            bail!("the plan needs speeds, training seeds and held-out seeds");
        }
        if self.every == 0 || self.mfs < 2 || self.epochs == 0 || self.round_epochs == 0 {
            bail!("every, epochs and round_epochs must be at least 1, mfs at least 2");
        }
        if !(self.drop >= 0.0 && self.duration > self.drop) {
            bail!(
                "the road ({} s) must be longer than the dropped time ({} s)",
                self.duration,
                self.drop
            );
        }
        Ok(())
    }
}

/// What produced a policy file: the packer refuses one whose teacher (the controller's tuned
/// parameters, plant and damper as the code has them now) or file format changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Producer {
    pub model_format_version: u32,
    pub model_hash: String,
    /// The sensor configuration (a name of `SENSOR_MODES`).
    pub sensors: String,
    /// The parameters in use of the teacher's controller (`mpc_anfis`, tuned preset, that
    /// configuration).
    pub teacher: ControllerParams,
    pub plan: DaggerPlan,
}

/// Mean rms driver accelerations \[m/s²\] over a set of roads, the random and the shock ones.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rms {
    pub random: f64,
    pub shock: f64,
}

/// One round's figures.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Round {
    pub labels: usize,
    /// The policy's rms imitation error (its force in the band against the teacher's) over all
    /// labels so far \[N\], after training.
    pub train_rmse: f64,
    /// On the training roads, the policy of this round driving.
    pub policy: Rms,
    pub seconds: f64,
}

/// The history file's content.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct History {
    /// The sensor configuration and the noise variances its filter was told.
    pub sensors: String,
    pub r_a: f64,
    pub r_stroke: f64,
    pub plan: DaggerPlan,
    /// The teacher driving the training roads.
    pub teacher: Rms,
    pub rounds: Vec<Round>,
    /// Held-out roads: the teacher and the final policy driving.
    pub held_out_teacher: Rms,
    pub held_out_policy: Rms,
    pub seconds: f64,
}

/// A training or held-out road: its speed, seed, whether it has the bump.
struct PlanRoad {
    road: Road,
    speed: f64,
    seed: i32,
    shock: bool,
}

/// The plan's roads of `seeds`: every speed and seed, random and with the bump.
fn roads(plan: &DaggerPlan, seeds: &[i32]) -> Result<Vec<PlanRoad>> {
    let mut out = Vec::new();
    for &speed in &plan.speeds {
        for &seed in seeds {
            for shock in [false, true] {
                let (height, length) = plan.bump;
                let spec = RoadSpec {
                    class: 4,
                    speed,
                    seed,
                    duration: plan.duration + 0.01,
                    rate: 1000.0,
                    bump: shock.then_some(Bump {
                        height,
                        length,
                        start: bump_start(plan),
                    }),
                };
                let road = Road::generate(&spec)
                    .map_err(|e| anyhow!("road at {speed} m/s, seed {seed}: {e}"))?;
                out.push(PlanRoad {
                    road,
                    speed,
                    seed,
                    shock,
                });
            }
        }
    }
    Ok(out)
}

/// When a shock road's bump starts: the middle of the kept time \[s\].
fn bump_start(plan: &DaggerPlan) -> f64 {
    0.5 * (plan.drop + plan.duration)
}

/// The means over the random and over the shock roads of `values` (one per road of `roads`).
fn rms_of(roads: &[PlanRoad], values: &[f64]) -> Rms {
    let mean_of = |shock: bool| {
        let v: Vec<f64> = roads
            .iter()
            .zip(values)
            .filter(|(r, _)| r.shock == shock)
            .map(|(_, &x)| x)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    Rms {
        random: mean_of(false),
        shock: mean_of(true),
    }
}

const H: f64 = 1e-3;

/// A training: its plan and sensor configuration.
#[derive(Clone, Copy)]
struct Job<'a> {
    plan: &'a DaggerPlan,
    sensing: Sensing,
}

/// The rms driver acceleration of the controller of `policy` (`None`: the teacher drives, a
/// lesson must run) on `road`, after `drop` s.
fn run(policy: Option<&Anfis>, road: &PlanRoad, job: &Job) -> Result<f64> {
    let plan = job.plan;
    let mut c = SeatController::new(job.sensing.controller_params(), policy.cloned())
        .map_err(|e| anyhow!("the mpc_anfis controller: {e}"))?;
    let acc = teacher::closed_loop(&mut c, &road.road, plan.duration, H).map_err(|e| {
        anyhow!(
            "closed loop on the road at {} m/s, seed {}{}: {e}",
            road.speed,
            road.seed,
            if road.shock { " with the bump" } else { "" }
        )
    })?;
    let kept = &acc[(plan.drop / H).round() as usize..];
    Ok((kept.iter().map(|a| a * a).sum::<f64>() / kept.len() as f64).sqrt())
}

/// The rms driver acceleration on `road` with `mode`'s driver (the teacher or `policy`), and
/// the labels the plan keeps of the run.
fn lesson(
    mode: Mode,
    policy: Option<&Anfis>,
    road: &PlanRoad,
    job: &Job,
) -> Result<(f64, Vec<Sample>)> {
    let plan = job.plan;
    let lesson = teacher::start(mode);
    let rms = run(policy, road, job)?;
    let mut samples = lesson.finish();
    let bump = bump_start(plan);
    samples.retain(|s| {
        let t = s.sample as f64 * H;
        s.sample.is_multiple_of(plan.every) || (road.shock && t >= bump - 0.5 && t <= bump + 2.5)
    });
    Ok((rms, samples))
}

/// The policy fitted to `samples`, its rms imitation error \[N\] and the fit's metadata.
fn fit(
    samples: &[Sample],
    plan: &DaggerPlan,
    epochs: usize,
) -> Result<(Anfis, f64, TrainingMetadata)> {
    let inputs = samples.iter().flat_map(|s| s.state).collect();
    let targets = samples
        .iter()
        .map(|s| policy_target(s.force, s.band.0, s.band.1))
        .collect();
    let data = Dataset::new(inputs, targets, POLICY_INPUTS).map_err(|e| anyhow!("{e}"))?;
    let names = STATE_NAMES.map(String::from).to_vec();
    let structure = Structure::with_names(names, plan.mfs, "force".into())
        .map_err(|e| anyhow!("the policy's structure: {e}"))?;
    let config = HybridConfig {
        epochs,
        ..HybridConfig::default()
    };
    let trained = train_hybrid(&data, &structure, &config)
        .map_err(|e| anyhow!("training the policy: {e}"))?;
    let model = trained.model;
    let e2: f64 = samples
        .iter()
        .map(|s| (in_band(model.eval(&s.state), s.band.0, s.band.1) - s.force).powi(2))
        .sum();
    Ok((model, (e2 / samples.len() as f64).sqrt(), trained.metadata))
}

/// Trains the policy of `sensing` by `plan` into `out` (its model file, stamp and history).
pub fn train(plan: &DaggerPlan, sensing: Sensing, out: &Path) -> Result<History> {
    plan.validate()?;
    let job = Job { plan, sensing };
    let name = sensing.name();
    let start = Instant::now();
    let (training, held_out) = (roads(plan, &plan.seeds)?, roads(plan, &plan.held_out)?);
    let mut labels = Vec::new();
    let mut teacher = Vec::new();
    for r in &training {
        let (rms, samples) = lesson(Mode::Drive, None, r, &job)?;
        teacher.push(rms);
        labels.extend(samples);
    }
    let teacher = rms_of(&training, &teacher);
    // Fit k drives round k; the last (k = rounds) is the policy kept.
    let epochs = |round: usize| {
        if round == plan.rounds {
            plan.epochs
        } else {
            plan.round_epochs
        }
    };
    let (mut policy, mut rmse, mut fitted) = fit(&labels, plan, epochs(0))?;
    let mut rounds = Vec::new();
    for round in 0..=plan.rounds {
        let t = Instant::now();
        let (last, mut rms, mut new) = (round == plan.rounds, Vec::new(), Vec::new());
        for r in &training {
            if last {
                // No labels after the last fit: the policy alone.
                rms.push(run(Some(&policy), r, &job)?);
            } else {
                let (x, samples) = lesson(Mode::Label, Some(&policy), r, &job)?;
                rms.push(x);
                new.extend(samples);
            }
        }
        let driven = rms_of(&training, &rms);
        eprintln!(
            "mpc_anfis ({name}) round {round}: {} labels, imitation rmse {rmse:.2} N, rms driver acceleration {:.4} / {:.4} m/s2 random / shock (teacher {:.4} / {:.4})",
            labels.len(),
            driven.random,
            driven.shock,
            teacher.random,
            teacher.shock
        );
        rounds.push(Round {
            labels: labels.len(),
            train_rmse: rmse,
            policy: driven,
            seconds: t.elapsed().as_secs_f64(),
        });
        if last {
            break;
        }
        labels.extend(new);
        (policy, rmse, fitted) = fit(&labels, plan, epochs(round + 1))?;
    }
    let (mut by_teacher, mut by_policy) = (Vec::new(), Vec::new());
    for r in &held_out {
        by_teacher.push(lesson(Mode::Drive, None, r, &job)?.0);
        by_policy.push(run(Some(&policy), r, &job)?);
    }
    let history = History {
        sensors: sensing.name().to_owned(),
        r_a: sensing.r_a,
        r_stroke: sensing.r_stroke,
        plan: plan.clone(),
        teacher,
        rounds,
        held_out_teacher: rms_of(&held_out, &by_teacher),
        held_out_policy: rms_of(&held_out, &by_policy),
        seconds: start.elapsed().as_secs_f64(),
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let model = out.join(sensing.model_file());
    // The parameters the policy is trained for, in its file (the FMU compares them with its own).
    let p = sensing.controller_params();
    for name in TRAINED_FOR {
        let r = row(name).ok_or_else(|| anyhow!("no controller parameter {name}"))?;
        fitted.metrics.insert(name.to_owned(), (r.get)(&p));
    }
    anfis::file::save(&model, &policy, Some(&fitted))
        .map_err(|e| anyhow!("saving {}: {e}", model.display()))?;
    stamp::write_record(
        &model,
        producer(sensing, policy.content_hash(), plan.clone()),
    )?;
    let text = serde_json::to_string_pretty(&history)? + "\n";
    let file = out.join(sensing.history_file());
    std::fs::write(&file, text).with_context(|| format!("writing {}", file.display()))?;
    Ok(history)
}

fn producer(sensing: Sensing, model_hash: String, plan: DaggerPlan) -> Producer {
    Producer {
        model_format_version: anfis::file::VERSION,
        model_hash,
        sensors: sensing.name().to_owned(),
        teacher: sensing.controller_params().in_use(),
        plan,
    }
}

/// The sensor configuration whose entry of `list` (`SENSOR_MODES`, `POLICY_FILES`) is `name`.
fn index_of(list: &[&str; 3], name: &str) -> Option<usize> {
    list.iter().position(|x| *x == name)
}

/// Refuses a policy whose stamp is missing, edited, or names another teacher, sensor
/// configuration or file format. The sensor configuration is the file name's; the filter's
/// noise variances are the stamp's (a training's choice, recorded).
pub fn check(model: &Path) -> Result<()> {
    let file = model.file_name().and_then(|f| f.to_str()).unwrap_or("");
    let mode = index_of(&POLICY_FILES, file).ok_or_else(|| {
        anyhow!(
            "{}: not a policy file of mpc_anfis ({})",
            model.display(),
            POLICY_FILES.join(", ")
        )
    })?;
    let how = if mode == 0 {
        String::new()
    } else {
        " --r-a A --r-stroke X (validation/run gives the simulated sensors': python -m mrseat.sensors --trainer-args)".to_owned()
    };
    let retrain = format!(
        "retrain it: cargo run --release -p damper-inverse --bin train -- mpc-anfis --sensors {}{how} (or delete it, and the packer trains it with the small plan and the start values' variances)",
        SENSOR_MODES[mode]
    );
    stamp::check_record(model, &retrain, |found: &Producer, hash| {
        let sensing = Sensing {
            r_a: found.teacher.kalman.r_a,
            r_stroke: found.teacher.sensing.r_stroke,
            ..Sensing::of_mode(mode)
        };
        producer(sensing, hash, found.plan.clone())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use seat_controller::{Measurements, SensingParams, Sensors};

    fn ideal() -> Sensing {
        Sensing::named("ideal").unwrap()
    }

    /// Multi-sine measurements, with a non-finite stroke now and then (the held-estimate path).
    fn measured(k: usize) -> Measurements {
        let (t, w) = (k as f64 * H, std::f64::consts::TAU);
        let sine = |a: f64, f: f64, p: f64| a * (f * w * t + p).sin();
        let rate = |a: f64, f: f64, p: f64| a * f * w * (f * w * t + p).cos();
        Measurements {
            seat_displacement: sine(0.01, 1.7, 0.0) + sine(0.002, 5.3, 0.0),
            seat_velocity: rate(0.01, 1.7, 0.0) + rate(0.002, 5.3, 0.0),
            seat_acceleration: -0.01 * (1.7 * w).powi(2) * (1.7 * w * t).sin(),
            stroke: if k % 700 == 350 {
                f64::NAN
            } else {
                sine(0.015, 1.7, 1.0) + sine(0.001, 7.1, 0.0)
            },
            stroke_velocity: rate(0.015, 1.7, 1.0) + rate(0.001, 7.1, 0.0),
            cab_acceleration: sine(0.3, 1.1, 0.5),
        }
    }

    #[test]
    fn a_driving_teacher_is_the_mpc_law_and_labels_its_demands() {
        let realistic = SensingParams {
            sensors: Sensors::Realistic,
            cab_accelerometer: true,
            ..ideal().controller_params().sensing
        };
        for sensing in [ideal().controller_params().sensing, realistic] {
            let p = |strategy| ControllerParams {
                sensing,
                ..ControllerParams::with(Preset::Tuned, strategy)
            };
            let mut mpc = SeatController::new(p(Strategy::Mpc), None).unwrap();
            let lesson = teacher::start(Mode::Drive);
            let mut taught = SeatController::new(p(Strategy::MpcAnfis), None).unwrap();
            let mut demands = Vec::new();
            for k in 0..3000 {
                let m = measured(k);
                let (a, b) = (mpc.step(&m, H).unwrap(), taught.step(&m, H).unwrap());
                assert_eq!(a.current.to_bits(), b.current.to_bits(), "step {k}");
                assert_eq!(
                    a.force_demand.to_bits(),
                    b.force_demand.to_bits(),
                    "step {k}"
                );
                assert_eq!(a.fallback, b.fallback, "step {k}");
                if a.warning.is_none() && a.fallback.is_none() {
                    demands.push(a.force_demand);
                }
            }
            let labels: Vec<f64> = lesson.finish().iter().map(|s| s.force).collect();
            assert!(labels.len() > 2900, "{} labels", labels.len());
            assert_eq!(labels, demands);
        }
    }

    #[test]
    fn a_lesson_ends_when_dropped() {
        {
            let _lesson = teacher::start(Mode::Drive);
            assert!(SeatController::new(ideal().controller_params(), None).is_ok());
        }
        // No lesson: the law needs its policy again.
        assert!(SeatController::new(ideal().controller_params(), None).is_err());
    }

    #[test]
    fn a_quick_policy_drives_near_its_teacher_and_its_stamp_guards_it() {
        let dir = tempfile::tempdir().unwrap();
        let h = train(&DaggerPlan::quick(), ideal(), dir.path()).unwrap();
        assert_eq!(h.rounds.len(), DaggerPlan::quick().rounds + 1);
        assert!(h.rounds.windows(2).all(|r| r[1].labels > r[0].labels));
        // On random roads a policy that had learnt little drives far from the teacher (sh_add
        // is ~1 % off it). The quick plan's 3 bumps generalise loosely to the held-out ones
        // (+11 % here; the main job's plan, 6 seeds and 3 rounds: +0.1 %).
        let (p, t) = (h.held_out_policy, h.held_out_teacher);
        assert!(p.random <= 1.05 * t.random, "{p:?} against {t:?}");
        assert!(p.shock <= 1.20 * t.shock, "{p:?} against {t:?}");
        let model = dir.path().join(ideal().model_file());
        check(&model).unwrap();
        // Packed as another sensor configuration's policy: refused, naming the difference.
        let realistic = Sensing::named("realistic").unwrap();
        let copy = dir.path().join(realistic.model_file());
        std::fs::copy(&model, &copy).unwrap();
        std::fs::copy(stamp::path_of(&model), stamp::path_of(&copy)).unwrap();
        let e = check(&copy).unwrap_err().to_string();
        assert!(e.contains("sensors: stamped \"ideal\""), "{e}");
        assert!(e.contains("--sensors realistic"), "{e}");
        let e = check(&dir.path().join("mine.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a policy file"), "{e}");
        // Trained for another teacher (the MPC's weights retuned since): stale.
        let hash = anfis::file::load(&model).unwrap().hash;
        let mut other = producer(ideal(), hash, DaggerPlan::quick());
        other.teacher.mpc.q_stroke *= 2.0;
        stamp::write_record(&model, other).unwrap();
        let e = check(&model).unwrap_err().to_string();
        assert!(e.contains("is stale (teacher: stamped"), "{e}");
        // Edited by hand: refused.
        let path = stamp::path_of(&model);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, text.replacen("\"every\": 5", "\"every\": 4", 1)).unwrap();
        let e = check(&model).unwrap_err().to_string();
        assert!(e.contains("does not match its content"), "{e}");
    }

    #[test]
    fn a_policy_of_other_inputs_is_refused() {
        let model = seat_controller_test_model(4);
        let e = SeatController::new(ideal().controller_params(), Some(model)).unwrap_err();
        assert_eq!(
            e,
            seat_controller::ControllerError::PolicyInputs { found: 4 }
        );
        let e = SeatController::new(ideal().controller_params(), None).unwrap_err();
        assert!(e.to_string().contains("mpc_anfis_ideal.json"), "{e}");
    }

    fn seat_controller_test_model(inputs: usize) -> Anfis {
        let structure = Structure::new(inputs, 2).unwrap();
        let scaling = anfis::Scaling::new(vec![
            anfis::InputRange {
                min: -1.0,
                max: 1.0
            };
            inputs
        ]);
        let antecedents = anfis::grid_antecedents(&structure);
        let consequents = vec![0.0; structure.n_consequents()];
        Anfis::new(structure, scaling, antecedents, consequents).unwrap()
    }
}
