//! lubricants-2022 §4.6 and §5.3 (Friction Issues over the Railway Wheels-Axis Assembly Motion, Lubricants 2022): the
//! tapered-roller axlebox bearing of the loaded Y25 wagon (48 070 kg,
//! wheelset 1 700 kg, wheels 0.92 m) on straight track (F_z = 0.5 Q,
//! Y/Q 0.5) and in a curve (overloaded wheel 0.75 Q with Y/Q 0.5,
//! underloaded 0.25 Q with Nadal's Y/Q at 60° and μ 0.3 — the paper gives
//! no μ there; 0.4 moves its indicator by 3 %), T_x = μQ/√2 (Eq. 9).
//! Published: the torque is least between 15 and 20 km/h; the curve
//! raises it 50 % on the overloaded wheel and lowers it 50 % on the
//! underloaded one (Figure 10); the indicator `I = M_min / (0.5 d_m √(F_z² + F_y²))`
//! of Table 3.

use super::{Band, Context, Published, Row};
use crate::GRAVITY;
use crate::error::Result;
use crate::vehicle::bearing::{Bearing, BearingLoad};

const SOURCE_FIG: &str = "Lubricants 2022 [lubricants-2022], §5.3 / Fig. 10";
const SOURCE_TABLE: &str = "Lubricants 2022 [lubricants-2022], Table 3";
/// Loaded wagon mass [kg] and wheelset mass [kg] (lubricants-2022, §4.4).
const WAGON_MASS: f64 = 48_070.0;
const WHEELSET_MASS: f64 = 1_700.0;
/// Wheel radius [m].
const WHEEL_RADIUS: f64 = 0.46;
/// Wheel–rail friction for the longitudinal force and Nadal's criterion [-] (assumed).
const MU: f64 = 0.3;
/// Nadal's largest contact angle [rad] (60°).
const NADAL_ANGLE: f64 = std::f64::consts::FRAC_PI_3;

/// One loading of Figure 10 and Table 3.
struct Loading {
    name: &'static str,
    /// Share of the axle load on the wheel [-].
    share: f64,
    /// Y/Q [-].
    y_over_q: f64,
}

/// The least torque over 0.5–120 km/h (0.1 km/h steps) [N m] and its speed [km/h].
fn minimum(bearing: &Bearing, load: &BearingLoad) -> Result<(f64, f64)> {
    let mut best = (f64::INFINITY, 0.0);
    for k in 5..=1200 {
        let kmh = 0.1 * k as f64;
        let t = bearing.torque(kmh / 3.6 / WHEEL_RADIUS, load)?.total_nm;
        if t < best.0 {
            best = (t, kmh);
        }
    }
    Ok(best)
}

pub(super) fn lubricants_2022(_: &Context) -> Result<Vec<Row>> {
    let weight = WAGON_MASS * GRAVITY;
    let axle = 0.25 * weight;
    let static_axlebox = 0.5 * (axle - WHEELSET_MASS * GRAVITY);
    let (s, c) = NADAL_ANGLE.sin_cos();
    let nadal = (s / c - MU) / (1.0 + MU * s / c);
    let loadings = [
        Loading {
            name: "straight, F_z = 0.5 Q",
            share: 0.5,
            y_over_q: 0.5,
        },
        Loading {
            name: "curve, overloaded F_z = 0.75 Q",
            share: 0.75,
            y_over_q: 0.5,
        },
        Loading {
            name: "curve, underloaded F_z = 0.25 Q (Nadal)",
            share: 0.25,
            y_over_q: nadal,
        },
    ];
    let bearing = Bearing::default();
    let dm = 0.5 * (bearing.bore + bearing.outer);
    let published_i = [0.0018, 0.0014, 0.0029];
    let mut rows = Vec::new();
    let mut minima = Vec::new();
    for (l, &i_pub) in loadings.iter().zip(&published_i) {
        let fz = l.share * axle;
        let fy = l.y_over_q * fz;
        let load = BearingLoad {
            vertical: fz,
            longitudinal: MU * fz / std::f64::consts::SQRT_2,
            lateral: fy,
            static_axlebox,
        };
        let (m_min, at) = minimum(&bearing, &load)?;
        minima.push(m_min);
        rows.push(Row {
            case: "lubricants-2022-bearing",
            source: SOURCE_FIG,
            quantity: format!("speed of least bearing torque, {}", l.name),
            unit: "km/h",
            published: Published::Range(15.0, 20.0),
            ours: at,
            band: Band::Inside(15.0, 20.0),
            known_miss: (l.share > 0.5).then_some(
                "a larger load moves the crossing of the falling sliding and rising rolling torque up",
            ),
        });
        rows.push(Row {
            case: "lubricants-2022-bearing",
            source: SOURCE_TABLE,
            quantity: format!("indicator I = M_min/(0.5 d_m √(F_z²+F_y²)), {}", l.name),
            unit: "-",
            published: Published::Value(i_pub),
            ours: m_min / (0.5 * dm * fz.hypot(fy)),
            band: Band::Relative(0.10),
            known_miss: Some(
                "1.3× the paper's for every loading (their ratios agree within 3 %): the paper's normalisation differs",
            ),
        });
    }
    for (k, published) in [(1, 1.5), (2, 0.5)] {
        rows.push(Row {
            case: "lubricants-2022-bearing",
            source: SOURCE_FIG,
            quantity: format!("least torque, {} over straight", loadings[k].name),
            unit: "-",
            published: Published::Value(published),
            ours: minima[k] / minima[0],
            band: Band::Relative(0.10),
            known_miss: Some(
                "the printed model cannot give it: seal and drag torques do not depend on load, rolling grows as load^0.31, Eq. 13 lifts a light wheel's load to the static axlebox load",
            ),
        });
    }
    Ok(rows)
}
