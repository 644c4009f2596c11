//! The matrix exponential of the exact discretisations, guarded where nalgebra's would fail.

use nalgebra::SMatrix;

/// Largest 1-norm exponentiated. nalgebra's scaling and squaring forms powers of the matrix up to
/// the 27th (`ell`'s bound on the scaled matrix) and Padé sums of powers up to the 13th; at
/// `‖m‖₁ ≤ 1e11` every one is finite (1e297). Beyond, a power overflows, and nalgebra then
/// squares endlessly (an infinite squaring count) or unwraps the solve of a Padé denominator
/// made singular by NaN (a panic). An exact discretisation `A·h` of the seat is `O(1…10⁴)`.
pub const MAX_NORM: f64 = 1e11;

/// `e^m`, or a matrix of NaN where nalgebra's would fail: `m` not finite or `‖m‖₁ > MAX_NORM`
/// (parameters whose products are huge, e.g. from an edited FMU state). Otherwise the result is
/// nalgebra's, bit for bit. The NaN then fails the step with the output named. Used by every
/// exact discretisation (the plant, the MPC, the LQR).
pub trait Expm {
    /// The exponential, guarded.
    fn expm(&self) -> Self;
}

macro_rules! guarded_exp {
    ($($n:literal),*) => {$(
        impl Expm for SMatrix<f64, $n, $n> {
            fn expm(&self) -> Self {
                let finite = self.iter().all(|x| x.is_finite());
                let norm = self
                    .column_iter()
                    .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
                    .fold(0.0, f64::max);
                if finite && norm <= MAX_NORM {
                    self.exp()
                } else {
                    Self::from_element(f64::NAN)
                }
            }
        }
    )*};
}

guarded_exp!(3, 7, 8, 12);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_matrices_are_exponentiated_and_others_give_nan() {
        let mut m = SMatrix::<f64, 3, 3>::zeros();
        m[(0, 1)] = 1.0; // nilpotent: e^m = I + m
        assert_eq!(m.expm(), SMatrix::<f64, 3, 3>::identity() + m);
        for bad in [f64::INFINITY, f64::NAN, 1e300, 1e40] {
            let m = SMatrix::<f64, 3, 3>::from_element(bad);
            assert!(m.expm().iter().all(|x| x.is_nan()), "{bad}");
        }
        // At the bound nalgebra's result; just beyond it NaN.
        let mut m = SMatrix::<f64, 3, 3>::zeros();
        m[(0, 0)] = -MAX_NORM;
        assert_eq!(m.expm(), m.exp());
        m[(0, 0)] = -MAX_NORM * 1.01;
        assert!(m.expm().iter().all(|x| x.is_nan()));
    }
}
