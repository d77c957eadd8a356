//! Plots: `railwear forecast --plots` on the test fleet writes the
//! standard set as valid SVG and PNG, and the points drawn are the
//! exports': every series of the gauges, profiles, plan and rail plots is
//! found in the SVG as a polyline (or bars) whose pixel coordinates are
//! an affine image of the exported values, within 1 px (plotters rounds
//! to whole pixels). `railwear plot --wheelset` marks the wheelset's position.

use railwear::export::forecast::{EVOLUTION, PLAN, PROFILES, RAILS, WHEELSETS};
use railwear::export::{Table, TableSchema, Values};
use std::path::Path;
use std::process::Command;

mod fleet_data;
use fleet_data::{scratch, write_fleet};

const BIN: &str = env!("CARGO_BIN_EXE_railwear");

fn read(dir: &Path, schema: &'static TableSchema) -> Table {
    let path = dir.join(format!("{}.parquet", schema.name));
    railwear::export::parquet::read(std::fs::read(&path).unwrap(), schema, "test")
        .unwrap()
        .0
}

fn floats(t: &Table, name: &str) -> Vec<Option<f64>> {
    match t.column(name).unwrap() {
        Values::Float(v) => v.clone(),
        Values::Int(v) => v.iter().map(|x| x.map(|x| x as f64)).collect(),
        _ => panic!("{name}"),
    }
}

fn texts<'a>(t: &'a Table, name: &str) -> &'a [Option<String>] {
    match t.column(name).unwrap() {
        Values::Text(v) => v,
        _ => panic!("{name}"),
    }
}

/// Every polyline's points (x, y) in pixels.
fn polylines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split('>').next())
        .filter_map(|p| {
            let pts = p.split("points=\"").nth(1)?.split('"').next()?;
            Some(
                pts.split_whitespace()
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect(),
            )
        })
        .collect()
}

/// The largest residual of `px` ≈ a + b·v, least squares.
fn affine_residual(v: &[f64], px: &[f64]) -> f64 {
    let n = v.len() as f64;
    let (mv, mp) = (v.iter().sum::<f64>() / n, px.iter().sum::<f64>() / n);
    let var: f64 = v.iter().map(|x| (x - mv).powi(2)).sum();
    let b = if var > 0.0 {
        v.iter()
            .zip(px)
            .map(|(x, p)| (x - mv) * (p - mp))
            .sum::<f64>()
            / var
    } else {
        0.0
    };
    v.iter()
        .zip(px)
        .map(|(x, p)| (p - (mp + b * (x - mv))).abs())
        .fold(0.0, f64::max)
}

/// Whether some polyline of `svg` draws `points` (an affine image within 1 px, in order).
fn drawn(svg: &str, points: &[(f64, f64)]) -> bool {
    let (vx, vy): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
    polylines(svg).iter().any(|l| {
        if l.len() != points.len() {
            return false;
        }
        let (px, py): (Vec<f64>, Vec<f64>) = l.iter().copied().unzip();
        affine_residual(&vx, &px) <= 1.0 && affine_residual(&vy, &py) <= 1.0
    })
}

