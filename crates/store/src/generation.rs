//! Writing one generation (and, after the last one, the front) atomically.

use std::collections::HashMap;

use analysis::GenerationStats;
use features::{FeatureValues, TrialOutcome, TrialResult};
use rusqlite::{Transaction, params};

use crate::{Store, StoreError};

/// The optimizer state after `generations_done` committed generations.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub generations_done: usize,
    /// The optimizer as JSON (moo::Nsga2, RNG included).
    pub optimizer: String,
}

/// Everything one generation of one context produced.
pub struct GenerationRecord<'a> {
    pub context_id: usize,
    pub generation: usize,
    /// The optimizer's genomes, in batch order.
    pub genomes: &'a [Vec<f64>],
    /// The tuned parameters' values, in batch and genome order.
    pub tuned_values: &'a [Vec<f64>],
    pub results: &'a [TrialResult],
    pub stats: &'a GenerationStats,
    /// Seconds for the whole generation.
    pub wall_time: f64,
    /// The optimizer state after this generation was told.
    pub checkpoint: &'a Checkpoint,
}

/// A trial of the final non-dominated set, as the front filter sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub trial_id: i64,
    pub success: bool,
    pub penalized: FeatureValues,
}

/// The final non-dominated genomes of a context, to store as its front.
pub struct FrontRequest<'a> {
    pub genomes: Vec<&'a [f64]>,
    /// The trial ids to keep, in front order, from the candidates (the
    /// genomes' trials, in genome order).
    pub select: &'a dyn Fn(&[Candidate]) -> Vec<i64>,
}

impl Store {
    /// Commits a generation's trials, statistics and checkpoint, and the front
    /// when given, in one transaction; returns the stored front's size.
    pub fn commit_generation(
        &mut self,
        record: &GenerationRecord,
        front: Option<FrontRequest>,
    ) -> Result<usize, StoreError> {
        let path = self.path.clone();
        let genome_params = self.genome_params.clone();
        let fail = |source| crate::classify(&path, source);
        let tx = self.transaction()?;
        insert_trials(&tx, record, &genome_params).map_err(fail)?;
        insert_stats(&tx, record).map_err(fail)?;
        tx.execute(
            "INSERT INTO checkpoints (context_id, generations_done, optimizer) VALUES (?1, ?2, ?3)
             ON CONFLICT (context_id) DO UPDATE SET generations_done = excluded.generations_done,
                                                    optimizer = excluded.optimizer",
            params![
                record.context_id as i64,
                record.checkpoint.generations_done as i64,
                record.checkpoint.optimizer
            ],
        )
        .map_err(fail)?;
        let front_size = match front {
            Some(front) => {
                insert_front(&tx, record.context_id, &front).map_err(|error| match error {
                    FrontError::Sqlite(source) => fail(source),
                    FrontError::Unmatched(position) => StoreError::Checkpoint {
                        path: path.clone(),
                        context_id: record.context_id,
                        message: format!("front member {position} matches no stored trial genome"),
                    },
                })?
            }
            None => 0,
        };
        tx.commit().map_err(fail)?;
        Ok(front_size)
    }
}

fn insert_trials(
    tx: &Transaction,
    record: &GenerationRecord,
    genome_params: &[i64],
) -> rusqlite::Result<()> {
    let mut trial = tx.prepare_cached(
        "INSERT INTO trials (context_id, generation, individual, success, failure, reason, fall_time, duration, wall_time)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
    )?;
    let mut param = tx.prepare_cached(
        "INSERT INTO trial_params (trial_id, param_index, genome, value) VALUES (?1, ?2, ?3, ?4)",
    )?;
    let mut feature = tx.prepare_cached(
        "INSERT INTO trial_features (trial_id, feature, measured, penalized) VALUES (?1, ?2, ?3, ?4)",
    )?;
    for (individual, ((genome, values), result)) in
        record.genomes.iter().zip(record.tuned_values).zip(record.results).enumerate()
    {
        let outcome = &result.outcome;
        trial.execute(params![
            record.context_id as i64,
            record.generation as i64,
            individual as i64,
            outcome.success,
            outcome.failure.map(|f| f.as_str()),
            outcome.reason,
            outcome.fall_time,
            outcome.duration,
            result.wall_time,
        ])?;
        let trial_id = tx.last_insert_rowid();
        for ((&param_index, gene), value) in genome_params.iter().zip(genome).zip(values) {
            param.execute(params![trial_id, param_index, gene, value])?;
        }
        for (name, measured, penalized) in feature_rows(outcome) {
            feature.execute(params![trial_id, name, measured, penalized])?;
        }
    }
    Ok(())
}

