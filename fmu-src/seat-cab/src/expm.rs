//! The matrix exponential of the exact discretisations, guarded for matrices that are not finite.

use nalgebra::SMatrix;

/// `e^m`, or a matrix of NaN when `‖m‖` exceeds [`NORM_LIMIT`] or is not finite: nalgebra's
/// scaling and squaring picks its number of squarings from norms of powers of `m` up to the
/// 10th, and when one overflows it never ends (parameters whose products are huge, e.g. from an
/// edited FMU state). The NaN then fails the step with the output named. Used by every exact discretisation (the plant, the MPC, the LQR).
pub trait Expm {
    /// The exponential, guarded.
    fn expm(&self) -> Self;
}

/// The largest `‖m‖` (Frobenius) exponentiated: its 10th power stays finite. A plant step of
/// sane parameters has `‖A h‖` below 10³.
pub const NORM_LIMIT: f64 = 1e30;

macro_rules! guarded_exp {
    ($($n:literal),*) => {$(
        impl Expm for SMatrix<f64, $n, $n> {
            fn expm(&self) -> Self {
                if self.iter().map(|x| x * x).sum::<f64>().sqrt() <= NORM_LIMIT {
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
        for bad in [f64::INFINITY, f64::NAN, 1e300, 1e31] {
            let m = SMatrix::<f64, 3, 3>::from_element(bad);
            assert!(m.expm().iter().all(|x| x.is_nan()), "{bad}");
        }
    }
}
