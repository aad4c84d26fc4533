//! The line itself: method of characteristics on N reaches, Courant number 1.
//!
//! Linearised water-hammer equations (Wylie & Streeter 1993, ch. 3), flow Q and absolute
//! pressure p:
//!
//! (rho/A) dQ/dt + dp/dx + G = 0,   dp/dt + (rho a^2 / A) dQ/dx = 0.
//!
//! Along dx/dt = +a and -a they become, with Zc = rho a / A and the reach friction loss
//! R = G dx,
//!
//! C+: p_P + Zc Q_P = p_A + Zc Q_A - R,    C-: p_P - Zc Q_P = p_B - Zc Q_B + R.
//!
//! The friction loss R is evaluated explicitly at the foot of each characteristic (node A
//! for C+, node B for C-, at the start of the step), the first-order scheme of Wylie &
//! Streeter, stable while a reach's friction resistance R / Q is small against Zc. (A loss shared by the two characteristics crossing a
//! reach would conserve the grid's stored volume exactly, but it cannot see the mode in
//! which the two interleaved sub-grids of a Courant-1 grid carry opposite flows, and it was
//! found to let that mode grow; the foot evaluation keeps the sub-grids independent.)
//! Without friction the stored volume of the grid (see [`DeliveryLine::stored_volume`])
//! changes per step by exactly dt (Q_0 - Q_N); with friction the balance is off by
//! dt (R_N - R_0) / (2 Zc) per step, which vanishes in steady flow (the tests bound it).

use super::friction::{self, TERMS};
use super::params::{FarEnd, FrictionModel, LineError, LineParams};

/// TLM wave variables of the pump end over the next step: p_pump_end = c + zc * Q_in.
///
/// This is the transmission-line-modelling convention of Hopsan and OMSimulator
/// (Krus et al., "Distributed simulation of hydromechanical systems", 1990): c is the
/// wave (characteristic) variable sent back by the line and zc the impedance the pump
/// sees. With no lumped volume at the pump end (`pump_end_volume_m3 = 0`, the set-up for
/// TLM coupling), zc is the line's characteristic impedance rho a / A and c is the C-
/// characteristic arriving at the pump end, p_1 - Zc Q_1 + R_1. With a lumped volume the
/// pair also includes that volume's (backward-Euler) compliance, so the relation stays
/// exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveVariables {
    /// Wave variable c \[Pa\].
    pub c: f64,
    /// Impedance seen by the pump [Pa s/m3].
    pub zc: f64,
}

/// A 1D delivery line: flow boundary with optional lumped volume at the pump end (node 0),
/// orifice / pressure / closed termination at the far end (node N).
#[derive(Debug, Clone)]
pub struct DeliveryLine {
    params: LineParams,
    far_end: FarEnd,
    area: f64,
    wave_speed: f64,
    zc: f64,
    dt: f64,
    dx: f64,
    /// Time step in Zielke's dimensionless time, 4 nu dt / D^2.
    dtau: f64,
    /// Recursive-convolution factors of laminar flow (the common case, computed once).
    laminar_kernel: friction::KernelStep,
    /// Laminar friction gradient per unit mean velocity, 32 mu / D^2 [Pa s/m2].
    laminar_gradient: f64,
    /// Orifice constant K, Q = K sqrt(dp) (thesis Eq. 2 with constant Cd).
    orifice_k: f64,
    /// Node pressures [Pa], N + 1.
    p: Vec<f64>,
    /// Node flows [m3/s], N + 1.
    q: Vec<f64>,
    /// Node velocities of the previous step [m/s], N + 1.
    v_node: Vec<f64>,
    /// Unsteady-friction states per node, N + 1.
    y: Vec<[f64; TERMS]>,
    /// Friction loss over one reach of a characteristic leaving each node [Pa], N + 1.
    loss: Vec<f64>,
    /// Scratch buffers of the next time level (no allocation per step).
    p_next: Vec<f64>,
    q_next: Vec<f64>,
    time: f64,
    steps: u64,
    volume_in: f64,
    volume_out: f64,
}

