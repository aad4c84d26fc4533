//! Fluid properties: density, effective bulk modulus and viscosity against absolute
//! pressure, at a temperature.
//!
//! # Temperature
//!
//! The liquid's density, viscosity and bulk modulus at atmospheric pressure follow the
//! temperature laws of [`temperature`] (ASTM D341 viscosity, thermal expansion, the bulk
//! modulus's exponential decrease); [`Fluid`] holds their values at one temperature, which
//! [`Fluid::at_temperature`] and [`Fluid::set_temperature`] move. The temperature is uniform
//! and given (an input): no heat balance of the pump is modelled.
//!
//! # Model
//!
//! The liquid has a bulk modulus that grows linearly with gauge pressure (thesis Table 4):
//! beta_l(p) = beta_0 + K_l (p - p_ref), with p_ref = 1.01325 bar. Integrating
//! d(rho)/rho = dp / beta_l gives
//!
//!   rho_l(p) = rho_0 (beta_l(p) / beta_0)^(1 / K_l)            (K_l > 0)
//!   rho_l(p) = rho_0 exp((p - p_ref) / beta_0)                 (K_l = 0)
//!
//! Undissolved (entrained) air occupies the volume fraction `alpha_0` at p_ref and follows
//! a polytropic law V_a = V_a0 ((p_ref - p_v) / (p - p_v))^(1/n), n = 1.4 (fast, adiabatic
//! compression within a tooth passage). This is the volume-fraction model without
//! dissolution discussed by Gholizadeh, Burton & Schoenau, "Fluid bulk modulus: a literature
//! survey", Int. J. Fluid Power 12(3), 2011 (their "Merritt"-type model).
//!
//! # Gas release and vapour below the saturation pressure
//!
//! The oil also holds dissolved gas (air): `f_0` kg per kg of oil at its saturation
//! pressure p_sat (thesis Table 4: f_0 = 2.94e-5, p_sat = 0.25 bar, the "dissolved gas
//! reference pressure"). In equilibrium the dissolved mass follows Henry's law,
//! f_d = f_0 p_g / p_sat, so below p_sat the mass f_0 (1 - p_g / p_sat) is free gas. That is
//! the thesis's own fluid model (Eq. 90-91, the "Equilibrium Dissolved Gas Model" of
//! Simerics MP+ with its time scale tau -> 0, so no extra state per chamber) with Eq. 89's
//! mixture density 1/rho = f_g/rho_g + (1 - f_g)/rho_l; the lumped-parameter models users
//! know structure the fluid the same way: HYGESim's (Casoli, Vacca, Franzoni, Berta,
//! "Modelling of fluid properties in hydraulic positive displacement machines", Simulation
//! Modelling Practice and Theory 14(8), 2006: liquid, released air and vapour, each with
//! its own law, summed by volume) and Amesim's hydraulic fluid properties with dissolved
//! air released below its saturation pressure. Released gas is an ideal gas at the fluid
//! temperature T (isothermal: it comes out of the liquid at the liquid's temperature),
//! rho_g = p_g / (R T), R = 287.05 J/(kg K) for air.
//!
//! Vapour: the bubbles hold saturated vapour at p_v (Table 4's saturation pressure, 1e-6
//! bar), so by Dalton's law the gas in them is at p_g = p - p_v. As the mixture expands
//! without bound the gas pressure goes to zero and p to p_v from above: the pressure is
//! never below the vapour pressure and needs no clamp. The vapour's mass
//! (p_v M_v / (R_0 T), about 1e-6 kg/m3 at Table 4's p_v) is neglected; with Table 4's
//! values vapour would matter only at expansions of some 2e4 times the liquid volume. A
//! liquid with neither entrained nor dissolved gas boils at p_v: below the liquid's density
//! at p_v the pressure is p_v (vapour fills the rest of the volume).
//!
//! Per unit volume of mixture at p_ref (liquid mass m_l = rho_0 (1 - alpha_0); gas masses,
//! 3e-5 of it, neglected), at pressure p:
//!
//!   v(p) = (1 - alpha_0) rho_0 / rho_l(p) + alpha_0 ((p_ref - p_v) / p_g)^(1/n)
//!          + m_l f_0 g(1 - p_g / p_sat) R T / p_g,            p_g = p - p_v,
//!
//! rho(p) = m_l / v(p), beta_eff = rho / (d rho / dp) = v / (-dv/dp). g(x) = max(x, 0) is
//! Henry's law; its corner at p_sat (where beta_eff drops some fifty-fold) is rounded over
//! |x| < w = [`RELEASE_ONSET_HALF_WIDTH`] by g(x) = (x + w)^3 (3w - x) / (16 w^3), which
//! matches value, slope and curvature at both ends: the law is C2 and strictly decreasing
//! in p, so its inverse (tabulated in `hydraulics::eos`) is smooth and unique. Above
//! p_v + p_sat (1 + w) no gas is free and the law is the liquid-air law above.
//! [`Fluid::released_gas_fraction`] is the volume fraction of released gas (and the vapour
//! sharing its bubbles) at a pressure.
//!
//! Viscosity follows Barus: mu(p) = mu_0 exp(alpha (p - p_ref)), alpha = 0 by default
//! (Table 4 gives one viscosity).

