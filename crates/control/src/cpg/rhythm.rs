//! The rhythm generator: one phase oscillator per leg, coupled to anti-phase.
//!
//! The thesis prints `φ̇_i = ω + k·sin(φ_i − φ_o + π)`. Since
//! `sin(x + π) = −sin x`, that is `ω − k·sin(φ_i − φ_o)`, and the phase
//! difference `δ = φ_l − φ_r` then obeys `δ̇ = −2k·sin δ`: for `k > 0` it
//! locks the legs *in* phase. We use `φ̇_i = ω + k·sin(φ_o − φ_i + π)`, for
//! which `δ̇ = 2k·sin δ`; its only stable state is `δ = π` (anti-phase), which
//! it approaches at rate `2k` once close.

use std::f64::consts::{PI, TAU};

/// Coupling strength k between the legs, 1/s. Fixed, not an open parameter:
/// the trials start exactly in anti-phase, where the coupling term vanishes;
/// it only matters after numerical drift or a deliberate perturbation, and
/// 2/s re-locks within a few seconds from any start.
pub const COUPLING: f64 = 2.0;

/// Two coupled phase oscillators, index 0 = left leg, 1 = right leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Rhythm {
    omega: f64,
    phases: [f64; 2],
}

impl Rhythm {
    /// Oscillators of period `period` seconds starting at `phases` (rad).
    pub fn new(period: f64, phases: [f64; 2]) -> Self {
        Rhythm { omega: TAU / period, phases: phases.map(|phase| phase.rem_euclid(TAU)) }
    }

    /// Current phases in [0, 2π).
    pub fn phases(&self) -> [f64; 2] {
        self.phases
    }

    /// Moves both phases by `shift` rad (a phase reset keeps the legs'
    /// relation).
    pub fn shift(&mut self, shift: f64) {
        self.phases = self.phases.map(|phase| (phase + shift).rem_euclid(TAU));
    }

    /// Advances by `h` seconds with one classic RK4 step. The caller keeps `h`
    /// small (see the controller's substeps), so the phase error is negligible.
    pub fn advance(&mut self, h: f64) {
        let rate = |[left, right]: [f64; 2]| {
            [
                self.omega + COUPLING * (right - left + PI).sin(),
                self.omega + COUPLING * (left - right + PI).sin(),
            ]
        };
        let at = |base: [f64; 2], slope: [f64; 2], scale: f64| {
            [base[0] + scale * slope[0], base[1] + scale * slope[1]]
        };
        let k1 = rate(self.phases);
        let k2 = rate(at(self.phases, k1, h / 2.0));
        let k3 = rate(at(self.phases, k2, h / 2.0));
        let k4 = rate(at(self.phases, k3, h));
        for leg in 0..2 {
            let step = h / 6.0 * (k1[leg] + 2.0 * k2[leg] + 2.0 * k3[leg] + k4[leg]);
            // Kept in [0, 2π) so precision does not degrade over long trials;
            // everything downstream is 2π-periodic.
            self.phases[leg] = (self.phases[leg] + step).rem_euclid(TAU);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::shape::wrap;

    fn run(rhythm: &mut Rhythm, seconds: f64, h: f64) {
        for _ in 0..(seconds / h).round() as usize {
            rhythm.advance(h);
        }
    }

    fn anti_phase_error(rhythm: &Rhythm) -> f64 {
        let [left, right] = rhythm.phases();
        wrap(left - right - PI).abs()
    }

    #[test]
    fn in_phase_is_unstable_and_anti_phase_is_restored() {
        // Starting almost in phase, the legs are pushed apart (the printed
        // coupling would pull them together instead).
        let mut rhythm = Rhythm::new(0.5, [0.01, 0.0]);
        run(&mut rhythm, 0.1, 1e-3);
        let [left, right] = rhythm.phases();
        assert!(wrap(left - right) > 0.01 * (2.0 * COUPLING * 0.1f64).exp() * 0.9);
        // A perturbation from anti-phase decays at about rate 2k.
        let mut rhythm = Rhythm::new(0.5, [0.2, PI]);
        run(&mut rhythm, 1.0, 1e-3);
        let expected = 0.2 * (-2.0 * COUPLING * 1.0f64).exp();
        assert!(
            (anti_phase_error(&rhythm) - expected).abs() < 0.2 * expected,
            "{:?}",
            rhythm.phases()
        );
    }

    #[test]
    fn locked_legs_turn_once_per_period() {
        let mut rhythm = Rhythm::new(0.4, [0.0, PI]);
        run(&mut rhythm, 0.1, 1e-3);
        let [left, right] = rhythm.phases();
        assert!((left - PI / 2.0).abs() < 1e-9, "{left}");
        assert!((right - 3.0 * PI / 2.0).abs() < 1e-9, "{right}");
    }
}
