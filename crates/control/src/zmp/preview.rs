//! ZMP preview control on the cart-table model (Kajita et al. 2003,
//! "Biped walking pattern generation by using preview control of
//! zero-moment point"; gains after Katayama et al. 1985).
//!
//! **Model.** One horizontal axis of the linear inverted pendulum, sampled
//! every `dt` with the CoM jerk held constant in between: state
//! `x = (c, ċ, c̈)`, `x⁺ = A x + B u`, ZMP `p = C x = c − (z_c/g)·c̈`.
//!
//! **Controller.** `u_k = −G_i Σ_{i≤k} (p_i − p_ref,i) − G_x x_k −
//! Σ_{j=1..N} G_p(j) p_ref,k+j`: integral action, state feedback and N
//! preview gains, minimising `Σ Q (p − p_ref)² + R Δu²`. The gains come from
//! the discrete-time Riccati equation of the augmented (error, Δx) system,
//! solved by fixed-point iteration ([`solve_dare`]).
//!
//! **Friction.** [`ComPlanner`] drives both axes and keeps the planned
//! horizontal CoM acceleration within `μ_c·g` (the horizontal force the
//! floor must supply is `m·c̈`): the jerk is cut so that the acceleration at
//! the next sample lies inside that circle. The acceleration is linear
//! between samples, so the bound holds at every instant. The integral action
//! then catches up with the reference once the bound lets go.

use super::GRAVITY;
use super::matrix::{Mat, add, column, dot, flatten, max_abs, mul, scale, sub, transpose};

/// Smallest R/Q used. R = 0 (allowed by the thesis's range, 0–0.00027) is a
/// "cheap control" problem with a singular limit; a floor far below any
/// value that changes the gains keeps the Riccati iteration well posed.
pub(crate) const MIN_R_ON_Q: f64 = 1e-10;

/// Convergence of the Riccati iteration: relative change of P per step.
const DARE_TOLERANCE: f64 = 1e-13;
const DARE_MAX_ITERATIONS: usize = 1_000_000;

/// One axis of the discrete cart-table model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CartTable {
    pub a: Mat<3, 3>,
    pub b: [f64; 3],
    pub c: [f64; 3],
    /// Sampling period, s.
    pub dt: f64,
}

impl CartTable {
    /// The model sampled every `dt` seconds with the CoM at `height` metres.
    pub fn new(dt: f64, height: f64) -> Self {
        assert!(
            dt > 0.0 && height > 0.0,
            "cart-table model needs dt = {dt} s > 0 and CoM height = {height} m > 0"
        );
        CartTable {
            a: [[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]],
            b: [dt * dt * dt / 6.0, dt * dt / 2.0, dt],
            c: [1.0, 0.0, -height / GRAVITY],
            dt,
        }
    }

    /// The state one sample later under a constant `jerk`.
    pub fn step(&self, x: [f64; 3], jerk: f64) -> [f64; 3] {
        std::array::from_fn(|i| dot(&self.a[i], &x) + self.b[i] * jerk)
    }

    /// The ZMP of state `x`.
    pub fn zmp(&self, x: [f64; 3]) -> f64 {
        dot(&self.c, &x)
    }
}

/// Integral, state and preview gains of one axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PreviewGains {
    /// G_i, on the summed ZMP error.
    pub integral: f64,
    /// G_x, on (c, ċ, c̈).
    pub state: [f64; 3],
    /// G_p(j) for j = 1..=N, on the reference j samples ahead.
    pub preview: Vec<f64>,
}

impl PreviewGains {
    /// Gains for `model` with weight ratio `r_on_q` = R/Q (floored at
    /// [`MIN_R_ON_Q`]) and `samples` = N preview samples.
    pub fn new(model: &CartTable, r_on_q: f64, samples: usize) -> Self {
        assert!(r_on_q >= 0.0, "R/Q = {r_on_q} must not be negative");
        let r = r_on_q.max(MIN_R_ON_Q);
        let (a, b, q) = augmented_system(model);
        let p = solve_dare(&a, b, &q, r);

        let b_col = column(b);
        let bt_p = mul(&transpose(&b_col), &p); // 1×4
        let denominator = r + mul(&bt_p, &b_col)[0][0];
        let k = scale(&mul(&bt_p, &a), 1.0 / denominator)[0]; // [G_i, G_x]
        let a_closed = sub(&a, &mul(&b_col, &[k]));
        let a_closed_t = transpose(&a_closed);
        // X_1 = −A_cᵀ P Ĩ with Ĩ = (1, 0, 0, 0); X_j = A_cᵀ X_{j−1};
        // G_p(1) = −G_i, G_p(j) = B̃ᵀ X_{j−1} / (R + B̃ᵀ P B̃).
        let mut x = scale(&mul(&a_closed_t, &column([p[0][0], p[1][0], p[2][0], p[3][0]])), -1.0);
        let mut preview = Vec::with_capacity(samples);
        preview.push(-k[0]);
        for _ in 2..=samples {
            preview.push(dot(&b, &flatten(&x)) / denominator);
            x = mul(&a_closed_t, &x);
        }
        PreviewGains { integral: k[0], state: [k[1], k[2], k[3]], preview }
    }
}