pub mod temperature;

use crate::config;
pub use temperature::ThermalLaw;

/// Reference (atmospheric) pressure \[Pa\].
pub const P_REF: f64 = 101_325.0;
/// Polytropic exponent of the entrained air.
pub const AIR_POLYTROPIC_EXPONENT: f64 = 1.4;
/// Specific gas constant of the dissolved gas (air) [J/(kg K)].
pub const GAS_CONSTANT: f64 = 287.05;
/// Half width w of the rounded onset of gas release, relative to the saturation pressure
/// (Henry's law exactly below p_sat (1 - w) and no free gas above p_sat (1 + w)).
pub const RELEASE_ONSET_HALF_WIDTH: f64 = 0.02;

/// The fluid model in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Fluid {
    /// Liquid density at p_ref [kg/m3].
    pub rho_0: f64,
    /// Dynamic viscosity at p_ref [Pa s].
    pub mu_0: f64,
    /// Liquid bulk modulus at p_ref \[Pa\].
    pub beta_0: f64,
    /// d(beta_l)/dp [-].
    pub k_l: f64,
    /// Air volume fraction at p_ref [-].
    pub alpha_0: f64,
    /// Barus coefficient [1/Pa].
    pub viscosity_pressure_coefficient: f64,
    /// Vapour pressure, absolute \[Pa\]: the partial pressure of the vapour in the bubbles.
    pub vapour_pressure: f64,
    /// Dissolved gas per oil mass at saturation, f_0 [-].
    pub gas_mass_fraction: f64,
    /// Gas saturation pressure p_sat (of the gas's partial pressure) \[Pa\].
    pub gas_saturation_pressure: f64,
    /// Fluid temperature \[K\].
    pub temperature: f64,
    /// The temperature laws that give rho_0, mu_0 and beta_0 at `temperature`.
    pub law: ThermalLaw,
    /// ln v at s = ln (p - p_v) on a uniform grid of s (see [`Fluid::pressure_at_density`]):
    /// the starting guess of the inversion. Only a guess: Newton converges from any start,
    /// so the table never decides the answer.
    inverse_table: InverseTable,
    /// The two states the fluid is between and how far (set by [`Fluid::set_thermal_span`],
    /// cleared by every other move of the temperature).
    span: Option<ThermalSpan>,
}

/// Uniform grid in s = ln (p - p_v) of the mixture's ln(specific volume), decreasing in s.
#[derive(Debug, Clone, PartialEq, Default)]
struct InverseTable {
    s0: f64,
    ds: f64,
    ln_v: Vec<f64>,
}

/// Density and its pressure derivative at one pressure.
#[derive(Debug, Clone, Copy)]
pub struct DensityState {
    /// rho [kg/m3]
    pub rho: f64,
    /// d rho / dp [kg/m3/Pa]
    pub drho_dp: f64,
}

/// Henry's law with a rounded onset: g(x) = max(x, 0) outside |x| < w, the quartic
/// (x + w)^3 (3w - x) / (16 w^3) inside (value, slope and curvature continuous); and g'(x).
#[inline]
fn release_ramp(x: f64) -> (f64, f64) {
    let w = RELEASE_ONSET_HALF_WIDTH;
    if x <= -w {
        (0.0, 0.0)
    } else if x >= w {
        (x, 1.0)
    } else {
        let a = x + w;
        (
            a * a * a * (3.0 * w - x) / (16.0 * w * w * w),
            a * a * (2.0 * w - x) / (4.0 * w * w * w),
        )
    }
}

