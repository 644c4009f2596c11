//! The fmi2Get*Status functions.

use super::*;

/// fmi2Get*Status: the kinds a synchronous FMU can answer (fmi2LastSuccessfulTime, fmi2Terminated)
/// and fmi2Discard for the others (FMI 2.0.2 §2.1.3: "fmi2Discard is returned also if the
/// slave is not able to return the required status information").
pub(super) fn variants() -> Vec<Variant> {
    use After::Same;
    use Expect::*;
    let k_step = sys::fmi2StatusKind_fmi2DoStepStatus;
    let k_pending = sys::fmi2StatusKind_fmi2PendingStatus;
    let k_time = sys::fmi2StatusKind_fmi2LastSuccessfulTime;
    let k_term = sys::fmi2StatusKind_fmi2Terminated;
    vec![
        variant(
            "fmi2GetStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetStatus(c.c(), k_step, null_mut()) },
        ),
        variant(
            "fmi2GetStatus",
            "status kind 99",
            false,
            Refused(&["99 is not an fmi2StatusKind"]),
            Same,
            |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), 99, &mut v) }
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "fmi2LastSuccessfulTime",
            true,
            Success,
            Same,
            move |c| {
                let mut v = f64::NAN;
                let s = unsafe { c.lib().fmi2GetRealStatus(c.c(), k_time, &mut v) };
                assert!(
                    s != OK || v == c.t,
                    "last successful time {v}, expected {}",
                    c.t
                );
                s
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0.0;
                unsafe { c.lib().fmi2GetRealStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetRealStatus(c.c(), k_time, null_mut()) },
        ),
        variant(
            "fmi2GetIntegerStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetIntegerStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetIntegerStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetIntegerStatus(c.c(), k_step, null_mut()) },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "fmi2Terminated",
            true,
            Success,
            Same,
            move |c| {
                let mut v = 7;
                let s = unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_term, &mut v) };
                assert!(s != OK || v == 0, "this FMU never asks to terminate");
                s
            },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_term, null_mut()) },
        ),
        variant(
            "fmi2GetStringStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v: sys::fmi2String = null();
                unsafe { c.lib().fmi2GetStringStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetStringStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetStringStatus(c.c(), k_pending, null_mut()) },
        ),
    ]
}
