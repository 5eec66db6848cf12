//! The framework of the study checks: the problem collector and how numbers and
//! ranges are printed in messages.

use crate::study::error::{ErrorKind, Problem};
use crate::study::schema::MaterialModel;

/// A bound of an allowed range.
#[derive(Debug, Clone, Copy)]
pub(crate) enum B {
    Open(f64),
    Closed(f64),
    Free,
}

/// Collects problems.
#[derive(Debug, Default)]
pub(crate) struct Checker {
    pub problems: Vec<Problem>,
}

impl Checker {
    pub fn fail(&mut self, path: &str, message: String) {
        self.problems.push(Problem::new(ErrorKind::Range, path, message));
    }

    /// Checks `lo (<|≤) v (<|≤) hi`; `sym` names the quantity in the allowed range
    /// (`ν`, `dx`), `unit` follows it. Returns whether the value is allowed.
    pub fn range(&mut self, path: &str, v: f64, lo: B, hi: B, sym: &str, unit: &str) -> bool {
        self.range_note(path, v, lo, hi, sym, unit, "")
    }

    /// Like `range`, with a reason appended to the message.
    #[allow(clippy::too_many_arguments)]
    pub fn range_note(&mut self, path: &str, v: f64, lo: B, hi: B, sym: &str, unit: &str, note: &str) -> bool {
        let ok = match lo {
            B::Open(a) => v > a,
            B::Closed(a) => v >= a,
            B::Free => !v.is_nan(),
        } && match hi {
            B::Open(b) => v < b,
            B::Closed(b) => v <= b,
            B::Free => true,
        };
        if !ok {
            let text = range_text(lo, hi, sym, unit);
            let note = if note.is_empty() { String::new() } else { format!(" ({note})") };
            self.fail(path, format!("{path} = {} is out of range: allowed {text}{note}", num(v)));
        }
        ok
    }

    /// Checks an integer against its minimum.
    pub fn at_least(&mut self, path: &str, v: u64, min: u64) -> bool {
        let ok = v >= min;
        if !ok {
            self.fail(path, format!("{path} = {v} is out of range: allowed ≥ {min}"));
        }
        ok
    }
}

fn range_text(lo: B, hi: B, sym: &str, unit: &str) -> String {
    let unit = match unit {
        "" => String::new(),
        "°" => "°".to_string(),
        u => format!(" {u}"),
    };
    match (lo, hi) {
        (B::Open(a), B::Free) => format!("{sym} > {}{unit}", approx(a)),
        (B::Closed(a), B::Free) => format!("{sym} ≥ {}{unit}", approx(a)),
        (B::Free, B::Open(b)) => format!("{sym} < {}{unit}", approx(b)),
        (B::Free, B::Closed(b)) => format!("{sym} ≤ {}{unit}", approx(b)),
        (B::Free, B::Free) => format!("any finite {sym}"),
        (lo, hi) => {
            let l = match lo {
                B::Open(a) => format!("{} < ", approx(a)),
                B::Closed(a) => format!("{} ≤ ", approx(a)),
                B::Free => String::new(),
            };
            let h = match hi {
                B::Open(b) => format!(" < {}", approx(b)),
                B::Closed(b) => format!(" ≤ {}", approx(b)),
                B::Free => String::new(),
            };
            format!("{l}{sym}{h}{unit}")
        }
    }
}

/// A value as the user would write it: `0.5`, `2000`, `1e8`, `2.5e6`.
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-3..1e5).contains(&a) { format!("{v}") } else { format!("{v:e}") }
}

/// A derived value (a limit computed from others), to four significant digits.
pub(crate) fn approx(v: f64) -> String {
    fn trim(s: &str) -> &str {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s }
    }
    let a = v.abs();
    if v == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        trim(&format!("{v:.digits$}")).to_string()
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim(mantissa))
    }
}

/// An upper limit to four significant digits, rounded down so that the value printed is
/// itself allowed (`approx(2/3)` is 0.6667, above the limit; this gives 0.6666).
pub(crate) fn approx_at_most(v: f64) -> String {
    let rounded = approx(v);
    if rounded.parse::<f64>().is_ok_and(|r| r <= v) || v == 0.0 || !v.is_finite() {
        return rounded;
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    approx((v * scale).floor() / scale)
}

pub(crate) fn model_name(m: MaterialModel) -> &'static str {
    match m {
        MaterialModel::Elastic => "elastic",
        MaterialModel::Brittle => "brittle",
        MaterialModel::MohrCoulomb => "mohr_coulomb",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_as_written() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(2000.0), "2000");
        assert_eq!(num(1e8), "1e8");
        assert_eq!(num(2.5e6), "2.5e6");
        assert_eq!(num(-1.0), "-1");
        assert_eq!(approx(1.0 / 3.0), "0.3333");
        assert_eq!(approx(2.0 / 3.0 * 100.0), "66.67");
        assert_eq!(approx_at_most(2.0 / 3.0), "0.6666");
        assert_eq!(approx_at_most(0.5), "0.5");
        assert_eq!(approx_at_most(1.0 / 3.0), "0.3333");
        assert_eq!(approx_at_most(2.0e7 / 3.0), "6.666e6");
        assert_eq!(approx(5.0), "5");
        assert_eq!(approx(1e5), "1e5");
        assert_eq!(approx(1.5e-7), "1.5e-7");
    }

    #[test]
    fn range_texts() {
        assert_eq!(range_text(B::Open(-1.0), B::Open(0.5), "ν", ""), "-1 < ν < 0.5");
        assert_eq!(range_text(B::Open(0.0), B::Closed(1e5), "ρ", "kg/m³"), "0 < ρ ≤ 1e5 kg/m³");
        assert_eq!(range_text(B::Closed(0.0), B::Free, "c", "Pa"), "c ≥ 0 Pa");
    }
}