const STATE_MAGIC: &[u8; 8] = b"GPLINE01";

/// What the grid takes from the fluid (density, bulk modulus, viscosity), for a reach dx.
struct FluidTerms {
    wave_speed: f64,
    zc: f64,
    dt: f64,
    dtau: f64,
    laminar_kernel: friction::KernelStep,
    laminar_gradient: f64,
    orifice_k: f64,
}

impl FluidTerms {
    fn of(params: &LineParams, dx: f64) -> Self {
        let wave_speed = params.wave_speed_m_s();
        let dt = dx / wave_speed;
        let nu = params.viscosity_pa_s / params.density_kg_m3;
        let d = params.inner_diameter_m;
        let orifice_area = std::f64::consts::PI * 0.25 * params.orifice_diameter_m.powi(2);
        Self {
            wave_speed,
            zc: params.characteristic_impedance(),
            dt,
            dtau: 4.0 * nu * dt / (d * d),
            laminar_kernel: friction::KernelStep::new(4.0 * nu * dt / (d * d), 0.0),
            laminar_gradient: 32.0 * params.viscosity_pa_s / (d * d),
            orifice_k: params.discharge_coefficient
                * orifice_area
                * (2.0 / params.density_kg_m3).sqrt(),
        }
    }
}

impl DeliveryLine {
    /// Build a line at rest at `initial_pressure_pa`.
    pub fn new(params: LineParams) -> Result<Self, LineError> {
        params.validate()?;
        let n = params.reaches;
        let dx = params.length_m / n as f64;
        let f = FluidTerms::of(&params, dx);
        let mut line = Self {
            far_end: params.far_end,
            area: params.area_m2(),
            wave_speed: f.wave_speed,
            zc: f.zc,
            dt: f.dt,
            dx,
            dtau: f.dtau,
            laminar_kernel: f.laminar_kernel,
            laminar_gradient: f.laminar_gradient,
            orifice_k: f.orifice_k,
            p: vec![params.initial_pressure_pa; n + 1],
            q: vec![0.0; n + 1],
            v_node: vec![0.0; n + 1],
            y: vec![[0.0; TERMS]; n + 1],
            loss: vec![0.0; n + 1],
            p_next: vec![0.0; n + 1],
            q_next: vec![0.0; n + 1],
            time: 0.0,
            steps: 0,
            volume_in: 0.0,
            volume_out: 0.0,
            params,
        };
        line.update_losses();
        Ok(line)
    }

    /// Give the line another fluid state (density \[kg/m3\], bulk modulus \[Pa\], dynamic
    /// viscosity \[Pa s\]; e.g. the oil at another temperature) from the next step on.
    ///
    /// The nodes stay where they are (dx = L / N) and the Courant number stays 1: the time
    /// step becomes dx / a of the new wave speed. Node pressures, flows and the unsteady-friction
    /// states carry over; the friction, the impedance and the orifice law take the new
    /// fluid. The line is the same as one built with these values and given that state (the
    /// terms are computed by the same code, to the bit). Not modelled: the thermal
    /// expansion of the fluid in the line as a flow (the linear line has no mass of its
    /// own to expand). Out-of-range values are refused and leave the line unchanged.
    pub fn set_fluid(
        &mut self,
        density_kg_m3: f64,
        bulk_modulus_pa: f64,
        viscosity_pa_s: f64,
    ) -> Result<(), LineError> {
        let params = LineParams {
            density_kg_m3,
            bulk_modulus_pa,
            viscosity_pa_s,
            ..self.params.clone()
        };
        params.validate()?;
        let f = FluidTerms::of(&params, self.dx);
        self.wave_speed = f.wave_speed;
        self.zc = f.zc;
        self.dt = f.dt;
        self.dtau = f.dtau;
        self.laminar_kernel = f.laminar_kernel;
        self.laminar_gradient = f.laminar_gradient;
        self.orifice_k = f.orifice_k;
        self.params = params;
        self.update_losses();
        Ok(())
    }

