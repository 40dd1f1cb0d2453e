//! Trial workspaces: a copy of a robot's compiled model with one context
//! applied, and the `mjData` that steps it. A trial leases one from its
//! robot's pool and gives it back after, so models are copied and data
//! allocated once per worker and context, not once per trial: on ROBOTIS OP3
//! (meshes) a model is a 77 MB buffer whose copy costs about 80 ms, more than
//! the physics of a 1-s trial.
//!
//! Reuse changes no result: a leased workspace's model is the robot's model
//! with the context applied exactly as a fresh copy would have it, and its
//! data is reset with `mj_resetData`, which is what `mj_makeData` ends with
//! (state, controls, warm start, contacts, sensors, time, warnings, act,
//! mocap and plugin state all cleared). A workspace whose trial ended in a
//! MuJoCo error or a panic is dropped, never reused.

use std::sync::{Mutex, MutexGuard};

use features::Context;
use mujoco_rs::mujoco_c::mj_copyModel;
use mujoco_rs::prelude::*;

use crate::context;
use crate::robot::Robot;

/// A model copy that a trial may edit, with the data that steps it.
pub(crate) type Physics = MjData<Box<MjModel>>;

/// A context's exact identity (its values' bit patterns).
type ContextKey = Vec<(String, u64)>;

fn key_of(context: &Context) -> ContextKey {
    context.iter().map(|(name, value)| (name.clone(), value.to_bits())).collect()
}

struct Workspace {
    context: ContextKey,
    physics: Physics,
}

/// The workspaces of one robot (each manikin size has its own).
///
/// Bound: at most (the most trials ever run at once) × (the most distinct
/// contexts ever run at once) workspaces. That is one per worker when
/// contexts run one after the other, and enough for each worker to find its
/// context's workspace when contexts run side by side, without keeping a
/// 77-MB model copy per context ever seen. When the pool is full, a trial
/// whose context has no idle workspace takes the least recently used one
/// and copies the robot's model into it in place (about 15 ms on OP3, once
/// per worker and context switch: no allocation, and its data fits as is).
#[derive(Default)]
pub(crate) struct Pool {
    state: Mutex<State>,
}

#[derive(Default)]
struct State {
    /// Idle workspaces, least recently used first.
    idle: Vec<Workspace>,
    /// The context of every leased workspace.
    leased: Vec<ContextKey>,
    peak_trials: usize,
    peak_contexts: usize,
}

impl State {
    fn capacity(&self) -> usize {
        self.peak_trials * self.peak_contexts
    }
}

/// A workspace of `robot`'s pool leased for one trial in `context`:
/// [`Lease::prepare`] readies it, and [`Lease::keep`] marks it fit to return
/// to the pool when the lease ends.
pub(crate) struct Lease<'a> {
    robot: &'a Robot,
    context: &'a Context,
    key: ContextKey,
    workspace: Option<Workspace>,
    keep: bool,
}

/// Leases a workspace of `robot` for a trial in `context`: an idle one of
/// the same context if there is one, else (pool full) the least recently
/// used idle one, else none yet (`prepare` makes one).
pub(crate) fn lease<'a>(robot: &'a Robot, context: &'a Context) -> Lease<'a> {
    let key = key_of(context);
    let mut state = robot.workspaces.lock();
    state.leased.push(key.clone());
    state.peak_trials = state.peak_trials.max(state.leased.len());
    let mut contexts: Vec<&ContextKey> = state.leased.iter().collect();
    contexts.sort();
    contexts.dedup();
    state.peak_contexts = state.peak_contexts.max(contexts.len());
    let workspace = match state.idle.iter().rposition(|w| w.context == key) {
        Some(i) => Some(state.idle.remove(i)),
        None if state.idle.len() + state.leased.len() > state.capacity() => {
            (!state.idle.is_empty()).then(|| state.idle.remove(0))
        }
        None => None,
    };
    drop(state);
    Lease { robot, context, key, workspace, keep: false }
}

impl Pool {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A poisoned lock (a panic while holding it) leaves lists that are
        // still consistent: every change to them is a single push or remove.
        self.state.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl Lease<'_> {
    /// The workspace with the robot's model under the context and data
    /// freshly reset (`qpos` = the model's `qpos0`, everything else
    /// cleared). May raise a MuJoCo error: call it inside the trial's error
    /// catcher.
    pub fn prepare(&mut self) -> &mut Physics {
        let (robot, context) = (self.robot, self.context);
        let workspace = match self.workspace.take() {
            Some(workspace) if workspace.context == self.key => workspace,
            Some(mut stale) => {
                // SAFETY: both models are copies of `robot.model` (same
                // sizes), so the copy only overwrites the buffer and the
                // data stays valid for it.
                unsafe { mj_copyModel(stale.physics.model_mut().ffi_mut(), robot.model.ffi()) };
                apply(&mut stale.physics, robot, context);
                Workspace { context: self.key.clone(), physics: stale.physics }
            }
            None => {
                let mut physics = MjData::new(Box::new(robot.model.clone()));
                apply(&mut physics, robot, context);
                Workspace { context: self.key.clone(), physics }
            }
        };
        let physics = &mut self.workspace.insert(workspace).physics;
        physics.reset();
        physics
    }

