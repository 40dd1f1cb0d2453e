//! The `ramp` context: the thesis's ramp (5.2.4, Fig. 5.7) as geometry. The
//! robot starts on the flat floor, walks a run-up, then up an incline of the
//! context's angle (degrees) and, past its crest, on along a flat top.
//!
//! The ramp is two boxes added to the world body of the robot's own MJCF
//! (MuJoCo's model-editing API), compiled once per angle: they are floor like
//! the rest of the world body (foot contacts, the `friction` context, contact
//! priority) and copy the floor's contact properties. Sizes scale with the
//! robot, in torso heights h (the torso's height above the soles at the
//! start, 0.327 m on darwin): run-up from the torso to the foot of the
//! incline 1.5 h, incline 100 h long along its surface (33 m on darwin: a
//! 20-s walk would need 1.6 m/s to reach the crest, Froude number 1 on its
//! legs), 100 h wide, 1 h thick. Angle 0 is the flat floor itself: no
//! geometry is added.
//!
//! The thesis does not give its run-up. 1.5 h (0.49 m on darwin) is inferred
//! from its results: at 10–12° its best gaits made 0.015–0.023 m/s (Table
//! 5.17), 0.3–0.47 m in 20 s, and 5.2.6 says the robot did not move past the
//! ramp, so the walk to the foot of the incline was about that long. A gait
//! that stops at the foot of this ramp (its toes there, the torso about
//! 0.05 m behind) has walked 0.44 m: 0.022 m/s.
//!
//! Trials measure on the ramp as the thesis does, in the sagittal plane along
//! the ground ([`Ground`]): forward positions are distances along the ground's
//! profile (the incline's surface counts its length, not its horizontal
//! projection), and the fall height is the torso's height above the ground
//! below it, so that walking up does not hide a fall.

use features::{ContactPoint, Context};
use mujoco_rs::prelude::*;

use crate::SimError;
use crate::robot::{GeomKind, Robot};

/// The context variable.
pub(crate) const NAME: &str = "ramp";

/// Ramp sizes in torso heights (see the module docs).
const RUN_UP: f64 = 1.5;
const LENGTH: f64 = 100.0;
const WIDTH: f64 = 100.0;
const THICKNESS: f64 = 1.0;

/// The ramp's colour (the floor's shade, warmer), so replays show it.
const RGBA: [f32; 4] = [0.5, 0.47, 0.4, 1.0];

/// The ramp angle a context asks for, degrees; `None` for no ramp (absent or 0).
pub(crate) fn angle(context: &Context) -> Option<f64> {
    context.get(NAME).copied().filter(|&degrees| degrees != 0.0)
}

/// A ramp's profile in the sagittal (x, z) plane, world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ramp {
    /// Incline, rad.
    angle: f64,
    /// x of the foot of the incline and of its crest.
    foot: f64,
    crest: f64,
    /// Length of the incline along its surface.
    length: f64,
}

impl Ramp {
    /// The ramp of `degrees` in front of `robot` as it starts, and the ground
    /// level it starts from.
    fn facing(robot: &Robot, degrees: f64) -> (Ramp, f64) {
        let mut data = MjData::new(&robot.model);
        data.qpos_mut().copy_from_slice(&robot.qpos0);
        data.forward();
        let torso = data.xpos()[robot.torso];
        let h = robot.body.torso_height;
        let angle = degrees.to_radians();
        let (foot, length) = (torso[0] + RUN_UP * h, LENGTH * h);
        let ramp = Ramp { angle, foot, crest: foot + length * angle.cos(), length };
        (ramp, robot.standing_height - h)
    }

    /// How far the ground at world `x` is above the run-up.
    fn rise(&self, x: f64) -> f64 {
        (x.clamp(self.foot, self.crest) - self.foot) * self.angle.tan()
    }

