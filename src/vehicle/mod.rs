//! Vehicles for curving passes: a car body, optional bogie frames and the
//! wheelsets, each a rigid body with lateral and yaw freedom, joined by
//! spring–damper connections (primary: wheelset to frame or body;
//! secondary: frame to body). Parameters come from TOML files
//! (`datasets/vehicles/*.toml`), never from code.

pub mod bearing;

use crate::error::{Error, Result};
use bearing::{Bearing, BearingSpec};
use serde::Deserialize;
use std::path::Path;

/// The built-in vehicle files, by name.
pub const BUILT_IN: [(&str, &str); 7] = [
    (
        "two-axle-wagon",
        include_str!("../../datasets/vehicles/two-axle-wagon.toml"),
    ),
    (
        "single-wheelset",
        include_str!("../../datasets/vehicles/single-wheelset.toml"),
    ),
    (
        "y25-swing-bolster-empty",
        include_str!("../../datasets/vehicles/y25-swing-bolster-empty.toml"),
    ),
    (
        "y25-swing-bolster-loaded",
        include_str!("../../datasets/vehicles/y25-swing-bolster-loaded.toml"),
    ),
    (
        "y25-no-swing-bolster-empty",
        include_str!("../../datasets/vehicles/y25-no-swing-bolster-empty.toml"),
    ),
    (
        "y25-no-swing-bolster-loaded",
        include_str!("../../datasets/vehicles/y25-no-swing-bolster-loaded.toml"),
    ),
    (
        "light-rail-motor-car",
        include_str!("../../datasets/vehicles/light-rail-motor-car.toml"),
    ),
];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VehicleFile {
    name: String,
    description: String,
    wheels: WheelsSpec,
    body: BodySpec,
    wheelset: WheelsetSpec,
    primary: SuspensionSpec,
    #[serde(default)]
    bogie: Option<BogieSpec>,
    #[serde(default)]
    secondary: Option<SuspensionSpec>,
    #[serde(default)]
    bearing: Option<BearingSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelsSpec {
    profile: String,
    radius_m: f64,
    flange_back_mm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodySpec {
    mass_kg: f64,
    yaw_inertia_kg_m2: f64,
    cg_height_m: f64,
    #[serde(default)]
    guided: bool,
    #[serde(default)]
    empty_mass_kg: Option<f64>,
    #[serde(default)]
    empty_cg_height_m: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelsetSpec {
    mass_kg: f64,
    yaw_inertia_kg_m2: f64,
    #[serde(default)]
    positions_m: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BogieSpec {
    mass_kg: f64,
    yaw_inertia_kg_m2: f64,
    positions_m: Vec<f64>,
    wheelbase_m: f64,
}

/// Stiffness and damping of one suspension stage, per unit (axlebox or bogie side).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct SuspensionSpec {
    kx_n_per_m: f64,
    ky_n_per_m: f64,
    #[serde(default)]
    kz_n_per_m: f64,
    #[serde(default)]
    cx_ns_per_m: f64,
    #[serde(default)]
    cy_ns_per_m: f64,
    /// Coulomb limit of a unit's longitudinal friction [N] (friction dampers: Lenoir links, side blocks).
    #[serde(default)]
    fx_friction_n: f64,
    /// Coulomb limit of a unit's lateral friction [N].
    #[serde(default)]
    fy_friction_n: f64,
    semi_spacing_m: f64,
}

/// A rigid body with lateral and yaw freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Mass [kg].
    pub mass: f64,
    /// Yaw moment of inertia [kg m²].
    pub yaw_inertia: f64,
    /// Longitudinal position of its centre ahead of the vehicle centre [m].
    pub x: f64,
    /// Held on the track centre line (y = ψ = 0): a frame guided by the
    /// rest of a vehicle, for single-wheelset studies.
    pub guided: bool,
}

/// A spring–damper stage between a parent body and a child body, acting
/// at the child's centre, left and right units `semi_spacing` from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Connection {
    /// Index of the parent body (frame or car body).
    pub parent: usize,
    /// Index of the child body (wheelset or frame).
    pub child: usize,
    /// Lateral stiffness of both units together [N/m].
    pub ky: f64,
    /// Lateral damping of both units together [N s/m].
    pub cy: f64,
    /// Yaw stiffness from the units' longitudinal springs, 2·kx·b² [N m/rad].
    pub k_yaw: f64,
    /// Yaw damping from the units' longitudinal dampers, 2·cx·b² [N m s/rad].
    pub c_yaw: f64,
    /// Coulomb limit of both units' lateral friction, 2·fy [N].
    pub lateral_friction: f64,
    /// Coulomb limit of the yaw friction torque of the units' longitudinal friction, 2·fx·b [N m].
    pub yaw_friction: f64,
    /// The units' lateral half-distance b [m] (a yaw rate ψ̇ slides them at b·ψ̇).
    pub semi_spacing: f64,
}

/// Sliding velocity of the friction elements' regularisation [m/s]: Coulomb
/// friction `F = F_c tanh(v / v0)` acts below v0 as a viscous damper of
/// F_c / v0 (near-stick) and above 2.65 v0 within 1 % of F_c. 10 mm/s is
/// a tenth of the axleboxes' sliding speed in a 5 mm, 3 Hz hunting cycle,
/// and keeps the damper's rate inside RK4's step (see `pass::model`).
pub const FRICTION_VELOCITY: f64 = 0.01;

impl Connection {
    /// The lateral force and yaw moment [N, N m] of the stage at relative
    /// displacement `dy`, `dpsi` [m, rad] and their rates [m/s, rad/s]:
    /// springs, dampers and regularised Coulomb friction.
    pub fn forces(&self, dy: f64, dpsi: f64, dy_rate: f64, dpsi_rate: f64) -> (f64, f64) {
        let f = -(self.ky * dy + self.cy * dy_rate)
            - self.lateral_friction * (dy_rate / FRICTION_VELOCITY).tanh();
        let m = -(self.k_yaw * dpsi + self.c_yaw * dpsi_rate)
            - self.yaw_friction * (self.semi_spacing * dpsi_rate / FRICTION_VELOCITY).tanh();
        (f, m)
    }

    /// Lateral and yaw damping [N s/m, N m s/rad] of the stage about rest,
    /// its friction's regularisation included (the linearised model's).
    pub fn linear_damping(&self) -> (f64, f64) {
        (
            self.cy + self.lateral_friction / FRICTION_VELOCITY,
            self.c_yaw + self.yaw_friction * self.semi_spacing / FRICTION_VELOCITY,
        )
    }
}

/// A vehicle ready for a pass.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Name (file stem of the built-in, or the file's `name`).
    pub name: String,
    /// One line on what it is and where its numbers come from.
    pub description: String,
    /// Built-in wheel profile name.
    pub wheel_profile: String,
    /// Rolling radius at the taping line [m].
    pub wheel_radius: f64,
    /// Flange-back spacing [m].
    pub flange_back_spacing: f64,
    /// Bodies: the car body first, then frames, then wheelsets.
    pub bodies: Vec<Body>,
    /// Indices of the wheelset bodies, leading first.
    pub wheelsets: Vec<usize>,
    /// Suspension connections.
    pub connections: Vec<Connection>,
    /// Height of the car body's centre of gravity above the rail [m].
    pub cg_height: f64,
    /// Vertical stiffness of one primary unit (axlebox) [N/m]; 0 where the file gives none.
    pub primary_kz: f64,
    /// The car body when empty, where the file gives it (`body.empty_mass_kg`).
    pub empty_body: Option<EmptyBody>,
    /// The axlebox bearing unit (`[bearing]`; lubricants-2022's tapered-roller unit by default).
    pub bearing: Bearing,
}

