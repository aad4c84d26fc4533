//! Jacobian-vector products of the chamber mass rates, from the linearisation the
//! right-hand side leaves in the scratch.
#![forbid(unsafe_code)]

use super::{Network, Scratch};

impl Network {
    /// Jacobian-vector product of the chamber mass rates with respect to the chamber masses
    /// (`out`), and of the boundary mass flows (to outlet, from inlet, to drain), from the
    /// linearisation left in `scratch` by [`Network::mass_rates`] at the same state. The
    /// density dependence of the flows on the pressures (a few per cent of the
    /// conductances) is left out: the Newton iteration of BDF converges with this
    /// approximate Jacobian, and the conservation of mass does not depend on it.
    /// `outlet_dp` is the perturbation of the outlet pressure that goes with `v` (zero when
    /// the outlet pressure is prescribed; the port volume's when it is a state).
    pub fn jvp(
        &self,
        scratch: &mut Scratch,
        v: &[f64],
        out: &mut [f64],
        outlet_dp: f64,
    ) -> [f64; 3] {
        let n = self.chambers();
        out[..n].iter_mut().for_each(|o| *o = 0.0);
        let mut boundary = [0.0; 3];
        // A perturbation of one node only (a unit vector: a column of the Jacobian) moves
        // only the connections at that node; every other term is exactly zero, so visiting
        // those alone gives the same bits.
        let mut moved = v
            .iter()
            .enumerate()
            .filter(|(_, x)| **x != 0.0)
            .map(|(i, _)| i);
        let single = match (moved.next(), moved.next(), outlet_dp != 0.0) {
            // No chamber and no outlet moved (the columns of the shaft angle and the
            // quadratures): nothing flows differently.
            (None, None, false) => return boundary,
            (Some(i), None, false) => Some(i),
            (None, None, true) => Some(n + 1),
            _ => None,
        };
        if single.is_some() {
            self.build_incidence(scratch);
        }
        let scratch = &*scratch;
        // Pressure perturbation of each extended node: chambers from their masses, the
        // outlet from `outlet_dp`, the inlet and drain none.
        let dp_of = |i: usize| {
            if i < n {
                v[i] * scratch.capacity_inv[i]
            } else if i == n + 1 {
                outlet_dp
            } else {
                0.0
            }
        };
        let visited = match single {
            Some(i) => {
                let (a, b) = (scratch.incident_start[i], scratch.incident_start[i + 1]);
                &scratch.incident[a as usize..b as usize]
            }
            None => &scratch.active[..],
        };
        for &index in visited {
            let index = index as usize;
            let c = &self.compiled[index];
            let (ia, ib) = (c.a as usize, c.b as usize);
            let dm = scratch.conductance[index] * (dp_of(ia) - dp_of(ib));
            if ia < n {
                out[ia] -= dm;
            } else {
                boundary[[1, 0, 2][ia - n]] += if ia == n { dm } else { -dm };
            }
            if ib < n {
                out[ib] += dm;
            } else {
                // (to outlet, from inlet, to drain)
                match ib - n {
                    0 => boundary[1] -= dm,
                    1 => boundary[0] += dm,
                    _ => boundary[2] += dm,
                }
            }
        }
        boundary
    }

    /// The active connections of every extended node (counting sort of `active` by both
    /// ends, keeping its order), once per linearisation.
    fn build_incidence(&self, scratch: &mut Scratch) {
        if scratch.incidence_built {
            return;
        }
        let start = &mut scratch.incident_start;
        start.iter_mut().for_each(|s| *s = 0);
        for &index in &scratch.active {
            let c = &self.compiled[index as usize];
            start[c.a as usize + 1] += 1;
            start[c.b as usize + 1] += 1;
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let total = start[start.len() - 1] as usize;
        scratch.incident.clear();
        scratch.incident.resize(total, 0);
        let mut next: Vec<u32> = start[..start.len() - 1].to_vec();
        for &index in &scratch.active {
            let c = &self.compiled[index as usize];
            for end in [c.a as usize, c.b as usize] {
                scratch.incident[next[end] as usize] = index;
                next[end] += 1;
            }
        }
        scratch.incidence_built = true;
    }
}
