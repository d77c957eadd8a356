//! Wheel–rail contact: the rigid-profile contact search and its tables
//! (with the rolling-radius difference and equivalent conicity), the normal
//! problem (Hertz), and the tangential problem (Kalker's linear theory, the
//! saturated creep-force laws and FASTSIM).
//!
//! Track frame, used by every stage and fixed here once: `x` along the
//! track in the direction of travel, `y` lateral, positive to the **left**
//! (looking in the direction of travel), `z` vertical, positive up, origin
//! on the track centre line in the plane of the rail tops. A wheelset
//! lateral shift `y > 0` moves it towards the left rail; a roll angle
//! `φ > 0` lifts its left wheel. Each wheel and rail profile lives in its
//! own frame whose lateral axis points towards that side's field side
//! (see `crate::profile`), so the left side maps `y_profile → +y` and the
//! right side is its mirror image.

pub mod conicity;
pub mod creep;
pub mod fastsim;
pub mod friction;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod table;

/// A side of the track or of the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// The left rail / wheel (positive track `y`).
    Left,
    /// The right rail / wheel (negative track `y`).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// +1 for the left side, −1 for the right: maps a profile's field-side
    /// lateral axis onto the track's `y`.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The name used in tables (`left`, `right`).
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}
