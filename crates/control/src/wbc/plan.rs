//! The walk the tasks follow: footsteps, the CoM planned by ZMP preview
//! control, and the swing feet's trajectories — the `zmp` controller's
//! pattern generator, read with velocities and accelerations, in the world
//! frame.

use crate::zmp::footsteps::{Footsteps, Gait, Phase};
use crate::zmp::preview::{CartTable, ComPlanner, PreviewGains};
use crate::zmp::reference::zmp_reference;
use crate::zmp::swing::swing_motion;
use crate::zmp::table::ZmpParams;
use crate::zmp::{GRAVITY, STARTUP};

/// What the plan asks of one foot at some instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Foot {
    /// On the floor, carrying at most `load` (a fraction of the robot's
    /// weight; it falls to 0 as the foot is about to lift).
    Support { load: f64 },
    /// In the air: sole centre position, velocity and acceleration.
    Swing { motion: [[f64; 3]; 3] },
}

/// The share of the weight a foot about to lift may still carry, at its
/// largest (the ZMP reference itself moves linearly off it).
const LIFT_LOAD: f64 = 1.5;

/// A walk from the measured start.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    steps: Footsteps,
    planner: ComPlanner,
    /// The CoM (x, y) at the start: where the ZMP reference starts.
    com_start: [f64; 2],
    /// Height of the floor under the starting soles.
    floor: f64,
    step_height: f64,
    swing_duration: f64,
    /// Seconds since the start.
    time: f64,
}

impl Plan {
    /// A walk with `params` from soles at `feet` (left, right: world x, y,
    /// z) and the CoM at `com` (x, y), the pendulum `height` above the
    /// floor, sampled every `period` seconds.
    pub fn new(
        params: &ZmpParams,
        period: f64,
        feet: [[f64; 3]; 2],
        com: [f64; 2],
        height: f64,
    ) -> Plan {
        let gait = Gait {
            step_length: params.step_length,
            step_width: params.step_width,
            step_duration: params.step_duration,
            single_support: params.step_phase_ratio,
            startup: STARTUP,
        };
        let steps = Footsteps::new(gait, feet.map(|[x, y, _]| [x, y]));
        let model = CartTable::new(period, height);
        let samples = (params.zmp_horizon / period).round().max(1.0) as usize;
        let gains = PreviewGains::new(&model, params.r_on_q, samples);
        let reference = |t: f64| zmp_reference(&steps, com, t);
        let bound = params.controller_friction * GRAVITY;
        let planner = ComPlanner::new(model, gains, bound, com, &reference);
        Plan {
            steps,
            planner,
            com_start: com,
            floor: (feet[0][2] + feet[1][2]) / 2.0,
            step_height: params.step_height,
            swing_duration: params.step_duration * params.step_phase_ratio,
            time: 0.0,
        }
    }

    /// Moves the plan `dt` seconds on (in whole preview samples).
    pub fn advance(&mut self, dt: f64) {
        self.time += dt;
        let (steps, start) = (&self.steps, self.com_start);
        let reference = |t: f64| zmp_reference(steps, start, t);
        while self.planner.time() + self.planner.dt() / 2.0 <= self.time {
            self.planner.advance(&reference);
        }
    }

    /// Planned CoM position, velocity and acceleration per axis (x, y) now.
    pub fn com(&self) -> [[f64; 3]; 2] {
        self.planner.motion_at(self.time)
    }

    /// The planned CoM's displacement (x, y) from its start at `time`.
    pub fn displacement_at(&self, time: f64) -> [f64; 2] {
        let [x, y] = self.planner.position_at(time);
        [x - self.com_start[0], y - self.com_start[1]]
    }

    /// What each foot (left, right) does now.
    pub fn feet(&self) -> [Foot; 2] {
        let full = Foot::Support { load: f64::INFINITY };
        let mut feet = [full; 2];
        match self.steps.phase(self.time) {
            Phase::Startup => {}
            Phase::Double { step, progress } => {
                let load = LIFT_LOAD * (1.0 - progress);
                feet[Footsteps::side(step)] = Foot::Support { load };
            }
            Phase::Single { step, progress } => {
                let (from, to) = (self.steps.footprint(step), self.steps.footprint(step + 2));
                let mut motion =
                    swing_motion(from, to, self.step_height, progress, self.swing_duration);
                motion[0][2] += self.floor;
                feet[Footsteps::side(step)] = Foot::Swing { motion };
            }
        }
        feet
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::footsteps::{LEFT, RIGHT};

    fn params() -> ZmpParams {
        ZmpParams::from_values(&[0.1, 0.1, 0.03, 0.6, 0.8, 1.5, 1e-6, 1.0])
    }

    #[test]
    fn feet_stand_then_alternate_and_land_on_the_next_footprint() {
        let feet = [[0.0, 0.07, 0.01], [0.0, -0.07, 0.01]];
        let mut plan = Plan::new(&params(), 0.008, feet, [0.01, 0.0], 0.45);
        assert!(
            plan.feet().iter().all(|f| matches!(f, Foot::Support { load } if load.is_infinite()))
        );
        // Step 0: double support 1.0–1.12 s, the right foot (F₀) lifting;
        // then it swings to F₂ (one step length ahead).
        plan.advance(1.06);
        match plan.feet()[RIGHT] {
            Foot::Support { load } => assert!((load - 0.75).abs() < 1e-9, "load {load}"),
            other => panic!("{other:?}"),
        }
        plan.advance(0.3);
        let Foot::Swing { motion } = plan.feet()[RIGHT] else { panic!("the right foot swings") };
        assert!(motion[0][2] > 0.01 && motion[1][0] > 0.0, "lifted and moving forward: {motion:?}");
        assert!(matches!(plan.feet()[LEFT], Foot::Support { .. }));
        plan.advance(0.239);
        let Foot::Swing { motion } = plan.feet()[RIGHT] else { panic!("still swinging") };
        assert!((motion[0][0] - 0.1).abs() < 1e-4 && (motion[0][2] - 0.01).abs() < 1e-4);
    }

    #[test]
    fn the_com_moves_towards_the_first_support_foot_before_it_steps() {
        let feet = [[0.0, 0.07, 0.0], [0.0, -0.07, 0.0]];
        let mut plan = Plan::new(&params(), 0.008, feet, [0.0, 0.0], 0.45);
        plan.advance(1.1);
        // The first step is the right foot's, so the weight goes left.
        let [_, y] = plan.com();
        assert!(y[0] > 0.005, "CoM y {y:?}");
        assert_eq!(plan.displacement_at(plan.time)[1], y[0]);
    }
}
