//! Monitor points: the solid particle nearest to a named or given point.

use super::Body;
use super::lattice::nearest_solid;
use crate::solver::model::MonitorPoint;
use crate::sph::Particles;
use crate::study::schema::{Monitor, NamedMonitor, Scene};

/// Resolves the study's `monitors` list.
pub fn resolve(requested: &[Monitor], p: &Particles, body: &Body, scene: &Scene) -> anyhow::Result<Vec<MonitorPoint>> {
    requested
        .iter()
        .map(|m| {
            let (name, x, y) = match m {
                Monitor::Point(pt) => (pt.name.clone(), pt.at[0], pt.at[1]),
                Monitor::Named(NamedMonitor::Top) => ("top".into(), 0.5 * (body.x0 + body.x1), body.y1),
                Monitor::Named(NamedMonitor::Tip) => match scene {
                    Scene::Plate(_) => ("tip".into(), body.x1, 0.5 * (body.y0 + body.y1)),
                    _ => anyhow::bail!("monitors: `tip` is only defined for scene.kind = plate"),
                },
                Monitor::Named(NamedMonitor::Crest) => match scene {
                    Scene::Slope(sl) => {
                        let (_, crest) = super::slope::outline(sl);
                        ("crest".into(), crest[0], crest[1])
                    }
                    _ => anyhow::bail!("monitors: `crest` is only defined for scene.kind = slope"),
                },
            };
            Ok(MonitorPoint { name, particle: nearest_solid(p, x, y) })
        })
        .collect()
}
