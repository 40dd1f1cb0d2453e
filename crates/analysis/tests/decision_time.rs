//! Decision time on a D_s of realistic size: 1,000 solutions × 30 contexts
//! = 30,000 rows over the ten catalog features.

use std::time::Instant;

use analysis::{
    ContextKey, IdentificationMode, IdentificationOptions, Normalization, Observation,
    Requirements, Row, SensitivityData, identify_context, select_at_context, select_id_solution,
};
use features::catalog;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SOLUTIONS: usize = 1000;
const CONTEXTS: usize = 30;

/// Features that drift with the context at a per-solution rate, plus noise;
/// solutions fall on the slippery end of the range at random.
fn synthetic() -> SensitivityData {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut rows = Vec::with_capacity(SOLUTIONS * CONTEXTS);
    for solution in 0..SOLUTIONS {
        let rate: f64 = rng.gen_range(0.1..2.0);
        let limit = rng.gen_range(0..CONTEXTS / 2);
        for c in 0..CONTEXTS {
            let friction = 0.1 + 0.03 * c as f64;
            let features = catalog()
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    let value =
                        (k + 1) as f64 * (1.0 + rate * friction) + rng.gen_range(-0.01..0.01);
                    (f.name.to_string(), (k != 9 || c % 7 != 0).then_some(value))
                })
                .collect();
            rows.push(Row {
                solution,
                context: ContextKey::new(friction),
                success: c >= limit,
                features,
            });
        }
    }
    SensitivityData::new(catalog().iter().map(|f| f.name.to_string()).collect(), rows).unwrap()
}

#[test]
fn adaptation_decides_in_milliseconds() {
    let data = synthetic();
    assert_eq!(data.rows().len(), 30_000);
    let requirements = Requirements::preset("balanced-friction").unwrap();
    for mode in [IdentificationMode::Thesis, IdentificationMode::Normalized] {
        let options = IdentificationOptions { mode, ..IdentificationOptions::friction() };
        let start = Instant::now();
        let norm = Normalization::of(&data);
        let id = select_id_solution(&data, &norm, &options).unwrap();
        // b_new: x_id's own row at context 20, as if the unknown context were it.
        let truth = &id.b_id(&data)[20];
        let observation = Observation { success: truth.success, features: truth.features.clone() };
        let identified = identify_context(&data, &norm, &id, &observation).unwrap();
        let selection = select_at_context(&data, identified.context, &requirements).unwrap();
        let elapsed = start.elapsed();
        println!(
            "{mode:?}: x_id {} → θ_id {} → x* {} in {elapsed:?}",
            id.solution, identified.context, selection.solution
        );
        assert_eq!(identified.context, truth.context);
        assert!(elapsed.as_secs_f64() < 2.0, "decision took {elapsed:?}");
    }
}
