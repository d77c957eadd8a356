//! Track layouts: a sequence of straights, circular arcs and transitions
//! (clothoids: curvature, cant and gauge widening ramp linearly between
//! their neighbours), read from TOML or built from a few numbers.
//!
//! Signs follow the track frame of `crate::contact`: curvature is positive
//! for a curve to the left (centre on the +y side); the cant angle is
//! positive when the track plane tilts towards +y, so a left curve with
//! its outer (right) rail raised has positive curvature and cant, and
//! gravity's component in the track plane, g·sin θ, points to the centre.

use crate::error::{Error, Result};
use serde::Deserialize;

/// Which way an arc turns, seen in the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Centre of curvature on the left (+y).
    Left,
    /// Centre of curvature on the right (−y).
    Right,
}

impl Direction {
    fn sign(self) -> f64 {
        match self {
            Direction::Left => 1.0,
            Direction::Right => -1.0,
        }
    }
}

/// One section of a layout file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum SectionSpec {
    /// Straight track.
    Straight {
        /// Length [m].
        length_m: f64,
    },
    /// Clothoid: curvature, cant and widening ramp linearly from the
    /// previous section's values to the next one's.
    Transition {
        /// Length [m].
        length_m: f64,
    },
    /// Circular arc.
    Arc {
        /// Length [m].
        length_m: f64,
        /// Radius [m].
        radius_m: f64,
        /// Turning direction.
        direction: Direction,
        /// Cant (elevation of the outer rail) [mm].
        #[serde(default)]
        cant_mm: f64,
        /// Gauge widening [mm].
        #[serde(default)]
        gauge_widening_mm: f64,
        /// Friction of both rails' tops with a top-of-rail friction modifier in this arc [-].
        #[serde(default)]
        top_of_rail_mu: Option<f64>,
        /// Friction of the high (outer) rail's gauge face, lubricated in this arc [-].
        #[serde(default)]
        gauge_face_mu: Option<f64>,
    },
}

/// A layout file: `[[section]]` tables in running order.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutFile {
    #[serde(default)]
    name: Option<String>,
    /// Lateral distance between the rails' running circles the cant is measured over [mm].
    #[serde(default = "default_cant_base_mm")]
    cant_base_mm: f64,
    section: Vec<SectionSpec>,
}

fn default_cant_base_mm() -> f64 {
    CANT_BASE * 1e3
}

/// Distance between the rails' contact points that cant is given over for standard gauge [m].
pub const CANT_BASE: f64 = 1.5;

/// Geometry of the track at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// Curvature [1/m], positive to the left.
    pub curvature: f64,
    /// Rate of change of curvature along the track [1/m²].
    pub curvature_rate: f64,
    /// Cant angle [rad], positive tilting the track plane towards +y.
    pub cant_angle: f64,
    /// Gauge widening [m].
    pub gauge_widening: f64,
    /// Friction of the rail tops where a friction modifier is applied [-].
    pub top_of_rail_mu: Option<f64>,
    /// Friction of the high rail's gauge face where it is lubricated [-].
    pub gauge_face_mu: Option<f64>,
}

/// A section with its end values, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Start [m].
    pub(crate) start: f64,
    /// Length [m].
    pub(crate) length: f64,
    /// Curvature at the start and end [1/m].
    pub(crate) curvature: (f64, f64),
    /// Cant angle at the start and end [rad].
    pub(crate) cant_angle: (f64, f64),
    /// Gauge widening at the start and end [m].
    pub(crate) widening: (f64, f64),
    /// Friction of friction-modified rail tops [-].
    pub(crate) top_of_rail_mu: Option<f64>,
    /// Friction of a lubricated gauge face [-].
    pub(crate) gauge_face_mu: Option<f64>,
}

/// A track layout along its centre line.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    name: String,
    segments: Vec<Segment>,
}

fn bad(file: &str, index: usize, field: &str, message: String) -> Error {
    Error::Input {
        file: file.to_string(),
        line: 0,
        field: format!("section[{index}].{field}"),
        message,
    }
}