    /// The parameters the line was built with.
    pub fn params(&self) -> &LineParams {
        &self.params
    }

    /// Time step of the characteristic grid, L / (N a) \[s\].
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Wave speed a [m/s].
    pub fn wave_speed(&self) -> f64 {
        self.wave_speed
    }

    /// Characteristic impedance Zc = rho a / A [Pa s/m3].
    pub fn characteristic_impedance(&self) -> f64 {
        self.zc
    }

    /// Simulated time since construction \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The current far-end termination.
    pub fn far_end(&self) -> FarEnd {
        self.far_end
    }

    /// Change the far-end termination from the next step on (e.g. an instantaneous valve
    /// closure: `FarEnd::Closed`).
    pub fn set_far_end(&mut self, far_end: FarEnd) {
        self.far_end = far_end;
    }

    /// Put the line in the steady state of a constant flow `q` [m3/s] discharging through
    /// the far end to `p_tank` \[Pa\]: uniform flow, the far-end pressure of the termination
    /// and the steady friction gradient upstream. Unsteady-friction states are cleared.
    /// Returns an error for a closed far end with a non-zero flow (no steady state).
    pub fn set_steady_state(&mut self, q: f64, p_tank: f64) -> Result<(), LineError> {
        if !q.is_finite() || !p_tank.is_finite() {
            return Err(LineError::OutOfRange {
                field: "steady flow / tank pressure".into(),
                value: format!("{q} / {p_tank}"),
                allowed: "must be finite".into(),
            });
        }
        let p_end = match self.far_end {
            FarEnd::Closed if q != 0.0 => {
                return Err(LineError::OutOfRange {
                    field: "steady flow".into(),
                    value: format!("{q}"),
                    allowed: "must be 0 with a closed far end".into(),
                })
            }
            FarEnd::Closed | FarEnd::Pressure => p_tank,
            // Inverse of Q = K sign(dp) sqrt(|dp|).
            FarEnd::Orifice => p_tank + q * q.abs() / (self.orifice_k * self.orifice_k),
        };
        let n = self.params.reaches;
        self.q.iter_mut().for_each(|v| *v = q);
        let v = q / self.area;
        self.v_node.iter_mut().for_each(|x| *x = v);
        self.y.iter_mut().for_each(|y| *y = [0.0; TERMS]);
        self.update_losses();
        let r = self.loss[0];
        for i in 0..=n {
            self.p[i] = p_end + r * (n - i) as f64;
        }
        Ok(())
    }

    /// Steady friction gradient of a mean velocity v [Pa/m].
    fn steady_gradient(&self, v: f64) -> f64 {
        match self.params.friction {
            FrictionModel::Frictionless => 0.0,
            _ => {
                let re = self.params.density_kg_m3 * v.abs() * self.params.inner_diameter_m
                    / self.params.viscosity_pa_s;
                let rel = self.params.roughness_m / self.params.inner_diameter_m;
                friction::steady_factor(re, rel) * self.laminar_gradient * v
            }
        }
    }

    fn reynolds(&self, v: f64) -> f64 {
        self.params.density_kg_m3 * v.abs() * self.params.inner_diameter_m
            / self.params.viscosity_pa_s
    }

    /// Friction loss of every node from the current node flows and convolution states.
    fn update_losses(&mut self) {
        for j in 0..=self.params.reaches {
            let v = self.q[j] / self.area;
            let mut g = self.steady_gradient(v);
            if self.params.friction == FrictionModel::Unsteady {
                // Zielke (1968): unsteady part (16 mu / D^2) int W dV/du du; the states
                // carry the integral (see friction.rs). 16 mu / D^2 = laminar_gradient / 2.
                g += 0.5 * self.laminar_gradient * self.y[j].iter().sum::<f64>();
            }
            self.loss[j] = g * self.dx;
        }
    }

    /// C- characteristic arriving at the pump end: p_0 = cm + Zc Q_0 after the next step.
    fn pump_end_cm(&self) -> f64 {
        self.p[1] - self.zc * self.q[1] + self.loss[1]
    }

