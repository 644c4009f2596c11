//! Strategies 0 and 1: a constant current.

use anfis::Anfis;

use crate::error::ControllerError;
use crate::law::{Decision, Law, Memory, Situation};
use crate::params::ControllerParams;
use crate::strategy::Strategy;

/// A constant current \[A\].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Constant(f64);

pub(crate) fn build(
    p: &ControllerParams,
    _: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    let i = match p.strategy {
        Strategy::PassiveConstant => p.i_passive,
        _ => 0.0,
    };
    Ok(Box::new(Constant(i)))
}

impl Law for Constant {
    fn decide(&mut self, s: &Situation, _: &mut Memory) -> Decision {
        s.constant(self.0)
    }
}