    /// Returns the workspace to the pool when the lease ends: call it only
    /// when the trial ended normally (a fall or an explosion MuJoCo caught is
    /// normal; a MuJoCo error or a panic is not).
    pub fn keep(&mut self) {
        self.keep = true;
    }
}

impl Drop for Lease<'_> {
    fn drop(&mut self) {
        let mut state = self.robot.workspaces.lock();
        if let Some(i) = state.leased.iter().position(|k| *k == self.key) {
            state.leased.swap_remove(i);
        }
        if let Some(workspace) = self.workspace.take().filter(|_| self.keep) {
            state.idle.push(workspace);
        }
    }
}

/// Applies `context` to a copy of the robot's model; inertial constants
/// (e.g. the solver's body weights) follow changed masses, computed from
/// freshly reset data.
fn apply(physics: &mut Physics, robot: &Robot, context: &Context) {
    // SAFETY: the context edits values only, never sizes or addresses.
    let model = unsafe { physics.model_mut() };
    if context::apply(model, &robot.geoms, context) {
        physics.reset();
        physics.set_const();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{TrialSettings, run_trial};

    fn context(pairs: &[(&str, f64)]) -> Context {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    /// What a workspace holds that a trial could see: the model's buffer and
    /// options, the data's buffer (state, controls, warm start, sensors,
    /// act, mocap, plugin state, …) and its header (time, sizes, stack,
    /// warnings, solver statistics). Not the arena, which MuJoCo writes
    /// before reading at every step.
    fn snapshot(physics: &Physics) -> (Vec<u8>, Vec<u8>, String) {
        let (m, d) = (physics.model().ffi(), physics.ffi());
        // SAFETY: each buffer holds `nbuffer` initialized bytes.
        let bytes = |buffer: *mut std::ffi::c_void, n| unsafe {
            std::slice::from_raw_parts(buffer as *const u8, n as usize).to_vec()
        };
        let header = format!(
            "{:?}",
            (
                (&m.opt, &m.stat),
                (d.time, d.energy, d.ncon, d.ne, d.nf, d.nl, d.nefc, d.nJ, d.nA, d.nisland),
                (d.pstack, d.pbase, d.parena, d.maxuse_stack, d.maxuse_arena, d.maxuse_con),
                d.warning.each_ref().map(|w| (w.number, w.lastinfo)),
                (d.solver_niter, d.solver_nnz, d.solver_fwdinv),
            )
        );
        (bytes(m.buffer, m.nbuffer), bytes(d.buffer, d.nbuffer), header)
    }

    /// A workspace of a robot just loaded.
    fn fresh(context: &Context) -> (Vec<u8>, Vec<u8>, String) {
        let robot = Robot::load("darwin", None).unwrap();
        snapshot(lease(&robot, context).prepare())
    }

    #[test]
    fn a_reused_workspace_is_a_fresh_one() {
        let robot = Robot::load("darwin", None).unwrap();
        let kind = control::controller("cpg").unwrap();
        // Mid-range parameters: darwin falls and lies on the floor.
        let params: Vec<f64> = kind.params().iter().map(|p| (p.min + p.max) / 2.0).collect();
        let settings = TrialSettings { duration: 3.0, ..TrialSettings::default() };
        let heavy = context(&[("mass_scale", 1.3)]);
        let ramp = context(&[("friction", 0.5), ("slope", 3.0)]);
        for (before, next) in [(&heavy, &ramp), (&ramp, &ramp), (&ramp, &heavy), (&heavy, &heavy)] {
            let outcome = run_trial(&robot, kind, &params, before, &settings);
            assert!(outcome.fall_time.is_some(), "the trial before falls: {outcome:?}");
            let mut leased = lease(&robot, next);
            let reused = snapshot(leased.prepare());
            let expected = fresh(next);
            assert!(reused.0 == expected.0, "model after {before:?} → {next:?}");
            assert!(reused.1 == expected.1, "data after {before:?} → {next:?}");
            assert_eq!(reused.2, expected.2, "after {before:?} → {next:?}");
            leased.keep();
        }
        assert_eq!(robot.workspaces.lock().idle.len(), 1, "one thread, one workspace");
    }

    #[test]
    fn the_pool_holds_one_workspace_per_concurrent_trial_and_context() {
        let robot = Robot::load("darwin", None).unwrap();
        let [a, b, c, d] = [0.2, 0.4, 0.6, 0.8].map(|mu| context(&[("friction", mu)]));
        let idle = || robot.workspaces.lock().idle.len();
        let run = |leases: &mut [Lease]| {
            for lease in leases.iter_mut() {
                lease.prepare();
                lease.keep();
            }
        };
        run(&mut [lease(&robot, &a), lease(&robot, &a)]);
        assert_eq!(idle(), 2, "two trials at once: two workspaces");
        run(&mut [lease(&robot, &b)]);
        assert_eq!(idle(), 2, "a new context reuses the least recently used one");
        run(&mut [lease(&robot, &b)]);
        run(&mut [lease(&robot, &a)]);
        assert_eq!(idle(), 2, "each context finds its own");
        run(&mut [lease(&robot, &c), lease(&robot, &d)]);
        assert_eq!(idle(), 3, "two contexts at once: room for two per context");
        // A trial that failed gives nothing back.
        lease(&robot, &a).prepare();
        assert_eq!(idle(), 2);
    }
}
