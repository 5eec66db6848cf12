//! What accuracy costs: a sweep over one numerical setting (the particle spacing, the
//! CFL number, a tolerance) as a table of the answer, its error and the wall time per
//! level, with the observed order of convergence, and a log–log picture of error
//! against wall time (README, "What accuracy costs"; `iksph summarize --accuracy`).
//!
//! The answer of a level is the mean over its `ok` runs of the quantity (SF, the
//! plate's period, the specimen's peak stress); its error is |answer − reference| /
//! |reference|, with the reference given (an analytic or published value) or, when
//! not, the answer of the finest level. Smaller is finer for every setting the
//! accuracy studies sweep (spacing, CFL number, tolerances).

use super::charts::err;
use super::plots::{FONT, PALETTE, atomically, register_font};
use super::sweep_data::f64_column;
use anyhow::{Context, Result, bail};
use plotters::prelude::*;
use polars::prelude::DataFrame;
use std::path::Path;

/// The quantities a level's answer can be, in the order `--quantity` defaults to the
/// first that the table has values of.
pub const QUANTITIES: [&str; 3] = ["sf", "period", "peak_stress"];

/// One value of the setting.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub setting: f64,
    pub runs: usize,
    /// Runs with status `ok` and a value of the quantity.
    pub answered: usize,
    pub answer: Option<f64>,
    /// Mean wall time of the level's runs (s).
    pub wall_seconds: f64,
    /// Relative error against the reference (`None` for the reference level itself).
    pub error: Option<f64>,
    /// Observed order of convergence from this level and the next coarser one(s).
    pub order: Option<f64>,
}

/// A sweep's accuracy against cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Accuracy {
    pub key: String,
    pub quantity: String,
    pub reference: f64,
    /// Where the reference came from: "given" or "finest level".
    pub reference_from: &'static str,
    /// Coarsest first.
    pub levels: Vec<Level>,
}

/// The levels of `key` in a runs table, coarsest (largest setting) first.
pub fn of_frame(df: &DataFrame, key: &str, quantity: Option<&str>, reference: Option<f64>) -> Result<Accuracy> {
    let setting = f64_column(df, key)?
        .with_context(|| format!("the runs table has no numeric column `{key}` (the setting the sweep varies)"))?;
    let quantity = match quantity {
        Some(q) => q.to_string(),
        None => QUANTITIES
            .iter()
            .find(|q| f64_column(df, q).ok().flatten().is_some_and(|v| v.iter().any(Option::is_some)))
            .with_context(|| format!("no run has a value of any of {}", QUANTITIES.join(", ")))?
            .to_string(),
    };
    let values =
        f64_column(df, &quantity)?.with_context(|| format!("the runs table has no numeric column `{quantity}`"))?;
    let wall = f64_column(df, "wall_seconds")?.context("the runs table has no `wall_seconds`")?;
    let status: Vec<bool> =
        df.column("status").context("the runs table has no `status`")?.str()?.iter().map(|s| s == Some("ok")).collect();
    let mut settings: Vec<f64> = setting.iter().flatten().copied().collect();
    settings.sort_by(|a, b| b.total_cmp(a));
    settings.dedup();
    if settings.len() < 2 {
        bail!("`{key}` takes {} value(s) in this sweep: an accuracy study needs at least two", settings.len());
    }
    let mut levels: Vec<Level> = settings
        .iter()
        .map(|&s| {
            let rows: Vec<usize> = (0..df.height()).filter(|&i| setting[i] == Some(s)).collect();
            let ok: Vec<f64> = rows.iter().filter(|&&i| status[i]).filter_map(|&i| values[i]).collect();
            let walls: Vec<f64> = rows.iter().filter_map(|&i| wall[i]).collect();
            Level {
                setting: s,
                runs: rows.len(),
                answered: ok.len(),
                answer: (!ok.is_empty()).then(|| ok.iter().sum::<f64>() / ok.len() as f64),
                wall_seconds: walls.iter().sum::<f64>() / walls.len().max(1) as f64,
                error: None,
                order: None,
            }
        })
        .collect();
    let given = reference.is_some();
    let (reference, reference_from) = match reference {
        Some(r) => (r, "given"),
        None => (
            levels
                .last()
                .and_then(|l| l.answer)
                .context("the finest level has no `ok` run to serve as the reference")?,
            "finest level",
        ),
    };
    let finest = levels.len() - 1;
    for (k, l) in levels.iter_mut().enumerate() {
        if given || k < finest {
            l.error = l.answer.map(|a| (a - reference).abs() / reference.abs());
        }
    }
    for k in 1..levels.len() {
        levels[k].order = observed_order(&levels, k, given);
    }
    Ok(Accuracy { key: key.to_string(), quantity, reference, reference_from, levels })
}

