//! `integrate_pass`, the CPU twin of the kernel: every pass of a batch by
//! `pass::PassSetup::run` (f64), in parallel.

use super::PassBatch;
use crate::error::Result;
use crate::pass::PassResult;
use rayon::prelude::*;

/// Runs every pass of `batch`.
pub fn integrate_pass(batch: &PassBatch) -> Result<Vec<PassResult>> {
    batch
        .passes
        .par_iter()
        .map(|(setup, params)| setup.run(params))
        .collect()
}