/// The augmented system on (e_k, Δx_k) and its weight (Q = 1 on the ZMP
/// error, nothing on the state increments): `Ã = [[1, CA], [0, A]]`,
/// `B̃ = [CB; B]`.
fn augmented_system(model: &CartTable) -> (Mat<4, 4>, [f64; 4], Mat<4, 4>) {
    let ca: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| model.c[i] * model.a[i][j]).sum());
    let a: Mat<4, 4> = std::array::from_fn(|i| {
        std::array::from_fn(|j| match (i, j) {
            (0, 0) => 1.0,
            (0, j) => ca[j - 1],
            (_, 0) => 0.0,
            (i, j) => model.a[i - 1][j - 1],
        })
    });
    let b = [dot(&model.c, &model.b), model.b[0], model.b[1], model.b[2]];
    let mut q = [[0.0; 4]; 4];
    q[0][0] = 1.0;
    (a, b, q)
}

/// The stabilising solution P of `P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA`
/// (one input, so the inverse is a division), by iterating the Riccati
/// difference equation from P = Q until it stops changing.
pub(crate) fn solve_dare(a: &Mat<4, 4>, b: [f64; 4], q: &Mat<4, 4>, r: f64) -> Mat<4, 4> {
    let (at, b) = (transpose(a), column(b));
    let mut p = *q;
    for _ in 0..DARE_MAX_ITERATIONS {
        let next = riccati_step(a, &at, &b, q, r, &p);
        let change = max_abs(&sub(&next, &p));
        p = next;
        if change <= DARE_TOLERANCE * max_abs(&p) {
            return p;
        }
    }
    panic!("the preview controller's Riccati equation did not converge (R = {r})");
}

/// `Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA`.
fn riccati_step(
    a: &Mat<4, 4>,
    at: &Mat<4, 4>,
    b: &Mat<4, 1>,
    q: &Mat<4, 4>,
    r: f64,
    p: &Mat<4, 4>,
) -> Mat<4, 4> {
    let pa = mul(p, a);
    let bt_pa = mul(&transpose(b), &pa); // 1×4
    let denominator = r + mul(&mul(&transpose(b), p), b)[0][0];
    let correction = scale(&mul(&transpose(&bt_pa), &bt_pa), 1.0 / denominator);
    sub(&add(q, &mul(at, &pa)), &correction)
}

/// The CoM plan in the ground plane: preview control on both axes, with the
/// horizontal acceleration held within the friction bound.
#[derive(Debug, Clone)]
pub(crate) struct ComPlanner {
    model: CartTable,
    gains: PreviewGains,
    /// μ_c·g, m/s².
    max_acceleration: f64,
    /// (c, ċ, c̈) per axis (x, y) at the current sample.
    state: [[f64; 3]; 2],
    error_sum: [f64; 2],
    sample: usize,
    /// Jerk per axis from the current sample to the next.
    jerk: [f64; 2],
}

impl ComPlanner {
    /// A planner at rest at `start` (x, y) at t = 0. `reference(t)` is the
    /// ZMP reference at time t (s); it is read up to the preview horizon.
    pub fn new(
        model: CartTable,
        gains: PreviewGains,
        max_acceleration: f64,
        start: [f64; 2],
        reference: &dyn Fn(f64) -> [f64; 2],
    ) -> Self {
        assert!(
            max_acceleration > 0.0,
            "the CoM acceleration bound {max_acceleration} m/s² must be positive"
        );
        let state = start.map(|c| [c, 0.0, 0.0]);
        let mut planner = ComPlanner {
            model,
            gains,
            max_acceleration,
            state,
            error_sum: [0.0; 2],
            sample: 0,
            jerk: [0.0; 2],
        };
        planner.plan_jerk(reference);
        planner
    }

    /// Moves the plan one sample on.
    pub fn advance(&mut self, reference: &dyn Fn(f64) -> [f64; 2]) {
        for axis in 0..2 {
            self.state[axis] = self.model.step(self.state[axis], self.jerk[axis]);
        }
        self.sample += 1;
        self.plan_jerk(reference);
    }

