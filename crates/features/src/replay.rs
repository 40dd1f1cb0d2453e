//! What a recorded walk draws: the model's visible geoms, each a fixed
//! shape on a body. `sim` records them (with every body's pose per frame);
//! `report` draws them in the page. Plain data, no engine.

use serde::Serialize;

/// A geom's shape as the replay draws it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplayShape {
    /// Drawn as the page's tiled floor.
    Plane,
    Sphere,
    Capsule,
    Ellipsoid,
    Cylinder,
    /// Boxes, and meshes by their bounding box.
    Box,
}

/// A geom drawn on a body, or fixed in the world when `body` is `None`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayGeom {
    /// Index into the recording's bodies; `None` for the world body (the floor).
    pub body: Option<usize>,
    pub shape: ReplayShape,
    /// MuJoCo's size triple (half-sizes for boxes; radius, half-length).
    pub size: [f64; 3],
    /// Pose in the body's frame: position (m), quaternion (w, x, y, z).
    pub pos: [f64; 3],
    pub quat: [f64; 4],
    /// The material's colour when the geom has one, else the geom's.
    pub rgba: [f32; 4],
}
