//! Test and benchmark support shared by the unit tests and `examples/controller_bench.rs`
//! (included into both with `#[path]`; not part of the library).

use anfis::{Anfis, InputRange, Scaling, Structure};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random-parameter ANFIS with the paper's structure (81 rules) and plausible input
/// ranges, its output roughly within [0, 3] A.
pub fn random_anfis(seed: u64) -> Anfis {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = Structure::paper();
    let ranges = [(-0.025, 0.025), (-0.6, 0.6), (-1500.0, 1500.0), (0.0, 3.0)];
    let scaling = Scaling::new(ranges.map(|(min, max)| InputRange { min, max }).to_vec());
    let mut antecedents: Vec<f64> = (0..s.n_mfs())
        .map(|k| -10.0 + 10.0 * (k % 3) as f64 + rng.gen_range(-1.0..1.0))
        .collect();
    antecedents.extend((0..s.n_mfs()).map(|_| rng.gen_range(3.0..7.0)));
    let consequents = (0..s.n_consequents())
        .map(|k| {
            if k % 5 == 4 {
                rng.gen_range(0.5..2.5)
            } else {
                rng.gen_range(-0.05..0.05)
            }
        })
        .collect();
    Anfis::new(s, scaling, antecedents, consequents).expect("a consistent model")
}

/// A random-parameter policy of strategy `mpc_anfis` (the 6 plant states, 2 MFs each, 64 rules)
/// with plausible state ranges, its output (the place in the damper's band) roughly in [−0.5, 1.5].
#[allow(dead_code)] // the unit tests use it, the controller bench does not
pub fn random_policy(seed: u64) -> Anfis {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let s = Structure::new(6, 2).expect("6 inputs, 2 MFs");
    let ranges = [0.01, 0.03, 0.02, 0.5, 0.5, 0.5].map(|r| InputRange { min: -r, max: r });
    let scaling = Scaling::new(ranges.to_vec());
    let mut antecedents: Vec<f64> = (0..s.n_mfs())
        .map(|k| -5.0 + 10.0 * (k % 2) as f64 + rng.gen_range(-1.0..1.0))
        .collect();
    antecedents.extend((0..s.n_mfs()).map(|_| rng.gen_range(3.0..7.0)));
    let consequents = (0..s.n_consequents())
        .map(|k| {
            if k % 7 == 6 {
                rng.gen_range(-0.5..1.5)
            } else {
                rng.gen_range(-0.1..0.1)
            }
        })
        .collect();
    Anfis::new(s, scaling, antecedents, consequents).expect("a consistent model")
}