    /// Time of the current sample, s.
    pub fn time(&self) -> f64 {
        self.sample as f64 * self.model.dt
    }

    /// The sampling period, s.
    pub fn dt(&self) -> f64 {
        self.model.dt
    }

    /// Planned CoM (x, y) at `time`: exact between the current sample and
    /// the next (constant jerk), extrapolated with the same polynomial
    /// elsewhere.
    pub fn position_at(&self, time: f64) -> [f64; 2] {
        let h = time - self.time();
        std::array::from_fn(|axis| {
            let [c, v, a] = self.state[axis];
            c + v * h + a * h * h / 2.0 + self.jerk[axis] * h * h * h / 6.0
        })
    }

    /// Planned CoM position, velocity and acceleration per axis (x, y) at
    /// `time`, from the same polynomial as [`ComPlanner::position_at`].
    pub fn motion_at(&self, time: f64) -> [[f64; 3]; 2] {
        let h = time - self.time();
        std::array::from_fn(|axis| {
            let [c, v, a] = self.state[axis];
            let jerk = self.jerk[axis];
            [
                c + v * h + a * h * h / 2.0 + jerk * h * h * h / 6.0,
                v + a * h + jerk * h * h / 2.0,
                a + jerk * h,
            ]
        })
    }

    /// The preview control law at the current sample, then the friction
    /// bound on the acceleration it leads to.
    fn plan_jerk(&mut self, reference: &dyn Fn(f64) -> [f64; 2]) {
        let dt = self.model.dt;
        let now = reference(self.time());
        let mut preview = [0.0; 2];
        for (j, gain) in self.gains.preview.iter().enumerate() {
            let ahead = reference((self.sample + j + 1) as f64 * dt);
            preview[0] += gain * ahead[0];
            preview[1] += gain * ahead[1];
        }
        for axis in 0..2 {
            let x = self.state[axis];
            self.error_sum[axis] += self.model.zmp(x) - now[axis];
            self.jerk[axis] = -self.gains.integral * self.error_sum[axis]
                - dot(&self.gains.state, &x)
                - preview[axis];
        }
        let next = [0, 1].map(|axis| self.state[axis][2] + self.jerk[axis] * dt);
        let magnitude = next[0].hypot(next[1]);
        if magnitude > self.max_acceleration {
            let factor = self.max_acceleration / magnitude;
            for ((jerk, state), next) in self.jerk.iter_mut().zip(&self.state).zip(next) {
                *jerk = (next * factor - state[2]) / dt;
            }
        }
    }
}

/// What the tests inspect of a plan.
#[cfg(test)]
impl ComPlanner {
    /// Planned CoM (x, y) at the current sample.
    pub(crate) fn position(&self) -> [f64; 2] {
        self.state.map(|x| x[0])
    }

    /// Planned CoM acceleration (x, y) at the current sample, m/s².
    pub(crate) fn acceleration(&self) -> [f64; 2] {
        self.state.map(|x| x[2])
    }

