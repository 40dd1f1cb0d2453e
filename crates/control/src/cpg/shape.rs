//! The two primitive shapes, as antiderivatives in phase.
//!
//! Every thesis primitive has the form `f = A·φ̇·dG/dφ`, so over any interval
//! its integral is exactly `A·(G(φ_end) − G(φ_start))`, however fast the
//! phase moves. The controller integrates the forcing that way instead of
//! sampling `f`, which would miss (or overshoot) a bell narrower than one
//! step.

use std::f64::consts::{PI, TAU};

/// A primitive's shape with its phase shift ψ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// `f = −A·φ̇·sin(φ + ψ)`; `G = cos(φ + ψ)`.
    Sinusoid { shift: f64 },
    /// `f = A·φ̇·u/σ²·exp(−u²/(2σ²))` with `u = wrap(φ + ψ)`;
    /// `G = −exp(−u²/(2σ²))`, a dip of depth 1 at `φ = −ψ`.
    Bell { shift: f64, sigma: f64 },
}

impl Shape {
    /// `G(phase)`, the antiderivative of the unit-amplitude primitive. Both
    /// are 2π-periodic and continuous: the wrapped bell is even in `u`, so it
    /// has the same value on both sides of `u = ±π`.
    pub fn antiderivative(self, phase: f64) -> f64 {
        match self {
            Shape::Sinusoid { shift } => (phase + shift).cos(),
            Shape::Bell { shift, sigma } => {
                let u = wrap(phase + shift);
                -(-u * u / (2.0 * sigma * sigma)).exp()
            }
        }
    }
}

/// `angle` wrapped to (−π, π].
pub fn wrap(angle: f64) -> f64 {
    PI - (PI - angle).rem_euclid(TAU)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The primitives exactly as printed in the thesis, per unit `A·φ̇`.
    fn printed(shape: Shape, phase: f64) -> f64 {
        match shape {
            Shape::Sinusoid { shift } => -(phase + shift).sin(),
            Shape::Bell { shift, sigma } => {
                let u = wrap(phase + shift);
                u / (sigma * sigma) * (-u * u / (2.0 * sigma * sigma)).exp()
            }
        }
    }

    #[test]
    fn wrap_lands_in_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap(-7.0 * TAU + 0.25) - 0.25).abs() < 1e-9);
    }

    #[test]
    fn antiderivatives_differentiate_to_the_printed_primitives() {
        let shapes = [
            Shape::Sinusoid { shift: PI / 2.0 },
            Shape::Bell { shift: 0.0, sigma: 0.3 },
            Shape::Bell { shift: -3.0 * PI / 4.0, sigma: 1.0 },
        ];
        let h = 1e-6;
        for shape in shapes {
            for i in 0..200 {
                let phase = -PI + 0.0313 * f64::from(i) + 0.001;
                let slope =
                    (shape.antiderivative(phase + h) - shape.antiderivative(phase - h)) / (2.0 * h);
                let expected = printed(shape, phase);
                assert!(
                    (slope - expected).abs() < 1e-5 * (1.0 + expected.abs()),
                    "{shape:?} at {phase}"
                );
            }
        }
    }

    #[test]
    fn bell_dips_by_one_at_minus_shift_with_width_sigma() {
        let (shift, sigma) = (PI / 3.0, 0.2);
        let bell = Shape::Bell { shift, sigma };
        assert!((bell.antiderivative(-shift) + 1.0).abs() < 1e-15);
        for side in [-1.0, 1.0] {
            let at_sigma = bell.antiderivative(-shift + side * sigma);
            assert!((at_sigma + (-0.5f64).exp()).abs() < 1e-12);
        }
        // Far from the centre it is flat at zero.
        assert!(bell.antiderivative(-shift + PI).abs() < 1e-50);
    }

    #[test]
    fn wrapped_bell_is_continuous_across_the_seam() {
        // Widest allowed bell, so the tail at u = ±π is as large as it gets.
        for sigma in [1.0, 0.01] {
            let bell = Shape::Bell { shift: 0.0, sigma };
            let before = bell.antiderivative(PI - 1e-9);
            let after = bell.antiderivative(PI + 1e-9);
            assert!((before - after).abs() < 1e-9, "σ = {sigma}: {before} vs {after}");
            // A full turn returns to the same value: the forcing nets zero per cycle.
            assert!((bell.antiderivative(0.7) - bell.antiderivative(0.7 + TAU)).abs() < 1e-12);
        }
    }
}