/// The fluid temperature T \[K\] and the liquid's properties at atmospheric pressure that
/// follow it (rho_0, mu_0, beta_0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalState {
    pub temperature: f64,
    pub rho_0: f64,
    pub mu_0: f64,
    pub beta_0: f64,
}

impl ThermalState {
    /// The state a fraction `s` of the way from `self` to `end`, each quantity on a straight
    /// line: `self` at s <= 0, `end` at s >= 1 (to the bit). Within a communication step
    /// the model moves the fluid so (its laws are evaluated at the step's ends only; for
    /// the 0.003 K of a step of 1e-4 s in a 30 K/s warm-up the lines are within 1e-9 of
    /// the laws).
    #[inline]
    pub fn between(&self, end: &Self, s: f64) -> Self {
        if s <= 0.0 {
            return *self;
        }
        if s >= 1.0 {
            return *end;
        }
        let mix = |a: f64, b: f64| a + s * (b - a);
        Self {
            temperature: mix(self.temperature, end.temperature),
            rho_0: mix(self.rho_0, end.rho_0),
            mu_0: mix(self.mu_0, end.mu_0),
            beta_0: mix(self.beta_0, end.beta_0),
        }
    }
}

/// A fluid on its way between two thermal states within a step: the states at the step's
/// ends and the fraction of the way done (the fluid's own state is
/// `ends[0].between(&ends[1], fraction)`). What depends on the temperature smoothly and is
/// costly (the boundary densities: a `ln_1p` and an `exp` each) can then be evaluated at
/// the two ends once and read on the same straight line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalSpan {
    pub ends: [ThermalState; 2],
    pub fraction: f64,
}

/// The entrained air's volume per unit mixture volume at p_ref at one pressure, and -dv/dp
/// of it: a function of the pressure alone (the polytropic law of the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirVolume {
    pub volume: f64,
    pub derivative: f64,
}

/// The mixture's specific volume split by phase (per unit volume at p_ref), with dv/dp.
#[derive(Debug, Clone, Copy)]
struct Volumes {
    total: f64,
    derivative: f64,
    released: f64,
}

impl Fluid {
    /// The fluid of a pump definition's `[fluid]` section, at its `temperature_c`.
    pub fn from_config(f: &config::Fluid) -> Self {
        let si = f.si();
        let law = ThermalLaw::from_config(f);
        let t = f.temperature_c + temperature::ZERO_CELSIUS;
        let mut fluid = Self {
            rho_0: law.density(t),
            mu_0: law.viscosity(t),
            beta_0: law.bulk_modulus(t),
            k_l: f.bulk_modulus_pressure_coefficient,
            alpha_0: f.air_volume_fraction,
            viscosity_pressure_coefficient: si.viscosity_pressure_coefficient,
            vapour_pressure: si.vapour_pressure,
            gas_mass_fraction: f.dissolved_gas_mass_fraction,
            gas_saturation_pressure: si.dissolved_gas_reference_pressure,
            temperature: t,
            law,
            inverse_table: InverseTable::default(),
            span: None,
        };
        fluid.tabulate_guess();
        fluid
    }

    /// The same fluid at temperature `t` \[K\], with its own starting-guess table (so the
    /// result is the fluid [`Fluid::from_config`] gives at that temperature, to the bit).
    pub fn at_temperature(&self, t: f64) -> Self {
        let mut fluid = self.clone();
        fluid.set_temperature(t);
        fluid.tabulate_guess();
        fluid
    }

    /// Move the fluid to temperature `t` \[K\]: rho_0, mu_0 and beta_0 from its laws. The
    /// starting-guess table of the inversion is kept (it is only a guess; see
    /// [`Fluid::pressure_at_density`]), so this is cheap enough for every step.
    pub fn set_temperature(&mut self, t: f64) {
        self.rho_0 = self.law.density(t);
        self.mu_0 = self.law.viscosity(t);
        self.beta_0 = self.law.bulk_modulus(t);
        self.temperature = t;
        self.span = None;
    }

