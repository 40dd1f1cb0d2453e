//! The weighted QP of one control step, assembled densely (it has a few
//! dozen variables) and solved by Clarabel, an interior-point conic solver:
//!
//! `min ½ Σ w_i² ‖E_i x − f_i‖²  s.t.  G x ≤ h,  x_c ∈ SOC`
//!
//! in Clarabel's form `min ½ xᵀPx + qᵀx  s.t.  A x + s = b, s ∈ K`, with K
//! the nonnegative cone (inequalities) and one three-dimensional
//! second-order cone per friction cone.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Rows of a constraint block, dense over all variables.
#[derive(Debug, Clone, Default)]
struct Rows {
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Rows {
    fn len(&self) -> usize {
        self.b.len()
    }
}

/// One QP under construction.
#[derive(Debug, Clone)]
pub(crate) struct Qp {
    n: usize,
    /// ½xᵀPx: dense, symmetric.
    p: Vec<f64>,
    q: Vec<f64>,
    inequalities: Rows,
    /// Three rows per cone: s = b − A x ∈ {s₀ ≥ ‖(s₁, s₂)‖}.
    cones: Rows,
}

/// A solution and what it cost.
#[derive(Debug, Clone)]
pub(crate) struct Solved {
    pub x: Vec<f64>,
    pub iterations: u32,
}

impl Qp {
    /// An empty problem over `n` variables.
    pub fn new(n: usize) -> Qp {
        Qp {
            n,
            p: vec![0.0; n * n],
            q: vec![0.0; n],
            inequalities: Rows::default(),
            cones: Rows::default(),
        }
    }

    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.n
    }

    /// Number of constraint rows (cones count three each).
    pub fn constraints(&self) -> usize {
        self.inequalities.len() + self.cones.len()
    }

    /// Adds `weight² · ‖E x − target‖²` for the k×n matrix `e` (row-major).
    pub fn task(&mut self, weight: f64, e: &[f64], target: &[f64]) {
        let (rows, n) = (target.len(), self.n);
        assert_eq!(e.len(), rows * n, "a task's rows span every variable");
        let w2 = weight * weight;
        if w2 == 0.0 {
            return;
        }
        for r in 0..rows {
            let row = &e[r * n..(r + 1) * n];
            for (i, &ei) in row.iter().enumerate() {
                if ei == 0.0 {
                    continue;
                }
                self.q[i] -= w2 * ei * target[r];
                for (p, &ej) in self.p[i * n..(i + 1) * n].iter_mut().zip(row) {
                    *p += w2 * ei * ej;
                }
            }
        }
    }

    /// Adds `weight² · ‖x‖²`.
    pub fn regularize(&mut self, weight: f64) {
        for i in 0..self.n {
            self.p[i * self.n + i] += weight * weight;
        }
    }

    /// `row · x ≤ h` (row over all variables); an infinite `h` adds
    /// nothing.
    pub fn inequality(&mut self, row: &[f64], h: f64) {
        if h.is_finite() {
            push(&mut self.inequalities, self.n, row, h);
        }
    }

    /// `x_i ≤ bound` (+1) or `x_i ≥ bound` (−1 as `direction`); infinite
    /// bounds add nothing.
    pub fn bound(&mut self, i: usize, direction: f64, bound: f64) {
        let mut row = vec![0.0; self.n];
        row[i] = direction;
        self.inequality(&row, direction * bound);
    }

    /// `‖(x_{i}, x_{i+1})‖ ≤ mu · x_{i+2}`: a friction cone on a force
    /// (x, y, z) whose normal is z.
    pub fn friction_cone(&mut self, i: usize, mu: f64) {
        for (k, coefficient) in [(2, -mu), (0, -1.0), (1, -1.0)] {
            let mut row = vec![0.0; self.n];
            row[i + k] = coefficient;
            push(&mut self.cones, self.n, &row, 0.0);
        }
    }

