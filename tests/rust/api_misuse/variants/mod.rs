//! The argument variants of every function that takes an instance: the life cycle, stepping
//! and the functions refused by a capability flag here; get/set, FMU states and status
//! queries in their own modules.

mod state;
mod status;
mod values;

use super::*;

/// `other_models`: the other packed FMUs, in the order of `Foreign::other_models`.
pub(crate) fn variants(
    fmu: &Fmu,
    table: &HashMap<&str, [bool; 6]>,
    other_models: &[&'static str],
) -> Vec<Variant> {
    use After::*;
    use Expect::*;
    let input = fmu.inputs()[0];
    let output = fmu.outputs()[0];
    let mut v = vec![
        // fmi2SetDebugLogging
        variant(
            "fmi2SetDebugLogging",
            "on, every category (nCategories = 0)",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 0, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "on, two named categories",
            true,
            Success,
            Same,
            |c| {
                let cats = CStrings::new(&["logEvents", "logStatusError"]);
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 2, cats.ptrs.as_ptr()) }
            },
        ),
        variant(
            "fmi2SetDebugLogging",
            "off",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 0, 0, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "an unknown category",
            false,
            Refused(&["unknown log category 'logNoSuchThing'"]),
            Same,
            |c| {
                let cats = CStrings::new(&["logNoSuchThing"]);
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, cats.ptrs.as_ptr()) }
            },
        ),
        variant(
            "fmi2SetDebugLogging",
            "categories NULL, nCategories = 1",
            false,
            Refused(&["NULL"]),
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "categories[0] NULL",
            false,
            Refused(&["NULL"]),
            Same,
            |c| {
                let p: [sys::fmi2String; 1] = [null()];
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, p.as_ptr()) }
            },
        ),
        // fmi2FreeInstance (void: the pseudo-status OK says the call returned)
        variant(
            "fmi2FreeInstance",
            "the instance",
            true,
            Success,
            Freed,
            |c| {
                c.inst.free();
                OK
            },
        ),
        // fmi2SetupExperiment
        variant(
            "fmi2SetupExperiment",
            "start 0, stop 10 s",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, 0.0, 1, 10.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "tolerance 1e-6, no stop time",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 1, 1e-6, 0.0, 0, 0.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "startTime NaN",
            false,
            Refused(&["startTime"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, f64::NAN, 0, 0.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "stopTime before startTime",
            false,
            Refused(&["stopTime"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, 0.0, 1, -1.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "tolerance -1",
            false,
            Refused(&["tolerance"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 1, -1.0, 0.0, 0, 0.0) },
        ),
        variant(
            "fmi2EnterInitializationMode",
            "the instance",
            true,
            Success,
            To(Phase::InitializationMode),
            |c| unsafe { c.lib().fmi2EnterInitializationMode(c.c()) },
        ),
        variant(
            "fmi2ExitInitializationMode",
            "the instance",
            true,
            Success,
            To(Phase::StepComplete),
            |c| unsafe { c.lib().fmi2ExitInitializationMode(c.c()) },
        ),
        variant(
            "fmi2Terminate",
            "the instance",
            true,
            Success,
            To(Phase::Terminated),
            |c| unsafe { c.lib().fmi2Terminate(c.c()) },
        ),
        variant(
            "fmi2Reset",
            "the instance",
            true,
            Success,
            To(Phase::Instantiated),
            |c| unsafe { c.lib().fmi2Reset(c.c()) },
        ),
        // The three functions behind a capability flag this FMU declares false.
        variant(
            "fmi2GetDirectionalDerivative",
            "d output / d input",
            true,
            Refused(&["not supported", "providesDirectionalDerivative"]),
            Same,
            move |c| {
                let (dv, mut du) = (1.0, 0.0);
                unsafe {
                    c.lib()
                        .fmi2GetDirectionalDerivative(c.c(), &output, 1, &input, 1, &dv, &mut du)
                }
            },
        ),
        variant(
            "fmi2SetRealInputDerivatives",
            "first derivative of an input",
            true,
            Refused(&["not supported", "canInterpolateInputs"]),
            Same,
            move |c| unsafe {
                c.lib()
                    .fmi2SetRealInputDerivatives(c.c(), &input, 1, &1, &0.0)
            },
        ),
        variant(
            "fmi2GetRealOutputDerivatives",
            "first derivative of an output",
            true,
            Refused(&["not supported", "maxOutputDerivativeOrder"]),
            Same,
            move |c| {
                let mut d = 0.0;
                unsafe {
                    c.lib()
                        .fmi2GetRealOutputDerivatives(c.c(), &output, 1, &1, &mut d)
                }
            },
        ),
        // fmi2DoStep
        variant(
            "fmi2DoStep",
            "at the FMU's time, h = 1 ms",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "noSetFMUStatePriorToCurrentPoint = false",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, H, 0) },
        ),
        variant(
            "fmi2DoStep",
            "h = 0",
            false,
            Refused(&["communicationStepSize 0"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, 0.0, 1) },
        ),
        variant(
            "fmi2DoStep",
            "h < 0",
            false,
            Refused(&["communicationStepSize -0.001"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, -H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "h NaN",
            false,
            Refused(&["communicationStepSize NaN"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, f64::NAN, 1) },
        ),
        variant(
            "fmi2DoStep",
            "a communication point 1 s ahead of the FMU",
            false,
            Refused(&["does not match the FMU's time"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t + 1.0, H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "communication point NaN",
            false,
            Refused(&["does not match the FMU's time"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), f64::NAN, H, 1) },
        ),
        // fmi2CancelStep: no step is ever in progress.
        variant(
            "fmi2CancelStep",
            "the instance",
            true,
            Refused(&["never runs asynchronously"]),
            Same,
            |c| unsafe { c.lib().fmi2CancelStep(c.c()) },
        ),
    ];
    v.extend(state::variants(other_models));
    v.extend(status::variants());
    v.extend(values::variants(fmu, table));
    v
}
