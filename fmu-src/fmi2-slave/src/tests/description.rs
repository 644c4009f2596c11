//! The variable table and the modelDescription.xml written from it: consistency, GUID, schema,
//! enumerations (also as fmpy reads them) and units.

use super::*;

#[test]
fn table_is_consistent() {
    INFO.check().unwrap();
}

#[test]
fn guid_follows_the_table() {
    let other = ModelInfo {
        version: "2",
        ..INFO
    };
    assert_ne!(crate::guid::of(&INFO), crate::guid::of(&other));
    let mut vars = VARS;
    vars[0].description = "another description";
    let vars: &'static [Variable] = Box::leak(Box::new(vars));
    let redescribed = ModelInfo {
        variables: vars,
        ..INFO
    };
    assert_ne!(crate::guid::of(&INFO), crate::guid::of(&redescribed));
    assert_eq!(crate::guid::of(&INFO), crate::guid::of(&INFO));
    assert_eq!(crate::guid::of(&INFO).len(), 38);
    let guid = crate::guid::of(&INFO);
    let xml = crate::xml::model_description(&INFO, "9.9");
    assert!(xml.contains(&format!(r#"guid="{guid}""#)));
    assert_eq!(
        xml.replace(&guid, "").replace("export 9.9", "export "),
        crate::xml::write(&INFO, "", ""),
        "the GUID is the hash of the description without it and the tool version"
    );
}

#[test]
fn model_description_parses_back_with_fmi_schema() {
    use std::str::FromStr;
    let xml = crate::xml::model_description(&INFO, "test");
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml).unwrap();
    assert_eq!(md.guid, crate::guid::of(&INFO));
    assert_eq!(md.num_variables(), VARS.len());
    assert!(
        xml.contains(r#"<Unknown index="2" dependencies="1"/>"#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<Real start="1" unit="s" min="0.001"/>"#),
        "{xml}"
    );
    // An output that depends on no input says so with an empty list (absent would mean "on all").
    assert!(
        xml.contains(r#"<Unknown index="3" dependencies=""/>"#),
        "{xml}"
    );
    let outputs = &md.model_structure.outputs.unknowns;
    assert_eq!(outputs.len(), 2);
    assert_eq!(
        (outputs[0].index, outputs[0].dependencies.clone()),
        (2, vec![1])
    );
    assert_eq!(
        (outputs[1].index, outputs[1].dependencies.clone()),
        (3, vec![])
    );
}

#[test]
fn an_enumeration_is_declared_typed_and_checked() {
    let xml = crate::xml::model_description(&INFO, "test");
    assert!(
        xml.contains(
            r#"<SimpleType name="Direction" description="Sign of the input the lag follows">"#
        ),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<Item name="reverse" value="-1" description="the lag follows -u"/>"#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<Enumeration declaredType="Direction" start="1"/>"#),
        "{xml}"
    );
    let table = crate::docs::variables_markdown(&INFO);
    assert!(
        table.contains("| Enumeration Direction |  | 1 (forward) | which way the lag follows the input. Items: -1 reverse: the lag follows -u; 1 forward: the lag follows u |"),
        "{table}"
    );

    let f = Fmu::new("enum1");
    let direction = 1u32;
    f.expect_error(
        unsafe { ffi::set_integer(f.c, &direction, 1, &0) },
        &[
            "'direction'",
            "0 is not an item of Direction: reverse (-1), forward (1)",
        ],
    );
    assert_eq!(unsafe { ffi::set_integer(f.c, &direction, 1, &-1) }, OK);
    assert_eq!(
        unsafe { ffi::setup_experiment(f.c, 0, 0.0, 0.0, 1, 10.0) },
        OK
    );
    assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
    assert_eq!(unsafe { ffi::exit_initialization_mode(f.c) }, OK);
    assert_eq!(f.set_real(0, 2.0), OK);
    assert_eq!(
        f.get_real(1),
        (OK, -FEEDTHROUGH * 2.0),
        "the lag follows -u"
    );
}

#[test]
fn an_inconsistent_enumeration_table_is_refused() {
    static EMPTY: SimpleType = SimpleType {
        name: "Empty",
        description: "no items",
        items: &[],
    };
    static TWICE: SimpleType = SimpleType {
        name: "Twice",
        description: "a value twice",
        items: &[Item::new("a", 1, "a"), Item::new("b", 1, "b")],
    };
    for (ty, start, words) in [
        (&EMPTY, 0, "has no items"),
        (&TWICE, 1, "share a name or a value"),
        (&DIRECTION, 0, "start 0 of 'e' is not an item of Direction"),
    ] {
        let vars: &'static [Variable] = Box::leak(Box::new([Variable::enumeration("e", 0, ty)
            .describe("e")
            .fixed_parameter()
            .start_integer(start)]));
        let info = ModelInfo {
            variables: vars,
            ..INFO
        };
        let e = info.check().unwrap_err();
        assert!(e.contains(words), "{e}");
    }
}

/// fmpy (the venv of `scripts/setup-env`) reads the enumeration type and validates the description.
#[test]
fn fmpy_reads_and_validates_the_enumeration() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let python = root.join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} missing: run scripts/setup-env",
        python.display()
    );
    let dir = std::env::temp_dir().join(format!("fmi2-slave-enum-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("modelDescription.xml"),
        crate::xml::model_description(&INFO, "test"),
    )
    .unwrap();
    let script = r#"
import sys
from fmpy.model_description import read_model_description
from fmpy.validation import validate_fmu
problems = validate_fmu(sys.argv[1])
assert not problems, problems
md = read_model_description(sys.argv[1])
t = md.typeDefinitions[0]
print(t.name, t.type, [(i.name, int(i.value)) for i in t.items])
v = next(v for v in md.modelVariables if v.name == "direction")
print(v.type, v.declaredType.name, v.start)
"#;
    let out = std::process::Command::new(&python)
        .args(["-c", script])
        .arg(&dir)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout,
        "Direction Enumeration [('reverse', -1), ('forward', 1)]\nEnumeration Direction 1\n"
    );
}

#[test]
fn a_radian_unit_declares_its_exponent() {
    let xml = crate::xml::model_description(&INFO, "test");
    assert!(
        xml.contains(r#"<Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>"#),
        "{xml}"
    );
}
