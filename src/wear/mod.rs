//! Wear physics: the wear laws and the wear distribution on the wheel and
//! rail profiles. The loop that applies them over a route, the routes and
//! the limits live in [`crate::fleet`].

pub mod distribute;
pub mod law;