    /// The temperature and the properties that follow it.
    pub fn thermal_state(&self) -> ThermalState {
        ThermalState {
            temperature: self.temperature,
            rho_0: self.rho_0,
            mu_0: self.mu_0,
            beta_0: self.beta_0,
        }
    }

    /// The [`ThermalState`] of this fluid's laws at `t` \[K\] ([`Fluid::set_temperature`]'s
    /// values).
    pub fn thermal_state_at(&self, t: f64) -> ThermalState {
        ThermalState {
            temperature: t,
            rho_0: self.law.density(t),
            mu_0: self.law.viscosity(t),
            beta_0: self.law.bulk_modulus(t),
        }
    }

    /// Install a temperature and its properties (one of [`Fluid::thermal_state_at`], or
    /// [`ThermalState::between`] two of them).
    pub fn set_thermal_state(&mut self, s: ThermalState) {
        self.install(s);
        self.span = None;
    }

    /// Install the state a fraction `s` of the way between `ends` ([`ThermalState::between`])
    /// and remember the span ([`Fluid::span`]).
    pub fn set_thermal_span(&mut self, ends: [ThermalState; 2], s: f64) {
        self.install(ends[0].between(&ends[1], s));
        self.span = Some(ThermalSpan { ends, fraction: s });
    }

    /// The span the fluid is on, if [`Fluid::set_thermal_span`] put it there.
    #[inline]
    pub fn span(&self) -> Option<&ThermalSpan> {
        self.span.as_ref()
    }

    fn install(&mut self, s: ThermalState) {
        self.temperature = s.temperature;
        self.rho_0 = s.rho_0;
        self.mu_0 = s.mu_0;
        self.beta_0 = s.beta_0;
    }

    /// ln v on the starting-guess grid of the inversion (see `inverse_table`).
    fn tabulate_guess(&mut self) {
        let (s0, s1, n) = (1e-3f64.ln(), 1e9f64.ln(), 2048);
        let ds = (s1 - s0) / (n - 1) as f64;
        let ln_v = (0..n)
            .map(|i| {
                self.volumes(self.vapour_pressure + (s0 + i as f64 * ds).exp())
                    .total
                    .ln()
            })
            .collect();
        self.inverse_table = InverseTable { s0, ds, ln_v };
    }

    /// Whether the fluid has neither entrained nor dissolved gas (then it boils at p_v).
    pub fn is_gas_free(&self) -> bool {
        self.alpha_0 == 0.0
            && (self.gas_mass_fraction == 0.0 || self.gas_saturation_pressure == 0.0)
    }

