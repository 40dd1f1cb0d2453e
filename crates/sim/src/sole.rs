//! A foot's sole from its collision shapes: where it can touch the floor.
//!
//! Each collision geom of the foot gives the points where it would touch a
//! floor below it: a box its corners, a capsule the bottoms of its two end
//! spheres (a capsule lying along the sole touches along the line between
//! them), a cylinder lying down the bottom line of its side; a sphere, a
//! standing cylinder and other shapes (meshes, ellipsoids) the corners of
//! their bounding box (a sphere counts as the square pad of its diameter).
//! The sole is the convex hull of those within [`SOLE_TOLERANCE`] of the
//! lowest, in the plane of the body axis that points down in the initial
//! pose. Its outline has four corners: the hull itself when it has at most
//! four and is not a rectangle (a triangle repeats a corner: Unitree H1's
//! heel is one capsule on the midline), else the bounding rectangle of all
//! the foot's candidate points (darwin's and icub's four corner spheres,
//! OP3's two crossed boxes): the outline gaitlab has always used there.

use mujoco_rs::prelude::MjtGeomBase;
use mujoco_rs::prelude::*;

use crate::robot::GeomKind;

/// Points this close to the lowest (along the down axis) are on the sole, m.
pub const SOLE_TOLERANCE: f64 = 0.003;

/// A foot's sole, in the foot body's frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sole {
    /// Outline corners at the sole level (a triangle or a segment repeats
    /// its last corner).
    pub outline: [[f64; 3]; 4],
    /// How many of the outline's corners are distinct (the first ones).
    pub corners: usize,
    /// The centre: for a rectangle the mean of its corners, else the area
    /// centroid (midpoint of a segment).
    pub centre: [f64; 3],
    /// Whether the outline is the bounding rectangle.
    pub rectangle: bool,
    /// The body axes spanning the sole plane.
    plane: [usize; 2],
    /// Whether `centre` was moved to where the ankle can hold the weight
    /// ([`Sole::hold_with_ankle`]).
    pub held: bool,
}

impl Sole {
    /// The distinct outline corners: the foot's contact points.
    pub fn corners(&self) -> &[[f64; 3]] {
        &self.outline[..self.corners]
    }

    /// Moves the centre to the area centroid of the part of the sole where
    /// the ankle pitch joint can hold the centre of pressure: within
    /// `reach` = τ_max/(m·g) of its axis (through `anchor` along `axis`, in
    /// the foot body's frame), when that cuts the sole. A pattern generator
    /// aims the ZMP at the centre; on Unitree H1 (ankle ±40 N·m, 51 kg) the
    /// outline's own centroid lies 8.2 cm ahead of the ankle, out of the
    /// ankle's 7.9 cm.
    pub fn hold_with_ankle(&mut self, anchor: [f64; 3], axis: [f64; 3], reach: f64) {
        let [u, v] = self.plane;
        // The axis's direction in the sole plane and its normal there.
        let norm = axis[u].hypot(axis[v]);
        if !(norm > 1e-9 && reach.is_finite()) {
            return;
        }
        let normal = (-axis[v] / norm, axis[u] / norm);
        let polygon: Vec<(f64, f64)> = self.corners().iter().map(|c| (c[u], c[v])).collect();
        let offset = |p: (f64, f64)| (p.0 - anchor[u]) * normal.0 + (p.1 - anchor[v]) * normal.1;
        if polygon.iter().all(|&p| offset(p).abs() <= reach) {
            return;
        }
        let clipped = clip(&clip(&polygon, &|p| reach - offset(p)), &|p| reach + offset(p));
        if clipped.is_empty() {
            return;
        }
        let (a, b) = centroid(&convex_hull(clipped));
        self.centre[u] = a;
        self.centre[v] = b;
        self.held = true;
    }
}