fn insert_stats(tx: &Transaction, record: &GenerationRecord) -> rusqlite::Result<()> {
    let stats = record.stats;
    let (context, generation) = (record.context_id as i64, record.generation as i64);
    tx.execute(
        "INSERT INTO generations (context_id, generation, trials, successes, failures, falls, explosions, errors, wall_time)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
        params![
            context,
            generation,
            stats.trials as i64,
            stats.successes as i64,
            stats.failures() as i64,
            stats.falls as i64,
            stats.explosions as i64,
            stats.errors as i64,
            record.wall_time
        ],
    )?;
    let mut insert = tx.prepare_cached(
        "INSERT INTO generation_stats (context_id, generation, feature, n, min, mean, max) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
    )?;
    for (name, feature) in &stats.features {
        insert.execute(params![
            context,
            generation,
            name,
            feature.n as i64,
            feature.min,
            feature.mean,
            feature.max
        ])?;
    }
    Ok(())
}

/// One (feature, measured, penalized) row per feature the outcome measured
/// or penalized: the shape of every `*_features` table.
pub(crate) fn feature_rows(
    outcome: &TrialOutcome,
) -> impl Iterator<Item = (&str, Option<f64>, Option<f64>)> {
    let names = outcome
        .features
        .keys()
        .chain(outcome.penalized.keys().filter(|k| !outcome.features.contains_key(*k)));
    names.map(|name| {
        let measured = outcome.features.get(name).copied().flatten();
        let penalized = outcome.penalized.get(name).copied().flatten();
        (name.as_str(), measured, penalized)
    })
}

enum FrontError {
    Sqlite(rusqlite::Error),
    /// The front member at this position has no trial with its genome.
    Unmatched(usize),
}

impl From<rusqlite::Error> for FrontError {
    fn from(error: rusqlite::Error) -> Self {
        FrontError::Sqlite(error)
    }
}

/// Finds the trial of each front genome (the earliest with a bit-identical
/// genome: survivors are copies of evaluated individuals), selects, inserts.
fn insert_front(
    tx: &Transaction,
    context_id: usize,
    front: &FrontRequest,
) -> Result<usize, FrontError> {
    let context = context_id as i64;
    let mut by_genome: HashMap<Vec<u64>, i64> = HashMap::new();
    {
        let mut genes = tx.prepare(
            "SELECT tp.trial_id, tp.genome FROM trial_params tp
               JOIN trials t ON t.trial_id = tp.trial_id
               JOIN parameters p ON p.param_index = tp.param_index
              WHERE t.context_id = ?1 ORDER BY tp.trial_id, p.genome_index",
        )?;
        let mut rows = genes.query([context])?;
        let mut current: Option<(i64, Vec<u64>)> = None;
        let mut finish = |entry: Option<(i64, Vec<u64>)>| {
            if let Some((trial_id, genome)) = entry {
                by_genome.entry(genome).or_insert(trial_id);
            }
        };
        while let Some(row) = rows.next()? {
            let (trial_id, gene): (i64, f64) = (row.get(0)?, row.get(1)?);
            match &mut current {
                Some((id, genome)) if *id == trial_id => genome.push(gene.to_bits()),
                _ => finish(current.replace((trial_id, vec![gene.to_bits()]))),
            }
        }
        finish(current);
    }
    let mut success = tx.prepare_cached("SELECT success FROM trials WHERE trial_id = ?1")?;
    let mut penalized =
        tx.prepare_cached("SELECT feature, penalized FROM trial_features WHERE trial_id = ?1")?;
    let mut candidates = Vec::with_capacity(front.genomes.len());
    for (position, genome) in front.genomes.iter().enumerate() {
        let key: Vec<u64> = genome.iter().map(|gene| gene.to_bits()).collect();
        let trial_id = *by_genome.get(&key).ok_or(FrontError::Unmatched(position))?;
        let success: bool = success.query_row([trial_id], |row| row.get(0))?;
        let penalized = penalized
            .query_map([trial_id], |row| {
                Ok((row.get::<_, String>(0)?, row.get::<_, Option<f64>>(1)?))
            })?
            .collect::<Result<_, _>>()?;
        candidates.push(Candidate { trial_id, success, penalized });
    }
    let kept = (front.select)(&candidates);
    let mut insert = tx.prepare_cached(
        "INSERT INTO fronts (context_id, position, trial_id) VALUES (?1, ?2, ?3)",
    )?;
    for (position, trial_id) in kept.iter().enumerate() {
        insert.execute(params![context, position as i64, trial_id])?;
    }
    Ok(kept.len())
}
