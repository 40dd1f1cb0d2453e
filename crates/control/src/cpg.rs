//! Controller `cpg`: the central pattern generator of the thesis (Appendix C).
//!
//! **Rhythm.** One phase per leg, `φ̇_i = ω + k·sin(φ_o − φ_i + π)` with
//! `ω = 2π/T` and `k` = [`rhythm::COUPLING`]. This is *not* the printed
//! coupling `k·sin(φ_i − φ_o + π)`, which locks the legs in phase; see
//! [`rhythm`]. Trials start in anti-phase, left at 0 and right at π.
//!
//! **Pattern.** Per joint, `ż = α(O − z) + Σ f` over the primitives driving
//! it, with sinusoids `f = −A·φ̇·sin(φ + ψ)` and bells
//! `f = A·φ̇·u/σ²·exp(−u²/(2σ²))`, `u = wrap(φ + ψ)` in (−π, π]. Integrated,
//! a sinusoid adds `A·cos(φ + ψ)` and a bell a dip of −A at `φ = −ψ`, on top
//! of the offset O (for `α ≪ ω`; a larger α also pulls the primitives' mean
//! back to O and shrinks them). A sign per joint fixes the direction.
//! z starts at the measured joint angles, so the first target is the pose the
//! robot is in; it then moves towards O at rate α.
//!
//! **Phases.** φ = 0 is mid-swing, π/2 heel strike, π mid-stance, 3π/2
//! toe-off. Both legs have the same pattern on their own phase; since the
//! legs are in anti-phase and roll and yaw are mirrored per leg (see
//! [`Role`]), the two legs' rolls and yaws deviate in opposite senses, which
//! is one body motion. Contributions below are for `α ≪ ω`, in the role
//! convention (hip pitch − = thigh forward, knee + = bent, roll + =
//! abduction, yaw + = toes out).
//!
//! | primitive | shape, ψ | joint: sign × amplitude | contribution, and why |
//! |---|---|---|---|
//! | balancing | sinusoid, π | hip roll −A_bal,hip; ankle roll −A_bal,ankle | `A·cos φ`: adducted (−A) at own mid-stance, abducted at mid-swing; with the other leg opposite, the pelvis sways over the stance foot. Ankle roll = hip roll keeps the sole flat when the amplitudes match |
//! | flexion, hip | bell σ_hip, 0 | hip pitch +A_flex,hip; ankle pitch +A_flex,ankle,h | dip −A at mid-swing: thigh forward; the ankle follows the hip |
//! | flexion, knee | bell σ_knee, 0 | knee −A_flex,knee; ankle pitch −A_flex,ankle,k | flipped: bump +A at mid-swing, the knee bends and lifts the foot; the ankle follows the knee. With both ankle amplitudes equal to the hip's and knee's, `ankle = hip + knee` and the sole stays flat |
//! | compass | sinusoid, π/2 | hip pitch +A_comp,hip; ankle pitch +A_comp,ankle | `−A·sin φ`: thigh furthest forward at heel strike, furthest back at toe-off; the ankle follows so the foot stays flat |
//! | knee yielding | sinusoid, −3π/4 | knee +A_yield,knee; ankle pitch +A_yield,ankle | `A·cos(φ − 3π/4)`: knee most bent at 3π/4, just after heel strike, absorbing the load; the ankle follows |
//! | pelvis rotation | sinusoid, π/2 | hip yaw −[`pattern::PELVIS_ROTATION_DEG`] (2°) | `A·sin φ`: toes out at own heel strike while the other leg's toes turn in, i.e. the pelvis turns the stepping side forward, lengthening the step |
//!
//! **Integration.** The control period (8 ms by default) can be long against
//! the pattern: at T = 0.1 s the phase moves 0.5 rad per step and a bell can
//! be 0.01 rad wide, so sampling `f` (Euler) would mostly miss the bell and
//! occasionally kick the joint by far more than A, never to return. Each
//! control step is split into equal substeps of at most [`MAX_SUBSTEP`]. In
//! each, the phases advance by one RK4 step, then every joint relaxes with
//! the forcing taken as the exact change of its antiderivative `Σ A·G(φ)`
//! over the substep (so a full cycle nets zero, however narrow the bell) and
//! the decay `α(O − z)` solved exactly ([`pattern::Pattern::relax`]). The
//! trajectory thus barely depends on the control period.
//!
//! **Feedback.** Controller `cpg_feedback` is this CPG with the optional
//! sensory feedback of [`feedback`] (phase resetting, torso pitch and roll,
//! slope lean): the same 20 parameters, then one gain per term. With every
//! gain 0 it is `cpg`, bit for bit.

mod feedback;
mod pattern;
mod rhythm;
mod shape;
mod table;
#[cfg(test)]
mod tests;

use crate::{Body, Controller, ControllerKind, Observation, ParamSpec, Role};
use feedback::{Feedback, Gains};
use pattern::{LEG_JOINTS, Pattern};
use rhythm::Rhythm;
use std::f64::consts::PI;
use table::{CpgParams, PARAMS, THESIS};

/// Longest internal integration substep, s: short against the fastest
/// allowed cycle (0.1 s), so RK4 on the phases is accurate to rounding and
/// the forcing rate is nearly constant within a substep.
const MAX_SUBSTEP: f64 = 1e-3;

/// The driven roles: both legs, left first, each in [`pattern`] slot order.
/// Arms and head are held by the trial.
const ROLES: [Role; 12] = Role::LEGS;

/// The `cpg` controller kind (the thesis's open loop) and `cpg_feedback`
/// (with the optional feedback).
pub struct CpgKind {
    feedback: bool,
}

