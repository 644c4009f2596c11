//! FMU states: get/set/serialize round trips, refused foreign states, and the explicitly set
//! values they carry.

use super::*;

/// Run `n` steps of 0.01 s from `t` with input `u`, returning the outputs.
fn run(f: &Fmu, t: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let tk = t + k as f64 * 0.01;
            assert_eq!(f.set_real(0, (3.0 * tk).sin()), OK);
            assert_eq!(f.step(tk, 0.01), OK);
            f.get_real(1).1
        })
        .collect()
}

#[test]
fn fmu_state_get_set_serialize_round_trip_bit_exact() {
    let f = Fmu::running("state2", 10.0);
    run(&f, 0.0, 20);
    let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { ffi::get_fmu_state(f.c, &mut s) }, OK);
    let first = run(&f, 0.2, 30);
    assert_eq!(unsafe { ffi::set_fmu_state(f.c, s) }, OK);
    assert_eq!(run(&f, 0.2, 30), first, "set state replays bit-exactly");

    let mut size = 0;
    assert_eq!(
        unsafe { ffi::serialized_fmu_state_size(f.c, s, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    let small = size - 1;
    f.expect_error(
        unsafe { ffi::serialize_fmu_state(f.c, s, bytes.as_mut_ptr().cast(), small) },
        &["smaller than"],
    );
    assert_eq!(
        unsafe { ffi::serialize_fmu_state(f.c, s, bytes.as_mut_ptr().cast(), size) },
        OK
    );

    let g = Fmu::running("state3", 10.0);
    let mut s2: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { ffi::deserialize_fmu_state(g.c, bytes.as_ptr().cast(), size, &mut s2) },
        OK
    );
    assert_eq!(unsafe { ffi::set_fmu_state(g.c, s2) }, OK);
    assert_eq!(
        run(&g, 0.2, 30),
        first,
        "deserialized state in another instance replays bit-exactly"
    );

    // Corruption anywhere, truncation, trailing bytes: refused with a reason, nothing changes.
    for at in [0, 9, 12, size / 2, size - 1] {
        let mut bad = bytes.clone();
        bad[at] ^= 0x40;
        let mut s3: sys::fmi2FMUstate = std::ptr::null_mut();
        g.expect_error(
            unsafe { ffi::deserialize_fmu_state(g.c, bad.as_ptr().cast(), size, &mut s3) },
            &["fmi2DeSerializeFMUstate"],
        );
        assert!(s3.is_null());
    }
    let mut s3: sys::fmi2FMUstate = std::ptr::null_mut();
    g.expect_error(
        unsafe { ffi::deserialize_fmu_state(g.c, bytes.as_ptr().cast(), size - 3, &mut s3) },
        &["fmi2DeSerializeFMUstate"],
    );
    g.expect_error(
        unsafe { ffi::deserialize_fmu_state(g.c, bytes.as_ptr().cast(), 5, &mut s3) },
        &["too short"],
    );
    for s in [&mut s, &mut s2] {
        assert_eq!(unsafe { ffi::free_fmu_state(f.c, s) }, OK);
        assert!(s.is_null());
    }
}

#[test]
fn serialized_state_of_another_model_version_is_refused() {
    let f = Fmu::running("state4", 10.0);
    let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { ffi::get_fmu_state(f.c, &mut s) }, OK);
    let mut size = 0;
    assert_eq!(
        unsafe { ffi::serialized_fmu_state_size(f.c, s, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { ffi::serialize_fmu_state(f.c, s, bytes.as_mut_ptr().cast(), size) },
        OK
    );
    // Same layout, other GUID, valid checksum: a state from another model version.
    let g = guid();
    let at = bytes
        .windows(g.as_bytes().len())
        .position(|w| w == g.as_bytes())
        .unwrap();
    bytes[at + 1] = if bytes[at + 1] == b'0' { b'1' } else { b'0' };
    let n = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..n]).to_le_bytes();
    bytes[n..].copy_from_slice(&crc);
    let mut s2: sys::fmi2FMUstate = std::ptr::null_mut();
    f.expect_error(
        unsafe { ffi::deserialize_fmu_state(f.c, bytes.as_ptr().cast(), size, &mut s2) },
        &["another model or model version"],
    );
    assert_eq!(unsafe { ffi::free_fmu_state(f.c, &mut s) }, OK);
}

/// The values the runtime hands the model, read straight from the instance.
fn seen(f: &Fmu) -> &Values {
    // SAFETY: `f.c` is a live instance created by `ffi::instantiate`.
    unsafe { &*(f.c as *const crate::instance::Instance) }.values()
}

#[test]
fn values_are_saved_restored_serialized_and_reset() {
    let f = Fmu::new("values1");
    assert_eq!(f.set_real(2, 3.0), OK);
    let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { ffi::get_fmu_state(f.c, &mut s) }, OK);
    assert_eq!(f.set_real(2, 4.0), OK);
    assert_eq!(unsafe { ffi::set_fmu_state(f.c, s) }, OK);
    assert_eq!(seen(&f).real[2], 3.0, "restored exactly");

    let mut size = 0;
    assert_eq!(
        unsafe { ffi::serialized_fmu_state_size(f.c, s, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { ffi::serialize_fmu_state(f.c, s, bytes.as_mut_ptr().cast(), size) },
        OK
    );
    let g = Fmu::new("values2");
    let mut s2: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { ffi::deserialize_fmu_state(g.c, bytes.as_ptr().cast(), size, &mut s2) },
        OK
    );
    assert_eq!(unsafe { ffi::set_fmu_state(g.c, s2) }, OK);
    assert_eq!(
        seen(&g),
        seen(&f),
        "the values travel in the serialized state"
    );

    assert_eq!(unsafe { ffi::reset(f.c) }, OK);
    assert_eq!(
        seen(&f),
        &Values::start(&INFO),
        "fmi2Reset brings back the start values"
    );
    for s in [&mut s, &mut s2] {
        assert_eq!(unsafe { ffi::free_fmu_state(f.c, s) }, OK);
    }
}