/// The car body of a loaded vehicle when it runs empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmptyBody {
    /// Body mass [kg]; its yaw inertia scales with the mass.
    pub mass: f64,
    /// Height of its centre of gravity above the rail [m].
    pub cg_height: f64,
}

/// Load state of a vehicle on a route.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LoadState {
    /// As the vehicle file gives it.
    Loaded,
    /// With the body's empty mass (`body.empty_mass_kg`).
    Empty,
}

fn field_error(file: &str, field: &str, message: String) -> Error {
    Error::Input {
        file: file.to_string(),
        line: 0,
        field: field.to_string(),
        message,
    }
}

fn positive(file: &str, field: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
    if v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(field_error(
            file,
            field,
            format!("{v}; expected a value between {lo} and {hi}"),
        ))
    }
}

impl SuspensionSpec {
    fn connection(
        &self,
        file: &str,
        stage: &str,
        parent: usize,
        child: usize,
    ) -> Result<Connection> {
        positive(
            file,
            &format!("{stage}.kx_n_per_m"),
            self.kx_n_per_m,
            0.0,
            1e10,
        )?;
        positive(
            file,
            &format!("{stage}.ky_n_per_m"),
            self.ky_n_per_m,
            0.0,
            1e10,
        )?;
        positive(
            file,
            &format!("{stage}.cx_ns_per_m"),
            self.cx_ns_per_m,
            0.0,
            1e8,
        )?;
        positive(
            file,
            &format!("{stage}.cy_ns_per_m"),
            self.cy_ns_per_m,
            0.0,
            1e8,
        )?;
        positive(
            file,
            &format!("{stage}.fx_friction_n"),
            self.fx_friction_n,
            0.0,
            1e6,
        )?;
        positive(
            file,
            &format!("{stage}.fy_friction_n"),
            self.fy_friction_n,
            0.0,
            1e6,
        )?;
        let b = positive(
            file,
            &format!("{stage}.semi_spacing_m"),
            self.semi_spacing_m,
            0.1,
            3.0,
        )?;
        Ok(Connection {
            parent,
            child,
            ky: 2.0 * self.ky_n_per_m,
            cy: 2.0 * self.cy_ns_per_m,
            k_yaw: 2.0 * self.kx_n_per_m * b * b,
            c_yaw: 2.0 * self.cx_ns_per_m * b * b,
            lateral_friction: 2.0 * self.fy_friction_n,
            yaw_friction: 2.0 * self.fx_friction_n * b,
            semi_spacing: b,
        })
    }
}