impl Layout {
    /// Builds a layout from sections in running order; `source` names them in errors.
    pub fn from_sections(
        name: &str,
        sections: &[SectionSpec],
        cant_base: f64,
        source: &str,
    ) -> Result<Self> {
        if sections.is_empty() {
            return Err(Error::Input {
                file: source.into(),
                line: 0,
                field: "section".into(),
                message: "a layout needs at least one section".into(),
            });
        }
        if !(cant_base > 0.5 && cant_base < 3.0) {
            return Err(Error::Input {
                file: source.into(),
                line: 0,
                field: "cant_base_mm".into(),
                message: format!("{} mm; expected 500 to 3000 mm", cant_base * 1e3),
            });
        }
        // End values of the constant sections (straight or arc); transitions take their neighbours'.
        let constant = |s: &SectionSpec| -> Option<(f64, f64, f64)> {
            match *s {
                SectionSpec::Straight { .. } => Some((0.0, 0.0, 0.0)),
                SectionSpec::Arc {
                    radius_m,
                    direction,
                    cant_mm,
                    gauge_widening_mm,
                    ..
                } => Some((
                    direction.sign() / radius_m,
                    direction.sign() * (cant_mm * 1e-3 / cant_base).asin(),
                    gauge_widening_mm * 1e-3,
                )),
                SectionSpec::Transition { .. } => None,
            }
        };
        let mut segments = Vec::with_capacity(sections.len());
        let mut start = 0.0;
        for (i, s) in sections.iter().enumerate() {
            let length = match *s {
                SectionSpec::Straight { length_m }
                | SectionSpec::Transition { length_m }
                | SectionSpec::Arc { length_m, .. } => length_m,
            };
            if !(length > 0.0 && length < 1e6) {
                return Err(bad(
                    source,
                    i,
                    "length_m",
                    format!("{length}; expected a positive length in metres"),
                ));
            }
            let (mut top_of_rail_mu, mut gauge_face_mu) = (None, None);
            if let SectionSpec::Arc {
                radius_m,
                cant_mm,
                gauge_widening_mm,
                top_of_rail_mu: tor,
                gauge_face_mu: gf,
                ..
            } = *s
            {
                for (field, mu) in [("top_of_rail_mu", tor), ("gauge_face_mu", gf)] {
                    if let Some(mu) = mu
                        && !(0.01..=1.0).contains(&mu)
                    {
                        return Err(bad(
                            source,
                            i,
                            field,
                            format!("{mu}; expected a friction coefficient between 0.01 and 1"),
                        ));
                    }
                }
                (top_of_rail_mu, gauge_face_mu) = (tor, gf);
                if !(10.0..1e6).contains(&radius_m) {
                    return Err(bad(
                        source,
                        i,
                        "radius_m",
                        format!("{radius_m}; expected a radius of at least 10 m"),
                    ));
                }
                if !(0.0..=200.0).contains(&cant_mm) {
                    return Err(bad(
                        source,
                        i,
                        "cant_mm",
                        format!("{cant_mm}; expected 0 to 200 mm"),
                    ));
                }
                if !(0.0..=40.0).contains(&gauge_widening_mm) {
                    return Err(bad(
                        source,
                        i,
                        "gauge_widening_mm",
                        format!("{gauge_widening_mm}; expected 0 to 40 mm"),
                    ));
                }
            }
            let (a, b) = match constant(s) {
                Some(v) => (v, v),
                None => {
                    let before = if i > 0 {
                        constant(&sections[i - 1])
                    } else {
                        Some((0.0, 0.0, 0.0))
                    };
                    let after = sections.get(i + 1).map_or(Some((0.0, 0.0, 0.0)), constant);
                    match (before, after) {
                        (Some(p), Some(n)) => (p, n),
                        _ => return Err(bad(source, i, "kind", "two transitions in a row; a transition joins a straight or arc to another".into())),
                    }
                }
            };
            segments.push(Segment {
                start,
                length,
                curvature: (a.0, b.0),
                cant_angle: (a.1, b.1),
                widening: (a.2, b.2),
                top_of_rail_mu,
                gauge_face_mu,
            });
            start += length;
        }
        Ok(Self {
            name: name.to_string(),
            segments,
        })
    }

