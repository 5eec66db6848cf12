//! Geometry checks of `scene`: positive sizes, a resolution that fits the body, and a
//! well-formed slope (parametric or a simple polygon).
//!
//! The spacing rule: `dx` must be at most a third of the smallest body dimension, so
//! that the thinnest part of the body has at least three particles across it; fewer
//! cannot carry a stress gradient (bending of the plate, the stress of a column).

use crate::study::checker::{B, Checker, approx_at_most, num};
use crate::study::schema::{Scene, SlopeScene};

pub(crate) fn check_scene(c: &mut Checker, scene: &Scene) {
    let res = scene.resolution();
    let dx_ok = c.range("scene.spacing", res.spacing, B::Open(0.0), B::Free, "dx", "m");
    c.range("scene.smoothing_ratio", res.smoothing_ratio, B::Closed(1.0), B::Closed(2.0), "h/dx", "");
    let mut dims: Vec<(String, f64)> = Vec::new();
    let d = &mut dims;
    match scene {
        Scene::Column(s) => {
            size(c, d, "width", s.width);
            size(c, d, "height", s.height);
        }
        Scene::Plate(s) => {
            size(c, d, "length", s.length);
            size(c, d, "thickness", s.thickness);
            size(c, d, "clamp_length", s.clamp_length);
            c.range("scene.tip_velocity_ratio", s.tip_velocity_ratio, B::Open(0.0), B::Open(1.0), "V_f/c0", "");
        }
        Scene::Specimen(s) => {
            size(c, d, "width", s.width);
            size(c, d, "height", s.height);
            c.range("scene.strain_rate", s.strain_rate, B::Open(0.0), B::Free, "strain rate", "1/s");
            c.range("scene.max_strain", s.max_strain, B::Open(0.0), B::Closed(0.5), "max strain", "");
            c.range("scene.stop_below", s.stop_below, B::Closed(0.0), B::Open(1.0), "post-peak stop fraction", "");
            c.range(
                "scene.confining_pressure",
                s.confining_pressure,
                B::Closed(0.0),
                B::Free,
                "confining pressure",
                "Pa",
            );
        }
        Scene::Slope(s) => *d = check_slope(c, s),
    }
    if !dx_ok {
        return;
    }
    if let Some((key, min)) = dims.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
        let limit = min / 3.0;
        if res.spacing > limit {
            c.fail(
                "scene.spacing",
                format!(
                    "scene.spacing = {} is out of range: allowed 0 < dx ≤ {} m, at most a third \
                     of the smallest body dimension ({key} = {}), so that the body is at least \
                     three particles thick",
                    num(res.spacing),
                    approx_at_most(limit),
                    num(*min)
                ),
            );
        }
    }
}

/// Checks a size > 0 and records it as a body dimension.
fn size(c: &mut Checker, dims: &mut Vec<(String, f64)>, key: &str, v: f64) {
    if c.range(&format!("scene.{key}"), v, B::Open(0.0), B::Free, key, "m") {
        dims.push((format!("scene.{key}"), v));
    }
}

const PARAMETRIC: [&str; 5] = ["height", "angle", "crest", "toe", "base"];

/// Checks a slope; returns its body dimensions for the spacing rule.
fn check_slope(c: &mut Checker, s: &SlopeScene) -> Vec<(String, f64)> {
    let values = [s.height, s.angle, s.crest, s.toe, s.base];
    let given: Vec<&str> = PARAMETRIC.iter().zip(values).filter_map(|(k, v)| v.map(|_| *k)).collect();
    if let Some(poly) = &s.polygon {
        for k in given {
            c.fail(
                &format!("scene.{k}"),
                format!(
                    "scene.{k} cannot be combined with scene.polygon: give either the parametric \
                     keys ({}) or a polygon",
                    PARAMETRIC.join(", ")
                ),
            );
        }
        return check_polygon(c, poly);
    }
    let mut dims = Vec::new();
    for (k, v) in PARAMETRIC.iter().zip(values) {
        let path = format!("scene.{k}");
        let Some(v) = v else {
            c.fail(
                &path,
                format!(
                    "{path} is required for a parametric slope (which needs all of {}), or give \
                     scene.polygon instead",
                    PARAMETRIC.join(", ")
                ),
            );
            continue;
        };
        match *k {
            "height" => {
                if c.range(&path, v, B::Open(0.0), B::Free, "height", "m") {
                    dims.push((path, v));
                }
            }
            "angle" => {
                c.range(&path, v, B::Open(0.0), B::Closed(90.0), "β", "°");
            }
            _ => {
                // The foundation has a thickness to resolve; the flats may be zero.
                if c.range(&path, v, B::Closed(0.0), B::Free, k, "m") && *k == "base" && v > 0.0 {
                    dims.push((path, v));
                }
            }
        }
    }
    dims
}

