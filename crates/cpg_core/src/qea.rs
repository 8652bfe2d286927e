//! Han & Kim's Quantum-inspired Evolutionary Algorithm (QEA), the optimizer of Park et al., on real
//! parameters by binary encoding; deterministic and parallel.
//!
//! # Model
//! K.-H. Han, J.-H. Kim, "Quantum-inspired evolutionary algorithm for a class of combinatorial
//! optimization", IEEE TEC 6(6), 2002; the H-epsilon gate from "Quantum-inspired evolutionary algorithms
//! with a new termination criterion, H-epsilon gate, and two-phase scheme", IEEE TEC 8(2), 2004.
//!
//! Each of P individuals is a string of m = D * N Q-bits (N bits per real parameter, see [`encoding`]);
//! a Q-bit is an angle theta in [0, pi/2] with P(1) = sin^2 theta ([`qbit`]). Minimisation:
//!
//! ```text
//! t = 0: Q(0) = pi/4 everywhere; observe P(0); evaluate; B(0) = P(0)
//! t >= 1: observe P(t) from Q(t-1); evaluate
//!         Q(t): each individual j whose x_j is worse than b_j (f(x_j) > f(b_j)) rotates every Q-bit where
//!               x_j and b_j differ by delta toward b_j's bit (lookup table, TEC 2002 Table I), b_j from B(t-1)
//!         B(t): b_j = x_j if f(x_j) < f(b_j)
//!         if t % global_period == 0: every b_j = best of B(t)          (global migration)
//!         else if t % local_period == 0: every b_j = best of its group  (local migration)
//! ```
//!
//! Defaults ([`QeaOptions::default`]) follow the papers, each documented with its source: P = 10,
//! delta = 0.01 pi, groups of 2 migrating locally every generation, global migration every 100
//! generations, plain rotation gate, plain binary code; N = 16 bits.
//!
//! # Determinism and threads
//! Every random draw is a pure function of (seed, generation, individual): individual i of generation t
//! observes with ChaCha8 seeded by `seed_from_u64(seed)` on stream `t * P + i`, one `u64` per Q-bit
//! mapped to [0, 1) as `(u >> 11) * 2^-53` ([`qbit::unit_f64`]). Only the objective evaluations run in
//! parallel (rayon's indexed `par_iter().map().collect()` in a pool of a chosen size); the gate, B(t),
//! migration and statistics are sequential in index order with the lowest index winning ties. Results
//! are therefore bit-identical for any thread count, and a checkpoint ([`Qea::to_json`]) resumes a run
//! exactly.
//!
//! # Fitness policy
//! Lower is better. A NaN fitness is scored as +inf (worst, never kept in B(t) over a finite one) and
//! counted ([`Qea::nan_evaluations`]); +-inf are kept as given.

mod checkpoint;
mod driver;
pub mod encoding;
pub mod migration;
mod optimizer;
mod options;
pub mod qbit;
pub mod serde_float;

pub use driver::{MAX_THREADS, QeaResult, StopReason, minimize, thread_pool};
pub use encoding::Encoding;
pub use migration::Solution;
pub use optimizer::{Best, GenerationRecord, Qea};
pub use options::{MAX_POPULATION, MinimizeOptions, QeaOptions, Termination};
pub use serde_float as float;
