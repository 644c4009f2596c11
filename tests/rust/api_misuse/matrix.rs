//! Every variant in every reachable state of one FMU, checked against the state table.

use super::*;

/// Counts of one FMU's matrix.
#[derive(Default, Debug)]
pub(crate) struct Tally {
    pub(crate) calls: usize,
    pub(crate) refused_by_state: usize,
}

/// The matrix of the FMU `id`; the calls that take a state of another model get one of each other
/// packed FMU.
pub(crate) fn run_matrix(id: &'static str) -> Tally {
    let fmu = Fmu::load(id);
    let other: Vec<Fmu> = fmus()
        .into_iter()
        .filter(|o| *o != id)
        .map(Fmu::load)
        .collect();
    let table = standard_table();
    let others = Others::new(&fmu, &other);
    let other_ids: Vec<&'static str> = other.iter().map(|o| o.id).collect();
    let variants = variants(&fmu, &table, &other_ids);
    let tested: std::collections::HashSet<&str> = variants.iter().map(|v| v.func).collect();
    for func in table.keys() {
        assert!(tested.contains(func), "{func} has no call in the matrix");
    }
    let mut tally = Tally::default();
    for phase in Phase::REACHABLE {
        for (k, v) in variants.iter().enumerate() {
            let name = format!("{id}/{}/{k}/{}", phase.name(), v.func);
            let (inst, t) = enter(&fmu, &name, phase);
            let mut case = Case {
                fmu: &fmu,
                inst,
                phase,
                t,
                foreign: &others.foreign,
                created: Vec::new(),
            };
            let status = (v.call)(&mut case);
            tally.calls += 1;
            let what = format!(
                "{id}: {} ({}) in {}: {} — {:?}",
                v.func,
                v.label,
                phase.name(),
                status_name(status),
                messages(&name).last()
            );
            let after = if allowed(&table, v.func, phase) {
                let expected = match v.expect {
                    Expect::Success => OK,
                    Expect::Refused(_) => ERROR,
                    Expect::Returns(s) => s,
                };
                assert_eq!(
                    status,
                    expected,
                    "{what}: expected {}",
                    status_name(expected)
                );
                if let Expect::Refused(words) = v.expect {
                    let m = case.inst.last_message();
                    for w in words {
                        assert!(m.contains(w), "{what}: the message lacks '{w}'");
                    }
                }
                v.after
            } else {
                tally.refused_by_state += 1;
                assert_eq!(status, ERROR, "{what}: the state table forbids the call");
                if v.valid {
                    let m = case.inst.last_message();
                    let reason = if v.func == "fmi2CancelStep" {
                        "never runs asynchronously".to_owned()
                    } else {
                        format!("{} called in state {}", v.func, phase.name())
                    };
                    assert!(m.contains(&reason), "{what}: the message lacks '{reason}'");
                }
                After::Same
            };
            if !matches!(after, After::Freed) {
                for mut s in case.created.drain(..) {
                    case.inst
                        .ok(case.inst.free_state(&mut s), "fmi2FreeFMUstate");
                }
                let expected = match after {
                    After::To(p) => p,
                    _ => phase,
                };
                assert_eq!(case.inst.phase(), expected, "{what}: the state afterwards");
                still_works(&case.inst);
            }
        }
    }
    println!(
        "{id}: API misuse matrix {} functions × {} states ({} variants each state): {} calls, {} refused by the state table",
        table.len(),
        Phase::REACHABLE.len(),
        variants.len(),
        tally.calls,
        tally.refused_by_state
    );
    tally
}
