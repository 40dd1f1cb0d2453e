//! The NSGA-II optimizer's state and its ask/tell loop.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::direction::Direction;
use crate::individual::Individual;
use crate::mating::offspring;
use crate::operators::{rank_and_crowding, uniform};
use crate::settings::Settings;

/// NSGA-II (Deb et al. 2002) over genomes in [0, 1]^n, driven by the caller:
/// [`ask`](Nsga2::ask) for genomes, evaluate them, [`tell`](Nsga2::tell) the
/// objective vectors back. The whole state, random generator included,
/// serializes, so a run checkpointed after any call resumes bit-identically.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Nsga2 {
    n_var: usize,
    directions: Vec<Direction>,
    settings: Settings,
    rng: ChaCha8Rng,
    population: Vec<Individual>,
    /// Genomes asked for and not yet told.
    pending: Vec<Vec<f64>>,
    generation: usize,
}

impl Nsga2 {
    /// An optimizer for `n_var` genes and one objective per direction.
    ///
    /// # Panics
    /// If `n_var` is 0, `directions` is empty, or the settings are invalid
    /// (see [`Settings::validate`]).
    pub fn new(n_var: usize, directions: Vec<Direction>, settings: Settings, seed: u64) -> Self {
        assert!(n_var > 0, "NSGA-II needs at least one gene");
        assert!(!directions.is_empty(), "NSGA-II needs at least one objective");
        if let Err(error) = settings.validate() {
            panic!("invalid NSGA-II settings: {error}");
        }
        Nsga2 {
            n_var,
            directions,
            settings,
            rng: ChaCha8Rng::seed_from_u64(seed),
            population: Vec::new(),
            pending: Vec::new(),
            generation: 0,
        }
    }

    /// Starts the initial population from `genomes` (a warm start from
    /// solutions found elsewhere), filled up with random genomes drawn from
    /// the optimizer's own generator. Without seeds the population is the
    /// one [`ask`](Nsga2::ask) would draw.
    ///
    /// # Panics
    /// After the first ask, with more genomes than the population, or with
    /// a genome of the wrong length or outside [0, 1].
    pub fn seed_population(&mut self, genomes: Vec<Vec<f64>>) {
        assert!(
            self.generation == 0 && self.pending.is_empty(),
            "only the initial population can be seeded"
        );
        let count = self.settings.population;
        assert!(genomes.len() <= count, "{} seeds for a population of {count}", genomes.len());
        for (i, genome) in genomes.iter().enumerate() {
            assert!(
                genome.len() == self.n_var && genome.iter().all(|g| (0.0..=1.0).contains(g)),
                "seed {i} is not a genome of {} genes in [0, 1]: {genome:?}",
                self.n_var
            );
        }
        let random = uniform(count - genomes.len(), self.n_var, &mut self.rng);
        self.pending = genomes.into_iter().chain(random).collect();
    }

