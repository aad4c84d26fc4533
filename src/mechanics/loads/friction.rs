//! The gap friction of the teeth (Eq. 29-41): tip, side and radial friction sums over a
//! gear's teeth at one evaluation.

use super::{GearLoads, LoadModel};
use crate::fluid::Fluid;

/// What the friction of the teeth needs at one evaluation (constants of the call).
pub(super) struct ToothFriction<'a> {
    pub fluid: &'a Fluid,
    pub constant_viscosity: bool,
    pub face_width: f64,
    pub tip_speed: f64,
    pub inv_fade_length: f64,
    pub lateral_gap: f64,
    pub tooth_radial_extent: f64,
    pub radial_force_per_pa: f64,
    pub p_drain: f64,
}

/// Sums over one gear's teeth: forces as sum_k f_k (cos k pitch, sin k pitch) (turned into
/// the fixed frame once, in `evaluate`), moments as sums of magnitudes.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct FrictionSums {
    tip: [f64; 2],
    side: [f64; 2],
    radial: [f64; 2],
    tip_sum: f64,
    mu_side: f64,
    mu_radial: f64,
}

impl ToothFriction<'_> {
    /// The friction sums of both gears' teeth, computed side by side (G, N) in two lanes:
    /// `rotations` (cos, sin) of k pitches from tooth 0, `p` the pressures of the chambers
    /// ahead of teeth 0..z and again chamber 0 (tooth k's chamber behind is k + 1), `gap`
    /// and `seal` the local tip gaps and covered tip lands, `tip` scratch of z pairs.
    #[inline]
    pub(super) fn sums(
        &self,
        rotations: &[[f64; 2]],
        p: &[[f64; 2]],
        gap: &[[f64; 2]],
        seal: &[[f64; 2]],
        tip: &mut [[f64; 2]],
    ) -> [FrictionSums; 2] {
        let z = gap.len();
        let (p, seal, tip, rotations) = (&p[..z + 1], &seal[..z], &mut tip[..z], &rotations[..z]);
        // Tip (Eq. 29-31): shear on the covered land, against the motion. The map first (its
        // division vectorises), the sums after.
        let tip_force = |gap: f64, seal: f64, dp: f64, mu: f64| {
            // Eq. 29-30: b l_tip (mu u / h + h/2 dp / l_tip). The Poiseuille part, b h/2 dp,
            // does not depend on the covered length; it fades out below 5 % of the land as
            // the leakage conductance does (`tip_leakage`), so that a round-off sliver of
            // cover does not carry the full pressure drop.
            let fade = (seal * self.inv_fade_length).min(1.0);
            // Eq. 29 (`leakage::gap_shear_stress` with u = 0 and with dp = 0, inlined)
            let couette = mu * self.tip_speed / gap;
            let poiseuille = 0.5 * gap * dp;
            let f = self.face_width * (couette * seal + poiseuille * fade); // Eq. 30
            if seal > 0.0 && gap > 0.0 {
                f
            } else {
                0.0
            }
        };
        for (k, t) in tip.iter_mut().enumerate() {
            for l in 0..2 {
                let (ahead, behind) = (p[k][l], p[k + 1][l]);
                let mu = if self.constant_viscosity {
                    self.fluid.mu_0
                } else {
                    self.fluid.viscosity(0.5 * (ahead + behind))
                };
                t[l] = tip_force(gap[k][l], seal[k][l], ahead - behind, mu);
            }
        }
        let (mut tip_c, mut tip_s, mut tip_sum) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let (mut side_c, mut side_s, mut radial_c, mut radial_s) =
            ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        for (k, (f, &[ck, sk])) in tip.iter().zip(rotations).enumerate() {
            for l in 0..2 {
                tip_c[l] += f[l] * ck;
                tip_s[l] += f[l] * sk;
                tip_sum[l] += f[l];
                // Side faces (Eq. 33-37, both plates): sum of dp (cos, sin), times
                // h (r_a - r_f) below. Radial leakage (Eq. 38-41, 55-59) under the chamber
                // ahead of the tooth: sum of (p - p_drain) (cos, sin).
                let dp = p[k][l] - p[k + 1][l];
                side_c[l] += dp * ck;
                side_s[l] += dp * sk;
                let dr = p[k][l] - self.p_drain;
                radial_c[l] += dr * ck;
                radial_s[l] += dr * sk;
            }
        }
        // Eq. 34, 36-37: (h/2) dp (r_a - r_f) per face; Eq. 55, 57.
        let side = 2.0 * 0.5 * self.lateral_gap * self.tooth_radial_extent;
        let gear = |l: usize| {
            let (mu_side, mu_radial) = if self.constant_viscosity {
                (z as f64 * self.fluid.mu_0, z as f64 * self.fluid.mu_0)
            } else {
                (0..z).fold((0.0, 0.0), |(s, r), k| {
                    (
                        s + self.fluid.viscosity(0.5 * (p[k][l] + p[k + 1][l])),
                        r + self.fluid.viscosity(0.5 * (p[k][l] + self.p_drain)),
                    )
                })
            };
            FrictionSums {
                tip: [tip_c[l], tip_s[l]],
                side: [side * side_c[l], side * side_s[l]],
                radial: [
                    self.radial_force_per_pa * radial_c[l],
                    self.radial_force_per_pa * radial_s[l],
                ],
                tip_sum: tip_sum[l],
                mu_side,
                mu_radial,
            }
        };
        [gear(0), gear(1)]
    }
}