    /// The distance along the ground from the foot of the incline to world `x`
    /// (negative before it).
    fn along(&self, x: f64) -> f64 {
        if x <= self.foot {
            x - self.foot
        } else if x <= self.crest {
            (x - self.foot) / self.angle.cos()
        } else {
            self.length + (x - self.crest)
        }
    }

    /// Adds the incline and the flat top to `spec`, at ground level `level`,
    /// with the contact properties of floor geom `floor` of `model`.
    fn add_to(&self, spec: &mut MjSpec, level: f64, model: &MjModel, floor: usize) {
        let h = self.length / LENGTH;
        let (half_length, half_width, half_thickness) =
            (self.length / 2.0, WIDTH * h / 2.0, THICKNESS * h / 2.0);
        let (sin, cos) = self.angle.sin_cos();
        // The incline's top face starts at (foot, level): its centre is half a
        // length up the surface and half a thickness below it. The box is
        // turned by −angle about y, so its x axis rises along the surface.
        let incline_centre = [
            self.foot + half_length * cos + half_thickness * sin,
            0.0,
            level + half_length * sin - half_thickness * cos,
        ];
        let half_turn = -self.angle / 2.0;
        let incline_quat = [half_turn.cos(), 0.0, half_turn.sin(), 0.0];
        let top = level + self.length * sin;
        let top_centre = [self.crest + half_length, 0.0, top - half_thickness];
        for (name, pos, quat) in [
            ("ramp_incline", incline_centre, incline_quat),
            ("ramp_top", top_centre, [1.0, 0.0, 0.0, 0.0]),
        ] {
            spec.world_body_mut()
                .add_geom()
                .with_name(name)
                .with_type(MjtGeomBase::mjGEOM_BOX)
                .with_size([half_length, half_width, half_thickness])
                .with_pos(pos)
                .with_quat(quat)
                .with_rgba(RGBA)
                .with_contype(model.geom_contype()[floor])
                .with_conaffinity(model.geom_conaffinity()[floor])
                .with_condim(model.geom_condim()[floor])
                .with_priority(model.geom_priority()[floor])
                .with_friction(model.geom_friction()[floor])
                .with_solref(model.geom_solref()[floor])
                .with_solimp(model.geom_solimp()[floor])
                .with_solmix(model.geom_solmix()[floor])
                .with_margin(model.geom_margin()[floor])
                .with_gap(model.geom_gap()[floor]);
        }
    }
}

/// The ground a trial measures against: the flat floor or a ramp.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) enum Ground {
    #[default]
    Flat,
    Ramp(Ramp),
}

impl Ground {
    /// World `x` as a forward position along the ground: x itself on the
    /// flat floor and the run-up; up the incline the foot's x plus the
    /// distance walked along its surface.
    pub fn forward(&self, x: f64) -> f64 {
        match self {
            Ground::Flat => x,
            Ground::Ramp(ramp) if x <= ramp.foot => x,
            Ground::Ramp(ramp) => ramp.foot + ramp.along(x),
        }
    }

    /// `points` with forward positions along the ground: themselves on the
    /// flat floor, else mapped into `buffer`.
    pub fn contacts<'a>(
        &self,
        points: &'a [Vec<ContactPoint>; 2],
        buffer: &'a mut [Vec<ContactPoint>; 2],
    ) -> [&'a [ContactPoint]; 2] {
        if *self == Ground::Flat {
            return [&points[0], &points[1]];
        }
        for (mapped, raw) in buffer.iter_mut().zip(points) {
            mapped.clear();
            mapped.extend(raw.iter().map(|p| ContactPoint {
                position: [self.forward(p.position[0]), p.position[1]],
                ..*p
            }));
        }
        [&buffer[0], &buffer[1]]
    }

    /// Whether forward position `forward` (see [`Ground::forward`]) is
    /// where the context's terrain is: past the foot of a ramp's incline,
    /// anywhere on the flat floor. A steady gait counts its periods there
    /// only, so a walk does not end on the run-up.
    pub fn on_incline(&self, forward: f64) -> bool {
        match self {
            Ground::Flat => true,
            Ground::Ramp(ramp) => forward > ramp.foot,
        }
    }

    /// The height of world point `p` above the start's ground level plus
    /// the ground's rise below it: z itself on the flat floor.
    pub fn height(&self, p: [f64; 3]) -> f64 {
        match self {
            Ground::Flat => p[2],
            Ground::Ramp(ramp) => p[2] - ramp.rise(p[0]),
        }
    }
}

