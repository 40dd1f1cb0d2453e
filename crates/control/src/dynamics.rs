//! The robot's rigid-body dynamics at one control instant, as the simulator
//! measures it, for model-based controllers (see
//! [`Controller::uses_dynamics`](crate::Controller::uses_dynamics)).
//!
//! Plain data in the model's generalized velocity coordinates (`nv` of them;
//! a floating base's 6 come first in MuJoCo models), world frame: the
//! control crate stays free of any physics engine, and the simulator fills
//! one [`Dynamics`] in place every control step.
//!
//! The equation of motion it describes is the one the simulator integrates
//! over its next physics step:
//!
//! `M q̈ + h = Σ_j τ_j e_{dof(j)} + Σ_c J_cᵀ f_c`
//!
//! with τ_j the torque on driven joint j ([`Dynamics::joints`]), f_c the
//! floor's force on contact point c, and every other generalized force
//! (gravity, Coriolis, joint damping and springs, the servos that hold the
//! joints no controller drives) folded into `M` and `h` by the simulator.

/// A frame on the robot: pose, velocity and its Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Origin, world frame, m.
    pub position: [f64; 3],
    /// Orientation: the frame's axes as columns in the world frame,
    /// row-major.
    pub rotation: [[f64; 3]; 3],
    /// Linear velocity of the origin, then angular velocity, world frame.
    pub velocity: [f64; 6],
    /// The 6×nv Jacobian (linear rows, then angular), row-major:
    /// `velocity = J q̇`.
    pub jacobian: Vec<f64>,
    /// `J̇ q̇`: the frame's acceleration when q̈ = 0 (linear, then angular).
    pub bias: [f64; 6],
}

/// A point on the robot: position, velocity and its Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// World frame, m.
    pub position: [f64; 3],
    /// World frame, m/s.
    pub velocity: [f64; 3],
    /// The 3×nv Jacobian, row-major: `velocity = J q̇`.
    pub jacobian: Vec<f64>,
    /// `J̇ q̇`: the point's acceleration when q̈ = 0.
    pub bias: [f64; 3],
}

/// A joint the controller drives (one per role of its kind that the robot
/// has, in the kind's order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenJoint {
    /// Its role's index in [`ControllerKind::roles`](crate::ControllerKind::roles):
    /// where its command goes in the controller's output.
    pub role: usize,
    /// Its index among the `nv` generalized velocities.
    pub dof: usize,
    /// Role angle = `sign` · (model angle − offset); a role torque is
    /// `sign` · the model torque.
    pub sign: f64,
    /// Model angle, rad.
    pub angle: f64,
    /// Model angular velocity, rad/s.
    pub velocity: f64,
    /// Model joint limits, when the joint is limited.
    pub range: Option<[f64; 2]>,
    /// The torques its actuator can apply now, model convention, N·m
    /// (infinite ends where it has no limit).
    pub torque: [f64; 2],
}

/// The dynamics at one instant (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    /// Number of generalized velocities.
    pub nv: usize,
    /// `M`, nv×nv, row-major, symmetric positive definite.
    pub mass_matrix: Vec<f64>,
    /// `h`, nv.
    pub bias: Vec<f64>,
    /// q̇, nv.
    pub velocity: Vec<f64>,
    /// Gravity, world frame, m/s².
    pub gravity: [f64; 3],
    /// Total mass, kg.
    pub mass: f64,
    /// Physics timestep, s.
    pub timestep: f64,
    /// The driven joints: one per role of the controller's kind that the
    /// robot has (an optional role the joint map lacks has none).
    pub joints: Vec<DrivenJoint>,
    /// The torso (the body the trial tracks).
    pub torso: Frame,
    /// Each foot (left, right): the sole centre, oriented as the foot body.
    pub feet: [Frame; 2],
    /// Each foot's contact points with the floor: the corners of its sole
    /// outline (3 or 4, from the collision shapes).
    pub contacts: [Vec<Point>; 2],
    /// The whole-body centre of mass.
    pub com: Point,
    /// The floor's normal force on each foot, N, and where it acts (the
    /// centre of pressure, world x, y; `None` without contact).
    pub foot_pressure: [(f64, Option<[f64; 2]>); 2],
}

impl Dynamics {
    /// A zeroed description of a robot with `nv` velocities, `joints` driven
    /// joints and `contacts` points per foot (the simulator fills it).
    pub fn zeroed(nv: usize, joints: usize, contacts: [usize; 2]) -> Dynamics {
        let frame = || Frame {
            position: [0.0; 3],
            rotation: [[0.0; 3]; 3],
            velocity: [0.0; 6],
            jacobian: vec![0.0; 6 * nv],
            bias: [0.0; 6],
        };
        let point = || Point {
            position: [0.0; 3],
            velocity: [0.0; 3],
            jacobian: vec![0.0; 3 * nv],
            bias: [0.0; 3],
        };
        let joint = DrivenJoint {
            role: 0,
            dof: 0,
            sign: 1.0,
            angle: 0.0,
            velocity: 0.0,
            range: None,
            torque: [f64::NEG_INFINITY, f64::INFINITY],
        };
        Dynamics {
            nv,
            mass_matrix: vec![0.0; nv * nv],
            bias: vec![0.0; nv],
            velocity: vec![0.0; nv],
            gravity: [0.0; 3],
            mass: 0.0,
            timestep: 0.0,
            joints: vec![joint; joints],
            torso: frame(),
            feet: [frame(), frame()],
            contacts: contacts.map(|n| (0..n).map(|_| point()).collect()),
            com: point(),
            foot_pressure: [(0.0, None); 2],
        }
    }
}
