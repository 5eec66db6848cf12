//! Particles as a struct of arrays (f64 everywhere).
//!
//! Stress is **tension positive**: σ = −p·I + τ (Eq. 2), with the deviatoric part τ
//! stored as (τxx, τyy, τxy); in plane strain τzz = −τxx − τyy.

/// What a particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Solid,
    /// A wall particle: moves with its prescribed velocity; how it holds the body is
    /// its [`WallKind`].
    Wall,
}

/// How a wall particle holds the body (physics::walls).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallKind {
    /// No slip: integrates its own stress from its velocity gradient like the solid.
    Fixed,
    /// Free slip: takes the solid's extrapolated stress and transmits only the force
    /// component along its unit `normal` (pointing into the body).
    Roller { normal: [f64; 2] },
}

/// Fracture state of a particle (intact until a criterion fires).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Intact,
    Tensile,
    Shear,
    /// A pre-existing fissure particle (ξ = 0 from the start, RFGM).
    Fissure,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Intact => "intact",
            State::Tensile => "tensile",
            State::Shear => "shear",
            State::Fissure => "fissure",
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct Particles {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    /// Positions at the start (displacements are measured from here).
    pub x_ref: Vec<f64>,
    pub y_ref: Vec<f64>,
    pub mass: Vec<f64>,
    pub rho: Vec<f64>,
    /// Reference density ρ0.
    pub rho0: Vec<f64>,
    pub p: Vec<f64>,
    pub txx: Vec<f64>,
    pub tyy: Vec<f64>,
    pub txy: Vec<f64>,
    /// Specific internal energy (only evolved with Mie–Grüneisen).
    pub e: Vec<f64>,
    pub kind: Vec<Kind>,
    /// How each wall particle holds the body; `None` for solid particles (exactly
    /// where `kind` is `Solid`).
    pub wall: Vec<Option<WallKind>>,
    /// Bulk modulus K and shear modulus G per particle (heterogeneity may vary them).
    pub bulk: Vec<f64>,
    pub shear: Vec<f64>,
    /// Fracture mark ξ (1 intact, 0 damaged), Eq. 6.
    pub xi: Vec<f64>,
    pub state: Vec<State>,
    /// Time at which the particle failed (NaN while intact).
    pub failed_at: Vec<f64>,
    /// Gravity (or strength-reduction) factor at which the particle failed (NaN while intact).
    pub failed_at_factor: Vec<f64>,
    /// Strength, per particle (heterogeneity may vary it): cohesion c (Pa), friction
    /// angle φ and dilation angle ψ (radians), tensile strength σt (Pa). Infinite
    /// strength for elastic particles.
    pub cohesion: Vec<f64>,
    pub friction: Vec<f64>,
    pub dilation: Vec<f64>,
    pub tensile: Vec<f64>,
    /// Pressure offset from plastic volume change and cut-offs: p = EOS(ρ, e) + p_shift.
    pub p_shift: Vec<f64>,
    /// Unit normal of the fissure a band particle lies on (physics::weak_plane); [0, 0]
    /// for every other particle. Set once when the fissures are marked, and kept when a
    /// band particle cracks: non-zero exactly for the particles that began in a band.
    pub joint_normal: Vec<[f64; 2]>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Adds a particle at rest with zero stress: a solid one for `wall: None`.
    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, wall: Option<WallKind>, x: f64, y: f64, mass: f64, rho0: f64, bulk: f64, shear: f64) {
        let kind = if wall.is_some() { Kind::Wall } else { Kind::Solid };
        self.x.push(x);
        self.y.push(y);
        self.vx.push(0.0);
        self.vy.push(0.0);
        self.x_ref.push(x);
        self.y_ref.push(y);
        self.mass.push(mass);
        self.rho.push(rho0);
        self.rho0.push(rho0);
        self.p.push(0.0);
        self.txx.push(0.0);
        self.tyy.push(0.0);
        self.txy.push(0.0);
        self.e.push(0.0);
        self.kind.push(kind);
        self.wall.push(wall);
        self.bulk.push(bulk);
        self.shear.push(shear);
        self.xi.push(1.0);
        self.state.push(State::Intact);
        self.failed_at.push(f64::NAN);
        self.failed_at_factor.push(f64::NAN);
        self.cohesion.push(f64::INFINITY);
        self.friction.push(0.0);
        self.dilation.push(0.0);
        self.tensile.push(f64::INFINITY);
        self.p_shift.push(0.0);
        self.joint_normal.push([0.0, 0.0]);
    }

    pub fn is_solid(&self, i: usize) -> bool {
        self.kind[i] == Kind::Solid
    }

    /// A particle broken by fracture (Eq. 8–9), tensile or shear; not a fissure particle.
    #[inline]
    pub fn is_broken(&self, i: usize) -> bool {
        matches!(self.state[i], State::Tensile | State::Shear)
    }

    /// A fixed (no-slip) wall particle.
    #[inline]
    pub fn is_fixed_wall(&self, i: usize) -> bool {
        self.wall[i] == Some(WallKind::Fixed)
    }

    /// The inward unit normal of a roller wall particle (`None` for others).
    #[inline(always)]
    pub fn roller_normal(&self, i: usize) -> Option<[f64; 2]> {
        match self.wall[i] {
            Some(WallKind::Roller { normal }) => Some(normal),
            _ => None,
        }
    }

    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// Total stress components (σxx, σyy, σxy, σzz), tension positive.
    #[inline]
    pub fn stress(&self, i: usize) -> [f64; 4] {
        let p = self.p[i];
        let (txx, tyy) = (self.txx[i], self.tyy[i]);
        [txx - p, tyy - p, self.txy[i], -txx - tyy - p]
    }

    /// Reorders every array by `order` (order[k] = old index of the new k-th particle).
    pub fn permute(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let old = std::mem::take(v);
            *v = order.iter().map(|&i| old[i]).collect();
        }
        apply(&mut self.x, order);
        apply(&mut self.y, order);
        apply(&mut self.vx, order);
        apply(&mut self.vy, order);
        apply(&mut self.x_ref, order);
        apply(&mut self.y_ref, order);
        apply(&mut self.mass, order);
        apply(&mut self.rho, order);
        apply(&mut self.rho0, order);
        apply(&mut self.p, order);
        apply(&mut self.txx, order);
        apply(&mut self.tyy, order);
        apply(&mut self.txy, order);
        apply(&mut self.e, order);
        apply(&mut self.kind, order);
        apply(&mut self.wall, order);
        apply(&mut self.bulk, order);
        apply(&mut self.shear, order);
        apply(&mut self.xi, order);
        apply(&mut self.state, order);
        apply(&mut self.failed_at, order);
        apply(&mut self.failed_at_factor, order);
        apply(&mut self.cohesion, order);
        apply(&mut self.friction, order);
        apply(&mut self.dilation, order);
        apply(&mut self.tensile, order);
        apply(&mut self.p_shift, order);
        apply(&mut self.joint_normal, order);
    }
}
