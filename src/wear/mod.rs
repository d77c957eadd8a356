//! Wear physics: the wear laws, FASTSIM's power and worn mass strip by
//! strip across a patch, and the wear distribution on the wheel and rail
//! profiles. The loop that applies them over a route, the routes and
//! the limits live in [`crate::fleet`].

pub mod distribute;
pub mod law;
pub mod strips;
