//! The parameter space of an exploration: which controller parameters are
//! tuned (and within which range), and the fixed values of the others.
//!
//! The optimizer works on genomes in [0, 1]^n (as Sferes2 does); this module
//! is the one place that scales them to parameter values.

use control::ParamSpec;

/// A tuned parameter: its place in the controller's table and its search range.
#[derive(Debug, Clone, PartialEq)]
pub struct TunedParam {
    /// Index in the controller's parameter table (and in full vectors).
    pub spec_index: usize,
    pub id: &'static str,
    pub min: f64,
    pub max: f64,
}

impl TunedParam {
    /// min + g·(max − min), with g clamped to [0, 1].
    pub fn scale(&self, gene: f64) -> f64 {
        let gene = gene.clamp(0.0, 1.0);
        (self.min + gene * (self.max - self.min)).clamp(self.min, self.max)
    }
}

#[derive(Debug, Clone)]
pub struct ParameterSpace {
    /// The controller's whole table, in its order.
    pub specs: &'static [ParamSpec],
    /// The tuned parameters, in genome order.
    pub tuned: Vec<TunedParam>,
    /// Per table entry: the base value from the base parameter file, if one
    /// was given (it is required for every parameter that is not tuned).
    pub base: Vec<Option<f64>>,
}

impl ParameterSpace {
    /// Number of genes.
    pub fn n_var(&self) -> usize {
        self.tuned.len()
    }

    /// The tuned parameters' values for `genome`, in genome order.
    pub fn tuned_values(&self, genome: &[f64]) -> Vec<f64> {
        self.tuned.iter().zip(genome).map(|(param, &gene)| param.scale(gene)).collect()
    }

    /// The full parameter vector (table order) a trial receives for `genome`.
    pub fn full_vector(&self, genome: &[f64]) -> Vec<f64> {
        self.full_from_tuned(&self.tuned_values(genome))
    }

    /// The full parameter vector from the tuned values (genome order).
    pub fn full_from_tuned(&self, tuned_values: &[f64]) -> Vec<f64> {
        let mut full: Vec<f64> = self.base.iter().map(|value| value.unwrap_or(f64::NAN)).collect();
        for (param, &value) in self.tuned.iter().zip(tuned_values) {
            full[param.spec_index] = value;
        }
        debug_assert!(
            full.iter().all(|v| !v.is_nan()),
            "validation guarantees a base value for untuned parameters"
        );
        full
    }

    /// Whether table entry `index` is tuned.
    pub fn is_tuned(&self, index: usize) -> bool {
        self.tuned.iter().any(|param| param.spec_index == index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static SPECS: [ParamSpec; 3] = [
        ParamSpec { id: "a", thesis_index: 1, symbol: "a", unit: "", min: 0.0, max: 10.0, doc: "" },
        ParamSpec { id: "b", thesis_index: 2, symbol: "b", unit: "", min: -1.0, max: 1.0, doc: "" },
        ParamSpec { id: "c", thesis_index: 3, symbol: "c", unit: "", min: 0.0, max: 1.0, doc: "" },
    ];

    fn space() -> ParameterSpace {
        ParameterSpace {
            specs: &SPECS,
            // Genome order differs from table order on purpose.
            tuned: vec![
                TunedParam { spec_index: 2, id: "c", min: 0.2, max: 0.6 },
                TunedParam { spec_index: 0, id: "a", min: 2.0, max: 4.0 },
            ],
            base: vec![Some(5.0), Some(0.5), Some(0.1)],
        }
    }

    #[test]
    fn scales_genes_into_ranges_and_fills_untuned_from_base() {
        let space = space();
        assert_eq!(space.n_var(), 2);
        assert_eq!(space.full_vector(&[0.0, 1.0]), vec![4.0, 0.5, 0.2]);
        assert_eq!(space.full_vector(&[0.5, 0.5]), vec![3.0, 0.5, 0.4]);
        // Out-of-range genes are clamped rather than producing illegal values.
        assert_eq!(space.tuned_values(&[-0.5, 1.5]), vec![0.2, 4.0]);
        assert!(space.is_tuned(0) && !space.is_tuned(1));
    }
}
