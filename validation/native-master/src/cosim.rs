//! The coupled loop of `validation/src/mrseat/cosim.py` (`_simulate`), in Rust, on the plant of
//! `seat_cab` (Eq. 1 stepped exactly): fixed step `h`, `t_k = k h`, Gauss–Seidel within step `k`
//! with the plant state exact at `t_k`:
//!
//! 1. plant outputs at `t_k`: stroke `x_k`, its velocity `v_k`, `z_s`, `ż_s`;
//! 2. damper: set `stroke`, `stroke_velocity`; `force` reads `F_k⁻` (current of the last step);
//! 3. seat accelerometer `z̈_s(t_k⁻)` from Eq. (1) with `F_k⁻` (and the cab floor's with `F_k⁻`
//!    and the road slope over the step); with sensor noise, the seeded noise of `noise` is added
//!    to the seat and cab accelerations and the stroke the controller is fed (the plant and the
//!    table stay exact);
//! 4. controller: set the measurements, read `current` `I_k`, `force_demand`,
//!    `disturbance_estimate`, `force_command`, then `doStep` (without a controller: a constant
//!    current);
//! 5. damper: set `current = I_k`, read `F_k⁺`, `doStep`, read the prediction `F̂_{k+1}`;
//! 6. plant: the exact map over the step with the force held — `(F_k⁺ + F̂_{k+1})/2` (trapezoid,
//!    the default) or `F_k⁺` (zero-order hold) — and the road linear from `z_0(t_k)` to `z_0(t_{k+1})`.

use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use fmi::CS;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi_schema::fmi2::Causality;
use seat_cab::{Plant, PlantParams, PlantState};
use serde::Deserialize;

use crate::fmu::{Assignment, Fmu};
use crate::noise::{NoiseSpec, SensorNoise};
use crate::road::RoadSource;
use crate::table::{Field, Table, the_layout};

/// What drives the damper current.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// `SeatController.fmu` with these parameter settings.
    Controller(Vec<Assignment>),
    /// A constant current (A), no controller.
    Current(f64),
}

/// How the damper force is held over a step in the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceHold {
    /// `(F_k⁺ + F̂_{k+1})/2`: the step mean to second order.
    #[default]
    Trapezoid,
    /// `F_k⁺`.
    Zoh,
}

/// One run: everything but the FMUs.
#[derive(Debug, Clone)]
pub struct Run {
    /// Shown in error messages and in the instance names.
    pub name: String,
    pub road: Arc<RoadSource>,
    pub duration: f64,
    pub step: f64,
    pub force_hold: ForceHold,
    pub plant: PlantParams,
    pub damper: Vec<Assignment>,
    pub drive: Drive,
    pub noise: Option<NoiseSpec>,
}

const CONTROLLER_INPUTS: [&str; 5] = [
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "stroke_velocity",
];
const CONTROLLER_OUTPUTS: [&str; 4] = [
    "current",
    "force_demand",
    "disturbance_estimate",
    "force_command",
];

/// Value references of the damper's and the controller's ports.
struct Ports {
    damper_motion: [u32; 2],
    damper_current: [u32; 1],
    damper_force: [u32; 1],
    controller: Option<ControllerPorts>,
}

struct ControllerPorts {
    inputs: Vec<u32>,
    cab_acceleration: bool,
    outputs: [u32; 4],
}

fn ports(damper: &Fmu, controller: Option<&Fmu>) -> Result<Ports> {
    let input = |f: &Fmu, n: &str| f.real(n, Causality::Input);
    let output = |f: &Fmu, n: &str| f.real(n, Causality::Output);
    let controller = controller
        .map(|c| -> Result<ControllerPorts> {
            let mut inputs = CONTROLLER_INPUTS
                .iter()
                .map(|n| input(c, n))
                .collect::<Result<Vec<u32>>>()?;
            let cab_acceleration = c.variable("cab_acceleration").is_ok();
            if cab_acceleration {
                inputs.push(input(c, "cab_acceleration")?);
            }
            let outputs = CONTROLLER_OUTPUTS
                .iter()
                .map(|n| output(c, n))
                .collect::<Result<Vec<u32>>>()?;
            Ok(ControllerPorts {
                inputs,
                cab_acceleration,
                outputs: [outputs[0], outputs[1], outputs[2], outputs[3]],
            })
        })
        .transpose()?;
    Ok(Ports {
        damper_motion: [input(damper, "stroke")?, input(damper, "stroke_velocity")?],
        damper_current: [input(damper, "current")?],
        damper_force: [output(damper, "force")?],
        controller,
    })
}

