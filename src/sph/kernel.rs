//! Smoothing kernels in 2D, both with support radius 2h.
//!
//! * Cubic spline (Monaghan & Lattanzio 1985), normalisation 10/(7πh²).
//! * Wendland C2, 7/(4πh²)·(1 − q/2)⁴(2q + 1), which resists particle pairing.
//!
//! The paper's Eq. 1 leaves the kernel open; physics-notes.md gives these forms.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A kernel with its smoothing length baked in.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    pub kind: KernelKind,
    pub h: f64,
    inv_h: f64,
    /// Normalisation divided by h² (value) and by h³ (derivative).
    norm_w: f64,
    norm_dw: f64,
}

impl Kernel {
    pub fn new(kind: KernelKind, h: f64) -> Kernel {
        let sigma = match kind {
            KernelKind::CubicSpline => 10.0 / (7.0 * PI),
            KernelKind::WendlandC2 => 7.0 / (4.0 * PI),
        };
        Kernel { kind, h, inv_h: 1.0 / h, norm_w: sigma / (h * h), norm_dw: sigma / (h * h * h) }
    }

    /// Support radius (2h for both kernels).
    #[inline]
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// W(r).
    #[inline]
    pub fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        self.norm_w
            * match self.kind {
                KernelKind::CubicSpline => {
                    if q < 1.0 {
                        1.0 - 1.5 * q * q + 0.75 * q * q * q
                    } else {
                        let t = 2.0 - q;
                        0.25 * t * t * t
                    }
                }
                KernelKind::WendlandC2 => {
                    let t = 1.0 - 0.5 * q;
                    let t2 = t * t;
                    t2 * t2 * (2.0 * q + 1.0)
                }
            }
    }

    /// (W(r), grad_factor(r)) in one evaluation, bit-identical to the two separate calls
    /// (the hot loops need both at the same distance). r > 0.
    #[inline(always)]
    pub fn w_and_grad_factor(&self, r: f64) -> (f64, f64) {
        let q = r * self.inv_h;
        if q >= 2.0 || r <= 0.0 {
            return (if q >= 2.0 { 0.0 } else { self.w(r) }, 0.0);
        }
        let (w, dwdq_over) = match self.kind {
            KernelKind::CubicSpline => {
                if q < 1.0 {
                    (1.0 - 1.5 * q * q + 0.75 * q * q * q, -3.0 * q + 2.25 * q * q)
                } else {
                    let t = 2.0 - q;
                    (0.25 * t * t * t, -0.75 * t * t)
                }
            }
            KernelKind::WendlandC2 => {
                let t = 1.0 - 0.5 * q;
                let t2 = t * t;
                (t2 * t2 * (2.0 * q + 1.0), -5.0 * q * t * t * t)
            }
        };
        (self.norm_w * w, self.norm_dw * dwdq_over / r)
    }

    /// (1/r)·dW/dr, so that ∇_i W_ij = grad_factor(r)·(x_i − x_j).
    /// Finite at r → 0 for both kernels' forms used here (r > 0 always for neighbours).
    #[inline]
    pub fn grad_factor(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 || r <= 0.0 {
            return 0.0;
        }
        let dwdq_over = match self.kind {
            KernelKind::CubicSpline => {
                if q < 1.0 {
                    -3.0 * q + 2.25 * q * q
                } else {
                    let t = 2.0 - q;
                    -0.75 * t * t
                }
            }
            KernelKind::WendlandC2 => {
                let t = 1.0 - 0.5 * q;
                -5.0 * q * t * t * t
            }
        };
        self.norm_dw * dwdq_over / r
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    CubicSpline,
    WendlandC2,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫W dA = 1 and ∫ r·dW/dr dA = −2 (the 2D moment identity) for both kernels.
    #[test]
    fn kernels_are_normalised() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            let k = Kernel::new(kind, 0.7);
            let n = 20_000;
            let dr = k.support() / n as f64;
            let (mut int_w, mut int_moment) = (0.0, 0.0);
            for i in 0..n {
                let r = (i as f64 + 0.5) * dr;
                int_w += k.w(r) * 2.0 * PI * r * dr;
                int_moment += k.grad_factor(r) * r * r * 2.0 * PI * r * dr;
            }
            assert!((int_w - 1.0).abs() < 1e-6, "{kind:?}: ∫W = {int_w}");
            assert!((int_moment + 2.0).abs() < 1e-5, "{kind:?}: moment {int_moment}");
        }
    }

    /// The combined evaluation is bit-identical to `w` and `grad_factor`.
    #[test]
    fn combined_evaluation_matches() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            let k = Kernel::new(kind, 1.3);
            for i in 0..300 {
                let r = i as f64 * 0.01;
                let (w, f) = k.w_and_grad_factor(r);
                assert_eq!(w.to_bits(), k.w(r).to_bits(), "{kind:?} r={r}");
                assert_eq!(f.to_bits(), k.grad_factor(r).to_bits(), "{kind:?} r={r}");
            }
        }
    }

    /// grad_factor is the derivative of w: a finite-difference check catches a sign or a
    /// missing factor.
    #[test]
    fn gradient_matches_finite_difference() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            let k = Kernel::new(kind, 1.3);
            for &r in &[0.1, 0.5, 1.0, 1.29, 1.31, 2.0, 2.5] {
                let e = 1e-6;
                let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
                let an = k.grad_factor(r) * r;
                assert!((fd - an).abs() < 1e-6 * (1.0 + fd.abs()), "{kind:?} r={r}: {fd} vs {an}");
            }
        }
    }
}
