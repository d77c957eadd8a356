//! The standard pass, the workload every speed comparison uses: the laden
//! two-axle wagon through 50 m straight, 40 m transition, 300 m of
//! R = 300 m arc with 100 mm cant, 40 m transition and 50 m straight, at
//! 60 km/h, μ = 0.4, medium random irregularities (seed 1), FASTSIM
//! 20 × 20 wear samples every 0.1 m.

use super::{PassParameters, PassSetup};
use crate::contact::fastsim::FastsimParameters;
use crate::contact::friction::Friction;
use crate::contact::geometry::Track;
use crate::error::Result;
use crate::profile::rail::RailHead;
use crate::track::{Direction, FraClass, Layout};
use crate::vehicle::Vehicle;

/// Everything the standard pass needs.
pub struct StandardPass {
    /// The laden two-axle wagon.
    pub vehicle: Vehicle,
    /// The R 300 m curve.
    pub layout: Layout,
    /// 60E1 rails inclined 1:40, 1435 mm gauge.
    pub track: Track,
    /// 60 km/h, μ 0.4, FASTSIM 20 × 20 every 0.1 m.
    pub params: PassParameters,
}

impl StandardPass {
    /// Builds the standard pass.
    pub fn new() -> Result<Self> {
        let mut params = PassParameters::new(60.0 / 3.6, Friction::constant(0.4)?);
        params.wear_grid = FastsimParameters {
            nx: 20,
            ny: 20,
            ..FastsimParameters::default()
        };
        params.wear_interval = 0.1;
        Ok(Self {
            vehicle: Vehicle::built_in("two-axle-wagon")?,
            layout: Layout::curve(300.0, 0.1, 300.0, 40.0, 50.0, Direction::Right)?,
            track: Track::symmetric(RailHead::Uic60.inclined(Some(40.0))?, 1.435),
            params,
        })
    }

    /// The pass setup with its medium irregularities (FRA class 5, seed 1).
    pub fn setup(&self) -> Result<PassSetup<'_>> {
        PassSetup::new(&self.vehicle, &self.layout, &self.track)?
            .with_irregularities(FraClass::from_name("medium").expect("medium is a level"), 1)
    }
}