    /// Backward-Euler compliance factor of the lumped pump-end volume, beta dt / V0.
    fn volume_factor(&self) -> Option<f64> {
        (self.params.pump_end_volume_m3 > 0.0)
            .then(|| self.params.bulk_modulus_pa * self.dt / self.params.pump_end_volume_m3)
    }

    /// TLM wave variables of the pump end for the next step (see [`WaveVariables`]).
    pub fn pump_end_wave(&self) -> WaveVariables {
        let cm = self.pump_end_cm();
        match self.volume_factor() {
            None => WaveVariables { c: cm, zc: self.zc },
            Some(k) => {
                // From V0/beta (p0' - p0) = dt (Q_in - Q_0') and p0' = cm + Zc Q_0'.
                let denom = 1.0 + k / self.zc;
                WaveVariables {
                    c: (self.p[0] + k * cm / self.zc) / denom,
                    zc: k / denom,
                }
            }
        }
    }

    /// Advance one time step dt with the pump delivering `q_in` [m3/s] into the line and
    /// the far end discharging to `p_tank` \[Pa\] (ignored for a closed end). Non-finite
    /// inputs are refused and leave the state untouched.
    pub fn step(&mut self, q_in: f64, p_tank: f64) -> Result<(), LineError> {
        if !q_in.is_finite() || !p_tank.is_finite() {
            return Err(LineError::OutOfRange {
                field: "pump flow / tank pressure".into(),
                value: format!("{q_in} / {p_tank}"),
                allowed: "must be finite".into(),
            });
        }
        let n = self.params.reaches;
        let zc = self.zc;
        let wave = self.pump_end_wave();
        let cm0 = self.pump_end_cm();
        let cp_n = self.p[n - 1] + zc * self.q[n - 1] - self.loss[n - 1];
        // Interior nodes, from the old state (p, q) into new vectors.
        let mut p_new = std::mem::take(&mut self.p_next);
        let mut q_new = std::mem::take(&mut self.q_next);
        for i in 1..n {
            let cp = self.p[i - 1] + zc * self.q[i - 1] - self.loss[i - 1];
            let cm = self.p[i + 1] - zc * self.q[i + 1] + self.loss[i + 1];
            p_new[i] = 0.5 * (cp + cm);
            q_new[i] = (cp - cm) / (2.0 * zc);
        }
        // Pump end: p_0 = c + Z Q_in (the TLM relation is the boundary condition itself).
        p_new[0] = wave.c + wave.zc * q_in;
        q_new[0] = (p_new[0] - cm0) / zc;
        // Far end.
        match self.far_end {
            FarEnd::Closed => {
                q_new[n] = 0.0;
                p_new[n] = cp_n;
            }
            FarEnd::Pressure => {
                p_new[n] = p_tank;
                q_new[n] = (cp_n - p_tank) / zc;
            }
            FarEnd::Orifice => {
                // Q = K sign(d) sqrt(|d|) with d = cp_n - Zc Q - p_tank: the root of
                // Q^2 + K^2 Zc Q - K^2 d0 = 0 (d0 = cp_n - p_tank, Q of the sign of d0),
                // written without cancellation.
                let d0 = cp_n - p_tank;
                let k2 = self.orifice_k * self.orifice_k;
                let b = k2 * zc;
                let qm = 2.0 * k2 * d0.abs() / (b + (b * b + 4.0 * k2 * d0.abs()).sqrt());
                q_new[n] = qm.copysign(d0);
                p_new[n] = cp_n - zc * q_new[n];
            }
        }
        self.p_next = std::mem::replace(&mut self.p, p_new);
        self.q_next = std::mem::replace(&mut self.q, q_new);
        // Unsteady-friction states follow each node's velocity change.
        if self.params.friction == FrictionModel::Unsteady {
            for j in 0..=n {
                let v = self.q[j] / self.area;
                let shift = friction::turbulent_kernel_shift(self.reynolds(v));
                if shift == 0.0 {
                    self.laminar_kernel
                        .update(&mut self.y[j], v - self.v_node[j]);
                } else {
                    friction::KernelStep::new(self.dtau, shift)
                        .update(&mut self.y[j], v - self.v_node[j]);
                }
                self.v_node[j] = v;
            }
        } else {
            for j in 0..=n {
                self.v_node[j] = self.q[j] / self.area;
            }
        }
        self.update_losses();
        self.time += self.dt;
        self.steps += 1;
        self.volume_in += q_in * self.dt;
        self.volume_out += self.q[n] * self.dt;
        Ok(())
    }