/// The part of a convex polygon where `inside` ≥ 0 (an affine function).
fn clip(polygon: &[(f64, f64)], inside: &dyn Fn((f64, f64)) -> f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let (fa, fb) = (inside(a), inside(b));
        if fa >= 0.0 {
            out.push(a);
        }
        if (fa >= 0.0) != (fb >= 0.0) {
            let t = fa / (fa - fb);
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
    out
}

/// The sole of the foot `side` (body `body`) at the pose of `data`.
pub(crate) fn sole(
    model: &MjModel,
    data: &MjData<&MjModel>,
    geoms: &[GeomKind],
    side: usize,
    body: usize,
) -> Sole {
    let body_pos = data.xpos()[body];
    let body_mat = data.xmat()[body];
    let to_body = |world: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|c| {
            (0..3).map(|r| body_mat[3 * r + c] * (world[r] - body_pos[r])).sum::<f64>()
        })
    };
    let mut points = Vec::new();
    for (g, kind) in geoms.iter().enumerate() {
        if *kind == GeomKind::Foot(side) {
            contact_candidates(model, data, g, &to_body, &mut points);
        }
    }
    // The body axis closest to world −z (row 2 of the rotation, negated).
    let down_axis =
        (0..3).max_by(|&a, &b| body_mat[6 + a].abs().total_cmp(&body_mat[6 + b].abs())).unwrap();
    let down_sign = -body_mat[6 + down_axis].signum();
    let [u, v] = [(down_axis + 1) % 3, (down_axis + 2) % 3];
    let depth = |p: &[f64; 3]| down_sign * p[down_axis];
    let lowest = points.iter().map(depth).fold(f64::NEG_INFINITY, f64::max);
    let level = down_sign * lowest;
    let place = |(a, b): (f64, f64)| {
        let mut corner = [0.0; 3];
        corner[u] = a;
        corner[v] = b;
        corner[down_axis] = level;
        corner
    };
    let extent = |axis: usize| {
        let values = points.iter().map(|p: &[f64; 3]| p[axis]);
        (values.clone().fold(f64::INFINITY, f64::min), values.fold(f64::NEG_INFINITY, f64::max))
    };
    let ((u0, u1), (v0, v1)) = (extent(u), extent(v));
    let rectangle = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)];
    let on_sole = points.iter().filter(|p| depth(p) >= lowest - SOLE_TOLERANCE);
    let hull = convex_hull(on_sole.map(|p| (p[u], p[v])).collect());
    // A hull that is the bounding rectangle (up to rounding) keeps its
    // exact corners, as do hulls of more than four corners.
    let is_rectangle = hull.len() > 4
        || (hull.len() == 4
            && hull.iter().all(|&(a, b)| {
                rectangle.iter().any(|&(x, y)| (a - x).abs() < 1e-9 && (b - y).abs() < 1e-9)
            }));
    if is_rectangle {
        let outline = rectangle.map(place);
        let centre = std::array::from_fn(|k| outline.iter().map(|c| c[k]).sum::<f64>() / 4.0);
        return Sole { outline, corners: 4, centre, rectangle: true, plane: [u, v], held: false };
    }
    let centre = place(centroid(&hull));
    let corners = hull.len();
    let outline = std::array::from_fn(|k| place(hull[k.min(corners - 1)]));
    Sole { outline, corners, centre, rectangle: false, plane: [u, v], held: false }
}