/// `robot` with the ramp of `degrees` in front of it.
pub(crate) fn build(robot: &Robot, degrees: f64) -> Result<Robot, SimError> {
    let label = format!("{} (ramp {degrees}°)", robot.name);
    let (ramp, level) = Ramp::facing(robot, degrees);
    let floor = robot
        .geoms
        .iter()
        .position(|&kind| kind == GeomKind::Floor)
        .expect("a loaded robot has a floor");
    let mut spec = robot.source.spec(&label)?;
    ramp.add_to(&mut spec, level, &robot.model, floor);
    let model = spec
        .compile()
        .map_err(|e| SimError::Model { model: label.clone(), message: e.to_string() })?;
    let mut ramped = Robot::bind(robot.name.clone(), model, robot.source.clone())?;
    ramped.ground = Ground::Ramp(ramp);
    Ok(ramped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context;
    use mujoco_rs::mujoco_c::mj_ray;

    fn darwin_on(degrees: f64) -> Robot {
        let darwin = Robot::load("darwin", None).unwrap();
        build(&darwin, degrees).unwrap()
    }

    fn ramp(robot: &Robot) -> Ramp {
        match robot.ground {
            Ground::Ramp(ramp) => ramp,
            Ground::Flat => panic!("no ramp"),
        }
    }

    /// The height of the world's geometry at (x, 0.5), beside the robot, by
    /// a ray cast down.
    fn surface(robot: &Robot, x: f64) -> f64 {
        let mut data = MjData::new(&robot.model);
        data.forward();
        let (start, down) = ([x, 0.5, 100.0], [0.0, 0.0, -1.0]);
        let mut geom = [-1];
        // SAFETY: valid model and data; the buffers hold what MuJoCo writes.
        let distance = unsafe {
            mj_ray(
                robot.model.ffi(),
                data.ffi(),
                &start,
                &down,
                std::ptr::null(),
                true,
                robot.torso as i32,
                geom.as_mut_ptr(),
                std::ptr::null_mut(),
            )
        };
        assert!(distance >= 0.0, "the ray at x = {x} hits nothing");
        start[2] - distance
    }

    #[test]
    fn angle_zero_is_no_ramp() {
        let of = |pairs: &[(&str, f64)]| {
            angle(&pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect())
        };
        assert_eq!(of(&[]), None);
        assert_eq!(of(&[("ramp", 0.0)]), None);
        assert_eq!(of(&[("ramp", 8.0), ("friction", 0.5)]), Some(8.0));
    }

    #[test]
    fn the_surface_is_a_run_up_then_the_incline_then_a_flat_top() {
        let robot = darwin_on(8.0);
        let r = ramp(&robot);
        let h = robot.body.torso_height;
        assert!((r.foot - RUN_UP * h).abs() < 1e-9, "darwin starts at x = 0: {}", r.foot);
        // The level the robot stands on (its resting penetration, 0.3 mm).
        let level = robot.standing_height - h;
        assert!(level.abs() < 1e-3, "{level}");
        let tan = 8f64.to_radians().tan();
        for x in [-0.5, 0.0, r.foot - 0.01] {
            assert!(surface(&robot, x).abs() < 1e-9, "the floor at x = {x}");
        }
        for d in [0.01, 0.1, 1.0, 10.0] {
            let expected = level + d * tan;
            let z = surface(&robot, r.foot + d);
            assert!((z - expected).abs() < 1e-9, "incline at {d} m: {z} vs {expected}");
        }
        let top = level + r.length * 8f64.to_radians().sin();
        assert!((surface(&robot, r.crest + 1.0) - top).abs() < 1e-9);
        assert!((r.crest - r.foot - r.length * 8f64.to_radians().cos()).abs() < 1e-9);
    }

    #[test]
    fn ramp_geoms_are_floor_with_the_floors_contact_properties() {
        let (darwin, robot) = (Robot::load("darwin", None).unwrap(), darwin_on(10.0));
        let floors: Vec<usize> =
            (0..robot.geoms.len()).filter(|&g| robot.geoms[g] == GeomKind::Floor).collect();
        assert_eq!(floors.len(), 3, "the floor plane, the incline and the top");
        let floor = darwin.geoms.iter().position(|&k| k == GeomKind::Floor).unwrap();
        let priority = robot.model.geom_priority()[floors[0]];
        for &g in &floors {
            assert_eq!(robot.model.geom_friction()[g], darwin.model.geom_friction()[floor]);
            assert_eq!(robot.model.geom_solref()[g], darwin.model.geom_solref()[floor]);
            assert_eq!(robot.model.geom_priority()[g], priority, "floors win every contact");
        }
        assert!(priority > *darwin.model.geom_priority().iter().min().unwrap());
        // The friction context reaches the ramp too.
        let mut model = robot.model.clone();
        let friction = [("friction".to_string(), 0.3)].into_iter().collect();
        context::apply(&mut model, &robot.geoms, &friction);
        assert!(floors.iter().all(|&g| model.geom_friction()[g][0] == 0.3));
        // The robot itself is the same: bodies, roles, start.
        assert_eq!(robot.model.ffi().nbody, darwin.model.ffi().nbody);
        assert_eq!(robot.qpos0, darwin.qpos0);
        assert_eq!(robot.standing_height, darwin.standing_height);
    }

    #[test]
    fn forward_positions_unroll_the_incline() {
        let angle = 10f64.to_radians();
        let r = Ramp { angle, foot: 1.0, crest: 1.0 + 5.0 * angle.cos(), length: 5.0 };
        let ground = Ground::Ramp(r);
        assert_eq!(ground.forward(0.3), 0.3, "the run-up is the floor itself");
        assert_eq!(ground.forward(1.0), 1.0);
        // 2 m up the incline's surface.
        let x = 1.0 + 2.0 * angle.cos();
        assert!((ground.forward(x) - 3.0).abs() < 1e-12);
        let z = 0.3 + 2.0 * angle.sin();
        assert!((ground.height([x, 0.0, z]) - 0.3).abs() < 1e-12);
        // Past the crest: the whole incline plus the distance on the top.
        assert!((ground.forward(r.crest + 0.5) - 6.5).abs() < 1e-12);
        let top = 5.0 * angle.sin();
        assert!((ground.height([r.crest + 0.5, 0.0, top + 0.2]) - 0.2).abs() < 1e-12);
        // Continuous at the foot and the crest.
        for edge in [r.foot, r.crest] {
            let gap = ground.forward(edge + 1e-9) - ground.forward(edge - 1e-9);
            assert!(gap > 0.0 && gap < 1e-8, "{edge}: {gap}");
        }
    }

    #[test]
    fn flat_ground_changes_nothing() {
        let ground = Ground::Flat;
        for x in [-3.7, 0.0, 0.1 + 0.2, 1e6] {
            assert_eq!(ground.forward(x).to_bits(), x.to_bits());
        }
        assert_eq!(ground.height([1.0, 2.0, 0.31]).to_bits(), 0.31f64.to_bits());
        let p = ContactPoint { position: [0.4, -0.1], normal: 3.0, tangential: 1.0 };
        let points = [vec![p], vec![]];
        let mut buffer = [Vec::new(), Vec::new()];
        let seen = ground.contacts(&points, &mut buffer);
        assert!(std::ptr::eq(seen[0], points[0].as_slice()), "no copy on the flat floor");
    }
}