    /// Pressure at the pump end (node 0, equal to the lumped volume's) \[Pa\].
    pub fn pump_end_pressure(&self) -> f64 {
        self.p[0]
    }

    /// Pressure at the tap, linear between the two nodes around it \[Pa\].
    pub fn tap_pressure(&self) -> f64 {
        self.pressure_at(self.params.tap_position_m)
    }

    /// Pressure at a distance x \[m\] from the pump end (clamped to the line), linear
    /// between nodes \[Pa\].
    pub fn pressure_at(&self, x: f64) -> f64 {
        let n = self.params.reaches;
        let s = (x / self.dx).clamp(0.0, n as f64);
        let i = (s.floor() as usize).min(n - 1);
        let f = s - i as f64;
        self.p[i] * (1.0 - f) + self.p[i + 1] * f
    }

    /// Flow leaving through the far end [m3/s]: through the orifice, into the pressure
    /// reservoir, or zero for a closed end.
    pub fn orifice_flow(&self) -> f64 {
        self.q[self.params.reaches]
    }

    /// Node pressures from the pump end to the far end \[Pa\].
    pub fn pressures(&self) -> &[f64] {
        &self.p
    }

    /// Node flows from the pump end to the far end [m3/s].
    pub fn flows(&self) -> &[f64] {
        &self.q
    }

    /// Fluid volume stored by compression (and wall stretch) above zero absolute
    /// pressure \[m3\], i.e. the extra fluid, measured at the reference density, that the
    /// line holds beyond its geometric volume.
    ///
    /// The line's compliance per reach is A dx / (rho a^2) = dt / Zc, which covers both
    /// the fluid bulk modulus and the wall stretch of the Korteweg wave speed. On the
    /// characteristic grid the conserved quantity is the trapezoidal sum of node pressures
    /// times dt / Zc plus the half-step boundary fluxes dt (Q_0 - Q_N) / 2: it is
    /// dt / (2 Zc) times the sum of the C+ values p + Zc Q of nodes 0..N-1 and the C- values
    /// p - Zc Q of nodes 1..N, which the scheme shifts by one node per step, so that it
    /// changes by exactly dt (Q_0 - Q_N) per step without friction (by
    /// dt (R_N - R_0) / (2 Zc) more with it, see the module notes). The lumped pump-end
    /// volume adds V0 p_0 / beta (its backward-Euler balance is exact).
    pub fn stored_volume(&self) -> f64 {
        let n = self.params.reaches;
        let trapezoid: f64 = self.p[1..n].iter().sum::<f64>() + 0.5 * (self.p[0] + self.p[n]);
        let line = self.dt / self.zc * trapezoid + 0.5 * self.dt * (self.q[0] - self.q[n]);
        line + self.params.pump_end_volume_m3 * self.p[0] / self.params.bulk_modulus_pa
    }

    /// Geometric volume of the line and the pump-end volume \[m3\].
    pub fn geometric_volume(&self) -> f64 {
        self.area * self.params.length_m + self.params.pump_end_volume_m3
    }

    /// Stored fluid mass \[kg\]: rho (geometric volume + stored volume), with the linear
    /// compressibility rho(p) = rho0 (1 + p / beta_eff) of the line model.
    pub fn stored_mass(&self) -> f64 {
        self.params.density_kg_m3 * (self.geometric_volume() + self.stored_volume())
    }

