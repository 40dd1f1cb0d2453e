//! Test helpers: the default parameters and a controller that holds a pose.

#![allow(dead_code)] // each test file uses a part

use std::sync::{Arc, Mutex};

use control::{Body, Controller, ControllerKind, Observation, ParamSpec, Role};
use features::Context;

/// The repository root.
pub fn repo() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `relative` under `../shared/robots` (the models nobody on the project
/// wrote), if it is there. Absent, a test skips with a message, except
/// under `CI=true` (CI has them), where it fails with the reason.
pub fn shared_robot(relative: &str) -> Option<std::path::PathBuf> {
    let path = repo().join("../shared/robots").join(relative);
    if path.exists() {
        return Some(path);
    }
    let reason = format!(
        "{} is absent (the shared robot models are not beside this checkout)",
        path.display()
    );
    testkit::missing(&reason);
    None
}

pub fn darwin() -> sim::Robot {
    sim::Robot::load("darwin", None).expect("built-in robot loads")
}

pub fn cpg() -> &'static dyn ControllerKind {
    control::controller("cpg").unwrap()
}

/// The shipped default CPG parameters.
pub fn default_params() -> Vec<f64> {
    let text = include_str!("../../../params/cpg-darwin-default.toml");
    let (_, values) = control::parse_param_file(text).unwrap();
    control::resolve_params(cpg().params(), &values).unwrap()
}

pub fn set(params: &mut [f64], id: &str, value: f64) {
    let index = cpg().params().iter().position(|p| p.id == id).unwrap();
    params[index] = value;
}

pub fn context(pairs: &[(&str, f64)]) -> Context {
    pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

/// What a [`Hold`] controller saw at its last step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Seen {
    pub time: f64,
    pub foot_force: [f64; 2],
}

/// Holds the leg joints at their initial angles, the ankles pitched by
/// `lean` radians (to stand upright against tilted gravity); what it saw is
/// shared. `misbehave` makes it fail at t ≥ 1 s, for failure-isolation tests.
pub struct Hold {
    pub seen: Arc<Mutex<Seen>>,
    pub lean: f64,
    pub misbehave: Option<fn()>,
}

const LEGS: [Role; 12] = [
    Role::LHipYaw,
    Role::LHipRoll,
    Role::LHipPitch,
    Role::LKnee,
    Role::LAnklePitch,
    Role::LAnkleRoll,
    Role::RHipYaw,
    Role::RHipRoll,
    Role::RHipPitch,
    Role::RKnee,
    Role::RAnklePitch,
    Role::RAnkleRoll,
];

impl ControllerKind for Hold {
    fn name(&self) -> &'static str {
        "hold"
    }
    fn roles(&self) -> &'static [Role] {
        &LEGS
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[]
    }
    fn build(&self, _: &[f64], _: f64, _: &Body) -> Box<dyn Controller> {
        Box::new(Holding {
            pose: Vec::new(),
            lean: self.lean,
            seen: self.seen.clone(),
            misbehave: self.misbehave,
        })
    }
}

struct Holding {
    pose: Vec<f64>,
    lean: f64,
    seen: Arc<Mutex<Seen>>,
    misbehave: Option<fn()>,
}

impl Controller for Holding {
    fn step(&mut self, observation: &Observation, _dt: f64, targets: &mut [f64]) {
        if self.pose.is_empty() {
            self.pose = observation.joint_angles.to_vec();
            for (role, angle) in LEGS.iter().zip(&mut self.pose) {
                if matches!(role, Role::LAnklePitch | Role::RAnklePitch) {
                    *angle += self.lean;
                }
            }
        }
        if let Some(fail) = self.misbehave.filter(|_| observation.time >= 1.0) {
            fail();
        }
        targets.copy_from_slice(&self.pose);
        *self.seen.lock().unwrap() =
            Seen { time: observation.time, foot_force: observation.foot_force };
    }
}

pub fn hold() -> (Hold, Arc<Mutex<Seen>>) {
    let seen = Arc::new(Mutex::new(Seen::default()));
    (Hold { seen: seen.clone(), lean: 0.0, misbehave: None }, seen)
}
