//! Contexts θ: named scalars that change the physics of a trial. Most edit
//! a copy of the compiled model, made once per worker and context (see
//! `workspace`); those that change the geometry (`ramp`, the manikin's
//! `height` and `mass`) choose a model compiled once per value (see
//! [`crate::Robot::for_context`]).

use features::Context;
use mujoco_rs::prelude::*;

use crate::SimError;
use crate::robot::GeomKind;

/// A context variable the MuJoCo trial understands.
#[derive(Debug, Clone, Copy)]
pub struct ContextVariable {
    pub name: &'static str,
    pub unit: &'static str,
    /// Allowed values, inclusive.
    pub min: f64,
    pub max: f64,
    pub doc: &'static str,
}

static VARIABLES: [ContextVariable; 6] = [
    ContextVariable {
        name: "friction",
        unit: "1",
        min: 0.001,
        max: 10.0,
        doc: "floor friction coefficient (the floor's wins every contact)",
    },
    ContextVariable {
        name: "slope",
        unit: "degrees",
        min: -45.0,
        max: 45.0,
        doc: "incline as rotated gravity: the robot starts on the incline, perpendicular to it, walking uphill along +x",
    },
    ContextVariable {
        name: "mass_scale",
        unit: "1",
        min: 0.01,
        max: 100.0,
        doc: "factor on every body's mass and inertia",
    },
    ContextVariable {
        name: "height",
        unit: "m",
        min: 0.5,
        max: 2.5,
        doc: "robot manikin only: total height (the model is generated for it)",
    },
    ContextVariable {
        name: "mass",
        unit: "kg",
        min: 5.0,
        max: 300.0,
        doc: "robot manikin only: total mass (the model is generated for it)",
    },
    ContextVariable {
        name: "ramp",
        unit: "degrees",
        min: 0.0,
        max: 45.0,
        doc: "a ramp as geometry (the thesis's): a flat run-up, then an incline of this angle uphill along +x",
    },
];

/// The context variables of MuJoCo trials.
pub fn context_variables() -> &'static [ContextVariable] {
    &VARIABLES
}

/// Names of the context variables.
pub fn context_names() -> Vec<&'static str> {
    VARIABLES.iter().map(|v| v.name).collect()
}

/// Checks every name and value of `context`.
pub fn check_context(context: &Context) -> Result<(), SimError> {
    for (name, &value) in context {
        let variable = VARIABLES.iter().find(|v| v.name == name).ok_or_else(|| {
            SimError::UnknownContext { name: name.clone(), allowed: context_names().join(", ") }
        })?;
        if !(variable.min..=variable.max).contains(&value) {
            let range = format!("{}..={} {}", variable.min, variable.max, variable.unit);
            return Err(SimError::ContextRange { name: name.clone(), value, range });
        }
    }
    if context.contains_key("slope") && context.contains_key(crate::ramp::NAME) {
        return Err(SimError::Contexts(
            "`slope` and `ramp` do not combine: slope rotates gravity, ramp builds an incline; give one"
                .into(),
        ));
    }
    Ok(())
}

/// Applies `context` to a trial's copy of the model. Returns whether
/// inertial constants must be recomputed (`mj_setConst`) once data exists.
pub(crate) fn apply(model: &mut MjModel, geoms: &[GeomKind], context: &Context) -> bool {
    let mut masses_changed = false;
    for (name, &value) in context {
        match name.as_str() {
            "friction" => {
                for (g, kind) in geoms.iter().enumerate() {
                    if *kind == GeomKind::Floor {
                        model.geom_friction_mut()[g][0] = value;
                    }
                }
            }
            "slope" => {
                // Tilting the floor geom at run time is ignored by MuJoCo's
                // collision code; rotating gravity about y is equivalent.
                let g = norm(model.opt().gravity);
                let angle = value.to_radians();
                model.opt_mut().gravity = [-g * angle.sin(), 0.0, -g * angle.cos()];
            }
            "mass_scale" => {
                for b in 1..model.ffi().nbody as usize {
                    model.body_mass_mut()[b] *= value;
                    model.body_inertia_mut()[b].iter_mut().for_each(|i| *i *= value);
                }
                masses_changed = true;
            }
            // They chose the model itself (the manikin's size, the ramp) before this.
            "height" | "mass" | "ramp" => {}
            _ => unreachable!("contexts are checked before trials run"),
        }
    }
    masses_changed
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn context(pairs: &[(&str, f64)]) -> Context {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    #[test]
    fn checks_names_and_ranges() {
        assert!(check_context(&context(&[("slope", 4.0), ("friction", 0.6)])).is_ok());
        let unknown = check_context(&context(&[("gravity", 1.0)])).unwrap_err().to_string();
        assert_eq!(
            unknown,
            "unknown context `gravity`; allowed: friction, slope, mass_scale, height, mass, ramp"
        );
        let both = check_context(&context(&[("slope", 4.0), ("ramp", 4.0)])).unwrap_err();
        assert!(both.to_string().contains("do not combine"), "{both}");
        let downhill = check_context(&context(&[("ramp", -2.0)])).unwrap_err().to_string();
        assert_eq!(downhill, "context ramp = -2 is outside its range 0..=45 degrees");
        let range = check_context(&context(&[("friction", 0.0)])).unwrap_err().to_string();
        assert_eq!(range, "context friction = 0 is outside its range 0.001..=10 1");
        assert!(check_context(&context(&[("slope", f64::NAN)])).is_err());
    }
}