/// The master: both FMUs (the controller optional).
pub struct Master {
    damper: Fmu,
    controller: Option<Fmu>,
    ports: Ports,
}

/// An FMI call's failure, with where it happened.
fn failed(what: &str, k: usize, h: f64, e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!(
        "{what} failed at communication step {k} (t = {:.6} s): {e}",
        k as f64 * h
    )
}

/// The values of one row, by what they record.
struct Sample {
    t: f64,
    z0: f64,
    zb: f64,
    zs: f64,
    zc: f64,
    ab: f64,
    a_s: f64,
    a_c: f64,
    x: f64,
    v: f64,
    current: f64,
    force: f64,
    demand: f64,
    disturbance: f64,
    command: f64,
}

impl Sample {
    fn get(&self, f: Field) -> f64 {
        match f {
            Field::Time => self.t,
            Field::Z0 => self.z0,
            Field::Zb => self.zb,
            Field::Zs => self.zs,
            Field::Zc => self.zc,
            Field::DriverAcceleration => self.ab,
            Field::SeatAcceleration => self.a_s,
            Field::CabAcceleration => self.a_c,
            Field::Stroke => self.x,
            Field::StrokeVelocity => self.v,
            Field::Current => self.current,
            Field::Force => self.force,
            Field::ForceDemand => self.demand,
            Field::Disturbance => self.disturbance,
            Field::ForceCommand => self.command,
        }
    }
}

impl Master {
    pub fn new(damper: Fmu, controller: Option<Fmu>) -> Result<Self> {
        let ports = ports(&damper, controller.as_ref())?;
        Ok(Self {
            damper,
            controller,
            ports,
        })
    }

    pub fn damper(&self) -> &Fmu {
        &self.damper
    }

    pub fn controller(&self) -> Option<&Fmu> {
        self.controller.as_ref()
    }

