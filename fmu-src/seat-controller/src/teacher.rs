//! The `mpc` law as the teacher of `mpc_anfis`, for training its policy (feature `teacher`; never
//! in the FMU). While a lesson runs on a thread ([`start`] until its [`Lesson`] is finished or
//! dropped), every `mpc_anfis` law built there also solves the MPC's problem at its own estimate
//! each sample and records the expert's force with the state: the labels of DAgger. The teacher
//! either drives (the law applies the expert's force: the first round, when there is no policy
//! yet) or only labels the states the policy visits. Driving, the law is the `mpc` law with the
//! exact inverse (`mpc_inverse = exact`), bit for bit over a run the controller does not reset or
//! roll back: the expert's plan lives in the teacher, outside the controller's state.
//! [`closed_loop`] runs a controller on the plant and the damper model.

use std::cell::RefCell;
use std::error::Error;

use mr_damper::{MrDamper, SolverSettings};
use seat_cab::{Plant, Road};

use crate::controller::{Measurements, SeatController};
use crate::error::ControllerError;
use crate::law::{Fallback, Situation};
use crate::laws::adrc::Inverse;
use crate::laws::mpc::{Mpc, State};
use crate::params::ControllerParams;

/// Who decides while a lesson runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The expert's force is applied.
    Drive,
    /// The policy's force is applied; the expert only labels.
    Label,
}

/// One label: the law's sample count at it (from 0), the estimated state, the expert's force there
/// and the damper's band at that sample \[N\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub sample: usize,
    pub state: [f64; 6],
    pub force: f64,
    pub band: (f64, f64),
}

/// The running lesson of a thread: its mode and the labels so far.
struct Running {
    mode: Mode,
    samples: Vec<Sample>,
}

thread_local! {
    static LESSON: RefCell<Option<Running>> = const { RefCell::new(None) };
}

/// A lesson on this thread; it ends when finished or dropped (a panic in between ends it too).
#[must_use = "the lesson ends when this is dropped"]
pub struct Lesson(());

/// Starts a lesson on this thread (ending one still running): the `mpc_anfis` laws built until it
/// ends are taught.
pub fn start(mode: Mode) -> Lesson {
    LESSON.with(|l| {
        *l.borrow_mut() = Some(Running {
            mode,
            samples: Vec::new(),
        })
    });
    Lesson(())
}

impl Lesson {
    /// Ends the lesson: its labels, in the order of the samples.
    pub fn finish(self) -> Vec<Sample> {
        LESSON.with(|l| l.borrow_mut().take().map(|r| r.samples).unwrap_or_default())
    }
}

impl Drop for Lesson {
    fn drop(&mut self) {
        LESSON.with(|l| l.borrow_mut().take());
    }
}

/// The expert of an `mpc_anfis` law.
#[derive(Clone, Debug)]
pub(crate) struct Teacher {
    expert: Mpc,
    mode: Mode,
    /// The law's samples so far.
    sample: usize,
}

/// The teacher of a law built now with `p`: one when a lesson runs on this thread.
pub(crate) fn for_law(p: &ControllerParams) -> Result<Option<Box<Teacher>>, ControllerError> {
    let Some(mode) = LESSON.with(|l| l.borrow().as_ref().map(|l| l.mode)) else {
        return Ok(None);
    };
    Ok(Some(Box::new(Teacher {
        expert: Mpc::new(p, Inverse::of(p, None))?,
        mode,
        sample: 0,
    })))
}

impl Teacher {
    pub fn drives(&self) -> bool {
        self.mode == Mode::Drive
    }

    /// The expert's force at the estimate `s0` (after the force `previous`; the band `band` at
    /// this sample), recorded; returned when the teacher drives (then exactly what `mpc`
    /// decides, a failure included).
    pub fn teach(
        &mut self,
        s: &Situation,
        s0: &State,
        previous: f64,
        estimated: bool,
        band: (f64, f64),
    ) -> Option<Result<f64, Fallback>> {
        let force = if estimated {
            self.expert.optimal_force(s, s0, previous)
        } else {
            Err(Fallback::NonFiniteEstimate)
        };
        self.expert.keep_plan(force.is_ok());
        if let Ok(f) = force {
            let mut state = [0.0; 6];
            state.copy_from_slice(s0.as_slice());
            LESSON.with(|l| {
                if let Some(lesson) = l.borrow_mut().as_mut() {
                    lesson.samples.push(Sample {
                        sample: self.sample,
                        state,
                        force: f,
                        band,
                    });
                }
            });
        }
        self.sample += 1;
        self.drives().then_some(force)
    }
}

/// `controller` in closed loop for `duration` s at step `h` on the plant of its parameters
/// (`plant`), a damper model of its `damper` parameters and `road`, measuring ideally; the
/// driver's acceleration at every step \[m/s²\].
pub fn closed_loop(
    controller: &mut SeatController,
    road: &Road,
    duration: f64,
    h: f64,
) -> Result<Vec<f64>, Box<dyn Error>> {
    let p = *controller.params();
    let mut plant = Plant::new(p.plant)?;
    let mut damper = MrDamper::new(p.damper, SolverSettings::default())?;
    damper.initialize(plant.stroke(), 0.0);
    let steps = (duration / h).round() as usize;
    let z0 = |t: f64| road.at(t).ok_or("the road ended before the run");
    let mut driver = Vec::with_capacity(steps);
    for k in 0..steps {
        let x = plant.state().x;
        let acc = plant.accelerations();
        let m = Measurements {
            seat_displacement: x[1],
            seat_velocity: x[4],
            seat_acceleration: acc[1],
            stroke: plant.stroke(),
            stroke_velocity: plant.stroke_velocity(),
            cab_acceleration: acc[2],
        };
        let current = controller.step(&m, h)?.current;
        let (x, v) = (plant.stroke(), plant.stroke_velocity());
        damper.step(x, v, current, h)?;
        let force = damper.force(x, v, current);
        let t = k as f64 * h;
        plant.step(force, z0(t)?, z0(t + h)?, h);
        driver.push(plant.accelerations()[0]);
    }
    Ok(driver)
}