/// The heights of the bars of fill `colour`, left to right.
fn bars(svg: &str, colour: &str) -> Vec<(f64, f64)> {
    let attr = |r: &str, k: &str| -> f64 {
        r.split(&format!(" {k}=\""))
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let mut out: Vec<(f64, f64)> = svg
        .split("<rect")
        .skip(1)
        .map(|r| r.split('>').next().unwrap())
        .filter(|r| r.contains(&format!("fill=\"{colour}\"")) && r.contains("stroke=\"none\""))
        .map(|r| (attr(r, "x"), attr(r, "height")))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Bars whose heights are `values` times one scale (the tallest bar's
/// over the largest value), within 1 px; a value under half a pixel at
/// that scale draws no bar.
fn bars_drawn(svg: &str, colour: &str, values: &[f64]) -> bool {
    let heights: Vec<f64> = bars(svg, colour)
        .iter()
        .map(|b| b.1)
        .filter(|h| *h > 0.0)
        .collect();
    let top = values.iter().copied().fold(0.0, f64::max);
    let tallest = heights.iter().copied().fold(0.0, f64::max);
    let scale = tallest / top;
    let visible: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| scale * v >= 0.5)
        .collect();
    if heights.len() != visible.len() || heights.is_empty() || top <= 0.0 {
        println!(
            "{colour}: {} bars for {} values ({values:?})",
            heights.len(),
            visible.len()
        );
        return false;
    }
    heights
        .iter()
        .zip(&visible)
        .all(|(h, v)| (h - scale * v).abs() <= 1.0)
}

#[test]
fn plots_show_the_exports() {
    let dir = scratch("plot", "forecast");
    let fleet = write_fleet(&dir);
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args([
            "forecast",
            "--no-cache",
            "--backend",
            "cpu",
            "--quiet",
            "--plots",
            "--fleet",
        ])
        .arg(&fleet)
        .arg("--output-dir")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plots = out.join("plots");
    let svg = |name: &str| {
        let s = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(
            s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
            "{name}.svg"
        );
        s
    };
    let (evolution, profiles) = (read(&out, &EVOLUTION), read(&out, &PROFILES));
    let ids: Vec<String> = {
        let mut v: Vec<String> = texts(&evolution, "trajectory_id")
            .iter()
            .flatten()
            .cloned()
            .collect();
        v.dedup();
        v
    };
    assert_eq!(ids.len(), 3);
    let km = floats(&evolution, "km");
    for id in &ids {
        let stem = railwear::plot::file_stem(id);
        let rows: Vec<usize> = (0..evolution.len())
            .filter(|&i| texts(&evolution, "trajectory_id")[i].as_deref() == Some(id))
            .collect();
        let g = svg(&format!("gauges-{stem}"));
        for q in ["sd", "sh", "qr", "diameter"] {
            for side in ["left", "right"] {
                let v = floats(&evolution, &format!("{side}_{q}_mm"));
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .map(|&i| (km[i].unwrap(), v[i].unwrap()))
                    .collect();
                assert!(pts.len() >= 3, "{id}: {} steps", pts.len());
                assert!(
                    drawn(&g, &pts),
                    "gauges of {id}: {side} {q} not drawn as exported"
                );
            }
        }
        // The design and the last step's worn profile, both wheels.
        let p = svg(&format!("profiles-{stem}"));
        let (step, wheel) = (floats(&profiles, "step"), texts(&profiles, "wheel"));
        let (y, z) = (floats(&profiles, "y_mm"), floats(&profiles, "z_mm"));
        let of = |s: f64, w: &str| -> Vec<(f64, f64)> {
            (0..profiles.len())
                .filter(|&i| {
                    texts(&profiles, "trajectory_id")[i].as_deref() == Some(id)
                        && step[i] == Some(s)
                        && wheel[i].as_deref() == Some(w)
                })
                .map(|i| (y[i].unwrap(), z[i].unwrap()))
                .collect()
        };
        let last = (rows.len() - 1) as f64;
        for w in ["left", "right"] {
            assert!(drawn(&p, &of(0.0, w)), "{id}: {w} design profile");
            assert!(drawn(&p, &of(last, w)), "{id}: {w} profile of step {last}");
        }
    }
    // Reprofilings per month, as the plan counts them.
    let plan = read(&out, &PLAN);
    let months: Vec<String> = {
        let mut m: Vec<String> = texts(&plan, "month").iter().flatten().cloned().collect();
        m.sort();
        m.dedup();
        m
    };
    let count = |kind: &str| -> Vec<f64> {
        months
            .iter()
            .map(|m| {
                (0..plan.len())
                    .filter(|&i| {
                        texts(&plan, "month")[i].as_deref() == Some(m)
                            && texts(&plan, "event")[i].as_deref() == Some(kind)
                    })
                    .count() as f64
            })
            .collect()
    };
    let p = svg("plan-per-month");
    assert!(
        bars_drawn(&p, "#000000", &count("reprofile")),
        "reprofilings per month"
    );
    assert!(
        bars_drawn(&p, "#1F77B4", &count("replace")),
        "replacements per month"
    );
    // Side wear of every curve's rails.
    let rails = read(&out, &RAILS);
    let curves: Vec<usize> = (0..rails.len())
        .filter(|&i| floats(&rails, "radius_m")[i].is_some())
        .collect();
    let r = svg("rail-side-wear");
    for (side, colour) in [("left", "#000000"), ("right", "#1F77B4")] {
        let v = floats(&rails, &format!("{side}_side_wear_mm_per_mgt"));
        let values: Vec<f64> = curves.iter().map(|&i| v[i].unwrap()).collect();
        assert!(bars_drawn(&r, colour, &values), "{side} rail side wear");
    }
    // Each curve's worn rails: the new head and the worn one at the last
    // tonnage drawn, moved along the exported normal by tonnage × wear.
    let profiles = read(&out, &railwear::export::forecast::RAIL_PROFILES);
    let fleet_in = railwear::fleet::inputs::Fleet::from_file(&fleet).unwrap();
    for &i in &curves {
        let (route, section) = (
            texts(&rails, "route")[i].clone().unwrap(),
            texts(&rails, "section")[i].clone().unwrap(),
        );
        let m = *railwear::plot::rail_traffic(&fleet_in, &rails, i)
            .last()
            .unwrap();
        assert!(m > 0.0);
        let g = svg(&format!(
            "rails-{}-{}",
            railwear::plot::file_stem(&route),
            railwear::plot::file_stem(&section)
        ));
        for side in ["left", "right"] {
            let rows: Vec<usize> = (0..profiles.len())
                .filter(|&k| {
                    texts(&profiles, "route")[k].as_deref() == Some(&route)
                        && texts(&profiles, "section")[k].as_deref() == Some(&section)
                        && texts(&profiles, "rail")[k].as_deref() == Some(side)
                })
                .collect();
            assert!(
                rows.len() > 100,
                "{route} {section} {side}: {} nodes",
                rows.len()
            );
            let col = |n: &str| floats(&profiles, n);
            let (y, z, ny, nz, w) = (
                col("y_mm"),
                col("z_new_mm"),
                col("normal_y"),
                col("normal_z"),
                col("wear_mm_per_mgt"),
            );
            let new: Vec<(f64, f64)> = rows
                .iter()
                .map(|&k| (y[k].unwrap(), z[k].unwrap()))
                .collect();
            let worn: Vec<(f64, f64)> = rows
                .iter()
                .map(|&k| {
                    let d = m * w[k].unwrap();
                    (
                        y[k].unwrap() - d * ny[k].unwrap(),
                        z[k].unwrap() - d * nz[k].unwrap(),
                    )
                })
                .collect();
            assert!(drawn(&g, &new), "{route} {section}: new {side} rail");
            assert!(
                drawn(&g, &worn),
                "{route} {section}: {side} rail after {m} MGT"
            );
        }
    }
    // Every PNG decodes, at the SVG's size.
    for entry in std::fs::read_dir(&plots).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "png") {
            let img = image::load_from_memory(&std::fs::read(&path).unwrap()).unwrap();
            let svg = std::fs::read_to_string(path.with_extension("svg")).unwrap();
            let width = format!("width=\"{}\"", img.width());
            assert!(
                svg.contains(&width),
                "{}: PNG and SVG sizes differ",
                path.display()
            );
        }
    }

    // One wheelset, SVG only: its trajectory's gauges with its position marked.
    let wheelsets = read(&out, &WHEELSETS);
    let i = texts(&wheelsets, "wheelset_id")
        .iter()
        .position(|w| w.as_deref() == Some("B-half"))
        .unwrap();
    let position = floats(&wheelsets, "position_km")[i].unwrap();
    assert!(position > 0.0);
    let o = Command::new(BIN)
        .args(["plot", "--wheelset", "B-half", "--format", "svg", "--fleet"])
        .arg(&fleet)
        .arg("--from")
        .arg(&out)
        .arg("--output-dir")
        .arg(dir.join("one"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let one = std::fs::read_to_string(dir.join("one/gauges-B-half.svg")).unwrap();
    assert!(!dir.join("one/gauges-B-half.png").exists());
    // Four panels, each with a vertical mark: a two-point polyline of one x.
    let marks = polylines(&one)
        .iter()
        .filter(|l| l.len() == 2 && l[0].0 == l[1].0 && (l[0].1 - l[1].1).abs() > 200.0)
        .count();
    assert!(marks >= 4, "{marks} position marks");
}
