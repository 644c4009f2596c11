//! Building blocks of the variants: typed get/set calls, values to pass, serialized states,
//! and the refusals several functions share.

use super::*;

pub(crate) const UNKNOWN_VR: u32 = 4_000_000_000;

/// Values to pass for some variables (their start values).
pub(crate) struct Values {
    pub(crate) vrs: Vec<u32>,
    pub(crate) reals: Vec<f64>,
    pub(crate) ints: Vec<i32>,
    pub(crate) strings: CStrings,
}

impl Values {
    pub(crate) fn of(vars: &[&abi::Var]) -> Values {
        let start = |v: &abi::Var| v.start.unwrap_or(0.0);
        // At least one value, so that a call told nvr = 1 always reads valid memory.
        let n = vars.len().max(1);
        let mut reals: Vec<f64> = vars.iter().map(|v| start(v)).collect();
        reals.resize(n, 0.0);
        Values {
            vrs: vars.iter().map(|v| v.vr).collect(),
            ints: reals.iter().map(|&x| x as i32).collect(),
            reals,
            strings: CStrings::new(&vec![""; n]),
        }
    }
}

/// Calls fmi2Set<ty> with `vr` (NULL when `None`) and the values in `values` (NULL when `None`).
pub(crate) fn set(
    c: &Case,
    ty: Ty,
    vr: Option<&[u32]>,
    n: usize,
    values: Option<&Values>,
) -> Status {
    let vrp = vr.map_or(null(), |v| v.as_ptr());
    let (l, i) = (c.lib(), c.c());
    unsafe {
        match ty {
            Ty::Real => l.fmi2SetReal(i, vrp, n, values.map_or(null(), |v| v.reals.as_ptr())),
            Ty::Integer => l.fmi2SetInteger(i, vrp, n, values.map_or(null(), |v| v.ints.as_ptr())),
            Ty::Boolean => l.fmi2SetBoolean(i, vrp, n, values.map_or(null(), |v| v.ints.as_ptr())),
            Ty::String => l.fmi2SetString(
                i,
                vrp,
                n,
                values.map_or(null(), |v| v.strings.ptrs.as_ptr()),
            ),
        }
    }
}

/// Calls fmi2Get<ty> for `vr` (NULL when `None`) into a buffer (NULL when `null_value`).
pub(crate) fn get(c: &Case, ty: Ty, vr: Option<&[u32]>, n: usize, null_value: bool) -> Status {
    let vrp = vr.map_or(null(), |v| v.as_ptr());
    let mut reals = vec![f64::NAN; n];
    let mut ints = vec![0i32; n];
    let mut strs: Vec<sys::fmi2String> = vec![null(); n];
    let (l, i) = (c.lib(), c.c());
    let s = unsafe {
        match ty {
            Ty::Real => l.fmi2GetReal(i, vrp, n, out(null_value, &mut reals)),
            Ty::Integer => l.fmi2GetInteger(i, vrp, n, out(null_value, &mut ints)),
            Ty::Boolean => l.fmi2GetBoolean(i, vrp, n, out(null_value, &mut ints)),
            Ty::String => l.fmi2GetString(i, vrp, n, out(null_value, &mut strs)),
        }
    };
    if s == OK && !null_value {
        if ty == Ty::Real {
            assert!(reals.iter().all(|x| x.is_finite()), "{reals:?}");
        }
        if ty == Ty::String {
            assert!(strs.iter().all(|p| !p.is_null()));
        }
    }
    s
}

pub(crate) fn out<T>(null_value: bool, buf: &mut [T]) -> *mut T {
    if null_value {
        null_mut()
    } else {
        buf.as_mut_ptr()
    }
}

pub(crate) fn variant(
    func: &'static str,
    label: &str,
    valid: bool,
    expect: Expect,
    after: After,
    call: impl Fn(&mut Case) -> Status + 'static,
) -> Variant {
    Variant {
        func,
        label: label.to_owned(),
        valid,
        expect,
        after,
        call: Box::new(call),
    }
}

pub(crate) const NULL_VR: Expect = Expect::Refused(&["'vr' is NULL"]);
pub(crate) const NULL_VALUE: Expect = Expect::Refused(&["'value' is NULL"]);
pub(crate) const NULL_STATE: Expect = Expect::Refused(&["'FMUstate' is NULL"]);
pub(crate) const ANOTHER_MODEL: Expect = Expect::Refused(&["another model"]);

/// The names of a type's get and set functions, and the message that refuses another type's
/// value reference.
pub(crate) fn type_functions(ty: Ty) -> (&'static str, &'static str, &'static [&'static str]) {
    match ty {
        Ty::Real => ("fmi2GetReal", "fmi2SetReal", &["not a Real variable"]),
        Ty::Integer => (
            "fmi2GetInteger",
            "fmi2SetInteger",
            &["not a Integer variable"],
        ),
        Ty::Boolean => (
            "fmi2GetBoolean",
            "fmi2SetBoolean",
            &["not a Boolean variable"],
        ),
        Ty::String => ("fmi2GetString", "fmi2SetString", &["not a String variable"]),
    }
}

pub(crate) const UNKNOWN: Expect = Expect::Refused(&["value reference 4000000000"]);

/// Serializes a state of this instance into a buffer `extra` bytes larger than asked (or NULL).
pub(crate) fn serialize_into(c: &mut Case, extra: isize, null_buffer: bool) -> Status {
    let s = c.own_state();
    let mut n = 0usize;
    c.inst.ok(
        unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, &mut n) },
        "fmi2SerializedFMUstateSize",
    );
    let size = n.checked_add_signed(extra).unwrap();
    let mut buf = vec![0u8; size];
    let p = if null_buffer {
        null_mut()
    } else {
        buf.as_mut_ptr().cast()
    };
    unsafe { c.lib().fmi2SerializeFMUstate(c.c(), s, p, size) }
}

/// Deserializes `bytes` into a new state, or into an existing state of this instance.
pub(crate) fn deserialize(c: &mut Case, bytes: &[u8], into_existing: bool) -> Status {
    let mut s = if into_existing {
        c.own_state()
    } else {
        null_mut()
    };
    let before = s;
    let st = unsafe {
        c.lib()
            .fmi2DeSerializeFMUstate(c.c(), bytes.as_ptr().cast(), bytes.len(), &mut s)
    };
    if into_existing {
        assert_eq!(s, before, "the existing state is updated in place");
    } else if !s.is_null() {
        c.created.push(s);
    }
    st
}