impl Vehicle {
    /// Parses a vehicle file; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let v: VehicleFile =
            toml::from_str(text).map_err(|e| field_error(file, "toml", e.message().to_string()))?;
        let mut bodies = vec![Body {
            mass: positive(file, "body.mass_kg", v.body.mass_kg, 1.0, 1e6)?,
            yaw_inertia: positive(
                file,
                "body.yaw_inertia_kg_m2",
                v.body.yaw_inertia_kg_m2,
                1.0,
                1e8,
            )?,
            x: 0.0,
            guided: v.body.guided,
        }];
        let ws_mass = positive(file, "wheelset.mass_kg", v.wheelset.mass_kg, 100.0, 1e5)?;
        let ws_yaw = positive(
            file,
            "wheelset.yaw_inertia_kg_m2",
            v.wheelset.yaw_inertia_kg_m2,
            1.0,
            1e5,
        )?;
        let mut wheelsets = Vec::new();
        let mut connections = Vec::new();
        let add_wheelset = |bodies: &mut Vec<Body>,
                            wheelsets: &mut Vec<usize>,
                            connections: &mut Vec<Connection>,
                            x: f64,
                            parent: usize|
         -> Result<()> {
            bodies.push(Body {
                mass: ws_mass,
                yaw_inertia: ws_yaw,
                x,
                guided: false,
            });
            wheelsets.push(bodies.len() - 1);
            connections.push(
                v.primary
                    .connection(file, "primary", parent, bodies.len() - 1)?,
            );
            Ok(())
        };
        match (&v.bogie, &v.secondary) {
            (Some(bogie), Some(secondary)) => {
                if !v.wheelset.positions_m.is_empty() {
                    return Err(field_error(file, "wheelset.positions_m", "with bogies the wheelsets sit at each bogie's ±wheelbase/2; leave positions_m out".into()));
                }
                let wb = positive(file, "bogie.wheelbase_m", bogie.wheelbase_m, 0.5, 10.0)?;
                for &x in &bogie.positions_m {
                    bodies.push(Body {
                        mass: positive(file, "bogie.mass_kg", bogie.mass_kg, 10.0, 1e5)?,
                        yaw_inertia: positive(
                            file,
                            "bogie.yaw_inertia_kg_m2",
                            bogie.yaw_inertia_kg_m2,
                            1.0,
                            1e6,
                        )?,
                        x,
                        guided: false,
                    });
                    let frame = bodies.len() - 1;
                    connections.push(secondary.connection(file, "secondary", 0, frame)?);
                    for dx in [0.5 * wb, -0.5 * wb] {
                        add_wheelset(&mut bodies, &mut wheelsets, &mut connections, x + dx, frame)?;
                    }
                }
            }
            (None, None) => {
                for &x in &v.wheelset.positions_m {
                    add_wheelset(&mut bodies, &mut wheelsets, &mut connections, x, 0)?;
                }
            }
            _ => {
                return Err(field_error(
                    file,
                    "bogie",
                    "a [bogie] needs a [secondary] suspension and the other way round".into(),
                ));
            }
        }
        if wheelsets.is_empty() {
            return Err(field_error(
                file,
                "wheelset.positions_m",
                "the vehicle has no wheelsets".into(),
            ));
        }
        // Leading first: sort wheelsets by position, front (largest x) first.
        wheelsets.sort_by(|&a, &b| bodies[b].x.total_cmp(&bodies[a].x));
        Ok(Self {
            name: v.name,
            description: v.description,
            wheel_profile: v.wheels.profile,
            wheel_radius: positive(file, "wheels.radius_m", v.wheels.radius_m, 0.2, 0.7)?,
            flange_back_spacing: positive(
                file,
                "wheels.flange_back_mm",
                v.wheels.flange_back_mm,
                900.0,
                1700.0,
            )? * 1e-3,
            bodies,
            wheelsets,
            connections,
            cg_height: positive(file, "body.cg_height_m", v.body.cg_height_m, 0.0, 5.0)?,
            primary_kz: positive(file, "primary.kz_n_per_m", v.primary.kz_n_per_m, 0.0, 1e10)?,
            empty_body: match v.body.empty_mass_kg {
                Some(m) => Some(EmptyBody {
                    mass: positive(file, "body.empty_mass_kg", m, 1.0, v.body.mass_kg)?,
                    cg_height: positive(
                        file,
                        "body.empty_cg_height_m",
                        v.body.empty_cg_height_m.unwrap_or(v.body.cg_height_m),
                        0.0,
                        5.0,
                    )?,
                }),
                None => None,
            },
            bearing: match &v.bearing {
                Some(b) => b.bearing(file)?,
                None => Bearing::default(),
            },
        })
    }

    /// The vehicle in load state `state`; `Empty` needs `body.empty_mass_kg`.
    pub fn in_state(&self, state: LoadState) -> Result<Self> {
        match (state, self.empty_body) {
            (LoadState::Loaded, _) => Ok(self.clone()),
            (LoadState::Empty, Some(e)) => {
                let mut v = self.clone();
                let body = &mut v.bodies[0];
                body.yaw_inertia *= e.mass / body.mass;
                body.mass = e.mass;
                v.cg_height = e.cg_height;
                v.name = format!("{} (empty)", self.name);
                Ok(v)
            }
            (LoadState::Empty, None) => Err(field_error(
                &self.name,
                "body.empty_mass_kg",
                "the route runs this vehicle empty, but its file gives no empty body mass".into(),
            )),
        }
    }

    /// A built-in vehicle by name.
    pub fn built_in(name: &str) -> Result<Self> {
        let (_, text) = BUILT_IN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            field_error(
                "<built-in>",
                "vehicle",
                format!(
                    "unknown vehicle `{name}`; built in: {}",
                    BUILT_IN.map(|b| b.0).join(", ")
                ),
            )
        })?;
        Self::from_toml(text, &format!("<built-in {name}>"))
    }

    /// A vehicle from a TOML file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Total mass [kg].
    pub fn mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Static load of one wheel [N]: the vehicle's weight shared equally by its wheels.
    pub fn static_wheel_load(&self) -> f64 {
        self.mass() * crate::GRAVITY / (2.0 * self.wheelsets.len() as f64)
    }

    /// Static load of one axlebox [N]: a wheel's static load less half its wheelset's weight
    /// (lubricants-2022, Eq. 12, `G = (G00 − Gr)/2`).
    pub fn static_axlebox_load(&self) -> f64 {
        let ws = self.wheelsets.first().map_or(0.0, |&i| self.bodies[i].mass);
        self.static_wheel_load() - 0.5 * ws * crate::GRAVITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-ins load; the two-axle wagon carries melnik-2020's Table 1:
    /// 40 770 kg body, two 1 925 kg wheelsets 5.2 m apart, so a 22.3 t axle load.
    #[test]
    fn two_axle_wagon_from_melnik_2020() {
        let v = Vehicle::built_in("two-axle-wagon").unwrap();
        assert_eq!(v.wheelsets.len(), 2);
        assert!(
            (v.bodies[v.wheelsets[0]].x - 2.6).abs() < 1e-12
                && (v.bodies[v.wheelsets[1]].x + 2.6).abs() < 1e-12
        );
        let axle_load_t = 2.0 * v.static_wheel_load() / crate::GRAVITY / 1e3;
        assert!((axle_load_t - 22.31).abs() < 0.01, "{axle_load_t}");
        // Yaw stiffness of the axlebox guidance: 2·kx·b² with kx = 12 MN/m.
        assert!((v.connections[0].k_yaw - 2.0 * 12e6 * 1.0).abs() < 1.0);
        assert!(Vehicle::built_in("single-wheelset").is_ok());
    }

    #[test]
    fn bad_vehicle_files_name_the_field() {
        let e = Vehicle::built_in("tram").unwrap_err().to_string();
        assert!(e.contains("tram") && e.contains("two-axle-wagon"), "{e}");
        let text = BUILT_IN[0].1.replace("mass_kg = 40770", "mass_kg = -1");
        let e = Vehicle::from_toml(&text, "w.toml").unwrap_err().to_string();
        assert!(e.contains("w.toml") && e.contains("body.mass_kg"), "{e}");
        let e = Vehicle::from_toml("name = 1", "w.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("w.toml"), "{e}");
    }
}