    /// ZMP (x, y) of the plan at the current sample.
    pub(crate) fn zmp(&self) -> [f64; 2] {
        self.state.map(|x| self.model.zmp(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.008;
    const HEIGHT: f64 = 0.45;

    /// A ZMP step of 0.1 m (x) and −0.05 m (y) at t = 2 s.
    fn step_reference(t: f64) -> [f64; 2] {
        if t < 2.0 { [0.0, 0.0] } else { [0.1, -0.05] }
    }

    /// Runs the planner for `duration` s; returns (time, ZMP error) pairs.
    fn track(horizon: f64, r_on_q: f64, max_acceleration: f64, duration: f64) -> Vec<(f64, f64)> {
        let model = CartTable::new(DT, HEIGHT);
        let gains = PreviewGains::new(&model, r_on_q, (horizon / DT).round() as usize);
        let mut planner =
            ComPlanner::new(model, gains, max_acceleration, [0.0, 0.0], &step_reference);
        let mut errors = Vec::new();
        while planner.time() < duration {
            let (zmp, goal) = (planner.zmp(), step_reference(planner.time()));
            errors.push((planner.time(), (zmp[0] - goal[0]).hypot(zmp[1] - goal[1])));
            planner.advance(&step_reference);
        }
        errors
    }

    fn max_error(errors: &[(f64, f64)], from: f64) -> f64 {
        errors.iter().filter(|(t, _)| *t >= from).map(|(_, e)| *e).fold(0.0, f64::max)
    }

    #[test]
    fn the_riccati_solution_satisfies_its_equation() {
        let model = CartTable::new(DT, HEIGHT);
        let gains = PreviewGains::new(&model, 1e-6, 10);
        assert!(gains.integral > 0.0 && gains.preview[0] == -gains.integral);
        let (a, b, q) = augmented_system(&model);
        let p = solve_dare(&a, b, &q, 1e-6);
        let residual =
            max_abs(&sub(&riccati_step(&a, &transpose(&a), &column(b), &q, 1e-6, &p), &p));
        assert!(residual < 1e-9 * max_abs(&p), "residual {residual}");
    }

    #[test]
    fn tracks_a_zmp_step_after_the_preview_settles() {
        let errors = track(1.6, 1e-6, f64::INFINITY, 6.0);
        // Before the step is in view the plan stays still; after it has
        // passed, the ZMP sits on the reference.
        assert!(max_error(&errors, 0.0) < 0.05, "largest error {}", max_error(&errors, 0.0));
        let settled = max_error(&errors, 3.0);
        assert!(settled < 1e-3, "ZMP error {settled} m a second after the step");
        assert!(max_error(&errors, 5.0) < 1e-5, "the integral action removes the offset");
    }

    #[test]
    fn a_longer_horizon_tracks_better() {
        // A step cannot be tracked exactly (it would take infinite jerk), so
        // compare the error over the whole run and half a second after it.
        let rms = |errors: &[(f64, f64)]| {
            (errors.iter().map(|(_, e)| e * e).sum::<f64>() / errors.len() as f64).sqrt()
        };
        let (short, long) =
            (track(0.3, 1e-6, f64::INFINITY, 6.0), track(1.6, 1e-6, f64::INFINITY, 6.0));
        assert!(
            rms(&long) < 0.5 * rms(&short),
            "RMS error: horizon 1.6 s {}, 0.3 s {}",
            rms(&long),
            rms(&short)
        );
        let (short, long) = (max_error(&short, 2.5), max_error(&long, 2.5));
        assert!(
            long < 0.01 * short,
            "0.5 s after the step: horizon 1.6 s {long} m, 0.3 s {short} m"
        );
    }

    #[test]
    fn zero_r_on_q_is_floored_and_still_tracks() {
        let errors = track(1.6, 0.0, f64::INFINITY, 6.0);
        assert!(errors.iter().all(|(_, e)| e.is_finite()));
        assert!(max_error(&errors, 3.0) < 1e-3, "{}", max_error(&errors, 3.0));
        // The largest R of the thesis's range still tracks, more smoothly.
        assert!(max_error(&track(2.0, 0.00027, f64::INFINITY, 8.0), 5.0) < 1e-3);
    }

    #[test]
    fn the_friction_bound_caps_the_planned_acceleration() {
        let peak = |bound: f64| {
            let model = CartTable::new(DT, HEIGHT);
            let gains = PreviewGains::new(&model, 1e-6, 200);
            let mut planner = ComPlanner::new(model, gains, bound, [0.0, 0.0], &step_reference);
            let mut peak: f64 = 0.0;
            // Sample between control instants too: the bound holds everywhere.
            while planner.time() < 6.0 {
                for i in 0..4 {
                    let h = DT * i as f64 / 4.0;
                    let [ax, ay] = std::array::from_fn(|axis| {
                        let [_, _, a] = planner.state[axis];
                        a + planner.jerk[axis] * h
                    });
                    peak = peak.max(ax.hypot(ay));
                }
                planner.advance(&step_reference);
            }
            peak
        };
        let free = peak(f64::INFINITY);
        let bound = 0.3 * free;
        let capped = peak(bound);
        assert!(capped <= bound * (1.0 + 1e-12), "peak {capped} m/s² above the bound {bound}");
        assert!(capped > 0.9 * bound, "the bound was reached: {capped} of {bound}");
    }

    #[test]
    fn position_at_interpolates_between_samples() {
        let model = CartTable::new(DT, HEIGHT);
        let gains = PreviewGains::new(&model, 1e-6, 200);
        let mut planner = ComPlanner::new(model, gains, f64::INFINITY, [0.0, 0.0], &step_reference);
        for _ in 0..200 {
            planner.advance(&step_reference);
        }
        let predicted = planner.position_at(planner.time() + DT);
        planner.advance(&step_reference);
        let reached = planner.position();
        assert!(
            (predicted[0] - reached[0]).abs() < 1e-15 && (predicted[1] - reached[1]).abs() < 1e-15
        );
    }
}
