//! The fissures as lines through the body, for the damage pictures (issue 12 asks for
//! the appendix figures with "fissures drawn as segments").
//!
//! A fissure is a segment in the reference configuration and is generated over the
//! body's bounding box (`random::fissures`), so on a slope part of it lies in the air
//! above the face; and once the body deforms, the straight reference segment no longer
//! sits on the particles it cut. A trace is the part of the segment that lies in the
//! body, carried with the body: the segment is sampled at dx/4, each sample keeps the
//! solid particle nearest to it in the reference configuration (within 0.75·dx: on a
//! square lattice no point of the body is farther than dx/√2 from a particle, and the
//! body's edge lies dx/2 beyond the outermost particles, so a trace overshoots the edge
//! by at most dx/4) and moves with that particle's displacement. A trace is broken where
//! a sample has no particle (a re-entrant corner, a fissure that leaves the body) and
//! where two consecutive displaced samples are more than dx apart (the fissure has been
//! torn across, as at a slip surface).

use crate::random::fissures::Fissure;
use crate::sph::neighbours::NeighbourList;

/// The traces of `fissures` through the body whose solid particles sit at
/// (`x_ref`, `y_ref`) in the reference configuration and have moved by (`ux`, `uy`);
/// `dx` is the particle spacing. Each trace is a polyline of at least two points, in the
/// order from the fissure's end 0 to its end 1. For the reference configuration pass
/// zero displacements.
pub fn traces(
    fissures: &[Fissure],
    x_ref: &[f64],
    y_ref: &[f64],
    ux: &[f64],
    uy: &[f64],
    dx: f64,
) -> Vec<Vec<(f64, f64)>> {
    if x_ref.is_empty() || dx.is_nan() || dx <= 0.0 {
        return Vec::new();
    }
    let step = 0.25 * dx;
    // Every fissure's samples in one query, so the particles' grid is built once.
    let (mut qx, mut qy, mut ends) = (Vec::new(), Vec::new(), Vec::with_capacity(fissures.len()));
    for f in fissures {
        let n = ((f.length.max(0.0) / step).ceil() as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            qx.push(f.x0 + t * (f.x1 - f.x0));
            qy.push(f.y0 + t * (f.y1 - f.y0));
        }
        ends.push(qx.len());
    }
    let near = NeighbourList::between(&qx, &qy, x_ref, y_ref, 0.75 * dx);
    let mut out = Vec::new();
    let mut first = 0;
    for end in ends {
        let mut line: Vec<(f64, f64)> = Vec::new();
        for k in first..end {
            let nearest = near.of(k).iter().map(|&j| j as usize).min_by(|&a, &b| {
                let d = |j: usize| (x_ref[j] - qx[k]).powi(2) + (y_ref[j] - qy[k]).powi(2);
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            });
            let Some(j) = nearest else {
                flush(&mut line, &mut out);
                continue;
            };
            let point = (qx[k] + ux[j], qy[k] + uy[j]);
            if let Some(&(px, py)) = line.last()
                && (point.0 - px).hypot(point.1 - py) > dx
            {
                flush(&mut line, &mut out);
            }
            line.push(point);
        }
        flush(&mut line, &mut out);
        first = end;
    }
    out
}

fn flush(line: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>) {
    if line.len() >= 2 {
        out.push(std::mem::take(line));
    } else {
        line.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 × 10 block of particles at spacing 1 (centres 0.5 … 9.5: the body is
    /// [0, 10]²).
    fn block() -> (Vec<f64>, Vec<f64>) {
        (0..100).map(|k| ((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5)).unzip()
    }

    #[test]
    fn a_trace_is_the_part_of_the_fissure_inside_the_body() {
        let (x, y) = block();
        let zero = vec![0.0; x.len()];
        // Horizontal at y = 5 from x = −20 to 30: only [−0.25, 10.25] lies within 0.75 of a
        // particle centre.
        let f = Fissure::from_centre(5.0, 5.0, 50.0, 0.0);
        let t = traces(&[f], &x, &y, &zero, &zero, 1.0);
        assert_eq!(t.len(), 1);
        let (first, last) = (t[0][0], *t[0].last().unwrap());
        assert!((-0.25..=0.25).contains(&first.0) && (9.75..=10.25).contains(&last.0), "{first:?} {last:?}");
        assert!(t[0].iter().all(|p| p.1 == 5.0));
        // A fissure wholly in the air above the body has no trace.
        let above = Fissure::from_centre(5.0, 15.0, 8.0, 30.0);
        assert!(traces(&[above], &x, &y, &zero, &zero, 1.0).is_empty());
        // Several fissures: each gives its own traces, in order.
        let down = Fissure::from_centre(2.0, 5.0, 4.0, 90.0);
        let all = traces(&[above, f, down], &x, &y, &zero, &zero, 1.0);
        assert_eq!(all.len(), 2);
        assert_eq!(all[0], t[0]);
        assert!(all[1].iter().all(|p| (p.0 - 2.0).abs() < 1e-12) && all[1].len() == 17, "{:?}", all[1]);
    }

    #[test]
    fn a_trace_moves_with_the_body_and_breaks_where_it_is_torn() {
        let (x, y) = block();
        // The block's right half (x > 5) has slid 3 up, the left half stays.
        let ux = vec![0.0; x.len()];
        let uy: Vec<f64> = x.iter().map(|&x| if x > 5.0 { 3.0 } else { 0.0 }).collect();
        let f = Fissure::from_centre(5.0, 2.0, 9.0, 0.0);
        let t = traces(&[f], &x, &y, &ux, &uy, 1.0);
        assert_eq!(t.len(), 2, "{t:?}");
        assert!(t[0].iter().all(|p| p.0 <= 5.0 && p.1 == 2.0));
        assert!(t[1].iter().all(|p| p.0 > 5.0 && p.1 == 5.0));
        // A uniform displacement carries the whole trace.
        let (u1, u2) = (vec![1.5; x.len()], vec![-0.5; x.len()]);
        let moved = traces(&[f], &x, &y, &u1, &u2, 1.0);
        let still = traces(&[f], &x, &y, &vec![0.0; x.len()], &vec![0.0; x.len()], 1.0);
        assert_eq!(moved.len(), 1);
        for (a, b) in moved[0].iter().zip(&still[0]) {
            assert!((a.0 - b.0 - 1.5).abs() < 1e-12 && (a.1 - b.1 + 0.5).abs() < 1e-12);
        }
    }
}
