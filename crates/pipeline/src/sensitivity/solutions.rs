//! X_Pf_all: the solutions of every stored front, optionally only those fast
//! enough, without repeats.

use store::FrontMember;

/// One solution of X_Pf_all.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// 0-based, in (front context, position) order.
    pub solution_id: i64,
    /// The front it came from (the first, if it is on several).
    pub context_id: i64,
    pub position: i64,
    /// Its exploration trial.
    pub trial_id: i64,
    /// The full parameter vector, in the controller's table order.
    pub params: Vec<f64>,
}

/// X_Pf_all from the front members (in context and position order):
/// members whose v_mean in their own exploration trial is below
/// `min_speed` (or undefined) are left out, and bit-identical parameter
/// vectors are one solution, credited to the first front that has it.
pub fn gather(
    members: &[FrontMember],
    v_mean: impl Fn(i64) -> Option<f64>,
    min_speed: Option<f64>,
) -> Vec<Solution> {
    let mut solutions: Vec<Solution> = Vec::new();
    for member in members {
        if let Some(min) = min_speed
            && !v_mean(member.trial_id).is_some_and(|v| v >= min)
        {
            continue;
        }
        let bits = |params: &[f64]| params.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        if solutions.iter().any(|s| bits(&s.params) == bits(&member.params)) {
            continue;
        }
        solutions.push(Solution {
            solution_id: solutions.len() as i64,
            context_id: member.context_id,
            position: member.position,
            trial_id: member.trial_id,
            params: member.params.clone(),
        });
    }
    solutions
}

#[cfg(test)]
mod tests {
    use super::*;

    fn member(context_id: i64, position: i64, trial_id: i64, params: &[f64]) -> FrontMember {
        FrontMember { context_id, position, trial_id, params: params.to_vec() }
    }

    #[test]
    fn repeats_are_one_solution_of_the_first_front_and_slow_ones_are_left_out() {
        let members = [
            member(0, 0, 10, &[1.0, 2.0]),
            member(0, 1, 11, &[1.0, 3.0]),
            member(1, 0, 20, &[1.0, 2.0]),
            member(1, 1, 21, &[4.0, 2.0]),
            member(2, 0, 30, &[5.0, 5.0]),
        ];
        let speed = |trial: i64| match trial {
            11 => Some(0.001),
            30 => None,
            _ => Some(0.1),
        };
        let all = gather(&members, speed, None);
        assert_eq!(
            all.iter().map(|s| (s.solution_id, s.trial_id)).collect::<Vec<_>>(),
            [(0, 10), (1, 11), (2, 21), (3, 30)]
        );
        let fast = gather(&members, speed, Some(0.0075));
        assert_eq!(
            fast.iter().map(|s| (s.solution_id, s.context_id, s.trial_id)).collect::<Vec<_>>(),
            [(0, 0, 10), (1, 1, 21)]
        );
    }
}
