//! fmi2Get… and fmi2Set… for the four types.

use super::*;

pub(super) fn variants(fmu: &Fmu, table: &HashMap<&str, [bool; 6]>) -> Vec<Variant> {
    use After::Same;
    use Expect::*;
    let mut out = Vec::new();
    for ty in [Ty::Real, Ty::Integer, Ty::Boolean, Ty::String] {
        let (getter, setter, wrong_type) = type_functions(ty);
        let all: Vec<u32> = fmu.of_type(ty).map(|v| v.vr).collect();
        let some_vr = all.first().copied().unwrap_or(0);
        // A value reference that exists only for Real, the type with the most variables.
        let real_vr = fmu.vr_end(Ty::Real) - 1;
        let one_real = |c: &Case, vr: u32| {
            let mut v = Values::of(&c.fmu.of_type(Ty::Real).take(1).collect::<Vec<_>>());
            v.vrs = vec![vr];
            v
        };

        let vrs = all.clone();
        out.push(variant(
            getter,
            "every variable of the type",
            true,
            Success,
            Same,
            move |c| get(c, ty, Some(&vrs), vrs.len(), false),
        ));
        out.push(variant(
            getter,
            "nvr = 0, NULL arrays",
            true,
            Success,
            Same,
            move |c| get(c, ty, None, 0, true),
        ));
        out.push(variant(
            getter,
            "vr NULL, nvr = 1",
            false,
            NULL_VR,
            Same,
            move |c| get(c, ty, None, 1, false),
        ));
        out.push(variant(
            getter,
            "value NULL, nvr = 1",
            false,
            NULL_VALUE,
            Same,
            move |c| get(c, ty, Some(&[some_vr]), 1, true),
        ));
        out.push(variant(
            getter,
            "an unknown value reference",
            false,
            UNKNOWN,
            Same,
            move |c| get(c, ty, Some(&[UNKNOWN_VR]), 1, false),
        ));
        let mut mixed = all.clone();
        mixed.push(UNKNOWN_VR);
        out.push(variant(
            getter,
            "valid value references and one unknown",
            false,
            UNKNOWN,
            Same,
            move |c| get(c, ty, Some(&mixed), mixed.len(), false),
        ));
        if ty != Ty::Real {
            out.push(variant(
                getter,
                "a Real variable's value reference",
                false,
                Refused(wrong_type),
                Same,
                move |c| get(c, ty, Some(&[real_vr]), 1, false),
            ));
        }

        // The variables the standard lets the master set in the call's state; where the table
        // forbids the call, those a master may set in instantiated (the misuse to refuse).
        let set_allowed = table[setter];
        out.push(variant(
            setter,
            "every settable variable at its start value",
            true,
            Success,
            Same,
            move |c| {
                let col = Phase::REACHABLE.iter().position(|p| *p == c.phase).unwrap();
                let p = if set_allowed[col] {
                    c.phase
                } else {
                    Phase::Instantiated
                };
                let v = Values::of(
                    &c.fmu
                        .of_type(ty)
                        .filter(|v| v.settable_in(p))
                        .collect::<Vec<_>>(),
                );
                set(c, ty, Some(&v.vrs), v.vrs.len(), Some(&v))
            },
        ));
        out.push(variant(
            setter,
            "nvr = 0, NULL arrays",
            true,
            Success,
            Same,
            move |c| set(c, ty, None, 0, None),
        ));
        out.push(variant(
            setter,
            "vr NULL, nvr = 1",
            false,
            NULL_VR,
            Same,
            move |c| {
                let v = one_real(c, some_vr);
                set(c, ty, None, 1, Some(&v))
            },
        ));
        out.push(variant(
            setter,
            "value NULL, nvr = 1",
            false,
            NULL_VALUE,
            Same,
            move |c| set(c, ty, Some(&[some_vr]), 1, None),
        ));
        out.push(variant(
            setter,
            "an unknown value reference",
            false,
            UNKNOWN,
            Same,
            move |c| {
                let v = one_real(c, UNKNOWN_VR);
                set(c, ty, Some(&v.vrs), 1, Some(&v))
            },
        ));
        if ty != Ty::Real {
            out.push(variant(
                setter,
                "a Real variable's value reference",
                false,
                Refused(wrong_type),
                Same,
                move |c| {
                    let v = one_real(c, real_vr);
                    set(c, ty, Some(&v.vrs), 1, Some(&v))
                },
            ));
        }
        match ty {
            Ty::Real => {
                let output = fmu.outputs()[0];
                out.push(variant(
                    setter,
                    "an output",
                    false,
                    Refused(&["is an output"]),
                    Same,
                    move |c| {
                        let v = one_real(c, output);
                        set(c, ty, Some(&v.vrs), 1, Some(&v))
                    },
                ));
            }
            Ty::String => {
                out.push(variant(
                    setter,
                    "value[0] NULL",
                    false,
                    Refused(&["NULL"]),
                    Same,
                    move |c| {
                        let p: [sys::fmi2String; 1] = [null()];
                        unsafe { c.lib().fmi2SetString(c.c(), &some_vr, 1, p.as_ptr()) }
                    },
                ));
                out.push(variant(
                    setter,
                    "value[0] not UTF-8",
                    false,
                    Refused(&["UTF-8"]),
                    Same,
                    move |c| {
                        let bad = CString::new(vec![0xff, 0xfe]).unwrap();
                        let p = [bad.as_ptr()];
                        unsafe { c.lib().fmi2SetString(c.c(), &some_vr, 1, p.as_ptr()) }
                    },
                ));
            }
            _ => {}
        }
    }
    out
}
