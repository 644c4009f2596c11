//! Type erasure between the generic [`Model`] trait and the C ABI: one [`ModelEntry`] per model in
//! the cdylib, picked by GUID at `fmi2Instantiate`.

use std::any::Any;

use crate::model::{
    ConfigError, Experiment, InstanceContext, Log, Model, ModelError, Outcome, Values,
};
use crate::variables::ModelInfo;

/// The object-safe face of a [`Model`].
pub(crate) trait DynModel: Send {
    fn initialize(
        &mut self,
        v: &mut Values,
        e: &Experiment,
        log: &mut dyn Log,
    ) -> Result<(), ConfigError>;
    fn parameters_changed(&mut self, v: &Values) -> Result<(), ConfigError>;
    fn compute_outputs(&mut self, v: &mut Values, log: &mut dyn Log)
    -> Result<Outcome, ModelError>;
    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError>;
    fn save(&self) -> Box<dyn Any + Send>;
    fn restore(&mut self, state: &(dyn Any + Send), v: &Values) -> Result<(), ConfigError>;
    fn encode(&self, state: &(dyn Any + Send)) -> Result<Vec<u8>, String>;
    fn decode(&self, bytes: &[u8]) -> Result<Box<dyn Any + Send>, String>;
}

impl<M: Model> DynModel for M {
    fn initialize(
        &mut self,
        v: &mut Values,
        e: &Experiment,
        log: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        Model::initialize(self, v, e, log)
    }
    fn parameters_changed(&mut self, v: &Values) -> Result<(), ConfigError> {
        Model::parameters_changed(self, v)
    }
    fn compute_outputs(
        &mut self,
        v: &mut Values,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        Model::compute_outputs(self, v, log)
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        Model::do_step(self, v, t, h, log)
    }
    fn save(&self) -> Box<dyn Any + Send> {
        Box::new(self.state())
    }
    fn restore(&mut self, state: &(dyn Any + Send), v: &Values) -> Result<(), ConfigError> {
        let s = (state as &dyn Any)
            .downcast_ref::<M::State>()
            .ok_or("the FMU state belongs to another model")?;
        self.set_state(s.clone(), v)
    }
    fn encode(&self, state: &(dyn Any + Send)) -> Result<Vec<u8>, String> {
        let s = (state as &dyn Any)
            .downcast_ref::<M::State>()
            .ok_or("the FMU state belongs to another model")?;
        postcard::to_stdvec(s).map_err(|e| format!("cannot serialize the model state: {e}"))
    }
    fn decode(&self, bytes: &[u8]) -> Result<Box<dyn Any + Send>, String> {
        let s: M::State = postcard::from_bytes(bytes)
            .map_err(|e| format!("the serialized model state does not decode: {e}"))?;
        Ok(Box::new(s))
    }
}

type Instantiate = fn(&InstanceContext, &Values) -> Result<Box<dyn DynModel>, ConfigError>;

/// A model as the cdylib's registry lists it.
pub struct ModelEntry {
    pub info: fn() -> &'static ModelInfo,
    pub(crate) instantiate: Instantiate,
}

fn instantiate_dyn<M: Model>(
    ctx: &InstanceContext,
    values: &Values,
) -> Result<Box<dyn DynModel>, ConfigError> {
    M::instantiate(ctx, values).map(|m| Box::new(m) as Box<dyn DynModel>)
}

/// The registry entry of model `M`.
pub const fn entry<M: Model>() -> ModelEntry {
    ModelEntry {
        info: M::info,
        instantiate: instantiate_dyn::<M>,
    }
}