    /// Solves; `None` unless Clarabel reports a solution (full or reduced
    /// accuracy).
    pub fn solve(&self) -> Option<Solved> {
        let p = upper_triangle(&self.p, self.n);
        let blocks = [&self.inequalities, &self.cones];
        let m = self.constraints();
        let a = stacked(&blocks, m, self.n);
        let b: Vec<f64> = blocks.iter().flat_map(|rows| rows.b.iter().copied()).collect();
        let mut cones = Vec::new();
        if self.inequalities.len() > 0 {
            cones.push(SupportedConeT::NonnegativeConeT(self.inequalities.len()));
        }
        cones.extend((0..self.cones.len() / 3).map(|_| SupportedConeT::SecondOrderConeT(3)));
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings()).ok()?;
        solver.solve();
        let solution = &solver.solution;
        matches!(solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            .then(|| Solved { x: solution.x.clone(), iterations: solution.iterations })
    }
}

/// Quiet, and bounded by iterations only (a time limit would make results
/// depend on the machine's load). Tolerances of 1e-6 are far below what
/// the tasks can tell apart; without equilibration, presolve and with 3
/// refinement steps at most, a solve costs about 40% less on icub's QPs.
fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(100)
        .tol_gap_abs(1e-6)
        .tol_gap_rel(1e-6)
        .tol_feas(1e-6)
        .equilibrate_enable(false)
        .presolve_enable(false)
        .iterative_refinement_max_iter(3)
        .build()
        .expect("valid Clarabel settings")
}

fn push(rows: &mut Rows, n: usize, row: &[f64], b: f64) {
    assert_eq!(row.len(), n, "a constraint row spans every variable");
    rows.a.extend_from_slice(row);
    rows.b.push(b);
}

/// The upper triangle of a dense symmetric n×n matrix, compressed by column.
fn upper_triangle(dense: &[f64], n: usize) -> CscMatrix<f64> {
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            let value = dense[i * n + j];
            if value != 0.0 {
                rowval.push(i);
                nzval.push(value);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// Row blocks (each row-major over n columns) stacked and compressed by
/// column.
fn stacked(blocks: &[&Rows], m: usize, n: usize) -> CscMatrix<f64> {
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        let mut offset = 0;
        for rows in blocks {
            for r in 0..rows.len() {
                let value = rows.a[r * n + j];
                if value != 0.0 {
                    rowval.push(offset + r);
                    nzval.push(value);
                }
            }
            offset += rows.len();
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_least_squares_task_with_inequalities() {
        // min (x0 − 1)² + (x1 − 2)²  s.t. x0 + x1 ≤ 2, x1 ≤ 0.8.
        let mut qp = Qp::new(2);
        qp.task(1.0, &[1.0, 0.0, 0.0, 1.0], &[1.0, 2.0]);
        qp.inequality(&[1.0, 1.0], 2.0);
        qp.bound(1, 1.0, 0.8);
        qp.bound(0, -1.0, f64::NEG_INFINITY);
        assert_eq!(qp.constraints(), 2, "an infinite bound adds no row");
        let x = qp.solve().expect("feasible").x;
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 0.8).abs() < 1e-6, "{x:?}");
        // Tight: the sum bound binds at the projection.
        let mut qp = Qp::new(2);
        qp.task(1.0, &[1.0, 0.0, 0.0, 1.0], &[1.0, 2.0]);
        qp.inequality(&[1.0, 1.0], 2.0);
        let x = qp.solve().expect("feasible").x;
        assert!((x[0] - 0.5).abs() < 1e-6 && (x[1] - 1.5).abs() < 1e-6, "{x:?}");
    }

    #[test]
    fn a_force_pulled_out_of_its_friction_cone_stops_on_its_surface() {
        // Force (fx, fy, fz) held at fz = 10, pulled towards fx = 10:
        // with μ = 0.5 it stops at fx = 5.
        let mut qp = Qp::new(3);
        qp.task(1.0, &[1.0, 0.0, 0.0], &[10.0]);
        qp.task(100.0, &[0.0, 0.0, 1.0], &[10.0]);
        qp.regularize(1e-3);
        qp.friction_cone(0, 0.5);
        let x = qp.solve().expect("feasible").x;
        assert!((x[0] - 5.0).abs() < 1e-3 && x[1].abs() < 1e-6, "{x:?}");
        assert!((x[0] - 0.5 * x[2]).abs() < 1e-5, "on the cone's surface: {x:?}");
    }

    #[test]
    fn an_infeasible_problem_has_no_solution() {
        let mut qp = Qp::new(1);
        qp.task(1.0, &[1.0], &[0.0]);
        qp.bound(0, 1.0, -1.0);
        qp.bound(0, -1.0, 1.0);
        assert!(qp.solve().is_none());
    }
}
