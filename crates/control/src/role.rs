//! Joint roles and the convention every controller writes targets in.

/// A joint role of a humanoid, independent of any model's naming or axes.
///
/// Convention (the thesis's DARwIn-OP convention, angles in radians; robot
/// frame x forward, y left, z up):
/// - hip pitch negative = thigh forward (flexion); knee positive = bent;
///   the sole is parallel to the floor when `ankle_pitch = hip_pitch + knee`;
/// - hip roll positive = leg away from the midline (abduction), each leg
///   mirrored; the sole stays parallel when `ankle_roll = hip_roll`;
/// - hip yaw positive = toes outward;
/// - shoulder pitch positive = arm forward; shoulder roll positive = arm away
///   from the body; elbow positive = bent; head pan positive = look left;
///   head tilt positive = look down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Role {
    LHipYaw,
    LHipRoll,
    LHipPitch,
    LKnee,
    LAnklePitch,
    LAnkleRoll,
    RHipYaw,
    RHipRoll,
    RHipPitch,
    RKnee,
    RAnklePitch,
    RAnkleRoll,
    LShoulderPitch,
    LShoulderRoll,
    LElbow,
    RShoulderPitch,
    RShoulderRoll,
    RElbow,
    HeadPan,
    HeadTilt,
}

impl Role {
    /// Every role, in declaration order.
    pub const ALL: [Role; 20] = [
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
        Role::LShoulderPitch,
        Role::LShoulderRoll,
        Role::LElbow,
        Role::RShoulderPitch,
        Role::RShoulderRoll,
        Role::RElbow,
        Role::HeadPan,
        Role::HeadTilt,
    ];

    /// The 12 leg roles, left leg then right, hip to ankle: the roles of
    /// controllers that drive the legs only.
    pub const LEGS: [Role; 12] = [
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

    /// The snake_case name used in joint-map files, e.g. `l_ankle_pitch`.
    pub fn name(self) -> &'static str {
        match self {
            Role::LHipYaw => "l_hip_yaw",
            Role::LHipRoll => "l_hip_roll",
            Role::LHipPitch => "l_hip_pitch",
            Role::LKnee => "l_knee",
            Role::LAnklePitch => "l_ankle_pitch",
            Role::LAnkleRoll => "l_ankle_roll",
            Role::RHipYaw => "r_hip_yaw",
            Role::RHipRoll => "r_hip_roll",
            Role::RHipPitch => "r_hip_pitch",
            Role::RKnee => "r_knee",
            Role::RAnklePitch => "r_ankle_pitch",
            Role::RAnkleRoll => "r_ankle_roll",
            Role::LShoulderPitch => "l_shoulder_pitch",
            Role::LShoulderRoll => "l_shoulder_roll",
            Role::LElbow => "l_elbow",
            Role::RShoulderPitch => "r_shoulder_pitch",
            Role::RShoulderRoll => "r_shoulder_roll",
            Role::RElbow => "r_elbow",
            Role::HeadPan => "head_pan",
            Role::HeadTilt => "head_tilt",
        }
    }

    /// The role named `name` in joint-map files.
    pub fn from_name(name: &str) -> Option<Role> {
        Role::ALL.into_iter().find(|role| role.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        for role in Role::ALL {
            assert_eq!(Role::from_name(role.name()), Some(role));
        }
        let mut names: Vec<_> = Role::ALL.iter().map(|r| r.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Role::ALL.len());
        assert_eq!(Role::from_name("l_toe"), None);
    }
}