/// The order p observed at level k (from the coarser ones): with a given reference,
/// from the errors of k − 1 and k, e ∝ h^p; against the finest level's answer, from
/// the answers of k − 2, k − 1 and k when the settings halve (or shrink by any one
/// ratio) evenly, p = ln(|A₁ − A₂| / |A₂ − A₃|) / ln r (Richardson), since the
/// finest level's own error is not known.
fn observed_order(levels: &[Level], k: usize, given: bool) -> Option<f64> {
    let ratio = |a: &Level, b: &Level| a.setting / b.setting;
    let finite = |p: f64| p.is_finite().then_some(p);
    if given {
        let (e1, e2) = (levels[k - 1].error?, levels[k].error?);
        return (e1 > 0.0 && e2 > 0.0)
            .then(|| (e1 / e2).ln() / ratio(&levels[k - 1], &levels[k]).ln())
            .and_then(finite);
    }
    if k < 2 {
        return None;
    }
    let (l1, l2, l3) = (&levels[k - 2], &levels[k - 1], &levels[k]);
    let r = ratio(l1, l2);
    if (r / ratio(l2, l3) - 1.0).abs() > 0.01 {
        return None;
    }
    let (d1, d2) = ((l1.answer? - l2.answer?).abs(), (l2.answer? - l3.answer?).abs());
    (d1 > 0.0 && d2 > 0.0).then(|| (d1 / d2).ln() / r.ln()).and_then(finite)
}