    /// Volume delivered into the line and discharged from it since construction \[m3\],
    /// (sum of Q_in dt, sum of Q_N dt).
    pub fn cumulative_volumes(&self) -> (f64, f64) {
        (self.volume_in, self.volume_out)
    }

    /// Serialize the dynamic state (not the parameters) to bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let n = self.params.reaches;
        let mut out = Vec::with_capacity(64 + 8 * ((n + 1) * (3 + TERMS)));
        out.extend_from_slice(STATE_MAGIC);
        out.extend_from_slice(&(n as u64).to_le_bytes());
        out.extend_from_slice(&(TERMS as u64).to_le_bytes());
        out.extend_from_slice(&self.dt.to_le_bytes());
        out.push(match self.far_end {
            FarEnd::Orifice => 0,
            FarEnd::Pressure => 1,
            FarEnd::Closed => 2,
        });
        out.extend_from_slice(&self.steps.to_le_bytes());
        for v in [self.time, self.volume_in, self.volume_out] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in self.p.iter().chain(&self.q).chain(&self.v_node) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for y in &self.y {
            for v in y {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        out
    }

    /// Restore a state written by [`save_state`](Self::save_state) of a line with the same
    /// parameters.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), LineError> {
        let bad = |m: &str| LineError::BadState(m.to_string());
        let n = self.params.reaches;
        let expected = 8 + 8 + 8 + 8 + 1 + 8 + 24 + 8 * (n + 1) * (3 + TERMS);
        if bytes.len() != expected || &bytes[..8] != STATE_MAGIC {
            return Err(bad(&format!(
                "expected {expected} bytes starting with {:?}, got {} bytes",
                std::str::from_utf8(STATE_MAGIC).unwrap_or(""),
                bytes.len()
            )));
        }
        let mut pos = 8;
        let u64_at = |pos: &mut usize| {
            let v = u64::from_le_bytes(bytes[*pos..*pos + 8].try_into().unwrap_or([0; 8]));
            *pos += 8;
            v
        };
        if u64_at(&mut pos) != n as u64 || u64_at(&mut pos) != TERMS as u64 {
            return Err(bad("saved by a line with another number of reaches"));
        }
        let f64_at = |pos: &mut usize| {
            let v = f64::from_le_bytes(bytes[*pos..*pos + 8].try_into().unwrap_or([0; 8]));
            *pos += 8;
            v
        };
        if f64_at(&mut pos) != self.dt {
            return Err(bad(
                "saved by a line with another time step (other parameters)",
            ));
        }
        let far_end = match bytes[pos] {
            0 => FarEnd::Orifice,
            1 => FarEnd::Pressure,
            2 => FarEnd::Closed,
            t => return Err(bad(&format!("unknown far-end tag {t}"))),
        };
        pos += 1;
        let steps = u64::from_le_bytes(bytes[pos..pos + 8].try_into().unwrap_or([0; 8]));
        pos += 8;
        let time = f64_at(&mut pos);
        let volume_in = f64_at(&mut pos);
        let volume_out = f64_at(&mut pos);
        let read_vec =
            |len: usize, pos: &mut usize| -> Vec<f64> { (0..len).map(|_| f64_at(pos)).collect() };
        let p = read_vec(n + 1, &mut pos);
        let q = read_vec(n + 1, &mut pos);
        let v_node = read_vec(n + 1, &mut pos);
        let flat = read_vec((n + 1) * TERMS, &mut pos);
        if p.iter()
            .chain(&q)
            .chain(&v_node)
            .chain(&flat)
            .any(|v| !v.is_finite())
        {
            return Err(bad("non-finite value in the saved state"));
        }
        self.far_end = far_end;
        self.steps = steps;
        self.time = time;
        self.volume_in = volume_in;
        self.volume_out = volume_out;
        self.p = p;
        self.q = q;
        self.v_node = v_node;
        for (j, y) in self.y.iter_mut().enumerate() {
            y.copy_from_slice(&flat[j * TERMS..(j + 1) * TERMS]);
        }
        self.update_losses();
        Ok(())
    }
}
