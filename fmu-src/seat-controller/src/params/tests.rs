use super::*;
use crate::choice::Choice;

fn all_sensor_modes() -> [ControllerParams; 3] {
    let s = ControllerParams::start();
    let realistic = SensingParams {
        sensors: Sensors::Realistic,
        ..s.sensing
    };
    [
        s,
        ControllerParams {
            sensing: realistic,
            ..s
        },
        ControllerParams {
            sensing: SensingParams {
                cab_accelerometer: true,
                ..realistic
            },
            ..s
        },
    ]
}

#[test]
fn paper_preset_is_the_paper() {
    let p = ControllerParams::with(Preset::Paper, Strategy::AdrcIcsaAnfis).in_use();
    assert_eq!(p.validate(), Ok(()));
    assert_eq!(p.omega_o, 4.0 * p.omega_c);
    assert_eq!((p.omega_c, p.xi, p.b0), (50.0, 1.0, -0.1));
    assert_eq!((p.k_p, p.k_d), (2500.0, 100.0));
    assert_eq!((p.reference, p.saturation_aware), (Reference::Zero, false));
    assert_eq!((p.i_max, p.disturbance_gain), (3.0, 1.0));
    assert_eq!(p.strategy, Strategy::AdrcIcsaAnfis);
    // Derived values follow the written ones.
    let mut q = ControllerParams::with(Preset::Paper, Strategy::AdrcExact);
    q.omega_c = 30.0;
    q.xi = 0.5;
    q.plant.m_s = 12.5;
    let q = q.in_use();
    assert_eq!((q.k_p, q.k_d, q.omega_o, q.b0), (900.0, 30.0, 120.0, -0.08));
}

#[test]
fn each_sensor_mode_is_its_index() {
    for (k, p) in all_sensor_modes().iter().enumerate() {
        assert_eq!(p.sensing.mode(), k);
        assert_eq!(ControllerParams::start().sensing.with_mode(k), p.sensing);
    }
}

#[test]
fn start_values_are_valid_in_every_preset_and_sensor_mode() {
    for base in all_sensor_modes() {
        for preset in Preset::ALL {
            let p = ControllerParams {
                preset: *preset,
                ..base
            };
            assert_eq!(p.in_use().validate(), Ok(()), "{preset:?} {:?}", p.sensing);
        }
    }
}

#[test]
fn tuned_at_ideal_sensors_is_the_start_values() {
    let start = ControllerParams::start();
    assert_eq!(start.preset, Preset::Tuned);
    let none = ControllerParams {
        preset: Preset::None,
        ..start
    };
    assert_eq!(
        ControllerParams {
            preset: Preset::None,
            ..start.in_use()
        },
        none.in_use()
    );
}

#[test]
fn the_tuned_preset_names_rows_with_values_in_their_bounds() {
    assert!(!TUNED.is_empty());
    for (name, values) in TUNED {
        let r =
            row(name).unwrap_or_else(|| panic!("presets/tuned.json tunes {name}, no parameter"));
        assert!(
            !matches!(r.kind, Kind::Enumeration { .. }) || *name != "strategy",
            "the strategy is never a preset's"
        );
        for (v, mode) in values.iter().zip(SENSOR_MODES) {
            assert_eq!(r.check(*v), Ok(()), "{mode}");
        }
    }
}

#[test]
fn rows_are_unique_with_defaults_in_their_bounds_and_notes_for_what_presets_change() {
    for (k, r) in ROWS.iter().enumerate() {
        assert!(
            ROWS[..k].iter().all(|q| q.name != r.name),
            "{} twice",
            r.name
        );
        assert_eq!(r.check(r.default()), Ok(()), "{}", r.name);
        assert_eq!(r.overridden(), !r.preset_note().is_empty(), "{}", r.name);
        // Set and get agree.
        let mut p = ControllerParams::DEFAULTS;
        (r.set)(&mut p, r.start());
        assert_eq!((r.get)(&p), r.start(), "{}", r.name);
    }
    let k_p = row("k_p").unwrap().preset_note();
    assert!(k_p.contains("preset = paper sets k_p = omega_c^2"), "{k_p}");
    assert!(k_p.contains("preset = tuned"), "{k_p}");
    assert!(row("m_b").unwrap().preset_note().is_empty());
}

#[test]
fn codes_round_trip_and_unknown_codes_list_the_values() {
    for (k, s) in Strategy::ALL.iter().enumerate() {
        assert_eq!(Strategy::from_code(k as i32), Ok(*s));
        assert_eq!(s.code(), k as i32);
    }
    let err = Strategy::from_code(99).unwrap_err();
    assert_eq!(err.variable(), Some("strategy"));
    assert!(err.to_string().contains("9 lqr_clipped"), "{err}");
    assert!(Preset::from_code(-1).is_err() && Sensors::from_code(2).is_err());
    let adrc: Vec<i32> = Strategy::ALL
        .iter()
        .filter(|s| s.is_adrc())
        .map(|s| s.code())
        .collect();
    assert_eq!(adrc, [3, 4, 5, 6]);
}

#[test]
fn validation_names_the_fmu_variable() {
    let d = ControllerParams {
        preset: Preset::None,
        ..ControllerParams::start()
    };
    for r in ROWS.iter().filter(|r| matches!(r.kind, Kind::Real)) {
        let mut p = d;
        (r.set)(&mut p, f64::NAN);
        let err = p.validate().unwrap_err();
        assert_eq!(err.variable(), Some(r.name), "{err}");
        assert!(
            err.to_string()
                .starts_with(&format!("parameter {} = NaN", r.name)),
            "{err}"
        );
    }
    let cases: Vec<(ControllerParams, &str)> = vec![
        (ControllerParams { omega_c: 0.0, ..d }, "omega_c"),
        (ControllerParams { b0: 0.0, ..d }, "b0"),
        (ControllerParams { i_max: 0.0, ..d }, "I_max"),
        (
            ControllerParams {
                i_passive: 3.5,
                ..d
            },
            "i_passive",
        ),
        (
            ControllerParams {
                sensing: SensingParams {
                    sensors: Sensors::Realistic,
                    r_stroke: 0.0,
                    ..d.sensing
                },
                ..d
            },
            "r_stroke",
        ),
    ];
    for (p, field) in cases {
        assert_eq!(p.validate().map_err(|e| e.variable()), Err(Some(field)));
    }
    let bad_damper = ControllerParams {
        damper: mr_damper::DamperParams {
            k0: 0.0,
            ..d.damper
        },
        ..d
    };
    let e = bad_damper.validate().unwrap_err();
    assert!(
        e.to_string().contains("k0") && e.variable().is_none(),
        "{e}"
    );
    // A flipped b0 is a legal experiment, and the controller's I_max replaces the damper's.
    assert_eq!(ControllerParams { b0: 0.1, ..d }.validate(), Ok(()));
    let narrow = ControllerParams { i_max: 2.0, ..d };
    assert_eq!(narrow.damper_params().i_max, 2.0);
}
