//! The `integrate_pass` kernel (`shaders/integrate_pass.wgsl`): one pass
//! of a vehicle through a track section per invocation. CPU twin:
//! [`cpu::integrate_pass`] (each pass by `pass::PassSetup::run`).

pub mod cpu;
pub mod gpu;
pub mod records;

use crate::pass::{PassParameters, PassSetup};

/// The kernel's name (its entry point).
pub const NAME: &str = "integrate_pass";

/// A batch of passes: each a vehicle on a track section with the contact
/// model of its wheels (a [`PassSetup`]; several passes may share one),
/// and the pass's parameters (speed, friction, creep law, wear sampling).
pub struct PassBatch<'s, 'a> {
    /// The passes, in the order of the results.
    pub passes: Vec<(&'s PassSetup<'a>, PassParameters)>,
}
