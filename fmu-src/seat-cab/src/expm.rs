//! The matrix exponential of the exact discretisations, guarded where nalgebra's would not end.

use nalgebra::SMatrix;

/// `e^m`, or a matrix of NaN where nalgebra's would never end: its scaling and squaring takes
/// `⌈log₂(min(max(d₆, d₈), max(d₈, d₁₀)) / θ₁₃)⌉` squarings (`dₖ = ‖mᵏ‖₁^{1/k}`), endless when
/// that minimum overflows (parameters whose products are huge, e.g. from an edited FMU state).
/// Otherwise the result is nalgebra's, bit for bit. The NaN then fails the step with the output
/// named. Used by every exact discretisation (the plant, the MPC, the LQR).
pub trait Expm {
    /// The exponential, guarded.
    fn expm(&self) -> Self;
}

macro_rules! guarded_exp {
    ($($n:literal),*) => {$(
        impl Expm for SMatrix<f64, $n, $n> {
            fn expm(&self) -> Self {
                let m2 = self * self;
                let m4 = m2 * m2;
                let m8 = m4 * m4;
                let finite = |p: &Self| p.iter().all(|x| x.is_finite());
                if finite(self) && finite(&m8) && (finite(&(m4 * m2)) || finite(&(m8 * m2))) {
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
        // A huge entry whose powers stay finite is no hazard.
        m[(0, 1)] = 1e300;
        assert_eq!(m.expm(), SMatrix::<f64, 3, 3>::identity() + m);
        for bad in [f64::INFINITY, f64::NAN, 1e300, 1e40] {
            let m = SMatrix::<f64, 3, 3>::from_element(bad);
            assert!(m.expm().iter().all(|x| x.is_nan()), "{bad}");
        }
    }
}
