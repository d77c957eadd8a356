//! Sharding a forecast over the machines of a cluster scheduler (a Slurm
//! job array, a Kubernetes Indexed Job): shard k of n runs a fixed part of
//! the fleet's trajectories, and `railwear merge` puts the parts together
//! into the files one unsharded run writes.
//!
//! The parts are **units**: a group's trajectory from the design profile
//! together with the trajectories of its wheelsets measured as profiles
//! (those wheelsets join the group's trajectory after their reprofiling,
//! so their projection needs both). Units go to shards by expected cost,
//! largest first, each to the shard with the least so far (ties to the
//! lower shard, then to the unit first in the fleet): the same fleet gives
//! the same partition on every machine.

use crate::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// One part of a sharded forecast: shard `index` of `count`, counted from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1 to `count`.
    pub index: usize,
    /// Shards in all, at least 1.
    pub count: usize,
}

/// Most shards of one forecast (far more than any fleet has trajectories).
pub const MAX_SHARDS: usize = 100_000;

impl Shard {
    /// Shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if !(1..=MAX_SHARDS).contains(&count) || !(1..=count).contains(&index) {
            return Err(Error::Simulation(format!(
                "shard {index}/{count}: expected k/n with n from 1 to {MAX_SHARDS} and k from 1 to n"
            )));
        }
        Ok(Self { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::Simulation(format!(
                "shard `{s}`: expected k/n, e.g. 2/8 (shard 2 of 8, counted from 1)"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

/// The shard (0-based) of every unit of expected cost `costs[u]`: largest
/// first, each to the shard with the least cost so far.
pub fn assign(costs: &[f64], count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut load = vec![0.0_f64; count.max(1)];
    let mut out = vec![0; costs.len()];
    for u in order {
        let s = (0..load.len())
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .expect("at least one shard");
        load[s] += costs[u];
        out[u] = s;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        assert_eq!(Shard::new(3, 3).unwrap().to_string(), "3/3");
        for bad in ["0/3", "4/3", "1/0", "2", "a/b", "1/3/4", ""] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains("expected k/n"), "{bad}: {e}");
        }
    }

    /// Largest first onto the least-loaded shard: costs 5, 4, 3, 3, 2, 1
    /// on two shards give 5 + 3 + 1 = 9 and 4 + 3 + 2 = 9; every unit
    /// once; the same input the same partition.
    #[test]
    fn balances_by_cost() {
        let costs = [3.0, 5.0, 1.0, 4.0, 3.0, 2.0];
        let a = assign(&costs, 2);
        let mut load = [0.0; 2];
        for (u, &s) in a.iter().enumerate() {
            load[s] += costs[u];
        }
        assert_eq!(load, [9.0, 9.0]);
        assert_eq!(assign(&costs, 2), a);
        // More shards than units: every unit alone, the rest empty.
        let b = assign(&costs, 10);
        let mut seen = b.clone();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), costs.len());
    }
}