impl LoadModel {
    /// The gap friction loads of gear `gi` (0: G, 1: N) from its teeth's `sums`, `tooth0`
    /// (cos, sin) of its tooth 0's direction, at speed `omega` \[rad/s\] with lateral gap
    /// `h` \[m\].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn add_gap_friction(
        &self,
        loads: &mut GearLoads,
        gi: usize,
        sums: &FrictionSums,
        tooth0: [f64; 2],
        omega: f64,
        h: f64,
        tip_radius: f64,
    ) {
        let [chx, shx] = self.half_helix;
        let [chp, shp] = self.half_pitch;
        // G turns clockwise: its tooth k + 1 is one pitch counter-clockwise of tooth k
        // (sigma = 1), its teeth move clockwise, a resisting moment is CCW. N the
        // opposite.
        let (sigma, resist) = if gi == 0 { (1.0, 1.0) } else { (-1.0, -1.0) };
        let motion_sign = -sigma;
        // Friction directions at mid face width (the sections turn by Delta over b).
        let [c, sn] = tooth0;
        let (c0, s0) = (
            c * chx - motion_sign * sn * shx,
            sn * chx + motion_sign * c * shx,
        );
        // sum_k f_k u_k from the sums of f_k (cos k pitch, sin k pitch), with
        // u_k = cos(k pitch) u_0 + sigma sin(k pitch) perp(u_0).
        let fixed = |[cs, ss]: [f64; 2]| [c0 * cs - sigma * s0 * ss, s0 * cs + sigma * c0 * ss];
        // Against the motion, whose direction is motion_sign perp(u_k).
        let against = |v: [f64; 2]| {
            let w = fixed(v);
            [motion_sign * w[1], -motion_sign * w[0]]
        };
        loads.tip_friction_force = against(sums.tip); // Eq. 51-52
        loads.tip_friction_moment = resist * sums.tip_sum * tip_radius; // Eq. 31
        if h > 0.0 {
            loads.side_friction_force = against(sums.side); // Eq. 53-54
                                                            // Eq. 35-37: the pressure part of a tooth, (h/2) dp (r_a^2 - r_f^2) / 2 per
                                                            // face, sums to zero over the gear (the chambers' pressure differences
                                                            // telescope round the gear); the Couette part is the sum of mu over the
                                                            // teeth times the polar moment of a tooth (Eq. 33-37).
            loads.side_friction_moment =
                resist * 2.0 * omega / h * sums.mu_side * self.tooth_polar_moment;
            // Inwards, from the middles of the chambers, half a pitch ahead of the teeth
            // (-pitch/2 for G, which turns clockwise, +pitch/2 for N). Eq. 58-59.
            let w = fixed(sums.radial);
            let sp = motion_sign * shp;
            loads.radial_friction_force = [-(w[0] * chp - w[1] * sp), -(w[1] * chp + w[0] * sp)];
            // Eq. 38-41
            loads.radial_friction_moment =
                resist * 2.0 * omega / h * sums.mu_radial * self.sector_polar_moment;
        }
    }
}
