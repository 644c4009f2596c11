//! fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialized form.

use super::*;

/// `other_models`: the other packed FMUs, in the order of `Foreign::other_models`; the calls
/// that take a state get one of each, refused.
pub(super) fn variants(other_models: &[&'static str]) -> Vec<Variant> {
    use After::*;
    use Expect::*;
    let mut v = vec![
        // fmi2GetFMUstate
        variant(
            "fmi2GetFMUstate",
            "*FMUstate NULL (a new state)",
            true,
            Success,
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                let st = unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) };
                if !s.is_null() {
                    c.created.push(s);
                }
                st
            },
        ),
        variant(
            "fmi2GetFMUstate",
            "*FMUstate a state of this instance (overwritten)",
            true,
            Success,
            Same,
            |c| {
                let mut s = c.own_state();
                let st = unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) };
                assert_eq!(s, c.created[0], "the state is updated in place");
                st
            },
        ),
        variant(
            "fmi2GetFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2GetFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2GetFMUstate",
            "*FMUstate points to no state",
            false,
            Refused(&["neither NULL nor a state"]),
            Same,
            |c| {
                let mut s = c.garbage();
                unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) }
            },
        ),
        // fmi2SetFMUstate
        variant(
            "fmi2SetFMUstate",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let s = c.own_state();
                unsafe { c.lib().fmi2SetFMUstate(c.c(), s) }
            },
        ),
        variant(
            "fmi2SetFMUstate",
            "a state of another instance of the model (stepComplete)",
            true,
            Success,
            To(Phase::StepComplete),
            |c| unsafe {
                c.lib()
                    .fmi2SetFMUstate(c.c(), c.foreign.other_instance_state)
            },
        ),
        variant(
            "fmi2SetFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2SetFMUstate",
            "a pointer to no state",
            false,
            Refused(&["not a live state"]),
            Same,
            |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), c.garbage()) },
        ),
        // fmi2FreeFMUstate
        variant(
            "fmi2FreeFMUstate",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let mut s = c.inst.get_state();
                let st = unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) };
                if st == OK {
                    assert!(s.is_null(), "*FMUstate is NULL after it was freed");
                } else {
                    c.created.push(s);
                }
                st
            },
        ),
        variant(
            "fmi2FreeFMUstate",
            "*FMUstate NULL",
            true,
            Success,
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) }
            },
        ),
        variant(
            "fmi2FreeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2FreeFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2FreeFMUstate",
            "*FMUstate points to no state",
            false,
            Refused(&["not a live state"]),
            Same,
            |c| {
                let mut s = c.garbage();
                unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) }
            },
        ),
        // fmi2SerializedFMUstateSize
        variant(
            "fmi2SerializedFMUstateSize",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let s = c.own_state();
                let mut n = 0usize;
                let st = unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, &mut n) };
                assert!(st != OK || n > 16, "size {n}");
                st
            },
        ),
        variant(
            "fmi2SerializedFMUstateSize",
            "size NULL",
            false,
            Refused(&["'size' is NULL"]),
            Same,
            |c| {
                let s = c.own_state();
                unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, null_mut()) }
            },
        ),
        variant(
            "fmi2SerializedFMUstateSize",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let mut n = 0usize;
                unsafe {
                    c.lib()
                        .fmi2SerializedFMUstateSize(c.c(), null_mut(), &mut n)
                }
            },
        ),
        // fmi2SerializeFMUstate
        variant(
            "fmi2SerializeFMUstate",
            "a buffer of the size asked",
            true,
            Success,
            Same,
            |c| serialize_into(c, 0, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "a larger buffer",
            true,
            Success,
            Same,
            |c| serialize_into(c, 100, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "a buffer one byte short",
            false,
            Refused(&["smaller than"]),
            Same,
            |c| serialize_into(c, -1, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "serializedState NULL",
            false,
            Refused(&["'serializedState' is NULL"]),
            Same,
            |c| serialize_into(c, 0, true),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let mut buf = vec![0u8; 4096];
                unsafe {
                    c.lib().fmi2SerializeFMUstate(
                        c.c(),
                        null_mut(),
                        buf.as_mut_ptr().cast(),
                        buf.len(),
                    )
                }
            },
        ),
        // fmi2DeSerializeFMUstate
        variant(
            "fmi2DeSerializeFMUstate",
            "this instance's bytes into a new state",
            true,
            Success,
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b, false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "this instance's bytes into an existing state",
            true,
            Success,
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b, true)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "truncated by one byte",
            false,
            Refused(&["fmi2DeSerializeFMUstate"]),
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b[..b.len() - 1], false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "one bit flipped",
            false,
            Refused(&["checksum"]),
            Same,
            |c| {
                let mut b = c.own_bytes();
                let mid = b.len() / 2;
                b[mid] ^= 0x10;
                deserialize(c, &b, false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "size 0",
            false,
            Refused(&["too short"]),
            Same,
            |c| deserialize(c, &[], false),
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "serializedState NULL, size 100",
            false,
            Refused(&["'serializedState' is NULL"]),
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                unsafe { c.lib().fmi2DeSerializeFMUstate(c.c(), null(), 100, &mut s) }
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let b = c.own_bytes();
                unsafe {
                    c.lib()
                        .fmi2DeSerializeFMUstate(c.c(), b.as_ptr().cast(), b.len(), null_mut())
                }
            },
        ),
    ];
    for (j, other) in other_models.iter().enumerate() {
        let state = move |c: &Case| c.foreign.other_models[j].state;
        v.extend([
            variant(
                "fmi2SetFMUstate",
                &format!("a state of {other}"),
                false,
                ANOTHER_MODEL,
                Same,
                move |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), state(c)) },
            ),
            variant(
                "fmi2SerializedFMUstateSize",
                &format!("a state of {other}"),
                false,
                ANOTHER_MODEL,
                Same,
                move |c| {
                    let mut n = 0usize;
                    unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), state(c), &mut n) }
                },
            ),
            variant(
                "fmi2SerializeFMUstate",
                &format!("a state of {other}"),
                false,
                ANOTHER_MODEL,
                Same,
                move |c| {
                    let mut buf = vec![0u8; 1 << 16];
                    unsafe {
                        c.lib().fmi2SerializeFMUstate(
                            c.c(),
                            state(c),
                            buf.as_mut_ptr().cast(),
                            buf.len(),
                        )
                    }
                },
            ),
            variant(
                "fmi2DeSerializeFMUstate",
                &format!("the bytes of a state of {other}"),
                false,
                ANOTHER_MODEL,
                Same,
                move |c| {
                    let b = c.foreign.other_models[j].bytes.clone();
                    deserialize(c, &b, false)
                },
            ),
        ]);
    }
    v
}