impl CpgKind {
    pub const OPEN_LOOP: CpgKind = CpgKind { feedback: false };
    pub const FEEDBACK: CpgKind = CpgKind { feedback: true };
}

impl ControllerKind for CpgKind {
    fn name(&self) -> &'static str {
        if self.feedback { "cpg_feedback" } else { "cpg" }
    }

    fn roles(&self) -> &'static [Role] {
        &ROLES
    }

    fn params(&self) -> &'static [ParamSpec] {
        if self.feedback { &PARAMS } else { &PARAMS[..THESIS] }
    }

    /// The CPG integrates whatever `dt` each step brings, so it does not need
    /// the nominal control period.
    fn build(&self, values: &[f64], _control_period: f64, body: &Body) -> Box<dyn Controller> {
        Box::new(Cpg::with_body(values, [0.0, PI], body))
    }
}

/// A running CPG (one per trial).
#[derive(Debug, Clone)]
pub struct Cpg {
    rhythm: Rhythm,
    pattern: Pattern,
    /// Set by the first step, from the measured pose.
    state: Option<State>,
    /// `None` for the open loop (every gain 0).
    feedback: Option<Feedback>,
}

/// Per leg (0 = left): the joint states z and the drive `Σ A·G(φ)` at the
/// current phase, whose change over a substep is the integrated forcing.
#[derive(Debug, Clone)]
struct State {
    z: [[f64; LEG_JOINTS]; 2],
    drive: [[f64; LEG_JOINTS]; 2],
}

impl Cpg {
    /// A CPG with the legs in anti-phase (left 0, right π), as in trials.
    /// `values` holds one value per parameter of `controller("cpg")` (or of
    /// `cpg_feedback`, with its gains), in table order.
    ///
    /// # Panics
    /// If a value is missing or outside its range.
    pub fn new(values: &[f64]) -> Self {
        Cpg::with_initial_phases(values, [0.0, PI])
    }

    /// A CPG starting at arbitrary leg phases (left, right), rad; panics like
    /// [`Cpg::new`].
    pub fn with_initial_phases(values: &[f64], phases: [f64; 2]) -> Self {
        Cpg::with_body(values, phases, &Body::default())
    }

    /// [`Cpg::with_initial_phases`] for a robot of `body` (the feedback's
    /// touch-down and stance thresholds are fractions of its weight).
    pub fn with_body(values: &[f64], phases: [f64; 2], body: &Body) -> Self {
        assert!(
            values.len() == THESIS || values.len() == PARAMS.len(),
            "the cpg controller takes {THESIS} parameter values ({} with feedback gains), got {}",
            PARAMS.len(),
            values.len()
        );
        let params = CpgParams::from_values(&values[..THESIS]);
        for (spec, &value) in PARAMS.iter().zip(values) {
            let id = spec.id;
            assert!(
                spec.contains(value),
                "cpg parameter `{id}` = {value:?} is outside {}..={}",
                spec.min,
                spec.max
            );
        }
        let gains = match values[THESIS..] {
            [phase_reset, pitch, roll, slope] => Gains { phase_reset, pitch, roll, slope },
            _ => Gains { phase_reset: 0.0, pitch: 0.0, roll: 0.0, slope: 0.0 },
        };
        Cpg {
            rhythm: Rhythm::new(params.period, phases),
            pattern: Pattern::new(&params),
            state: None,
            feedback: (!gains.is_open_loop()).then(|| Feedback::new(gains, params.period, body)),
        }
    }

    /// Current leg phases (left, right) in [0, 2π).
    pub fn phases(&self) -> [f64; 2] {
        self.rhythm.phases()
    }
}

impl Controller for Cpg {
    fn step(&mut self, observation: &Observation, dt: f64, targets: &mut [f64]) {
        assert_eq!(targets.len(), ROLES.len(), "the cpg controller writes one target per leg role");
        assert!(
            dt >= 0.0 && dt.is_finite(),
            "control step dt = {dt} must be finite and not negative"
        );
        let Cpg { rhythm, pattern, state, feedback } = self;
        let state = state.get_or_insert_with(|| {
            let angles = observation.joint_angles;
            assert_eq!(
                angles.len(),
                ROLES.len(),
                "the cpg controller needs one measured angle per leg role"
            );
            State {
                z: [0, 1].map(|leg| std::array::from_fn(|joint| angles[leg * LEG_JOINTS + joint])),
                drive: rhythm.phases().map(|phase| pattern.drive(phase)),
            }
        });
        if let Some(feedback) = feedback {
            let shift = feedback.phase_shift(observation, rhythm.phases());
            if shift != 0.0 {
                // The joint states stay where they are; the pattern goes on
                // from the new phases.
                rhythm.shift(shift);
                state.drive = rhythm.phases().map(|phase| pattern.drive(phase));
            }
        }
        // The relative allowance keeps e.g. 8 ms at 8 substeps despite
        // rounding; dt = 0 gives none.
        let substeps = (dt / MAX_SUBSTEP * (1.0 - 1e-12)).ceil() as usize;
        let h = dt / substeps as f64;
        for _ in 0..substeps {
            rhythm.advance(h);
            for (leg, phase) in rhythm.phases().into_iter().enumerate() {
                let drive = pattern.drive(phase);
                let change = std::array::from_fn(|joint| drive[joint] - state.drive[leg][joint]);
                pattern.relax(&mut state.z[leg], change, h);
                state.drive[leg] = drive;
            }
        }
        for (target, z) in targets.iter_mut().zip(state.z.iter().flatten()) {
            *target = *z;
        }
        if let Some(feedback) = feedback {
            let corrections = feedback.corrections(observation, dt, &state.z);
            for (target, correction) in targets.iter_mut().zip(corrections.iter().flatten()) {
                *target += correction;
            }
        }
    }
}
