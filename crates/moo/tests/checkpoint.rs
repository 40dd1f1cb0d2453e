//! A checkpoint (the optimizer serialized as JSON, as the store keeps it) resumes
//! bit-identically: random generator, population and pending batch included.

use moo::problems::zdt1;
use moo::{Direction, Nsga2, Settings};

fn new(settings: &Settings) -> Nsga2 {
    Nsga2::new(30, vec![Direction::Minimize; 2], settings.clone(), 17)
}

fn generations(nsga2: &mut Nsga2, count: usize) {
    for _ in 0..count {
        let objectives = nsga2.ask().iter().map(|x| zdt1(x)).collect();
        nsga2.tell(objectives);
    }
}

fn round_trip(nsga2: &Nsga2) -> Nsga2 {
    serde_json::from_str(&serde_json::to_string(nsga2).expect("serializes")).expect("deserializes")
}

/// Every number of the population, bit for bit.
fn bits(nsga2: &Nsga2) -> Vec<u64> {
    nsga2
        .population()
        .iter()
        .flat_map(|i| {
            i.genome
                .iter()
                .chain(&i.objectives)
                .chain([&i.crowding])
                .map(|v| v.to_bits())
                .chain([i.rank as u64])
        })
        .collect()
}

fn presets() -> [Settings; 2] {
    [
        Settings { population: 40, ..Settings::thesis() },
        Settings { population: 40, ..Settings::pymoo() },
    ]
}

#[test]
fn ten_generations_equal_five_checkpointed_and_five_resumed() {
    for settings in presets() {
        let mut straight = new(&settings);
        generations(&mut straight, 10);
        let mut halted = new(&settings);
        generations(&mut halted, 5);
        let mut resumed = round_trip(&halted);
        generations(&mut resumed, 5);
        assert_eq!(resumed.generation(), 10);
        assert_eq!(bits(&resumed), bits(&straight));
        // The generator continued identically too.
        assert_eq!(resumed.ask(), straight.ask());
        assert_eq!(
            serde_json::to_string(&resumed).unwrap(),
            serde_json::to_string(&straight).unwrap()
        );
    }
}

#[test]
fn a_checkpoint_between_ask_and_tell_keeps_the_batch() {
    let settings = &presets()[1];
    let mut original = new(settings);
    generations(&mut original, 3);
    let batch = original.ask();
    let mut resumed = round_trip(&original);
    assert_eq!(resumed.ask(), batch);
    generations(&mut original, 2);
    generations(&mut resumed, 2);
    assert_eq!(bits(&resumed), bits(&original));
}

#[test]
fn infinite_crowding_distances_survive_json() {
    let mut nsga2 = new(&presets()[0]);
    generations(&mut nsga2, 2);
    assert!(nsga2.population().iter().any(|i| i.crowding.is_infinite()));
    assert_eq!(bits(&round_trip(&nsga2)), bits(&nsga2));
}

#[test]
fn settings_round_trip_through_json() {
    for settings in presets() {
        let json = serde_json::to_string(&settings).unwrap();
        assert_eq!(serde_json::from_str::<Settings>(&json).unwrap(), settings);
    }
}
