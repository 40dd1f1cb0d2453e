//! The ZDT bi-objective test problems (Zitzler, Deb & Thiele 2000), in
//! their 30-variable form on [0, 1]^n, both objectives minimized.

use std::f64::consts::PI;

/// ZDT's distance function: 1 on the Pareto set (genes 1.. all zero).
fn g(x: &[f64]) -> f64 {
    1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64
}

/// (f1, g·h(f1, g)) with f1 = x0 and the problem's shape function h.
fn objectives(x: &[f64], h: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    assert!(x.len() >= 2, "ZDT problems need at least two variables");
    let g = g(x);
    vec![x[0], g * h(x[0], g)]
}

/// Convex front f2 = 1 − √f1.
pub fn zdt1(x: &[f64]) -> Vec<f64> {
    objectives(x, |f1, g| 1.0 - (f1 / g).sqrt())
}

/// Concave front f2 = 1 − f1².
pub fn zdt2(x: &[f64]) -> Vec<f64> {
    objectives(x, |f1, g| 1.0 - (f1 / g).powi(2))
}

/// Five disconnected pieces of f2 = 1 − √f1 − f1·sin(10π f1). The sine
/// takes f1 itself, not f1 / g.
pub fn zdt3(x: &[f64]) -> Vec<f64> {
    objectives(x, |f1, g| 1.0 - (f1 / g).sqrt() - f1 / g * (10.0 * PI * f1).sin())
}

/// The fronts: h at g = 1.
pub(super) fn zdt1_front(f1: f64) -> f64 {
    1.0 - f1.sqrt()
}

pub(super) fn zdt2_front(f1: f64) -> f64 {
    1.0 - f1 * f1
}

pub(super) fn zdt3_curve(f1: f64) -> f64 {
    1.0 - f1.sqrt() - f1 * (10.0 * PI * f1).sin()
}

/// The f1 intervals on which ZDT3's curve is Pareto-optimal (as tabulated by
/// pymoo); on each the curve decreases.
pub(super) const ZDT3_PIECES: [(f64, f64); 5] = [
    (0.0, 0.0830015349),
    (0.182228780, 0.2577623634),
    (0.4093136748, 0.4538821041),
    (0.6183967944, 0.6525117038),
    (0.8233317983, 0.8518328654),
];

/// `n` points of a continuous front over f1 in [0, 1].
pub(super) fn sampled(n: usize, front: fn(f64) -> f64) -> Vec<Vec<f64>> {
    linspace(0.0, 1.0, n).map(|f1| vec![f1, front(f1)]).collect()
}

/// ZDT3's front with `per_piece` points on each piece.
pub(super) fn zdt3_sampled(per_piece: usize) -> Vec<Vec<f64>> {
    ZDT3_PIECES
        .iter()
        .flat_map(|&(a, b)| linspace(a, b, per_piece))
        .map(|f1| vec![f1, zdt3_curve(f1)])
        .collect()
}

fn linspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    let step = if n > 1 { (b - a) / (n - 1) as f64 } else { 0.0 };
    (0..n).map(move |k| if k + 1 == n && n > 1 { b } else { a + step * k as f64 })
}

/// Hypervolume of a front f2 = curve(f1) on [0, 1] with antiderivative
/// `integral`, ending at (1, 0), against `reference`.
pub(super) fn front_hypervolume(integral: fn(f64) -> f64, reference: &[f64]) -> f64 {
    let [r1, r2] = [reference[0], reference[1]];
    assert!(
        r1 >= 1.0 && r2 >= 1.0,
        "the reference {reference:?} must bound the front's nadir (1, 1)"
    );
    r2 - (integral(1.0) - integral(0.0)) + (r1 - 1.0) * r2
}

/// ZDT3's optimum hypervolume: under each piece the area above the curve;
/// across each gap, and after the last piece, the area above the last
/// piece's end.
pub(super) fn zdt3_hypervolume(reference: &[f64]) -> f64 {
    let [r1, r2] = [reference[0], reference[1]];
    let last = ZDT3_PIECES[4].1;
    assert!(
        r1 >= last && r2 >= 1.0,
        "the reference {reference:?} must bound the front's nadir ({last}, 1)"
    );
    let a = 10.0 * PI;
    let integral =
        |x: f64| x - 2.0 / 3.0 * x.powf(1.5) - (a * x).sin() / (a * a) + x * (a * x).cos() / a;
    let mut total = 0.0;
    for (i, &(start, end)) in ZDT3_PIECES.iter().enumerate() {
        total += r2 * (end - start) - (integral(end) - integral(start));
        let next = ZDT3_PIECES.get(i + 1).map_or(r1, |p| p.0);
        total += (next - end) * (r2 - zdt3_curve(end));
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_set_lies_on_the_front() {
        for f1 in [0.0, 0.25, 0.7, 1.0] {
            let mut x = vec![0.0; 30];
            x[0] = f1;
            assert_eq!(zdt1(&x), vec![f1, 1.0 - f1.sqrt()]);
            assert_eq!(zdt2(&x), vec![f1, 1.0 - f1 * f1]);
            assert_eq!(zdt3(&x), vec![f1, zdt3_curve(f1)]);
        }
    }

    #[test]
    fn distance_genes_push_away_from_the_front() {
        let x: Vec<f64> = std::iter::once(0.25).chain(std::iter::repeat_n(1.0, 29)).collect();
        // g = 10, so f2 = 10·h(0.25, 10).
        assert!((zdt1(&x)[1] - 10.0 * (1.0 - 0.025f64.sqrt())).abs() < 1e-12);
        assert!((zdt2(&x)[1] - 10.0 * (1.0 - 0.025f64.powi(2))).abs() < 1e-12);
        let sine = (2.5 * PI).sin();
        assert!((zdt3(&x)[1] - 10.0 * (1.0 - 0.025f64.sqrt() - 0.025 * sine)).abs() < 1e-12);
    }

    #[test]
    fn zdt3_pieces_join_into_a_decreasing_front() {
        // Each piece starts where the previous one's end stops dominating,
        // to the tabulated bounds' 1e-9 accuracy.
        let front = zdt3_sampled(200);
        for pair in front.windows(2) {
            assert!(pair[1][0] > pair[0][0] && pair[1][1] < pair[0][1] + 1e-9, "{pair:?}");
        }
    }

    #[test]
    fn sampling_hits_both_ends() {
        let front = sampled(5, zdt1_front);
        assert_eq!(front.first(), Some(&vec![0.0, 1.0]));
        assert_eq!(front.last(), Some(&vec![1.0, 0.0]));
        assert_eq!(sampled(1, zdt1_front), vec![vec![0.0, 1.0]]);
    }
}
