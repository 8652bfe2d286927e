//! Binary solutions with their fitness, and the migration of best solutions B(t) (Han & Kim, TEC 2002).
//!
//! Migration copies a good b_j into other individuals' B(t), so that their Q-bits then rotate toward it:
//! *local* migration within fixed groups of consecutive individuals, *global* migration of the overall
//! best to every individual. Ties go to the lowest index, so the result depends on nothing but B(t).

use serde::{Deserialize, Serialize};

use super::serde_float as float;

/// An observed binary solution (one word per parameter) and its fitness (lower is better; NaN never
/// appears: it is replaced by `+inf` on entry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Observed bits, one word per parameter, the parameter's N low bits used.
    pub bits: Vec<u64>,
    /// Its fitness.
    #[serde(with = "float")]
    pub fitness: f64,
}

/// Index of the best (lowest fitness) solution; the lowest index among equals. `None` if empty.
pub fn best_index(solutions: &[Solution]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, s) in solutions.iter().enumerate() {
        match best {
            Some(j) if solutions[j].fitness <= s.fitness => {}
            _ => best = Some(i),
        }
    }
    best
}

/// Local migration: B(t) is cut into groups of `group` consecutive individuals (`[0, group)`,
/// `[group, 2 group)`, ...; the last group may be smaller) and every b_j of a group becomes the group's
/// best. `group` must be >= 1.
pub fn local_migration(best: &mut [Solution], group: usize) {
    for chunk in best.chunks_mut(group.max(1)) {
        if let Some(i) = best_index(chunk) {
            let winner = chunk[i].clone();
            for s in chunk.iter_mut() {
                s.clone_from(&winner);
            }
        }
    }
}

/// Global migration: every b_j becomes the best of B(t).
pub fn global_migration(best: &mut [Solution]) {
    local_migration(best, best.len());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sol(bits: u64, fitness: f64) -> Solution {
        Solution {
            bits: vec![bits],
            fitness,
        }
    }

    #[test]
    fn local_groups_of_two_take_their_best() {
        let mut b = vec![sol(1, 3.0), sol(2, 1.0), sol(3, 0.5), sol(4, 2.0), sol(5, 9.0)];
        local_migration(&mut b, 2);
        assert_eq!(b, vec![sol(2, 1.0), sol(2, 1.0), sol(3, 0.5), sol(3, 0.5), sol(5, 9.0)]);
    }

    #[test]
    fn global_migration_spreads_the_overall_best() {
        let mut b = vec![sol(1, 3.0), sol(2, 1.0), sol(3, 0.5), sol(4, 2.0)];
        global_migration(&mut b);
        assert!(b.iter().all(|s| *s == sol(3, 0.5)));
    }

    #[test]
    fn ties_go_to_the_lowest_index() {
        let b = vec![sol(1, 2.0), sol(2, 1.0), sol(3, 1.0)];
        assert_eq!(best_index(&b), Some(1));
        let inf = vec![sol(1, f64::INFINITY), sol(2, f64::INFINITY)];
        assert_eq!(best_index(&inf), Some(0));
        assert_eq!(best_index(&[]), None);
    }
}