    /// Run from rest over `[0, duration]`; fresh FMU instances (named after the run), freed at
    /// the end.
    pub fn simulate(&self, run: &Run) -> Result<Table> {
        let h = run.step;
        let duration = run.duration;
        if !(h.is_finite() && h > 0.0) {
            bail!("the step must be > 0 s, got {h}");
        }
        if !(duration.is_finite() && duration > 0.0) {
            bail!("duration must be > 0, got {duration}");
        }
        let n = (duration / h).round() as usize;
        if n < 1 || (n as f64 * h - duration).abs() > 1e-9 * duration {
            bail!("duration {duration} s is not a whole number of steps of {h} s");
        }
        let z0: Vec<f64> = (0..=n)
            .map(|k| run.road.at(k as f64 * h))
            .collect::<Result<_>>()
            .context("the road is shorter than the run")?;
        let noise = match (&run.noise, &run.drive) {
            (Some(spec), Drive::Controller(_)) => Some(SensorNoise::draw(spec, n)),
            (Some(_), Drive::Current(_)) => {
                bail!("sensor noise is on but the run has no controller to feed")
            }
            (None, _) => None,
        };
        let stop = n as f64 * h;
        let p = &self.ports;
        let (current0, controller_settings) = match &run.drive {
            Drive::Current(i) if i.is_finite() && *i >= 0.0 => (*i, None),
            Drive::Current(i) => bail!("the constant current must be finite and >= 0 A, got {i}"),
            Drive::Controller(s) => (0.0, Some(s)),
        };
        let mut damper = self
            .damper
            .instantiate(&format!("damper:{}", run.name), &run.damper)?;
        let start = |inst: &mut Instance<CS>, what: &str| -> Result<()> {
            inst.setup_experiment(None, 0.0, Some(stop))
                .and_then(|_| Common::enter_initialization_mode(inst))
                .map(drop)
                .map_err(|e| failed(&format!("{what}: initialisation"), 0, h, e))
        };
        start(&mut damper, "damper")?;
        let init = |d: &mut Instance<CS>| -> Result<(), fmi::fmi2::Fmi2Error> {
            d.set_real(&p.damper_motion, &[0.0, 0.0])?;
            d.set_real(&p.damper_current, &[current0])?;
            Common::exit_initialization_mode(d)?;
            Ok(())
        };
        init(&mut damper).map_err(|e| failed("damper: initialisation", 0, h, e))?;
        let mut controller = match (controller_settings, &self.controller, &p.controller) {
            (Some(s), Some(fmu), Some(_)) => {
                let mut c = fmu.instantiate(&format!("controller:{}", run.name), s)?;
                start(&mut c, "controller")?;
                Common::exit_initialization_mode(&mut c)
                    .map_err(|e| failed("controller: initialisation", 0, h, e))?;
                Some(c)
            }
            (Some(_), _, _) => bail!("the run asks for a controller but the master has none"),
            (None, _, _) => None,
        };

        let layout = the_layout()?;
        let mut plant = Plant::new(run.plant).map_err(|e| anyhow!("plant: {e}"))?;
        plant.set_state(PlantState::REST);
        let (_, b) = seat_cab::continuous_matrices(&run.plant);
        let (b_seat_f, b_cab_z0, b_cab_z0dot, b_cab_f) =
            (b[(4, 2)], b[(5, 0)], b[(5, 1)], b[(5, 2)]);
        let mut table = Table::with_capacity(h, n)?;
        let mut force = [0.0];
        let nan = f64::NAN;
        let mut y = [current0, nan, nan, nan];
        for k in 0..n {
            let t = k as f64 * h;
            let (z0_k, z0_next) = (z0[k], z0[k + 1]);
            let st = plant.state().x;
            let (zb, zs, zc, vs) = (st[0], st[1], st[2], st[4]);
            let (x, v) = (plant.stroke(), plant.stroke_velocity());
            // Eq. (1) at t_k with the state and no force: the force terms are added below.
            let [ab, a_s0, a_c0] = plant.state_accelerations();
            let a_c_road = a_c0 + b_cab_z0 * z0_k + b_cab_z0dot * (z0_next - z0_k) / h;
            let d = &mut damper;
            let fail = |what: &str, e| failed(what, k, h, e);
            d.set_real(&p.damper_motion, &[x, v])
                .and_then(|_| d.get_real(&p.damper_force, &mut force))
                .map_err(|e| fail("damper: fmi2SetReal/GetReal", e))?;
            let f_minus = force[0];
            if let (Some(c), Some(cp)) = (controller.as_mut(), &p.controller) {
                let (na, nc, nx) = noise.as_ref().map_or((0.0, 0.0, 0.0), |s| {
                    (s.seat_acceleration[k], s.cab_acceleration[k], s.stroke[k])
                });
                let measured = [
                    zs,
                    vs,
                    a_s0 + b_seat_f * f_minus + na,
                    x + nx,
                    v,
                    a_c_road + b_cab_f * f_minus + nc,
                ];
                let m = if cp.cab_acceleration { 6 } else { 5 };
                c.set_real(&cp.inputs, &measured[..m])
                    .and_then(|_| c.get_real(&cp.outputs, &mut y))
                    .map_err(|e| fail("controller: fmi2SetReal/GetReal", e))?;
                c.do_step(t, h, true)
                    .map_err(|e| fail("controller: fmi2DoStep", e))?;
            }
            let i_cmd = y[0];
            d.set_real(&p.damper_current, &[i_cmd])
                .and_then(|_| d.get_real(&p.damper_force, &mut force))
                .map_err(|e| fail("damper: fmi2SetReal/GetReal", e))?;
            let f_plus = force[0];
            d.do_step(t, h, true)
                .and_then(|_| d.get_real(&p.damper_force, &mut force))
                .map_err(|e| fail("damper: fmi2DoStep", e))?;
            let f_end = force[0];
            let sample = Sample {
                t,
                z0: z0_k,
                zb,
                zs,
                zc,
                ab,
                a_s: a_s0 + b_seat_f * f_plus,
                a_c: a_c_road + b_cab_f * f_plus,
                x,
                v,
                current: i_cmd,
                force: f_plus,
                demand: y[1],
                disturbance: y[2],
                command: y[3],
            };
            table
                .data
                .extend(layout.fields.iter().map(|&f| sample.get(f)));
            let held = match run.force_hold {
                ForceHold::Trapezoid => 0.5 * (f_plus + f_end),
                ForceHold::Zoh => f_plus,
            };
            plant.step(held, z0_k, z0_next, h);
            let (x, v) = (plant.stroke(), plant.stroke_velocity());
            if !(x + v).is_finite() {
                bail!(
                    "the plant diverged at communication step {} (t = {} s): stroke {x} m, \
                     velocity {v} m/s",
                    k + 1,
                    t + h
                );
            }
        }
        for (inst, what) in [
            (Some(&mut damper), "damper"),
            (controller.as_mut(), "controller"),
        ] {
            if let Some(i) = inst {
                Common::terminate(i)
                    .map_err(|e| failed(&format!("{what}: fmi2Terminate"), n, h, e))?;
            }
        }
        Ok(table)
    }
}