/// The points of geom `g` that can touch a floor below, in the foot body's
/// frame (`to_body` maps world points there).
fn contact_candidates(
    model: &MjModel,
    data: &MjData<&MjModel>,
    g: usize,
    to_body: &dyn Fn([f64; 3]) -> [f64; 3],
    points: &mut Vec<[f64; 3]>,
) {
    let (pos, mat) = (data.geom_xpos()[g], data.geom_xmat()[g]);
    let world = |local: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|r| pos[r] + (0..3).map(|c| mat[3 * r + c] * local[c]).sum::<f64>())
    };
    let size = model.geom_size()[g];
    // The geom's z axis in the world.
    let axis = [mat[2], mat[5], mat[8]];
    let kind = model.geom_type()[g];
    let lying = axis[2].abs() < 0.9;
    match kind {
        MjtGeomBase::mjGEOM_BOX => {
            for corner in 0..8 {
                let local =
                    std::array::from_fn(|i| if corner >> i & 1 == 1 { size[i] } else { -size[i] });
                points.push(to_body(world(local)));
            }
        }
        MjtGeomBase::mjGEOM_CAPSULE => {
            for end in [-1.0, 1.0] {
                let [x, y, z] = world([0.0, 0.0, end * size[1]]);
                points.push(to_body([x, y, z - size[0]]));
            }
        }
        MjtGeomBase::mjGEOM_CYLINDER if lying => {
            // The lowest line of the side: the radius along the part of
            // world down across the axis.
            let across = [axis[0] * axis[2], axis[1] * axis[2], axis[2] * axis[2] - 1.0];
            let norm = across.iter().map(|a| a * a).sum::<f64>().sqrt();
            for end in [-1.0, 1.0] {
                let centre = world([0.0, 0.0, end * size[1]]);
                points
                    .push(to_body(std::array::from_fn(|k| centre[k] + size[0] * across[k] / norm)));
            }
        }
        _ => {
            let aabb = model.geom_aabb()[g];
            for corner in 0..8 {
                let local: [f64; 3] = std::array::from_fn(|i| {
                    aabb[i] + if corner >> i & 1 == 1 { aabb[i + 3] } else { -aabb[i + 3] }
                });
                points.push(to_body(world(local)));
            }
        }
    }
}

/// Andrew's monotone chain, counter-clockwise, collinear points dropped.
fn convex_hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in [false, true] {
        let start = hull.len();
        let ordered: Vec<_> =
            if pass { points.iter().rev().copied().collect() } else { points.clone() };
        for p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 1e-15
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The area centroid of a convex polygon (its midpoint for two points).
fn centroid(hull: &[(f64, f64)]) -> (f64, f64) {
    let n = hull.len();
    let mean = (
        hull.iter().map(|p| p.0).sum::<f64>() / n as f64,
        hull.iter().map(|p| p.1).sum::<f64>() / n as f64,
    );
    if n < 3 {
        return mean;
    }
    let (mut area2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for (i, &a) in hull.iter().enumerate() {
        let b = hull[(i + 1) % n];
        let w = a.0 * b.1 - b.0 * a.1;
        area2 += w;
        cx += (a.0 + b.0) * w;
        cy += (a.1 + b.1) * w;
    }
    if area2.abs() < 1e-18 { mean } else { (cx / (3.0 * area2), cy / (3.0 * area2)) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_moves_to_where_the_ankle_holds_the_weight() {
        // An H1-like triangle: heel point, toe line 0.175 m ahead.
        let outline =
            [[-0.035, 0.0, 0.0], [0.14, -0.03, 0.0], [0.14, 0.03, 0.0], [0.14, 0.03, 0.0]];
        let mut sole = Sole {
            outline,
            corners: 3,
            centre: [0.0817, 0.0, 0.0],
            rectangle: false,
            plane: [0, 1],
            held: false,
        };
        let unchanged = sole.clone();
        sole.hold_with_ankle([0.0; 3], [0.0, 1.0, 0.0], 0.5);
        assert_eq!(sole, unchanged, "an ankle strong enough for the whole sole");
        sole.hold_with_ankle([0.0; 3], [0.0, 1.0, 0.0], 0.079);
        // The triangle cut at x = 0.079: a smaller one, centroid at 2/3 of
        // its length from the heel.
        let expected = -0.035 + 2.0 / 3.0 * (0.079 + 0.035);
        assert!(sole.held && (sole.centre[0] - expected).abs() < 1e-9, "{:?}", sole.centre);
        assert!(sole.centre[1].abs() < 1e-12);
    }

    #[test]
    fn hulls_and_centroids() {
        let square = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)];
        assert_eq!(convex_hull(square).len(), 4);
        let triangle = vec![(0.0, 0.0), (0.0, 0.0), (3.0, 1.0), (3.0, -1.0), (2.0, 0.0)];
        let hull = convex_hull(triangle);
        assert_eq!(hull.len(), 3, "{hull:?}");
        let (x, y) = centroid(&hull);
        assert!((x - 2.0).abs() < 1e-12 && y.abs() < 1e-12, "{x} {y}");
        assert_eq!(centroid(&convex_hull(vec![(0.0, 0.0), (2.0, 0.0)])), (1.0, 0.0));
    }
}