    /// The genomes to evaluate next: the random initial population on the
    /// first call, `population` offspring afterwards. Asking again before
    /// telling returns the same batch.
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        if self.pending.is_empty() {
            let count = self.settings.population;
            self.pending = if self.generation == 0 {
                uniform(count, self.n_var, &mut self.rng)
            } else {
                offspring(&self.population, &self.directions, &self.settings, count, &mut self.rng)
            };
        }
        self.pending.clone()
    }

    /// The objective vectors of the last asked batch, in its order; the
    /// parents and the batch then compete for survival.
    ///
    /// # Panics
    /// If nothing was asked, the number of vectors differs from the batch's,
    /// a vector's length differs from the number of objectives, or a value
    /// is not finite (infinities and NaN break crowding distances).
    pub fn tell(&mut self, objectives: Vec<Vec<f64>>) {
        assert!(!self.pending.is_empty(), "tell without a pending ask");
        assert_eq!(
            objectives.len(),
            self.pending.len(),
            "told {} objective vectors for {} asked genomes",
            objectives.len(),
            self.pending.len()
        );
        for (i, vector) in objectives.iter().enumerate() {
            assert_eq!(
                vector.len(),
                self.directions.len(),
                "objective vector {i} has {} values, expected {}",
                vector.len(),
                self.directions.len()
            );
            assert!(
                vector.iter().all(|v| v.is_finite()),
                "objective vector {i} is not finite: {vector:?}"
            );
        }
        let children = std::mem::take(&mut self.pending)
            .into_iter()
            .zip(objectives)
            .map(|(genome, objectives)| Individual { genome, objectives, rank: 0, crowding: 0.0 });
        let mut candidates = std::mem::take(&mut self.population);
        candidates.extend(children);
        let count = self.settings.population.min(candidates.len());
        self.population = rank_and_crowding(candidates, &self.directions, count, &mut self.rng);
        self.generation += 1;
    }

    /// Completed tells (the initial population counts as one).
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// Whether the settings' number of generations has been told.
    pub fn finished(&self) -> bool {
        self.generation >= self.settings.generations
    }

    /// The parents after the last survival, front by front.
    pub fn population(&self) -> &[Individual] {
        &self.population
    }

    /// The non-dominated (rank 0) members of the population.
    pub fn front(&self) -> Vec<&Individual> {
        self.population.iter().filter(|i| i.rank == 0).collect()
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn directions(&self) -> &[Direction] {
        &self.directions
    }

    pub fn n_var(&self) -> usize {
        self.n_var
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::{Maximize, Minimize};

    /// Minimize (x0, 1 - x0 + x1²): a front along x1 = 0.
    fn evaluate(genomes: &[Vec<f64>]) -> Vec<Vec<f64>> {
        genomes.iter().map(|g| vec![g[0], 1.0 - g[0] + g[1] * g[1]]).collect()
    }

    fn run(settings: Settings, seed: u64, generations: usize) -> Nsga2 {
        let mut nsga2 = Nsga2::new(2, vec![Minimize, Minimize], settings, seed);
        for _ in 0..generations {
            let genomes = nsga2.ask();
            nsga2.tell(evaluate(&genomes));
        }
        nsga2
    }

    fn small() -> Settings {
        Settings { population: 20, generations: 30, ..Settings::thesis() }
    }

    #[test]
    fn first_ask_is_the_initial_population_then_offspring() {
        let mut nsga2 = Nsga2::new(3, vec![Minimize], small(), 1);
        let first = nsga2.ask();
        assert_eq!(first.len(), 20);
        assert!(first.iter().all(|g| g.len() == 3));
        assert_eq!(nsga2.ask(), first, "asking twice returns the pending batch");
        assert_eq!(nsga2.generation(), 0);
        nsga2.tell(first.iter().map(|g| vec![g[0]]).collect());
        assert_eq!(nsga2.generation(), 1);
        assert_eq!(nsga2.population().len(), 20);
        let second = nsga2.ask();
        assert_eq!(second.len(), 20);
        assert_ne!(second, first);
    }

    #[test]
    fn same_seed_same_run_other_seed_other_run() {
        let population = |seed| run(small(), seed, 15).population().to_vec();
        assert_eq!(population(4), population(4));
        assert_ne!(population(4), population(5));
    }

    #[test]
    fn converges_to_the_front() {
        for settings in [small(), Settings { population: 20, generations: 30, ..Settings::pymoo() }]
        {
            let nsga2 = run(settings, 2, 30);
            assert!(nsga2.finished());
            let front = nsga2.front();
            assert!(front.len() >= 10);
            assert!(front.iter().all(|i| i.genome[1] < 0.1), "{front:?}");
            assert!(nsga2.population().iter().all(|i| i.rank > 0 || front.contains(&i)));
        }
    }

    #[test]
    fn maximizing_moves_the_other_way() {
        let mut nsga2 = Nsga2::new(1, vec![Maximize], small(), 3);
        for _ in 0..10 {
            let genomes = nsga2.ask();
            nsga2.tell(genomes.iter().map(|g| vec![g[0]]).collect());
        }
        assert!(nsga2.front().iter().all(|i| i.genome[0] > 0.95));
    }

    #[test]
    fn a_seeded_population_starts_with_the_seeds_then_draws_the_rest() {
        let seeds = vec![vec![0.5, 0.5, 0.5], vec![1.0, 0.0, 0.25]];
        let mut seeded = Nsga2::new(3, vec![Minimize], small(), 1);
        seeded.seed_population(seeds.clone());
        let first = seeded.ask();
        assert_eq!(first.len(), 20);
        assert_eq!(first[..2], seeds[..]);
        // The random rest is the start of what the unseeded optimizer draws.
        let cold = Nsga2::new(3, vec![Minimize], small(), 1).ask();
        assert_eq!(first[2..], cold[..18]);
        let mut empty = Nsga2::new(3, vec![Minimize], small(), 1);
        empty.seed_population(Vec::new());
        assert_eq!(empty.ask(), cold);
    }

    #[test]
    #[should_panic(expected = "seed 0 is not a genome of 2 genes")]
    fn a_seed_outside_the_unit_cube_panics() {
        Nsga2::new(2, vec![Minimize], small(), 0).seed_population(vec![vec![0.5, 1.5]]);
    }

    #[test]
    #[should_panic(expected = "told 19 objective vectors for 20 asked genomes")]
    fn telling_the_wrong_number_panics() {
        let mut nsga2 = Nsga2::new(2, vec![Minimize, Minimize], small(), 0);
        let mut objectives = evaluate(&nsga2.ask());
        objectives.pop();
        nsga2.tell(objectives);
    }

    #[test]
    #[should_panic(expected = "is not finite")]
    fn non_finite_objectives_panic() {
        let mut nsga2 = Nsga2::new(1, vec![Minimize], small(), 0);
        let mut objectives: Vec<Vec<f64>> = nsga2.ask().iter().map(|g| vec![g[0]]).collect();
        objectives[3][0] = f64::NAN;
        nsga2.tell(objectives);
    }

    #[test]
    #[should_panic(expected = "tell without a pending ask")]
    fn tell_before_ask_panics() {
        Nsga2::new(1, vec![Minimize], small(), 0).tell(vec![]);
    }

    #[test]
    #[should_panic(expected = "invalid NSGA-II settings: population 1 is below 2")]
    fn invalid_settings_panic() {
        Nsga2::new(1, vec![Minimize], Settings { population: 1, ..small() }, 0);
    }
}