/// The log–log picture: relative error (%) against wall time per level, one line per
/// sweep, each point labelled with its setting and its signed error (the log scale
/// shows |error|; the sign says from which side). Levels without an error (the
/// reference level, runs without an answer) and exact answers (error 0) are left out.
pub fn picture(path: &Path, title: &str, sweeps: &[(String, Accuracy)]) -> Result<()> {
    // (wall time, |error| %, setting, signed error %)
    let points: Vec<Vec<(f64, f64, f64, f64)>> = sweeps
        .iter()
        .map(|(_, a)| {
            a.levels
                .iter()
                .filter_map(|l| {
                    let e = l.error.filter(|&e| e > 0.0)?;
                    let signed = l.answer.map_or(f64::NAN, |v| 100.0 * (v - a.reference) / a.reference.abs());
                    Some((l.wall_seconds.max(1e-3), 100.0 * e, l.setting, signed))
                })
                .collect()
        })
        .collect();
    let all = || points.iter().flatten();
    if all().next().is_none() {
        bail!("no level has a non-zero error to draw");
    }
    let span = |f: fn(&(f64, f64, f64, f64)) -> f64| {
        let (lo, hi) = all().map(f).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        (lo / 2.0, hi * 2.0)
    };
    let ((x0, x1), (y0, y1)) = (span(|p| p.0), span(|p| p.1));
    atomically(path, |tmp| {
        register_font();
        let root = BitMapBackend::new(tmp, (900, 620)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("wall time per run (s)")
            .y_desc("relative error (%)")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for (n, ((label, a), pts)) in sweeps.iter().zip(&points).enumerate() {
            let color = PALETTE[n % PALETTE.len()];
            let line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
            chart
                .draw_series(LineSeries::new(line.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(format!("{label} ({}, {})", a.quantity, a.key))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            chart.draw_series(line.iter().map(|&p| Circle::new(p, 5, color.filled()))).map_err(err)?;
            let style = TextStyle::from((FONT, 13).into_font()).color(&color);
            let short = a.key.rsplit('.').next().unwrap_or(&a.key);
            let text = |p: &(f64, f64, f64, f64)| {
                Text::new(format!("{short} {}: {:+.1}%", p.2, p.3), (p.0 * 1.06, p.1 * 1.06), style.clone())
            };
            chart.draw_series(pts.iter().map(text)).map_err(err)?;
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    fn sweep(h: &[f64], answer: &[f64], wall: &[f64]) -> DataFrame {
        let n = h.len();
        df!(
            "scene.spacing" => h,
            "sf" => answer,
            "wall_seconds" => wall,
            "status" => vec!["ok"; n],
        )
        .unwrap()
    }

    /// A second-order answer A(h) = 3 + 0.5 h²: against the exact 3 the errors fall
    /// 4× per halving (order 2); against the finest level, Richardson gives 2 too.
    #[test]
    fn second_order_answers_show_order_two() {
        let h = [1.0, 0.5, 0.25, 0.125];
        let a: Vec<f64> = h.iter().map(|h| 3.0 + 0.5 * h * h).collect();
        let df = sweep(&h, &a, &[1.0, 8.0, 64.0, 512.0]);
        let given = of_frame(&df, "scene.spacing", None, Some(3.0)).unwrap();
        assert_eq!(given.quantity, "sf");
        assert!((given.levels[0].error.unwrap() - 0.5 / 3.0).abs() < 1e-12);
        for l in &given.levels[1..] {
            assert!((l.order.unwrap() - 2.0).abs() < 1e-9, "{l:?}");
        }
        let finest = of_frame(&df, "scene.spacing", None, None).unwrap();
        assert_eq!(finest.reference, a[3]);
        assert_eq!(finest.levels[3].error, None);
        assert!(finest.levels[1].order.is_none());
        for l in &finest.levels[2..] {
            assert!((l.order.unwrap() - 2.0).abs() < 1e-9, "{l:?}");
        }
    }

    /// Replicates are averaged over `ok` runs only; a level without one has no answer.
    #[test]
    fn levels_average_their_ok_runs() {
        let df = df!(
            "numerics.cfl" => [0.4, 0.4, 0.2, 0.2, 0.1],
            "sf" => [Some(2.0), Some(4.0), Some(1.0), None, Some(3.0)],
            "wall_seconds" => [1.0, 3.0, 5.0, 5.0, 9.0],
            "status" => ["ok", "ok", "diverged", "diverged", "ok"],
        )
        .unwrap();
        let a = of_frame(&df, "numerics.cfl", None, Some(3.0)).unwrap();
        assert_eq!(a.levels.iter().map(|l| l.setting).collect::<Vec<_>>(), [0.4, 0.2, 0.1]);
        assert_eq!((a.levels[0].answer, a.levels[0].wall_seconds, a.levels[0].error), (Some(3.0), 2.0, Some(0.0)));
        assert_eq!((a.levels[1].answered, a.levels[1].answer, a.levels[1].error), (0, None, None));
        assert!(of_frame(&df, "numerics.cfl", Some("period"), None).is_err());
    }

    #[test]
    fn the_picture_is_drawn() {
        let h = [1.0, 0.5, 0.25];
        let df = sweep(&h, &[3.3, 3.1, 3.02], &[1.0, 6.0, 40.0]);
        let a = of_frame(&df, "scene.spacing", None, Some(3.0)).unwrap();
        let dir = std::env::temp_dir().join(format!("iksph-accuracy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("accuracy.png");
        picture(&path, "test", &[("cut".into(), a)]).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 1000);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
