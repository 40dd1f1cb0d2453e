//! Context variants of a robot: the models that some context variables
//! choose (the manikin's size, the ramp), compiled once per value from the
//! robot's own source and shared by every trial thread.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

use control::Role;
use mujoco_rs::prelude::*;

use crate::SimError;
use crate::joint_map::{JointMap, RoleJoint};
use crate::robot::Robot;

/// The variants compiled so far, by key. Whichever thread compiles a key
/// first, the model is a pure function of the key, so results never depend
/// on it.
pub(crate) struct Variants<K> {
    compiled: Mutex<BTreeMap<K, Arc<Robot>>>,
}

impl<K> Default for Variants<K> {
    fn default() -> Self {
        Variants { compiled: Mutex::new(BTreeMap::new()) }
    }
}

impl<K: Ord + Copy> Variants<K> {
    /// The variant of `key`, built on first use.
    pub fn get(
        &self,
        key: K,
        build: impl FnOnce() -> Result<Robot, SimError>,
    ) -> Result<Arc<Robot>, SimError> {
        if let Some(robot) = self.lock().get(&key) {
            return Ok(robot.clone());
        }
        // Compile outside the lock: other keys need not wait, and a failure
        // leaves the cache as it was.
        let robot = Arc::new(build()?);
        Ok(self.lock().entry(key).or_insert(robot).clone())
    }

    fn lock(&self) -> MutexGuard<'_, BTreeMap<K, Arc<Robot>>> {
        // The map is only ever inserted into, so a poisoned lock still holds
        // consistent entries.
        self.compiled.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// Where a robot's model came from, kept so that its variants can be built
/// from the same MJCF and bound to the same joint map.
#[derive(Debug, Clone)]
pub(crate) struct Source {
    pub mjcf: Mjcf,
    pub map: (JointMap, BTreeMap<Role, RoleJoint>),
    /// The joint map's name in error messages.
    pub map_name: String,
}

#[derive(Debug, Clone)]
pub(crate) enum Mjcf {
    /// MJCF text: a built-in or generated model.
    Text(Cow<'static, str>),
    /// An MJCF file (its includes and assets are found relative to it).
    File(PathBuf),
}

impl Source {
    /// The model, parsed for editing.
    pub fn spec(&self, model: &str) -> Result<MjSpec, SimError> {
        match &self.mjcf {
            Mjcf::Text(text) => MjSpec::from_xml_string(text),
            Mjcf::File(path) => MjSpec::from_xml(path),
        }
        .map_err(|e| SimError::Model { model: model.to_string(), message: e.to_string() })
    }
}
