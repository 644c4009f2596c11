//! A dense box-constrained convex QP, `min ½ uᵀHu + cᵀu` s.t. `lo ≤ u ≤ hi`, by projected Newton
//! (Bertsekas 1982): the variables at a bound whose gradient pushes outward are held there, a
//! Newton step on the others (Cholesky of their block of `H`), then a projected Armijo line search.
//! For a strictly convex `H` the active set settles in a few iterations from a warm start; every
//! buffer is allocated at construction, so [`BoxQp::solve`] does not allocate. The solver owns `H`,
//! so the factor of a free block is reused while the free set stays the same (often from one warm
//! started solve to the next).

/// Why a solve did not return a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpFailure {
    /// The iteration cap was reached before the projected gradient vanished.
    IterationCap,
    /// A non-finite number or a non-positive pivot (the reduced Hessian not positive definite).
    Numerical,
    /// A lower bound above its upper bound.
    Infeasible,
}

/// The solver with its workspace for problems of `n` variables.
#[derive(Clone, Debug)]
pub struct BoxQp {
    n: usize,
    /// `H`, column-major `n × n` (its product with a vector runs down the columns: `n` independent
    /// sums, each in the order of a row-by-row dot product, so the same numbers, vectorised).
    h: Vec<f64>,
    /// Column-major `n × n` scratch: the Cholesky factor of the free block of the variables
    /// `factored` (when `factored_valid`).
    chol: Vec<f64>,
    factored: Vec<usize>,
    factored_valid: bool,
    /// `H u` at the iterate and at the line search's trial point.
    hu: Vec<f64>,
    hu_trial: Vec<f64>,
    grad: Vec<f64>,
    step: Vec<f64>,
    trial: Vec<f64>,
    free: Vec<usize>,
    rhs: Vec<f64>,
}

/// Stopping rules.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub max_iterations: usize,
    /// Stop when the projected gradient's largest entry is at most this (in `c`'s units).
    pub tolerance: f64,
}

/// One solve's data besides the Hessian: `c`, the bounds, the stopping rules.
#[derive(Clone, Copy)]
struct Problem<'a> {
    c: &'a [f64],
    lo: &'a [f64],
    hi: &'a [f64],
    settings: Settings,
}

impl BoxQp {
    /// The solver of problems with the Hessian `h` (row-major `n × n`, symmetric positive definite)
    /// of at least one variable.
    pub fn new(n: usize, h: Vec<f64>) -> Self {
        assert!(n > 0, "a QP of no variables");
        assert_eq!(
            h.len(),
            n * n,
            "the Hessian of {n} variables has {} entries",
            n * n
        );
        BoxQp {
            n,
            h: (0..n * n).map(|k| h[(k % n) * n + k / n]).collect(),
            chol: vec![0.0; n * n],
            factored: Vec::with_capacity(n),
            factored_valid: false,
            hu: vec![0.0; n],
            hu_trial: vec![0.0; n],
            grad: vec![0.0; n],
            step: vec![0.0; n],
            trial: vec![0.0; n],
            free: Vec::with_capacity(n),
            rhs: vec![0.0; n],
        }
    }

    /// `hu = H u` into `hu` (`h` column-major), and returns `½ uᵀHu + cᵀu` (the gradient `c + H u`
    /// follows from `hu`, so an accepted trial point's product serves the next iteration). Each
    /// `hu[i]` sums `H[i][j] u[j]` over `j` in order from `−0`, as `Iterator::sum` of row `i` does.
    #[inline(always)]
    fn objective(n: usize, h: &[f64], c: &[f64], u: &[f64], hu: &mut [f64]) -> f64 {
        let hu = &mut hu[..n];
        hu.fill(-0.0);
        for (column, &uj) in h.chunks_exact(n).zip(u) {
            for (s, &hij) in hu.iter_mut().zip(column) {
                *s += hij * uj;
            }
        }
        let mut f = 0.0;
        for i in 0..n {
            f += u[i] * (0.5 * hu[i] + c[i]);
        }
        f
    }

    /// `H`, row-major (what [`BoxQp::new`] was given).
    #[cfg(feature = "qp-bench")]
    pub fn hessian(&self) -> Vec<f64> {
        let n = self.n;
        (0..n * n).map(|k| self.h[(k % n) * n + k / n]).collect()
    }