    /// Starting guess of s = ln (p - p_v) for the target ln v, by bisection and linear
    /// interpolation in the table (None if the table is empty or ln v is outside it).
    fn guess_ln_gas_pressure(&self, ln_v: f64) -> Option<f64> {
        let t = &self.inverse_table;
        let n = t.ln_v.len();
        if n < 2 || !(ln_v <= t.ln_v[0] && ln_v >= t.ln_v[n - 1]) {
            return None;
        }
        let (mut lo, mut hi) = (0usize, n - 1);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if t.ln_v[mid] >= ln_v {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (a, b) = (t.ln_v[lo], t.ln_v[hi]);
        let frac = if a > b { (a - ln_v) / (a - b) } else { 0.0 };
        Some(t.s0 + (lo as f64 + frac) * t.ds)
    }

    /// Liquid specific volume ratio rho_0 / rho_l(p) and its derivative.
    ///
    /// rho_0/rho_l = (beta_l/beta_0)^(-1/K_l) = exp(-ln(1 + K_l u) / K_l), u = (p - p_ref) /
    /// beta_0, written so that it is exact for every K_l >= 0: `powf` of a base within a few
    /// ulps of 1 to the power -1/K_l (1e12 for K_l = 1e-12) amplifies the rounding of the
    /// base into a noisy, non-monotonic density law on which the integrator stalls.
    /// `ln_1p` keeps ln(1 + x) to full relative precision, and for |x| < 1e-8
    /// the series ln(1 + x) / x = 1 - x/2 + x^2/3 (truncation error below x^3/4 < 1e-24)
    /// joins the exponential law K_l = 0 continuously instead of dividing by a vanishing K_l.
    /// With the bulk modulus `beta_0` at p_ref given (the fluid's own, or that of one end of
    /// a [`ThermalSpan`]).
    #[inline(always)]
    fn liquid_volume_ratio_at(&self, beta_0: f64, p: f64) -> (f64, f64) {
        let u = (p - P_REF) / beta_0;
        // beta_l / beta_0 = 1 + K_l u, kept above 1e-3 (trial iterates far below p_ref).
        let x = (self.k_l * u).max(-0.999);
        let s = if x.abs() < 1e-8 {
            u * (1.0 - x / 2.0 + x * x / 3.0)
        } else {
            x.ln_1p() / self.k_l
        };
        let r = (-s).exp();
        // d/dp: -r / beta_l, beta_l = beta_0 (1 + K_l u) (= beta_0 for K_l = 0).
        (r, -r / (beta_0 * (1.0 + x)))
    }

    /// [`Fluid::liquid_volume_ratio_at`] at the fluid's own bulk modulus.
    #[cfg(test)]
    fn liquid_volume_ratio(&self, p: f64) -> (f64, f64) {
        self.liquid_volume_ratio_at(self.beta_0, p)
    }

    /// Liquid mass per unit mixture volume at p_ref, m_l = rho_0 (1 - alpha_0) [kg/m3].
    #[inline]
    fn liquid_mass(&self) -> f64 {
        self.rho_0 * (1.0 - self.alpha_0)
    }

    /// v(p) of the module docs: liquid, entrained air and released gas.
    #[inline]
    fn volumes(&self, p: f64) -> Volumes {
        self.volumes_with_air(p, self.air_volume(p))
    }

    /// The entrained air's part of v(p) and of dv/dp, [`AirVolume`].
    #[inline]
    pub fn air_volume(&self, p: f64) -> AirVolume {
        let a = self.alpha_0;
        if a > 0.0 {
            let pg = (p - self.vapour_pressure).max(f64::MIN_POSITIVE);
            let m = 1.0 / AIR_POLYTROPIC_EXPONENT;
            let air = a * ((P_REF - self.vapour_pressure) / pg).powf(m);
            AirVolume {
                volume: air,
                derivative: m * air / pg,
            }
        } else {
            AirVolume {
                volume: 0.0,
                derivative: 0.0,
            }
        }
    }

    /// [`Fluid::volumes`] with the air's part given (it is the same at every temperature).
    #[inline]
    fn volumes_with_air(&self, p: f64, air: AirVolume) -> Volumes {
        self.volumes_with_air_at(&self.thermal_state(), p, air)
    }

    /// [`Fluid::volumes_with_air`] in thermal state `s` (its rho_0, beta_0 and T).
    #[inline(always)]
    fn volumes_with_air_at(&self, s: &ThermalState, p: f64, air: AirVolume) -> Volumes {
        let (lr, dlr) = self.liquid_volume_ratio_at(s.beta_0, p);
        let a = self.alpha_0;
        let mut total = (1.0 - a) * lr;
        let mut derivative = (1.0 - a) * dlr;
        // Gas partial pressure (the bubbles hold vapour at p_v).
        let pg = (p - self.vapour_pressure).max(f64::MIN_POSITIVE);
        if a > 0.0 {
            total += air.volume;
            derivative -= air.derivative;
        }
        let mut released = 0.0;
        let p_sat = self.gas_saturation_pressure;
        if self.gas_mass_fraction > 0.0 && p_sat > 0.0 {
            let (g, dg) = release_ramp(1.0 - pg / p_sat);
            if g > 0.0 {
                // m_l f_0 g R T / p_g: released mass over the gas density p_g / (R T).
                let c = s.rho_0 * (1.0 - a) * self.gas_mass_fraction * GAS_CONSTANT * s.temperature;
                released = c * g / pg;
                total += released;
                derivative -= c * (dg / (p_sat * pg) + g / (pg * pg));
            }
        }
        Volumes {
            total,
            derivative,
            released,
        }
    }

    /// Mixture density and its pressure derivative.
    #[inline]
    pub fn density(&self, p: f64) -> DensityState {
        self.density_with_air(p, self.air_volume(p))
    }

    /// [`Fluid::density`] with the entrained air's part `air` = [`Fluid::air_volume`] at p
    /// (the same at every temperature: a caller that evaluates one pressure at a moving
    /// temperature keeps it), to the bit.
    #[inline]
    pub fn density_with_air(&self, p: f64, air: AirVolume) -> DensityState {
        self.density_with_air_at(&self.thermal_state(), p, air)
    }

    /// [`Fluid::density_with_air`] in thermal state `s` instead of the fluid's own (the
    /// ends of a [`ThermalSpan`]); the same as moving the fluid there first, to the bit.
    #[inline]
    pub fn density_with_air_at(&self, s: &ThermalState, p: f64, air: AirVolume) -> DensityState {
        let v = self.volumes_with_air_at(s, p, air);
        let mass = s.rho_0 * (1.0 - self.alpha_0);
        DensityState {
            rho: mass / v.total,
            drho_dp: -mass * v.derivative / (v.total * v.total),
        }
    }

    /// Volume fraction of released gas (with the vapour in its bubbles) at pressure p [-]:
    /// 0 above p_v + p_sat (1 + w).
    pub fn released_gas_fraction(&self, p: f64) -> f64 {
        let onset = self.gas_saturation_pressure * (1.0 + RELEASE_ONSET_HALF_WIDTH);
        if p - self.vapour_pressure >= onset {
            return 0.0;
        }
        let v = self.volumes(p);
        v.released / v.total
    }

    /// The pressure at which the mixture has density `rho` \[Pa\], and the density state
    /// there: the inverse of [`Fluid::density`].
    ///
    /// Newton's method on ln v(s) = ln v*, with s = ln (p - p_v) and v the mixture's
    /// specific volume: in the gas-dominated range ln v is linear in s (v ~ p_g^-1 for the
    /// released gas, p_g^(-1/n) for the entrained air) and in the liquid range nearly linear
    /// in p, so a handful of iterations suffice from the tabulated guess. The start depends
    /// on `rho` only, so the result does too (bit-for-bit reproducible runs). p > p_v
    /// always, except for a gas-free liquid below its density at p_v (boiling: p = p_v).
    pub fn pressure_at_density(&self, rho: f64) -> (f64, DensityState) {
        let mass = self.liquid_mass();
        let v_target = mass / rho;
        let target = v_target.ln();
        let p_v = self.vapour_pressure;
        if self.is_gas_free() && (v_target >= self.volumes(p_v).total || v_target.is_nan()) {
            let boiling = self.density(p_v);
            return (p_v, DensityState { rho, ..boiling });
        }
        // Start: the tabulated guess; outside the table (or for a fluid whose fields were
        // changed after construction), the inverse of the liquid law alone below the
        // liquid's volume, of the gas laws alone above it.
        let fallback = || {
            let pg = if v_target < 1.0 || self.is_gas_free() {
                // Inverse of the liquid law: u = ((rho/rho_0)^K - 1) / K, through exp_m1
                // so that it tends to ln(rho/rho_0) as K -> 0 (see liquid_volume_ratio).
                let ln_liquid = (rho / (1.0 - self.alpha_0) / self.rho_0).ln();
                let y = self.k_l * ln_liquid;
                let u = if y.abs() < 1e-8 {
                    ln_liquid * (1.0 + y / 2.0 + y * y / 6.0)
                } else {
                    y.exp_m1() / self.k_l
                };
                P_REF + self.beta_0 * u - p_v
            } else {
                let gas = mass * self.gas_mass_fraction * GAS_CONSTANT * self.temperature;
                let air = self.alpha_0 * (P_REF - p_v);
                (gas + air) / (v_target - (1.0 - self.alpha_0)).max(1e-300)
            };
            pg.max(1e-300).ln()
        };
        let mut s = self.guess_ln_gas_pressure(target).unwrap_or_else(fallback);
        for _ in 0..60 {
            let pg = s.exp();
            let v = self.volumes(p_v + pg);
            let slope = pg * v.derivative / v.total; // d ln v / d s
            if slope.is_nan() || slope >= 0.0 {
                break;
            }
            let step = ((target - v.total.ln()) / slope).clamp(-2.0, 2.0);
            s += step;
            // Quadratic convergence: after a step below 1e-10 the error is at round-off.
            if step.abs() < 1e-10 {
                break;
            }
        }
        let p = p_v + s.exp();
        (p, self.density(p))
    }

    /// Effective bulk modulus rho / (d rho / dp) \[Pa\].
    pub fn bulk_modulus(&self, p: f64) -> f64 {
        let d = self.density(p);
        d.rho / d.drho_dp
    }

    /// Dynamic viscosity [Pa s].
    #[inline]
    pub fn viscosity(&self, p: f64) -> f64 {
        if self.viscosity_pressure_coefficient == 0.0 {
            self.mu_0
        } else {
            self.mu_0 * (self.viscosity_pressure_coefficient * (p.max(0.0) - P_REF)).exp()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table4() -> Fluid {
        Fluid::from_config(&config::Fluid::default())
    }

    #[test]
    fn pressure_at_density_inverts_density() {
        let f = table4();
        for p in [
            0.5, 1.0, 100.0, 2e3, 2.4e4, 2.5e4, 2.52e4, 9e4, 1.12e5, 3e6, 2.4e7,
        ] {
            let rho = f.density(p).rho;
            let (back, state) = f.pressure_at_density(rho);
            assert!(
                (state.rho / rho - 1.0).abs() < 1e-12,
                "p={p}: {} vs {rho}",
                state.rho
            );
            assert!((back / p - 1.0).abs() < 1e-10, "p={p} back={back}");
        }
    }

    #[test]
    fn pure_liquid_bulk_modulus_is_linear_in_pressure() {
        let mut f = table4();
        f.alpha_0 = 0.0;
        for p_bar in [1.01325, 50.0, 200.0, 300.0] {
            let p = p_bar * 1e5;
            let expected = f.beta_0 + f.k_l * (p - P_REF);
            assert!((f.bulk_modulus(p) / expected - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let f = table4();
        // Across the rounded onset of release at p_sat = 0.25 bar too.
        for p in [3e3, 2.46e4, 2.5e4, 2.54e4, 5e4, 1.12e5, 2e7] {
            let h = p * 1e-6;
            let d = f.density(p);
            let (dp, dm) = (f.density(p + h), f.density(p - h));
            let fd1 = (dp.rho - dm.rho) / (2.0 * h);
            assert!((d.drho_dp / fd1 - 1.0).abs() < 1e-6, "p={p}");
        }
    }

    #[test]
    fn air_softens_the_fluid_at_low_pressure_and_vanishes_at_high_pressure() {
        let f = table4();
        let low = f.bulk_modulus(0.2e5);
        let high = f.bulk_modulus(200e5);
        let liquid_high = f.beta_0 + f.k_l * (200e5 - P_REF);
        assert!(low < 0.01 * f.beta_0, "air-laden fluid at 0.2 bar: {low}");
        assert!((high / liquid_high - 1.0).abs() < 0.01);
        // The mixture gets ever softer towards zero pressure, so a starved chamber expands
        // its air instead of reaching zero absolute pressure.
        assert!(f.bulk_modulus(1e3) < 1e-3 * f.beta_0);
        assert!(f.bulk_modulus(1e3) > f.bulk_modulus(5e2));
        assert!((f.density(P_REF).rho / (f.rho_0 * (1.0 - f.alpha_0)) - 1.0).abs() < 1e-12);
    }

    /// A tiny K_l > 0 is the exponential law K_l = 0 to within K_l u (the next term of
    /// ln(1 + K u) / K = u (1 - K u / 2 + ...)), smooth, and strictly monotonic: the
    /// integrator stalls on the noise of a `powf` form.
    #[test]
    fn tiny_pressure_coefficient_tends_to_the_exponential_law() {
        let mut exponential = table4();
        exponential.k_l = 0.0;
        for k in [1e-6, 1e-8, 1e-12, 1e-20, 1e-100, 1e-300, 5e-324] {
            let mut f = table4();
            f.k_l = k;
            let mut last = 0.0;
            for i in 0..400 {
                let p = 100.0 * (5e8f64 / 100.0).powf(i as f64 / 399.0);
                let (r, dr) = f.liquid_volume_ratio(p);
                let (r0, dr0) = exponential.liquid_volume_ratio(p);
                let u = (p - P_REF) / f.beta_0;
                // ln r = -u (1 - K u / 2 + ...): relative difference K u^2 / 2 plus round-off.
                let allowed = k * u * u + 1e-15 * (1.0 + u.abs());
                assert!(((r / r0).ln()).abs() <= allowed, "K {k} p {p}: {r} vs {r0}");
                assert!(
                    (dr / dr0 - 1.0).abs() <= 2.0 * k * u.abs() + 1e-14,
                    "K {k} p {p}"
                );
                let rho = f.density(p).rho;
                assert!(rho > last, "K {k}: density not increasing at p {p}");
                last = rho;
            }
            // The inverse still inverts.
            for p in [5e3, 1.12e5, 2e7] {
                let (back, _) = f.pressure_at_density(f.density(p).rho);
                assert!((back / p - 1.0).abs() < 1e-9, "K {k} p {p}: {back}");
            }
        }
    }

    /// At the Table 4 value the stable form is the closed form (beta_l / beta_0)^(-1/K).
    #[test]
    fn liquid_law_matches_the_closed_form() {
        let f = table4();
        for p in [1e3, 1e5, 3e6, 2e7, 1e8] {
            let x = 1.0 + f.k_l * (p - P_REF) / f.beta_0;
            let closed = x.powf(-1.0 / f.k_l);
            let (r, dr) = f.liquid_volume_ratio(p);
            assert!((r / closed - 1.0).abs() < 1e-13, "p {p}");
            assert!(
                (dr / (-closed / (f.beta_0 * x)) - 1.0).abs() < 1e-13,
                "p {p}"
            );
        }
    }

    #[test]
    fn released_gas_follows_henrys_law_below_the_saturation_pressure() {
        let f = table4();
        let (p_sat, f0, p_v) = (
            f.gas_saturation_pressure,
            f.gas_mass_fraction,
            f.vapour_pressure,
        );
        let w = RELEASE_ONSET_HALF_WIDTH;
        assert_eq!(f.released_gas_fraction(p_v + p_sat * (1.0 + w)), 0.0);
        assert_eq!(f.released_gas_fraction(1.12e5), 0.0);
        let mut last = 0.0;
        for p in [2.4e4, 1e4, 1e3, 10.0, 0.2] {
            // Free gas f0 (1 - p_g / p_sat) per kg of oil, at the density p_g / (R T).
            let pg = p - p_v;
            let gas = f0 * (1.0 - pg / p_sat) * GAS_CONSTANT * f.temperature / pg;
            let v = f.volumes(p);
            let expected = f.liquid_mass() * gas;
            assert!((v.released / expected - 1.0).abs() < 1e-12, "p {p}");
            let fraction = f.released_gas_fraction(p);
            assert!(fraction > last && fraction < 1.0, "p {p}: {fraction}");
            last = fraction;
        }
        // Table 4 at 0.1 bar: about 12 % of the volume is released gas.
        let at = f.released_gas_fraction(1e4);
        assert!((0.1..0.15).contains(&at), "{at}");
    }

    #[test]
    fn the_pressure_stays_above_the_vapour_pressure_without_a_clamp() {
        let f = table4();
        // Down to a millionth of the liquid's density: a finite pressure above p_v.
        let mut last = f64::INFINITY;
        for k in 1..=6 {
            let rho = f.rho_0 * 10f64.powi(-k);
            let (p, state) = f.pressure_at_density(rho);
            assert!(p > f.vapour_pressure && p < last, "rho {rho}: {p}");
            assert!(state.drho_dp > 0.0 && (state.rho / rho - 1.0).abs() < 1e-9);
            last = p;
        }
        // A liquid without gas boils: below its density at p_v the pressure is p_v.
        let mut pure = f.clone();
        pure.alpha_0 = 0.0;
        pure.gas_mass_fraction = 0.0;
        let rho_v = pure.density(pure.vapour_pressure).rho;
        assert_eq!(
            pure.pressure_at_density(0.9 * rho_v).0,
            pure.vapour_pressure
        );
        let (p, _) = pure.pressure_at_density(1.0001 * rho_v);
        assert!(p > pure.vapour_pressure);
    }
}
