//! The term lists of `effects`, compiled for the hot loops: the same terms in the same
//! order, held as fields, so the per-pair code is straight-line and its sums stay in
//! registers. (Walking the list with a `match` per term per pair kept the sums in
//! memory and made a step 1.45× slower: `iksph bench --particles 5000 --threads 1`,
//! 0.55 against 0.37 CPU seconds.)
//!
//! A compiled set is built from its list only, and each field delegates to the term's
//! own code (`terms`), so what runs is exactly what the list (and `active_effects`)
//! says. The field order is the list order of `Effects::of`; `from_list` asserts it, so
//! the summation order (and every bit of the result) is the list's.

use super::effects::{PairTerm, RateTerm};
use super::terms::{ForceContext, ForcePair, Rate, RatePair, RateSums};
use crate::physics::artificial_stress::ArtificialStress;
use crate::physics::hourglass::HourglassControl;
use crate::physics::viscosity::MonaghanViscosity;
use crate::physics::xsph::Xsph;
use crate::sph::Particles;

/// Pass A's terms (`RateTerm`) as fields.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RateSet {
    continuity: bool,
    velocity_gradient: bool,
    corrected: bool,
    jaumann: bool,
    energy: bool,
    xsph: Option<Xsph>,
}

/// A term's place in the canonical order of its pass (for the order check).
fn rate_rank(t: &RateTerm) -> u8 {
    match t {
        RateTerm::Continuity => 0,
        RateTerm::VelocityGradient => 1,
        RateTerm::CorrectedKinematics => 2,
        RateTerm::Jaumann => 3,
        RateTerm::Energy => 4,
        RateTerm::Xsph(_) => 5,
    }
}

fn pair_rank(t: &PairTerm) -> u8 {
    match t {
        PairTerm::Stress { .. } => 0,
        PairTerm::DamagedContact => 1,
        PairTerm::ArtificialStress(_) => 2,
        PairTerm::Viscosity(_) => 3,
        PairTerm::Hourglass(_) => 4,
    }
}

impl RateSet {
    pub fn from_list(terms: &[RateTerm]) -> RateSet {
        assert!(terms.windows(2).all(|w| rate_rank(&w[0]) < rate_rank(&w[1])), "rate terms out of order: {terms:?}");
        let mut s = RateSet::default();
        for t in terms {
            match *t {
                RateTerm::Continuity => s.continuity = true,
                RateTerm::VelocityGradient => s.velocity_gradient = true,
                RateTerm::CorrectedKinematics => s.corrected = true,
                RateTerm::Jaumann => s.jaumann = true,
                RateTerm::Energy => s.energy = true,
                RateTerm::Xsph(x) => s.xsph = Some(x),
            }
        }
        s
    }

    /// `RateTerm::add` of every term, in list order.
    #[inline(always)]
    pub fn add(&self, p: &Particles, vol: &[f64], q: &RatePair, s: &mut RateSums) {
        if self.continuity {
            RateTerm::Continuity.add(p, vol, q, s);
        }
        if self.velocity_gradient {
            RateTerm::VelocityGradient.add(p, vol, q, s);
        }
        if self.corrected {
            RateTerm::CorrectedKinematics.add(p, vol, q, s);
        }
        if let Some(x) = self.xsph {
            RateTerm::Xsph(x).add(p, vol, q, s);
        }
    }

    /// `RateTerm::finish` of every term, in list order.
    #[inline]
    pub fn finish(&self, p: &Particles, i: usize, s: &mut RateSums, out: &mut Rate) {
        if self.corrected {
            RateTerm::CorrectedKinematics.finish(p, i, s, out);
        }
        if self.jaumann {
            RateTerm::Jaumann.finish(p, i, s, out);
        }
        if self.energy {
            RateTerm::Energy.finish(p, i, s, out);
        }
        if let Some(x) = self.xsph {
            RateTerm::Xsph(x).finish(p, i, s, out);
        }
    }
}

/// Pass B's terms (`PairTerm`) as fields.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairSet {
    /// `Some(corrected)` for the stress term.
    stress: Option<bool>,
    damaged_contact: bool,
    artificial_stress: Option<ArtificialStress>,
    viscosity: Option<MonaghanViscosity>,
    hourglass: Option<HourglassControl>,
}

impl PairSet {
    pub fn from_list(terms: &[PairTerm]) -> PairSet {
        assert!(terms.windows(2).all(|w| pair_rank(&w[0]) < pair_rank(&w[1])), "pair terms out of order: {terms:?}");
        let mut s = PairSet::default();
        for t in terms {
            match *t {
                PairTerm::Stress { corrected } => s.stress = Some(corrected),
                PairTerm::DamagedContact => s.damaged_contact = true,
                PairTerm::ArtificialStress(a) => s.artificial_stress = Some(a),
                PairTerm::Viscosity(v) => s.viscosity = Some(v),
                PairTerm::Hourglass(h) => s.hourglass = Some(h),
            }
        }
        s
    }

    /// `PairTerm::tensor` of every term, in list order.
    #[inline(always)]
    pub fn tensor(&self, c: &ForceContext, q: &ForcePair, t: &mut [f64; 3]) {
        if let Some(corrected) = self.stress {
            PairTerm::Stress { corrected }.tensor(c, q, t);
        }
        if self.damaged_contact {
            PairTerm::DamagedContact.tensor(c, q, t);
        }
        if let Some(a) = self.artificial_stress {
            PairTerm::ArtificialStress(a).tensor(c, q, t);
        }
        if let Some(v) = self.viscosity {
            PairTerm::Viscosity(v).tensor(c, q, t);
        }
    }

    /// `PairTerm::force` of every term, in list order (only the corrected stress and
    /// the hourglass control add a direct force).
    #[inline(always)]
    pub fn force(&self, c: &ForceContext, q: &ForcePair, f: &mut [f64; 2]) {
        if let Some(true) = self.stress {
            PairTerm::Stress { corrected: true }.force(c, q, f);
        }
        if let Some(h) = self.hourglass {
            PairTerm::Hourglass(h).force(c, q, f);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::effects::Effects;

    /// Every list the assembly builds compiles (in order), and back: the compiled set
    /// holds exactly the listed terms.
    #[test]
    fn compiled_sets_hold_the_lists() {
        let study = crate::run::bench::plate_study(400);
        let mut model = crate::scene::build(&study, 1).unwrap().model;
        let on = Effects::of(&model);
        let set = PairSet::from_list(&on.pairs);
        assert!(set.artificial_stress.is_some() && set.viscosity.is_some() && set.stress == Some(false));
        assert!(RateSet::from_list(&on.rates).xsph.is_some());
        model.artificial_stress = None;
        model.viscosity = None;
        model.xsph = 0.0;
        model.kernel_correction = true;
        let off = Effects::of(&model);
        assert_eq!(PairSet::from_list(&off.pairs), PairSet { stress: Some(true), ..Default::default() });
        let r = RateSet::from_list(&off.rates);
        assert!(r.corrected && r.jaumann && !r.continuity && !r.velocity_gradient && r.xsph.is_none());
    }

    #[test]
    #[should_panic(expected = "out of order")]
    fn a_list_out_of_order_is_refused() {
        PairSet::from_list(&[PairTerm::DamagedContact, PairTerm::Stress { corrected: false }]);
    }
}
