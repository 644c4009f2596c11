//! NumPy's default bit generator, bit for bit: `numpy.random.default_rng(seed)` is PCG64 (XSL-RR
//! 128/64) seeded through `SeedSequence(seed)`; `uniform` draws `(next_u64 >> 11) · 2⁻⁵³`. The road
//! generator uses it so that a seed gives the same road here as in `validation/src/mrseat/roads.py`,
//! and the sensor noise of the native master the same stream as `mrseat.sensors`
//! (`default_rng([seed, key])`, [`Pcg64::from_words`]).

const INIT_A: u32 = 0x43b0_d7e5;
const MULT_A: u32 = 0x931e_8875;
const INIT_B: u32 = 0x8b51_f9dd;
const MULT_B: u32 = 0x58f3_8ded;
const MIX_MULT_L: u32 = 0xca01_f9dd;
const MIX_MULT_R: u32 = 0x4973_f715;
const XSHIFT: u32 = 16;
const POOL: usize = 4;
const MULTIPLIER: u128 = 0x2360_ed05_1fc6_5da4_4385_df64_9fcc_f645;

fn hashmix(value: u32, hash: &mut u32) -> u32 {
    let mut v = value ^ *hash;
    *hash = hash.wrapping_mul(MULT_A);
    v = v.wrapping_mul(*hash);
    v ^ (v >> XSHIFT)
}

fn mix(x: u32, y: u32) -> u32 {
    let r = MIX_MULT_L
        .wrapping_mul(x)
        .wrapping_sub(MIX_MULT_R.wrapping_mul(y));
    r ^ (r >> XSHIFT)
}

/// The 32-bit words NumPy makes of a seed, least significant first (one word below 2^32, also 0).
fn words(seed: u64) -> Vec<u32> {
    if seed >> 32 == 0 {
        vec![seed as u32]
    } else {
        vec![seed as u32, (seed >> 32) as u32]
    }
}

/// `SeedSequence(entropy).generate_state(4, uint64)` for at most 4 entropy words.
fn seed_state(entropy: &[u32]) -> [u64; 4] {
    assert!(entropy.len() <= POOL, "at most {POOL} entropy words");
    let mut hash = INIT_A;
    let mut pool = [0u32; POOL];
    for (i, slot) in pool.iter_mut().enumerate() {
        *slot = hashmix(entropy.get(i).copied().unwrap_or(0), &mut hash);
    }
    for src in 0..POOL {
        for dst in 0..POOL {
            if src != dst {
                let h = hashmix(pool[src], &mut hash);
                pool[dst] = mix(pool[dst], h);
            }
        }
    }
    // At most 4 words, the pool's size: no word is left to mix in.
    let mut hash = INIT_B;
    let mut words = [0u32; 8];
    for (i, w) in words.iter_mut().enumerate() {
        let mut v = pool[i % POOL] ^ hash;
        hash = hash.wrapping_mul(MULT_B);
        v = v.wrapping_mul(hash);
        *w = v ^ (v >> XSHIFT);
    }
    std::array::from_fn(|i| words[2 * i] as u64 | (words[2 * i + 1] as u64) << 32)
}

pub struct Pcg64 {
    state: u128,
    inc: u128,
}

impl Pcg64 {
    /// `numpy.random.default_rng(seed)`.
    pub fn new(seed: u64) -> Self {
        Self::from_words(&words(seed))
    }

    /// `numpy.random.default_rng([w0, w1, …])` with every entry below 2^32 (at most 4).
    pub fn from_words(entropy: &[u32]) -> Self {
        let s = seed_state(entropy);
        let init_state = (s[0] as u128) << 64 | s[1] as u128;
        let init_seq = (s[2] as u128) << 64 | s[3] as u128;
        let mut rng = Pcg64 {
            state: 0,
            inc: init_seq << 1 | 1,
        };
        rng.advance();
        rng.state = rng.state.wrapping_add(init_state);
        rng.advance();
        rng
    }

    fn advance(&mut self) {
        self.state = self.state.wrapping_mul(MULTIPLIER).wrapping_add(self.inc);
    }

    pub fn next_u64(&mut self) -> u64 {
        self.advance();
        ((self.state >> 64) as u64 ^ self.state as u64).rotate_right((self.state >> 122) as u32)
    }

    /// `Generator.random()`: `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// `Generator.uniform(low, high)`.
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.next_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: `numpy.random.default_rng(seed).bit_generator.random_raw(3)` (NumPy 2.4.6).
    /// Reference: `numpy.random.default_rng([seed, 2631]).bit_generator.random_raw(3)` (NumPy
    /// 2.4.6) and `.random(1)` of the same seed.
    #[test]
    fn word_list_seeds_match_numpy() {
        let want: [(u32, [u64; 3]); 2] = [
            (
                0,
                [
                    5985021375604492032,
                    827602099545189558,
                    11540851292999980514,
                ],
            ),
            (
                5,
                [
                    13117250136611068141,
                    8858818431364753898,
                    3241806796878680980,
                ],
            ),
        ];
        for (seed, raw) in want {
            let mut rng = Pcg64::from_words(&[seed, 2631]);
            let got: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
            assert_eq!(got, raw, "seed {seed}");
        }
        assert_eq!(Pcg64::from_words(&[5, 2631]).next_f64(), 0.711087554757475);
    }

    #[test]
    fn matches_numpy_raw_draws() {
        for (seed, want) in REFERENCE {
            let mut rng = Pcg64::new(seed);
            let got: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
            assert_eq!(got, want, "seed {seed}");
        }
    }

    const REFERENCE: [(u64, [u64; 3]); 4] = [
        (
            0,
            [
                11749869230777074271,
                4976686463289251617,
                755828109848996024,
            ],
        ),
        (
            1,
            [
                9441442522235856127,
                17532960557476522086,
                2659275481604167885,
            ],
        ),
        (
            7,
            [
                11530976094092348043,
                16550673365885938325,
                14308875409591826786,
            ],
        ),
        (
            1099511627779,
            [
                14271435802380633900,
                18370326226487632705,
                8728610338774297736,
            ],
        ),
    ];
}