/// A polygon must be simple (no repeated points, no crossing edges) with non-zero area.
fn check_polygon(c: &mut Checker, poly: &[[f64; 2]]) -> Vec<(String, f64)> {
    let n = poly.len();
    if n < 3 {
        c.fail("scene.polygon", format!("scene.polygon has {n} points; a polygon needs at least 3"));
        return Vec::new();
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if poly[i] == poly[j] {
            let what = if j == 0 {
                "repeats the first point (the polygon closes itself; remove the last point)"
            } else {
                "repeats the previous point"
            };
            let k = if j == 0 { n - 1 } else { j };
            c.fail(&format!("scene.polygon[{k}]"), format!("scene.polygon[{k}] {what}"));
            return Vec::new();
        }
    }
    'outer: for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let (p, q) = (poly[j], poly[(j + 1) % n]);
            if segments_touch(a, b, p, q) {
                c.fail(
                    "scene.polygon",
                    format!(
                        "scene.polygon is not simple: edge {i}→{} crosses edge {j}→{}; the \
                         section must not intersect itself",
                        (i + 1) % n,
                        (j + 1) % n
                    ),
                );
                break 'outer;
            }
        }
    }
    let twice_area: f64 = (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in poly {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
    if twice_area.abs() <= 1e-12 * w * h || w == 0.0 || h == 0.0 {
        c.fail("scene.polygon", "scene.polygon has zero area (its points are collinear)".into());
        return Vec::new();
    }
    vec![("the width of scene.polygon".into(), w), ("the height of scene.polygon".into(), h)]
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0]) && p[0] <= a[0].max(b[0]) && p[1] >= a[1].min(b[1]) && p[1] <= a[1].max(b[1])
}

/// Whether segments ab and pq share any point (crossing, touching or overlapping).
fn segments_touch(a: [f64; 2], b: [f64; 2], p: [f64; 2], q: [f64; 2]) -> bool {
    let (o1, o2) = (orient(a, b, p), orient(a, b, q));
    let (o3, o4) = (orient(p, q, a), orient(p, q, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, p))
        || (o2 == 0.0 && on_segment(a, b, q))
        || (o3 == 0.0 && on_segment(p, q, a))
        || (o4 == 0.0 && on_segment(p, q, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly_problems(poly: &[[f64; 2]]) -> Vec<String> {
        let mut c = Checker::default();
        check_polygon(&mut c, poly);
        c.problems.into_iter().map(|p| p.message).collect()
    }

    #[test]
    fn polygons() {
        assert!(poly_problems(&[[0.0, 0.0], [10.0, 0.0], [10.0, 5.0], [0.0, 8.0]]).is_empty());
        let m = poly_problems(&[[0.0, 0.0], [10.0, 0.0]]);
        assert_eq!(m, ["scene.polygon has 2 points; a polygon needs at least 3"]);
        let m = poly_problems(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
        assert_eq!(m, ["scene.polygon has zero area (its points are collinear)"]);
        let m = poly_problems(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]);
        assert!(m[0].contains("edge 0→1 crosses edge 2→3"), "{m:?}");
        let m = poly_problems(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]]);
        assert!(m[0].starts_with("scene.polygon[3] repeats the first point"), "{m:?}");
    }
}
