//! `[montecarlo]`: the runs and the seed of `lob-cli montecarlo`.

use super::Resolver;
use crate::defaults as d;
use crate::schema::MonteCarloFile;

impl Resolver<'_> {
    /// `[montecarlo]`: (runs, seed); the seed defaults to the scenario's `seed`.
    pub(super) fn montecarlo(&mut self, m: Option<&MonteCarloFile>, seed: u64) -> (u32, u64) {
        match m {
            None => (d::MONTECARLO_RUNS, seed),
            Some(m) => (
                self.count(&m.runs, d::MONTECARLO_RUNS, "runs", 1),
                self.seed(&m.seed, seed, "seed"),
            ),
        }
    }
}