    /// The diagonal of `H`.
    pub fn diagonal(&self) -> impl Iterator<Item = f64> + '_ {
        self.h.iter().step_by(self.n + 1).copied()
    }

    /// Solves in place from the warm start `u`; returns the iterations used. On failure `u` is
    /// unspecified.
    pub fn solve(
        &mut self,
        c: &[f64],
        lo: &[f64],
        hi: &[f64],
        u: &mut [f64],
        settings: Settings,
    ) -> Result<usize, QpFailure> {
        // Lent to the iteration, which borrows the workspace mutably (taking a Vec allocates nothing).
        let h = std::mem::take(&mut self.h);
        let problem = Problem {
            c,
            lo,
            hi,
            settings,
        };
        #[cfg(target_arch = "x86_64")]
        let result = if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { self.solve_avx2(&h, problem, u) }
        } else {
            self.solve_with(&h, problem, u)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let result = self.solve_with(&h, problem, u);
        self.h = h;
        result
    }

    /// [`BoxQp::solve_with`] compiled for AVX2: wider vectors, the same numbers (no fused
    /// multiply–add, and Rust does not reorder floating-point operations).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn solve_avx2(&mut self, h: &[f64], p: Problem<'_>, u: &mut [f64]) -> Result<usize, QpFailure> {
        self.solve_with(h, p, u)
    }

    #[inline(always)]
    fn solve_with(&mut self, h: &[f64], p: Problem<'_>, u: &mut [f64]) -> Result<usize, QpFailure> {
        let Problem {
            c,
            lo,
            hi,
            settings,
        } = p;
        let n = self.n;
        debug_assert!(c.len() == n && lo.len() == n && hi.len() == n);
        if lo
            .iter()
            .zip(hi)
            .any(|(l, h)| l.partial_cmp(h).is_none_or(|o| o.is_gt()))
        {
            return Err(QpFailure::Infeasible);
        }
        for ((x, l), h) in u.iter_mut().zip(lo).zip(hi) {
            *x = x.clamp(*l, *h);
        }
        let mut f = Self::objective(n, h, c, u, &mut self.hu);
        for iteration in 0..settings.max_iterations {
            for ((g, c), hu) in self.grad.iter_mut().zip(c).zip(&self.hu) {
                *g = c + hu;
            }
            // The projected gradient: zero where a bound blocks the descent direction.
            let width = |i: usize| 1e-12 * (1.0 + lo[i].abs().max(hi[i].abs()));
            let mut largest = 0.0f64;
            self.free.clear();
            for i in 0..n {
                let g = self.grad[i];
                let at_lo = u[i] <= lo[i] + width(i) && g > 0.0;
                let at_hi = u[i] >= hi[i] - width(i) && g < 0.0;
                if !(at_lo || at_hi) {
                    self.free.push(i);
                    largest = largest.max(g.abs());
                }
            }
            if !largest.is_finite() || !f.is_finite() {
                return Err(QpFailure::Numerical);
            }
            if largest <= settings.tolerance {
                return Ok(iteration);
            }
            self.newton_step(h)?;
            // Projected Armijo search along the Newton step.
            let mut alpha = 1.0;
            loop {
                for i in 0..n {
                    self.trial[i] = (u[i] + alpha * self.step[i]).clamp(lo[i], hi[i]);
                }
                let ft = Self::objective(n, h, c, &self.trial, &mut self.hu_trial);
                let decrease: f64 = (0..n).map(|i| self.grad[i] * (u[i] - self.trial[i])).sum();
                if ft <= f - 1e-4 * decrease || alpha < 1e-10 {
                    u.copy_from_slice(&self.trial);
                    std::mem::swap(&mut self.hu, &mut self.hu_trial);
                    f = ft;
                    break;
                }
                alpha *= 0.5;
            }
        }
        Err(QpFailure::IterationCap)
    }

    /// The Cholesky factor `L` of `H_FF` (the free set `free`) into the leading `m × m` of `chol`,
    /// column by column (`L[a][b]` at `chol[b·n + a]`); remembered as the factor of that free set
    /// when it succeeds. Below the diagonal an entry is `(H[a][b] − Σ_{k<b} L[a][k] L[b][k]) /
    /// L[b][b]`, on it the square root of that sum, each sum in ascending `k` as a row-by-row
    /// factorisation forms it; a column's entries are independent sums, computed side by side.
    #[inline(always)]
    fn factor(&mut self, h: &[f64]) -> Result<(), QpFailure> {
        let n = self.n;
        let m = self.free.len();
        self.factored_valid = false;
        for b in 0..m {
            let (done, rest) = self.chol.split_at_mut(b * n);
            let column = &mut rest[b..m];
            let hb = &h[self.free[b] * n..];
            for (s, &fa) in column.iter_mut().zip(&self.free[b..m]) {
                *s = hb[fa];
            }
            for earlier in done.chunks_exact(n) {
                let lbk = earlier[b];
                for (s, &lak) in column.iter_mut().zip(&earlier[b..m]) {
                    *s -= lak * lbk;
                }
            }
            let d = column[0];
            if d.is_nan() || d <= 0.0 {
                return Err(QpFailure::Numerical);
            }
            let d = d.sqrt();
            column[0] = d;
            column[1..].iter_mut().for_each(|s| *s /= d);
        }
        self.factored.clear();
        self.factored.extend_from_slice(&self.free);
        self.factored_valid = true;
        Ok(())
    }

    /// `step` = the Newton step on the free variables (`H_FF d = −g_F`), 0 on the others.
    #[inline(always)]
    fn newton_step(&mut self, h: &[f64]) -> Result<(), QpFailure> {
        let n = self.n;
        let m = self.free.len();
        if !(self.factored_valid && self.factored == self.free) {
            self.factor(h)?;
        }
        // Forward substitution by columns (each entry's sum in ascending k), then backward.
        for (r, &f) in self.rhs.iter_mut().zip(&self.free) {
            *r = -self.grad[f];
        }
        for k in 0..m {
            let column = &self.chol[k * n..k * n + m];
            let x = self.rhs[k] / column[k];
            self.rhs[k] = x;
            for (s, &lak) in self.rhs[k + 1..m].iter_mut().zip(&column[k + 1..]) {
                *s -= lak * x;
            }
        }
        for a in (0..m).rev() {
            let column = &self.chol[a * n..a * n + m];
            let mut s = self.rhs[a];
            for (&lka, &x) in column[a + 1..].iter().zip(&self.rhs[a + 1..m]) {
                s -= lka * x;
            }
            self.rhs[a] = s / column[a];
        }
        self.step.iter_mut().for_each(|d| *d = 0.0);
        for a in 0..m {
            self.step[self.free[a]] = self.rhs[a];
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The exact solution by enumeration of the active sets: every assignment of each variable to
    /// lower bound, upper bound or free, the free ones from the linear system, kept when feasible
    /// and optimal (KKT signs). An independent reference for small problems.
    fn brute_force(n: usize, h: &[f64], c: &[f64], lo: &[f64], hi: &[f64]) -> Vec<f64> {
        let mut best: Option<(f64, Vec<f64>)> = None;
        for code in 0..3usize.pow(n as u32) {
            let mut u = vec![0.0; n];
            let mut free = Vec::new();
            let mut k = code;
            for i in 0..n {
                match k % 3 {
                    0 => u[i] = lo[i],
                    1 => u[i] = hi[i],
                    _ => free.push(i),
                }
                k /= 3;
            }
            // Solve H_FF u_F = −c_F − H_FB u_B by Gaussian elimination.
            let m = free.len();
            let mut a = vec![0.0; m * (m + 1)];
            for (r, &i) in free.iter().enumerate() {
                for (s, &j) in free.iter().enumerate() {
                    a[r * (m + 1) + s] = h[i * n + j];
                }
                let fixed: f64 = (0..n)
                    .filter(|j| !free.contains(j))
                    .map(|j| h[i * n + j] * u[j])
                    .sum();
                a[r * (m + 1) + m] = -c[i] - fixed;
            }
            for p in 0..m {
                let piv = a[p * (m + 1) + p];
                for r in 0..m {
                    if r != p {
                        let f = a[r * (m + 1) + p] / piv;
                        for s in 0..=m {
                            a[r * (m + 1) + s] -= f * a[p * (m + 1) + s];
                        }
                    }
                }
            }
            for (r, &i) in free.iter().enumerate() {
                u[i] = a[r * (m + 1) + m] / a[r * (m + 1) + r];
            }
            if (0..n).any(|i| u[i] < lo[i] - 1e-12 || u[i] > hi[i] + 1e-12) {
                continue;
            }
            let f: f64 = (0..n)
                .map(|i| u[i] * (0.5 * (0..n).map(|j| h[i * n + j] * u[j]).sum::<f64>() + c[i]))
                .sum();
            if best.as_ref().is_none_or(|(b, _)| f < *b) {
                best = Some((f, u));
            }
        }
        best.unwrap().1
    }

    fn random_problem(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let m: Vec<f64> = (0..n * n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] = (0..n).map(|k| m[k * n + i] * m[k * n + j]).sum::<f64>();
            }
            h[i * n + i] += 0.1;
        }
        let c: Vec<f64> = (0..n).map(|_| rng.gen_range(-3.0..3.0)).collect();
        let lo: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..0.0)).collect();
        let hi: Vec<f64> = lo.iter().map(|l| l + rng.gen_range(0.1..2.0)).collect();
        (h, c, lo, hi)
    }

    /// A Hessian not quite symmetric, as one summed in floating point may be (a transposed
    /// product or factor would show), and a linear term.
    fn not_quite_symmetric(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>) {
        let (mut h, c, _, _) = random_problem(rng, n);
        h.iter_mut().for_each(|x| *x += rng.gen_range(-1e-3..1e-3));
        (h, c)
    }

    /// Settings of the tests that compare solutions.
    const TIGHT: Settings = Settings {
        max_iterations: 50,
        tolerance: 1e-10,
    };

    #[test]
    fn the_product_is_each_rows_sum_bit_for_bit() {
        // The column-major product gives what summing each row of `H` does (`Iterator::sum`),
        // signed zeros included, so the MPC's plans are those of the row-by-row product.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for trial in 0..200 {
            let n = 1 + trial % 40;
            let (mut h, c) = not_quite_symmetric(&mut rng, n);
            let mut u: Vec<f64> = (0..n).map(|_| rng.gen_range(-1e3..1e3)).collect();
            if trial % 4 == 0 {
                // Zero products of either sign.
                u.iter_mut().step_by(2).for_each(|x| *x = 0.0);
                h.iter_mut().step_by(3).for_each(|x| *x = -0.0);
            }
            let qp = BoxQp::new(n, h.clone());
            let mut hu = vec![f64::NAN; n];
            let f = BoxQp::objective(n, &qp.h, &c, &u, &mut hu);
            let mut g = 0.0;
            for i in 0..n {
                let row: f64 = (0..n).map(|j| h[i * n + j] * u[j]).sum();
                assert_eq!(hu[i].to_bits(), row.to_bits(), "trial {trial}, row {i}");
                g += u[i] * (0.5 * row + c[i]);
            }
            assert_eq!(f.to_bits(), g.to_bits(), "trial {trial}");
        }
    }

    /// The Newton step on the free set `free` as the row-by-row Cholesky factor and substitutions
    /// computed it (row-major `h`), or `None` at a non-positive pivot: the reference of the
    /// column-oriented factor.
    fn row_by_row_step(n: usize, h: &[f64], free: &[usize], grad: &[f64]) -> Option<Vec<f64>> {
        let m = free.len();
        let mut l = vec![0.0; m * m];
        for a in 0..m {
            for b in 0..=a {
                let mut s = h[free[a] * n + free[b]];
                for k in 0..b {
                    s -= l[a * m + k] * l[b * m + k];
                }
                if a == b {
                    if s.is_nan() || s <= 0.0 {
                        return None;
                    }
                    l[a * m + a] = s.sqrt();
                } else {
                    l[a * m + b] = s / l[b * m + b];
                }
            }
        }
        let mut x = vec![0.0; m];
        for a in 0..m {
            let mut s = -grad[free[a]];
            for k in 0..a {
                s -= l[a * m + k] * x[k];
            }
            x[a] = s / l[a * m + a];
        }
        for a in (0..m).rev() {
            let mut s = x[a];
            for k in a + 1..m {
                s -= l[k * m + a] * x[k];
            }
            x[a] = s / l[a * m + a];
        }
        let mut step = vec![0.0; n];
        for (a, &f) in free.iter().enumerate() {
            step[f] = x[a];
        }
        Some(step)
    }

    #[test]
    fn the_newton_step_is_the_row_by_row_factors_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for trial in 0..300 {
            let n = 1 + trial % 33;
            let (mut h, _) = not_quite_symmetric(&mut rng, n);
            if trial % 10 == 0 {
                // Indefinite: both must refuse it.
                let i = rng.gen_range(0..n);
                h[i * n + i] = -1.0;
            }
            let free: Vec<usize> = (0..n).filter(|_| rng.gen_bool(0.7)).collect();
            let grad: Vec<f64> = (0..n).map(|_| rng.gen_range(-5.0..5.0)).collect();
            let mut qp = BoxQp::new(n, h.clone());
            qp.free = free.clone();
            qp.grad = grad.clone();
            let hc = std::mem::take(&mut qp.h);
            let ours = qp.newton_step(&hc).ok().map(|()| qp.step.clone());
            let reference = row_by_row_step(n, &h, &free, &grad);
            let bits = |v: &Option<Vec<f64>>| {
                v.as_ref()
                    .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
            };
            assert_eq!(
                bits(&ours),
                bits(&reference),
                "trial {trial}, free {free:?}"
            );
        }
    }

    #[test]
    fn the_baseline_build_gives_the_same_bits() {
        // `solve` (AVX2 where the CPU has it) against the body compiled for the baseline target;
        // on a CPU without AVX2 both are the baseline build and only the other tests speak.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for trial in 0..100 {
            let n = 1 + trial % 35;
            let (h, c, lo, hi) = random_problem(&mut rng, n);
            let (mut a, mut b) = (BoxQp::new(n, h.clone()), BoxQp::new(n, h));
            let (mut u, mut w) = (vec![0.0; n], vec![0.0; n]);
            let ra = a.solve(&c, &lo, &hi, &mut u, TIGHT);
            let hb = std::mem::take(&mut b.h);
            let p = Problem {
                c: &c,
                lo: &lo,
                hi: &hi,
                settings: TIGHT,
            };
            let rb = b.solve_with(&hb, p, &mut w);
            assert_eq!(ra, rb, "trial {trial}");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&u), bits(&w), "trial {trial}");
        }
    }

    #[test]
    fn matches_the_enumerated_active_sets() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let settings = TIGHT;
        for trial in 0..300 {
            let n = 1 + trial % 6;
            let (h, c, lo, hi) = random_problem(&mut rng, n);
            let exact = brute_force(n, &h, &c, &lo, &hi);
            let mut qp = BoxQp::new(n, h);
            let mut u = vec![0.0; n];
            qp.solve(&c, &lo, &hi, &mut u, settings)
                .unwrap_or_else(|e| panic!("trial {trial}: {e:?}"));
            for (a, b) in u.iter().zip(&exact) {
                assert!((a - b).abs() < 1e-7, "trial {trial}: {u:?} vs {exact:?}");
            }
        }
    }

    #[test]
    fn failures_are_reported() {
        let settings = Settings {
            max_iterations: 20,
            tolerance: 1e-12,
        };
        let h = vec![1.0, 0.0, 0.0, 1.0];
        let mut qp = BoxQp::new(2, h.clone());
        let mut u = [0.0, 0.0];
        assert_eq!(
            qp.solve(&[1.0, 1.0], &[0.0, 1.0], &[1.0, 0.0], &mut u, settings),
            Err(QpFailure::Infeasible)
        );
        assert_eq!(
            qp.solve(
                &[f64::NAN, 1.0],
                &[-1.0, -1.0],
                &[1.0, 1.0],
                &mut u,
                settings
            ),
            Err(QpFailure::Numerical)
        );
        let mut indefinite = BoxQp::new(2, vec![-1.0, 0.0, 0.0, 1.0]);
        assert_eq!(
            indefinite.solve(&[0.1, 0.1], &[-1.0, -1.0], &[1.0, 1.0], &mut u, settings),
            Err(QpFailure::Numerical)
        );
        let none = Settings {
            max_iterations: 0,
            ..settings
        };
        assert_eq!(
            qp.solve(&[1.0, 1.0], &[-5.0, -5.0], &[5.0, 5.0], &mut u, none),
            Err(QpFailure::IterationCap)
        );
        // After the failures, a solve is as a fresh solver's.
        let (c, lo, hi) = ([0.3, -2.0], [-1.0, -1.0], [1.0, 1.0]);
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        qp.solve(&c, &lo, &hi, &mut a, settings).unwrap();
        BoxQp::new(2, h)
            .solve(&c, &lo, &hi, &mut b, settings)
            .unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn a_reused_factor_gives_a_fresh_solvers_answer_bit_for_bit() {
        // A sequence of warm-started solves on one Hessian, as the MPC makes them: the solver
        // that keeps its factor answers as one built anew for every solve.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let settings = TIGHT;
        let n = 8;
        let (h, mut c, lo, hi) = random_problem(&mut rng, n);
        let mut kept = BoxQp::new(n, h.clone());
        let (mut u, mut w) = (vec![0.0; n], vec![0.0; n]);
        let mut reused = 0;
        for _ in 0..200 {
            for x in &mut c {
                *x += rng.gen_range(-0.3..0.3);
            }
            let before = (kept.factored_valid, kept.factored.clone());
            kept.solve(&c, &lo, &hi, &mut u, settings).unwrap();
            reused += usize::from(before.0 && before.1 == kept.factored);
            BoxQp::new(n, h.clone())
                .solve(&c, &lo, &hi, &mut w, settings)
                .unwrap();
            assert_eq!(u, w);
        }
        assert!(
            reused > 20,
            "the factor was reused in {reused} of 200 solves"
        );
    }
}
