//! The fleet layer, above the physics: routes (what a wheelset runs
//! through), limits (when it must be reprofiled), the wear loop (its
//! profiles worn step by step) and the fleet forecast (every wheelset of a
//! fleet, its trajectories in lockstep, the maintenance plan, the rails),
//! its calibration to measured wheels and its bands.
//! Nothing below this layer imports it.

pub mod cache;
pub mod calibration;
pub mod checkpoint;
pub mod compare;
pub mod draws;
pub mod forecast;
pub mod inputs;
pub mod limits;
pub mod rail_loop;
pub mod route;
pub mod shard;
pub mod wear_loop;
