//! Track: the layout of a section (curvature and cant along the centre
//! line, from straights, clothoid transitions and circular arcs) and its
//! irregularities (rail-joint dips).

pub mod irregularity;
pub mod layout;

pub use irregularity::{Alignment, FraClass, JointDips};
pub use layout::{Direction, Layout, SectionSpec, TrackPoint};
