//! The kernel's one configuration: every tolerance ([`Settings`]), the
//! friction-cone linearisation (28.43–28.47) and the simplex's settings,
//! validated once when it is set on a front-door type
//! ([`crate::Analyzer::set_config`], [`crate::ContactForceSolver::set_config`]).

use crate::cone::ConeSettings;
use crate::error::Error;
use crate::linalg::real::Real;
use crate::simplex::SimplexSettings;

/// `f32` unit and orthogonality tolerance: 2^6 `f32::EPSILON`.
const F32_UNIT_TOL: f64 = 64.0 * f32::EPSILON as f64;
/// `f32` rank tolerance: 2^10 `f32::EPSILON`.
const F32_RANK_TOL: f64 = 1024.0 * f32::EPSILON as f64;
/// `f32` closed-ness tolerance of d*: 2^10 `f32::EPSILON`.
const F32_CLOSED_TOL: f64 = 1024.0 * f32::EPSILON as f64;

/// Tolerances of the geometric and rank tests (defaults: [`Settings::DEFAULT`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// A normal, tangent or axis must have length 1 to within this (default 1e-6).
    /// The kernel never normalises silently.
    pub unit_tol: f64,
    /// A tangent must satisfy |n . t| <= this (default 1e-6).
    pub orthogonality_tol: f64,
    /// Rank tolerance, relative: a singular value counts when it exceeds
    /// `rank_tol * max(1, sigma_max)` (default 1e-9). The one rank tolerance
    /// of the kernel: ranks, null spaces and pseudoinverses all use it.
    pub rank_tol: f64,
    /// A closure metric d* counts as positive ("closed") when it exceeds this
    /// (default 1e-9).
    pub closed_tol: f64,
    /// Largest magnitude accepted for a coordinate (contact point, joint
    /// origin, object origin), an explicit G or J entry, and an external
    /// wrench or force budget (default 1e50). Beyond it the products the
    /// analysis forms (GJ, the simplex's pivots) can overflow; no physical
    /// grasp comes near it in any unit system. Must be finite and >= 1.
    pub max_magnitude: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Settings {
    /// The documented defaults.
    pub const DEFAULT: Settings = Settings {
        unit_tol: 1e-6,
        orthogonality_tol: 1e-6,
        rank_tol: 1e-9,
        closed_tol: 1e-9,
        max_magnitude: 1e50,
    };

    /// The defaults of a front-door type computing in `f32`, each stated
    /// against `f32::EPSILON` (2^-23 = 1.19e-7) and the data's scale; why
    /// each is safe is the table of [`crate::linalg::real`].
    pub const F32: Settings = Settings {
        // 2^6 eps = 7.63e-6: a unit vector rounded to f32 and its norm
        // formed in f32 are off by at most about 4 eps.
        unit_tol: F32_UNIT_TOL,
        orthogonality_tol: F32_UNIT_TOL,
        // 2^10 eps = 1.22e-4 relative to max(1, sigma_max).
        rank_tol: F32_RANK_TOL,
        // 2^10 eps = 1.22e-4: d* is normalised (sum of normal forces <= n_c).
        closed_tol: F32_CLOSED_TOL,
        // 1e6: its sixth power (the deepest product the analysis forms)
        // stays below f32::MAX = 3.4e38, as 1e50 does for f64.
        max_magnitude: 1e6,
    };

    /// Checks every tolerance is finite and in [0, 1), and `max_magnitude`
    /// finite and at least 1.
    pub fn validate(&self) -> Result<(), Error> {
        let ok = |x: f64| x.is_finite() && (0.0..1.0).contains(&x);
        if !ok(self.unit_tol) {
            return Err(Error::BadSetting { name: "unit_tol" });
        }
        if !ok(self.orthogonality_tol) {
            return Err(Error::BadSetting {
                name: "orthogonality_tol",
            });
        }
        if !ok(self.rank_tol) {
            return Err(Error::BadSetting { name: "rank_tol" });
        }
        if !ok(self.closed_tol) {
            return Err(Error::BadSetting { name: "closed_tol" });
        }
        if !(self.max_magnitude.is_finite() && self.max_magnitude >= 1.0) {
            return Err(Error::BadSetting {
                name: "max_magnitude",
            });
        }
        Ok(())
    }
}

/// Everything a front-door type can be configured with. The defaults are the
/// documented ones of each part; [`Config::validate`] checks them all, and the
/// front-door types accept a configuration only through it, so no call
/// re-validates settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// Geometric, rank and closure tolerances.
    pub tolerances: Settings,
    /// How friction cones are linearised (n_g, inscribed or circumscribed, b).
    pub cone: ConeSettings,
    /// The simplex's tolerances and limits.
    pub lp: SimplexSettings,
}

impl Default for Config {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Config {
    /// The documented defaults: [`Settings::DEFAULT`], [`ConeSettings::DEFAULT`]
    /// (n_g = 8, inscribed, b = 1), [`SimplexSettings::DEFAULT`].
    pub const DEFAULT: Config = Config {
        tolerances: Settings::DEFAULT,
        cone: ConeSettings::DEFAULT,
        lp: SimplexSettings::DEFAULT,
    };

    /// The defaults of a front-door type computing in `f32`
    /// ([`Settings::F32`], [`ConeSettings::DEFAULT`], [`SimplexSettings::F32`]).
    pub const F32: Config = Config {
        tolerances: Settings::F32,
        cone: ConeSettings::DEFAULT,
        lp: SimplexSettings::F32,
    };

    /// The defaults of a front-door type computing in `R` ([`Real::CONFIG`]).
    pub const fn default_for<R: Real>() -> Config {
        R::CONFIG
    }

    /// Checks every part ([`Settings::validate`], [`ConeSettings::validate`],
    /// [`SimplexSettings::validate`]).
    pub fn validate(&self) -> Result<(), Error> {
        self.tolerances.validate()?;
        self.cone.validate()?;
        self.lp.validate()?;
        Ok(())
    }
}

/// The configuration a front-door type holds: the defaults of its scalar
/// ([`Real::CONFIG`]; [`Config::DEFAULT`] for `f64`) until one is set. Unset, it is all-zero bytes, so a front-door type in a `static`
/// lands in `.bss`: n_g = 0 marks it (a validated configuration has
/// n_g >= 3), and the zero configuration is never read.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConfigSlot(Config);

impl ConfigSlot {
    /// No configuration set: reads as [`Real::CONFIG`].
    pub(crate) const UNSET: ConfigSlot = ConfigSlot(Config {
        tolerances: Settings {
            unit_tol: 0.0,
            orthogonality_tol: 0.0,
            rank_tol: 0.0,
            closed_tol: 0.0,
            max_magnitude: 0.0,
        },
        cone: ConeSettings {
            generators: 0,
            approximation: crate::cone::Approximation::Inscribed,
            characteristic_length: 0.0,
        },
        lp: SimplexSettings {
            feasibility_abs: 0.0,
            feasibility_rel: 0.0,
            optimality_abs: 0.0,
            optimality_rel: 0.0,
            pivot_tol: 0.0,
            bland_after: 0,
            pivot_limit_factor: 0,
        },
    });

    /// The configuration in use by a front-door type of scalar `R`.
    pub(crate) fn get<R: Real>(&self) -> &Config {
        if self.0.cone.generators == 0 {
            &R::CONFIG
        } else {
            &self.0
        }
    }

    /// Uses `config` from now on; it must have passed [`Config::validate`]
    /// (so n_g >= 3).
    pub(crate) fn set(&mut self, config: Config) {
        self.0 = config;
    }
}