    /// Reads a layout from TOML text (`[[section]]` tables with `kind` =
    /// `straight`, `transition` or `arc`); `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let parsed: LayoutFile =
            toml::from_str(text).map_err(|e| crate::error::toml_error(text, file, &e))?;
        Self::from_sections(
            parsed.name.as_deref().unwrap_or(file),
            &parsed.section,
            parsed.cant_base_mm * 1e-3,
            file,
        )
    }

    /// A single curve: `straight` [m], transition [m], arc of `radius` [m]
    /// and `arc_length` [m] with `cant` [m], transition, `straight` again.
    pub fn curve(
        radius: f64,
        cant: f64,
        arc_length: f64,
        transition: f64,
        straight: f64,
        direction: Direction,
    ) -> Result<Self> {
        let mut sections = vec![SectionSpec::Straight { length_m: straight }];
        if transition > 0.0 {
            sections.push(SectionSpec::Transition {
                length_m: transition,
            });
        }
        sections.push(SectionSpec::Arc {
            length_m: arc_length,
            radius_m: radius,
            direction,
            cant_mm: cant * 1e3,
            gauge_widening_mm: 0.0,
            top_of_rail_mu: None,
            gauge_face_mu: None,
        });
        if transition > 0.0 {
            sections.push(SectionSpec::Transition {
                length_m: transition,
            });
        }
        sections.push(SectionSpec::Straight { length_m: straight });
        Self::from_sections(&format!("R{radius} m curve"), &sections, CANT_BASE, "curve")
    }

    /// Straight track of `length` [m] (stability runs).
    pub fn straight(length: f64) -> Result<Self> {
        Self::from_sections(
            &format!("straight {length} m"),
            &[SectionSpec::Straight { length_m: length }],
            CANT_BASE,
            "straight",
        )
    }

    /// The layout's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The sections with their end values, in order (what the GPU's pass kernel evaluates).
    pub(crate) fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Total length [m].
    pub fn length(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.start + s.length)
    }

    /// Track geometry at distance `s` [m] from the start (clamped to the layout).
    pub fn at(&self, s: f64) -> TrackPoint {
        let i = self
            .segments
            .partition_point(|seg| seg.start <= s)
            .saturating_sub(1);
        let seg = &self.segments[i];
        let f = ((s - seg.start) / seg.length).clamp(0.0, 1.0);
        let lerp = |(a, b): (f64, f64)| a + f * (b - a);
        TrackPoint {
            curvature: lerp(seg.curvature),
            curvature_rate: (seg.curvature.1 - seg.curvature.0) / seg.length,
            cant_angle: lerp(seg.cant_angle),
            gauge_widening: lerp(seg.widening),
            top_of_rail_mu: seg.top_of_rail_mu,
            gauge_face_mu: seg.gauge_face_mu,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// melnik-2020, Table 2, scenario 1 (`datasets/tracks/melnik-2020-scenario1.toml`).
    const S_CURVE_SCENARIO1: &str =
        include_str!("../../datasets/tracks/melnik-2020-scenario1.toml");

    #[test]
    fn melnik_2020_s_curve() {
        let l = Layout::from_toml(S_CURVE_SCENARIO1, "s.toml").unwrap();
        assert!((l.length() - 220.0).abs() < 1e-9);
        let p = l.at(60.0);
        assert!((p.curvature + 1.0 / 150.0).abs() < 1e-12);
        assert!((p.cant_angle + (0.15f64 / 1.5).asin()).abs() < 1e-12);
        assert!((l.at(160.0).curvature - 1.0 / 150.0).abs() < 1e-12);
        // Halfway along the first transition: half the curvature, ramping at 1/(150·0.25) per metre.
        let t = l.at(29.875);
        assert!(
            (t.curvature + 0.5 / 150.0).abs() < 1e-12
                && (t.curvature_rate + 1.0 / (150.0 * 0.25)).abs() < 1e-9
        );
        assert_eq!(l.at(5.0).curvature, 0.0);
    }

    #[test]
    fn bad_layouts_name_the_field() {
        let e = Layout::from_toml(
            "[[section]]\nkind = \"arc\"\nlength_m = 10\nradius_m = -5\ndirection = \"left\"\n",
            "t.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("t.toml") && e.contains("section[0].radius_m"),
            "{e}"
        );
        let e = Layout::from_toml("[[section]]\nkind = \"bend\"\nlength_m = 10\n", "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.toml") && e.contains("bend"), "{e}");
        let e = Layout::from_toml("[[section]]\nkind = \"transition\"\nlength_m = 10\n[[section]]\nkind = \"transition\"\nlength_m = 10\n", "t.toml").unwrap_err().to_string();
        assert!(e.contains("two transitions"), "{e}");
    }
}
