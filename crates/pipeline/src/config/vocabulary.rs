//! The names a config may use: robots, context variables and controllers.
//! The built-in vocabulary comes from `sim` and `control`; tests pass their own
//! (synthetic robots and controllers) so that validation needs no simulator.

use control::ControllerKind;
use evaluate::RobotChoice;

/// Loads a robot's MuJoCo model, for what depends on it (whether the
/// control period is a whole number of physics steps, the parameters'
/// search ranges and defaults); None for a robot that MuJoCo does not run.
pub type LoadModel = fn(&RobotChoice) -> Option<Result<sim::Robot, String>>;

/// A context variable and the values it accepts (inclusive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContextVariable {
    pub name: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub max: f64,
}

pub struct Vocabulary {
    /// Built-in robot names (a path to an MJCF file is accepted besides).
    pub robots: Vec<&'static str>,
    /// Context variables the trial backend understands.
    pub contexts: Vec<ContextVariable>,
    pub controllers: Vec<&'static dyn ControllerKind>,
    /// How to load a robot's model, where validation may (the simulator's
    /// vocabulary; None: validation loads no model).
    pub models: Option<LoadModel>,
}

impl From<&sim::ContextVariable> for ContextVariable {
    fn from(v: &sim::ContextVariable) -> Self {
        ContextVariable { name: v.name, unit: v.unit, min: v.min, max: v.max }
    }
}

impl Vocabulary {
    /// What the MuJoCo backend and the registered controllers offer.
    pub fn builtin() -> Self {
        Vocabulary {
            robots: sim::robot_names().to_vec(),
            contexts: sim::context_variables().iter().map(ContextVariable::from).collect(),
            controllers: control::controllers().to_vec(),
            models: Some(load_model),
        }
    }

    pub fn context(&self, name: &str) -> Option<&ContextVariable> {
        self.contexts.iter().find(|variable| variable.name == name)
    }

    pub fn controller(&self, name: &str) -> Option<&'static dyn ControllerKind> {
        self.controllers.iter().copied().find(|kind| kind.name() == name)
    }

    pub fn controller_names(&self) -> Vec<&'static str> {
        self.controllers.iter().map(|kind| kind.name()).collect()
    }
}

fn load_model(robot: &RobotChoice) -> Option<Result<sim::Robot, String>> {
    let loaded = match robot {
        RobotChoice::Builtin(name) => sim::Robot::load(name, None),
        RobotChoice::File { robot, joint_map } => {
            sim::Robot::load(&robot.to_string_lossy(), joint_map.as_deref())
        }
        RobotChoice::External(_) => return None,
    };
    Some(loaded.map_err(|error| error.to_string()))
}
