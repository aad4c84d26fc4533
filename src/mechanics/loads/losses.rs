//! The losses of Eq. 12 beyond the pressure and gap-friction moments: the journal
//! bearings' friction and the sliding friction of the teeth contact, in N's moment balance.

use super::{GearLoads, LoadModel};
use crate::geometry::Gear;
use crate::hydraulics::Network;
use crate::mechanics::mesh_friction::{MeshFriction, MeshFrictionMoments};
use crate::mechanics::micromotion::Bearings;

/// The losses of Eq. 12 beyond the pressure and gap-friction moments: the journal bearings
/// (`bearing`) and the sliding friction of the teeth contact (`mesh_friction`). Churning
/// is not modelled (see the module documentation).
#[derive(Debug, Clone)]
pub struct ShaftLosses {
    pub bearings: Bearings,
    pub mesh: MeshFriction,
}

impl PartialEq for ShaftLosses {
    fn eq(&self, other: &Self) -> bool {
        self.bearings.bearing == other.bearings.bearing && self.mesh == other.mesh
    }
}

impl LoadModel {
    /// The same model with the bearing and teeth-contact friction in the torque.
    pub fn with_losses(mut self, losses: ShaftLosses) -> Self {
        self.losses = Some(losses);
        self
    }

    /// Bearing and teeth-contact friction (Eq. 12) on both gears, and the contact force of
    /// N's moment balance with them, which is returned and set on both gears.
    ///
    /// * Bearings: each gear's two bearings under its net radial force with the contact
    ///   force of the balance without these two losses (their own change of the contact
    ///   force, below 2 % of it, is not fed back into the bearing loads), quasi-static:
    ///   the eccentricity of the steady film under the instantaneous load (the squeeze
    ///   film of a load rippling at the tooth frequency is not modelled). Film viscosity:
    ///   the fluid's at the drain pressure, as for the journal centres (`micromotion`).
    /// * Contact: friction coefficients at the contact force of N's balance with the
    ///   bearings, then at the force that results; the friction moment on N enters that
    ///   balance, which is solved exactly: A + F_t r_b + |F_t| K_N = 0 (A the other moments
    ///   on N, K_N the friction moment per unit contact force), with the loaded flanks
    ///   kept. Viscosity: the
    ///   fluid's at its reference pressure (Benedict & Kelley's inlet viscosity). The
    ///   friction force's own part of the radial loads (mu times the contact force) is not
    ///   added to them.
    pub(super) fn add_losses(
        &self,
        losses: &ShaftLosses,
        network: &Network,
        phi: f64,
        omega: f64,
        g: &mut GearLoads,
        nn: &mut GearLoads,
    ) -> f64 {
        let mu_bearing = network.fluid.viscosity(network.drain_pressure);
        // Against the rotation: G turns clockwise (a CCW moment resists it), N the other way.
        let sense = omega.signum();
        let bearing = |gear, force| {
            losses
                .bearings
                .friction_torque(gear, force, omega.abs(), mu_bearing)
        };
        g.bearing_friction_moment = sense * bearing(Gear::Drive, g.total_force());
        nn.bearing_friction_moment = -sense * bearing(Gear::Driven, nn.total_force());
        let a = nn.pressure_moment + nn.friction_moment() + nn.bearing_friction_moment;
        // The coefficients depend on the load (logarithmically): taken at the balance
        // without contact friction, then once more at the force that balance gives (the
        // second pass moves F_t by about 1e-5 of itself).
        let mut f_t = -a / self.base_radius;
        let mut m = MeshFrictionMoments::default();
        // Both passes read the same contacts (the shaft angle's), found once.
        let mut mesh = losses.mesh.at(phi);
        for _ in 0..2 {
            let sign = f_t.signum();
            m = mesh.moments(f_t, omega, network.fluid.mu_0);
            f_t = -a / (self.base_radius + sign * m.on_driven);
        }
        g.mesh_friction_moment = f_t.abs() * m.on_drive;
        nn.mesh_friction_moment = f_t.abs() * m.on_driven;
        self.set_contact(g, nn, f_t);
        f_t
    }
}
