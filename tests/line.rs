//! Oracles of the delivery line (docs/design.md, delivery-line oracles): natural frequencies of closed-closed
//! and closed-open lines, Joukowsky's surge, damping versus viscosity, exact mass
//! conservation, steady pressure drops, TLM wave variables and state save/restore.

use gearpump::line::{spectral_peaks, DeliveryLine, FarEnd, FrictionModel, LineParams};

const P_TANK: f64 = 10e5;

fn params(far_end: FarEnd, viscosity: f64) -> LineParams {
    LineParams {
        far_end,
        viscosity_pa_s: viscosity,
        reaches: 40,
        initial_pressure_pa: P_TANK,
        tap_position_m: 0.1,
        ..LineParams::default()
    }
}

/// Pump-end pressure after a step of inlet flow `q` applied at t = 0, for `periods`
/// fundamental periods of length `period_trips` * L / a.
fn step_response(p: &LineParams, q: f64, duration: f64) -> (DeliveryLine, Vec<f64>) {
    let mut line = DeliveryLine::new(p.clone()).unwrap();
    let steps = (duration / line.time_step()).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        line.step(q, P_TANK).unwrap();
        out.push(line.pump_end_pressure());
    }
    (line, out)
}

/// Flow step of 1 L/min: laminar for every viscosity used here.
const Q_STEP: f64 = 1e-3 / 60.0;

fn check_frequencies(far_end: FarEnd, viscosity: f64, expected: impl Fn(f64) -> f64) {
    let p = params(far_end, viscosity);
    let a = p.wave_speed_m_s();
    let (line, signal) = step_response(&p, Q_STEP, 60.0 * 2.0 * p.length_m / a);
    let peaks = spectral_peaks(&signal, line.time_step(), 3);
    assert_eq!(peaks.len(), 3, "{peaks:?}");
    for (k, f) in peaks.iter().enumerate() {
        let f_exp = expected((k + 1) as f64);
        let err = f / f_exp - 1.0;
        println!(
            "{far_end:?} mu {viscosity}: mode {}: {f:.2} Hz vs {f_exp:.2} Hz ({:+.3} %)",
            k + 1,
            100.0 * err
        );
        assert!(err.abs() < 0.01, "mode {}: {f} Hz vs {f_exp} Hz", k + 1);
    }
}

#[test]
fn natural_frequencies_closed_closed() {
    let p = params(FarEnd::Closed, 1.0);
    let (a, l) = (p.wave_speed_m_s(), p.length_m);
    // n a / (2 L). A light oil (1 mPa s) keeps the viscous dispersion well below 1 %.
    check_frequencies(FarEnd::Closed, 1e-3, |n| n * a / (2.0 * l));
}

#[test]
fn natural_frequencies_closed_open() {
    let p = params(FarEnd::Pressure, 1.0);
    let (a, l) = (p.wave_speed_m_s(), p.length_m);
    // (2n - 1) a / (4 L).
    check_frequencies(FarEnd::Pressure, 1e-3, |n| (2.0 * n - 1.0) * a / (4.0 * l));
}

/// Steady flow at 1 m/s through a line open to the tank, then an instantaneous closure of
/// the far-end valve. Returns rho a v, the valve pressure rise averaged until the wave
/// returns (2 L / a), and the rise of the front as it passes the middle of the line.
fn valve_closure(viscosity: f64) -> (f64, f64, f64) {
    let p = LineParams {
        reaches: 50,
        ..params(FarEnd::Pressure, viscosity)
    };
    let v = 1.0;
    let q = v * p.area_m2();
    let mut line = DeliveryLine::new(p.clone()).unwrap();
    line.set_steady_state(q, P_TANK).unwrap();
    let n = p.reaches;
    let p_mid_before = line.pressures()[n / 2];
    line.set_far_end(FarEnd::Closed);
    let mut valve = Vec::new();
    let mut mid_front = 0.0;
    for k in 0..2 * n - 2 {
        line.step(q, P_TANK).unwrap();
        valve.push(line.pressures()[n] - P_TANK);
        // The front leaves the valve at step 1 and reaches node n/2 at step n/2 + 1.
        if k == n / 2 {
            mid_front = line.pressures()[n / 2] - p_mid_before;
        }
    }
    let mean = valve.iter().sum::<f64>() / valve.len() as f64;
    (p.density_kg_m3 * p.wave_speed_m_s() * v, mean, mid_front)
}

#[test]
fn joukowsky_surge_of_a_fast_valve_closure() {
    // Light oil (1 mPa s, Re = 8500: turbulent friction): the valve pressure sits at
    // rho a dv until the wave returns.
    let (joukowsky, mean, front) = valve_closure(1e-3);
    println!("light oil: Joukowsky {joukowsky:.0} Pa, valve mean {mean:.0} Pa, front at L/2 {front:.0} Pa");
    assert!(
        (mean / joukowsky - 1.0).abs() < 0.02,
        "{mean} vs {joukowsky}"
    );
    assert!(
        (front / joukowsky - 1.0).abs() < 0.02,
        "{front} vs {joukowsky}"
    );
    // The rig oil (laminar, Re = 226): after the rho a dv jump the valve pressure keeps
    // climbing (laminar unsteady friction, the behaviour Zielke's model was built to
    // reproduce) and the front smears as it travels, so only the ordering is checked.
    let (joukowsky, mean, front) = valve_closure(0.03763);
    println!(
        "rig oil: Joukowsky {joukowsky:.0} Pa, valve mean {mean:.0} Pa, front at L/2 {front:.0} Pa"
    );
    assert!(mean > joukowsky && front < joukowsky);
}

/// Ratio of the oscillation's RMS late (periods 12-16) to early (periods 1-5) in the
/// closed-open step response: smaller means more damping.
fn decay_ratio(viscosity: f64, friction: FrictionModel) -> f64 {
    let p = LineParams {
        friction,
        ..params(FarEnd::Pressure, viscosity)
    };
    let period = 4.0 * p.length_m / p.wave_speed_m_s();
    let (line, signal) = step_response(&p, Q_STEP, 16.0 * period);
    // Steady value: Hagen-Poiseuille drop 128 mu L Q / (pi D^4) above the tank.
    let d = p.inner_diameter_m;
    let p_final =
        P_TANK + 128.0 * viscosity * p.length_m * Q_STEP / (std::f64::consts::PI * d.powi(4));
    let per = period / line.time_step();
    let rms = |from: f64, to: f64| {
        let s = &signal[(from * per) as usize..(to * per) as usize];
        (s.iter().map(|x| (x - p_final).powi(2)).sum::<f64>() / s.len() as f64).sqrt()
    };
    rms(12.0, 16.0) / rms(1.0, 5.0)
}

#[test]
fn damping_grows_with_viscosity() {
    let ratios: Vec<f64> = [0.005, 0.02, 0.03763, 0.1]
        .iter()
        .map(|&mu| decay_ratio(mu, FrictionModel::Unsteady))
        .collect();
    println!("decay ratios {ratios:?}");
    for w in ratios.windows(2) {
        assert!(w[1] < 0.9 * w[0], "{ratios:?}");
    }
    // Zielke's unsteady term adds damping to the quasi-steady friction.
    let quasi = decay_ratio(0.03763, FrictionModel::QuasiSteady);
    println!("quasi-steady {quasi}");
    assert!(ratios[2] < 0.9 * quasi, "{} vs {quasi}", ratios[2]);
    // Without friction nothing decays (ratio 1 within the window alignment).
    let ideal = decay_ratio(0.03763, FrictionModel::Frictionless);
    assert!((ideal - 1.0).abs() < 0.05, "{ideal}");
}

/// Residual of the mass balance rho (V_in - V_out) - (m - m0) along a run with a rippled
/// inflow: its worst value over the largest stored-mass change, and its final value over
/// the mass delivered.
fn mass_residual(friction: FrictionModel) -> Balance {
    // Orifice end, pump-end volume, a rippled inflow around the rig's mean flow
    // (14.5 cm3/rev at 1500 rev/min, 12 teeth, +-30 %).
    let p = LineParams {
        pump_end_volume_m3: 5e-6,
        initial_pressure_pa: 1e5,
        friction,
        ..LineParams::default()
    };
    let mut line = DeliveryLine::new(p).unwrap();
    let m0 = line.stored_mass();
    let q_mean = 14.5e-6 * 1500.0 / 60.0;
    let f_tooth = 12.0 * 1500.0 / 60.0;
    let rho = line.params().density_kg_m3;
    let (mut worst_residual, mut max_stored): (f64, f64) = (0.0, 0.0);
    for k in 0..20_000 {
        let t = k as f64 * line.time_step();
        let q = q_mean * (1.0 + 0.3 * (2.0 * std::f64::consts::PI * f_tooth * t).sin());
        line.step(q, 1e5).unwrap();
        let (v_in, v_out) = line.cumulative_volumes();
        let stored = line.stored_mass() - m0;
        worst_residual = worst_residual.max((rho * (v_in - v_out) - stored).abs());
        max_stored = max_stored.max(stored.abs());
    }
    let (v_in, v_out) = line.cumulative_volumes();
    let final_residual = (rho * (v_in - v_out) - (line.stored_mass() - m0)).abs();
    println!(
        "{friction:?}: in {:.4e} kg, out {:.4e} kg, stored {max_stored:.4e} kg, worst residual {worst_residual:.2e} kg, final {final_residual:.2e} kg",
        rho * v_in,
        rho * v_out
    );
    Balance {
        worst_vs_stored: worst_residual / max_stored,
        final_vs_delivered: final_residual / (rho * v_in),
        pump_end_pressure: line.pump_end_pressure(),
    }
}

struct Balance {
    worst_vs_stored: f64,
    final_vs_delivered: f64,
    pump_end_pressure: f64,
}

#[test]
fn mass_is_conserved() {
    // Without friction the characteristic grid's stored volume balances to rounding.
    let b = mass_residual(FrictionModel::Frictionless);
    // The pressure must have built up to the orifice's load (the test is not trivial).
    assert!(b.pump_end_pressure > 50e5, "{}", b.pump_end_pressure);
    assert!(b.worst_vs_stored < 1e-10, "{}", b.worst_vs_stored);
    assert!(b.final_vs_delivered < 1e-13, "{}", b.final_vs_delivered);
    // With the explicit friction losses the balance is off by dt (R_N - R_0) / (2 Zc)
    // per step (moc.rs), which averages out once the flow is periodic: the residual stays
    // below 1e-3 of the stored mass (the charging transient) and does not drift.
    let b = mass_residual(FrictionModel::Unsteady);
    assert!(b.worst_vs_stored < 1e-3, "{}", b.worst_vs_stored);
    assert!(b.final_vs_delivered < 1e-5, "{}", b.final_vs_delivered);
}

#[test]
fn steady_pressure_drops() {
    // Laminar Hagen-Poiseuille drop along an open line after the step has died out.
    let p = params(FarEnd::Pressure, 0.03763);
    let (line, _) = step_response(&p, Q_STEP, 1.0);
    let d = p.inner_diameter_m;
    let hp = 128.0 * p.viscosity_pa_s * p.length_m * Q_STEP / (std::f64::consts::PI * d.powi(4));
    let drop = line.pump_end_pressure() - P_TANK;
    assert!((drop / hp - 1.0).abs() < 0.005, "{drop} vs {hp}");
    // The rig: mean pump flow through the 1.72 mm orifice, rho/2 (Q / (Cd A))^2 + HP.
    let p = params(FarEnd::Orifice, 0.03763);
    let q = 14.5e-6 * 1500.0 / 60.0;
    let mut line = DeliveryLine::new(p.clone()).unwrap();
    for _ in 0..(1.0 / line.time_step()) as usize {
        line.step(q, P_TANK).unwrap();
    }
    let a_o = std::f64::consts::PI * 0.25 * p.orifice_diameter_m.powi(2);
    let orifice = 0.5 * p.density_kg_m3 * (q / (p.discharge_coefficient * a_o)).powi(2);
    let hp = 128.0 * p.viscosity_pa_s * p.length_m * q / (std::f64::consts::PI * d.powi(4));
    let expected = P_TANK + orifice + hp;
    println!(
        "rig steady pump-end pressure {:.2} bar",
        line.pump_end_pressure() / 1e5
    );
    assert!((line.pump_end_pressure() / expected - 1.0).abs() < 0.005);
    assert!((line.orifice_flow() / q - 1.0).abs() < 1e-3);
    // set_steady_state gives a state the scheme keeps.
    let mut line = DeliveryLine::new(p).unwrap();
    line.set_steady_state(q, P_TANK).unwrap();
    let before = line.pressures().to_vec();
    for _ in 0..1000 {
        line.step(q, P_TANK).unwrap();
    }
    for (a, b) in before.iter().zip(line.pressures()) {
        assert!((a - b).abs() < 1e-6 * a, "{a} vs {b}");
    }
}

#[test]
fn tlm_wave_variables_predict_the_pump_end_pressure() {
    for volume in [0.0, 5e-6] {
        let p = LineParams {
            pump_end_volume_m3: volume,
            ..LineParams::default()
        };
        let mut line = DeliveryLine::new(p.clone()).unwrap();
        if volume == 0.0 {
            let zc = p.density_kg_m3 * p.wave_speed_m_s() / p.area_m2();
            assert_eq!(line.pump_end_wave().zc, zc);
            assert_eq!(line.characteristic_impedance(), zc);
        }
        for k in 0..3000 {
            let q = 3.6e-4 * (1.0 + 0.5 * (k as f64 * 0.05).sin());
            let w = line.pump_end_wave();
            line.step(q, 1e5).unwrap();
            let p_end = line.pump_end_pressure();
            assert!(
                (p_end - (w.c + w.zc * q)).abs() <= 1e-9 * p_end.abs(),
                "step {k}: {p_end} vs {}",
                w.c + w.zc * q
            );
        }
    }
}

#[test]
fn tap_pressure_interpolates_between_nodes() {
    let p = LineParams {
        tap_position_m: 0.0375, // 1.5 reaches of 0.025 m
        ..params(FarEnd::Orifice, 0.03763)
    };
    let (line, _) = step_response(&p, 3e-4, 0.01);
    let nodes = line.pressures();
    let expected = 0.5 * (nodes[1] + nodes[2]);
    assert!((line.tap_pressure() - expected).abs() < 1e-9 * expected);
    assert_eq!(line.pressure_at(0.0), nodes[0]);
    assert_eq!(line.pressure_at(p.length_m), nodes[p.reaches]);
}

#[test]
fn state_save_restore_and_clone_reproduce_the_run() {
    let p = LineParams::default();
    let mut line = DeliveryLine::new(p.clone()).unwrap();
    let drive = |line: &mut DeliveryLine, from: usize, to: usize| -> Vec<f64> {
        (from..to)
            .map(|k| {
                line.step(3.6e-4 * (1.0 + 0.3 * (k as f64 * 0.1).sin()), 1e5)
                    .unwrap();
                line.tap_pressure()
            })
            .collect()
    };
    drive(&mut line, 0, 500);
    let saved = line.save_state();
    let copy = line.clone();
    let reference = drive(&mut line, 500, 800);
    let mut restored = DeliveryLine::new(p.clone()).unwrap();
    restored.restore_state(&saved).unwrap();
    assert_eq!(drive(&mut restored, 500, 800), reference);
    let mut copy = copy;
    assert_eq!(drive(&mut copy, 500, 800), reference);
    // A line with another grid refuses the state; so does garbage.
    let mut other = DeliveryLine::new(LineParams {
        reaches: 21,
        ..p.clone()
    })
    .unwrap();
    assert!(other.restore_state(&saved).is_err());
    let mut same = DeliveryLine::new(p).unwrap();
    assert!(same.restore_state(&saved[..saved.len() - 1]).is_err());
}

#[test]
fn invalid_parameters_are_errors() {
    let err = DeliveryLine::new(LineParams {
        wall_thickness_m: -1.0,
        ..LineParams::default()
    })
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("wall_thickness_m") && msg.contains("-1"),
        "{msg}"
    );
    let mut line = DeliveryLine::new(params(FarEnd::Closed, 0.03)).unwrap();
    assert!(line.set_steady_state(1e-4, P_TANK).is_err());
    // Non-finite inputs are refused and leave the state as it was.
    line.step(1e-4, P_TANK).unwrap();
    let before = line.save_state();
    assert!(line.step(f64::NAN, P_TANK).is_err());
    assert!(line.step(1e-4, f64::INFINITY).is_err());
    assert_eq!(line.save_state(), before);
}

#[test]
fn cli_line_reports_wave_speed_and_frequencies() {
    let exe = env!("CARGO_BIN_EXE_gearpump");
    let out = std::process::Command::new(exe)
        .args([
            "line",
            "--ends",
            "closed-open",
            "--viscosity-pa-s",
            "0.001",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = v["wave_speed_m_s"].as_f64().unwrap();
    let expected = LineParams::default().wave_speed_m_s();
    assert!((a / expected - 1.0).abs() < 1e-12);
    let f: Vec<f64> = v["natural_frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 3);
    for (k, f) in f.iter().enumerate() {
        let ideal = (2 * k + 1) as f64 * a / 4.0;
        assert!((f / ideal - 1.0).abs() < 0.01, "{f} vs {ideal}");
    }
    // Bad input: an error naming the quantity, non-zero exit.
    let out = std::process::Command::new(exe)
        .args(["line", "--wall-mm", "0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error:") && err.contains("--wall-mm"),
        "{err}"
    );
}

mod dissipative_model {
    //! The exact linear laminar transmission line (D'Souza & Oldenburger 1964; the model
    //! from which Zielke 1968 derived his weighting function): series impedance
    //! Z = (rho s / A) / (1 - 2 J1(r) / (r J0(r))), r = i R sqrt(s / nu), shunt admittance
    //! A s / (rho a^2), propagation Gamma = (s / a) / sqrt(1 - 2 J1(r) / (r J0(r))).
    use rustfft::num_complex::Complex64 as C;

    /// J1(z) / J0(z) by the backward continued fraction J_n/J_(n-1) = 1 / (2n/z - J_(n+1)/J_n),
    /// stable for any complex z.
    fn bessel_ratio(z: C) -> C {
        let n_max = (2.0 * z.norm()) as usize + 60;
        let mut h = C::new(0.0, 0.0);
        for n in (1..=n_max).rev() {
            h = C::new(1.0, 0.0) / (C::new(2.0 * n as f64, 0.0) / z - h);
        }
        h
    }

    pub fn gamma(s: C, a: f64, radius: f64, nu: f64) -> C {
        let r = C::new(0.0, 1.0) * radius * (s / nu).sqrt();
        let g = C::new(1.0, 0.0) - 2.0 * bessel_ratio(r) / r;
        s / a / g.sqrt()
    }

    /// The complex natural frequency s = sigma + i omega with Gamma(s) L = i theta
    /// (theta = n pi closed-closed, (n - 1/2) pi closed-open), by Newton's method.
    pub fn mode(theta: f64, length: f64, a: f64, radius: f64, nu: f64) -> C {
        let target = C::new(0.0, theta);
        let mut s = C::new(0.0, theta * a / length);
        for _ in 0..50 {
            let f = gamma(s, a, radius, nu) * length - target;
            let h = s * 1e-7;
            let df = (gamma(s + h, a, radius, nu) * length - target - f) / h;
            let step = f / df;
            s -= step;
            if step.norm() < 1e-12 * s.norm() {
                break;
            }
        }
        s
    }

    #[test]
    fn inviscid_limit_is_the_ideal_line() {
        // Tiny viscosity: Gamma -> s / a.
        let s = C::new(0.0, 1000.0);
        let g = gamma(s, 1000.0, 0.005, 1e-12);
        assert!((g - s / 1000.0).norm() < 1e-4 * (s / 1000.0).norm());
    }
}

/// Frequency [Hz] and decay rate [1/s] of the fundamental of the closed-open step response.
fn measured_fundamental(p: &LineParams, f_guess: f64) -> (f64, f64) {
    let period = 1.0 / f_guess;
    let (line, signal) = step_response(p, Q_STEP, 14.0 * period);
    let dt = line.time_step();
    let f = spectral_peaks(&signal[(4.0 * period / dt) as usize..], dt, 1)[0];
    // Amplitude of the component at f in Hann windows of 4 periods at 4-8 and 9-13
    // periods (higher modes, at odd multiples of f, have decayed and are rejected by the
    // window); the decay rate follows from their ratio.
    let amplitude = |start: f64| {
        let (i0, len) = ((start * period / dt) as usize, (4.0 * period / dt) as usize);
        let mean = signal[i0..i0 + len].iter().sum::<f64>() / len as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..len {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / len as f64).cos();
            let phase = 2.0 * std::f64::consts::PI * f * (i0 + i) as f64 * dt;
            re += w * (signal[i0 + i] - mean) * phase.cos();
            im += w * (signal[i0 + i] - mean) * phase.sin();
        }
        (re * re + im * im).sqrt()
    };
    let sigma = (amplitude(9.0) / amplitude(4.0)).ln() / (5.0 * period);
    (f, sigma)
}

#[test]
fn viscous_dispersion_and_damping_match_the_exact_laminar_line() {
    // Zielke's friction is the time-domain form of the exact laminar line: the fundamental
    // of the simulated line must carry the same frequency shift and decay rate.
    for viscosity in [0.03763, 0.2] {
        let p = LineParams {
            reaches: 40,
            ..params(FarEnd::Pressure, viscosity)
        };
        let a = p.wave_speed_m_s();
        let nu = viscosity / p.density_kg_m3;
        let s = dissipative_model::mode(
            0.5 * std::f64::consts::PI,
            p.length_m,
            a,
            0.5 * p.inner_diameter_m,
            nu,
        );
        let (f_exact, sigma_exact) = (s.im / (2.0 * std::f64::consts::PI), s.re);
        let (f, sigma) = measured_fundamental(&p, f_exact);
        let f_ideal = a / (4.0 * p.length_m);
        println!(
            "mu {viscosity}: f {f:.2} Hz (exact {f_exact:.2}, ideal {f_ideal:.2}), decay {sigma:.1} 1/s (exact {sigma_exact:.1})"
        );
        assert!((f / f_exact - 1.0).abs() < 0.002, "{f} vs {f_exact}");
        assert!(
            (sigma / sigma_exact - 1.0).abs() < 0.03,
            "{sigma} vs {sigma_exact}"
        );
        // Quasi-steady laminar friction alone damps every mode at sigma = -16 nu / D^2
        // (the damped wave equation with the Poiseuille resistance): a second oracle, and
        // the measure of what the unsteady term adds.
        let quasi = LineParams {
            friction: FrictionModel::QuasiSteady,
            ..p
        };
        let (_, sigma_quasi) = measured_fundamental(&quasi, f_exact);
        println!("mu {viscosity}: quasi-steady decay {sigma_quasi:.1} 1/s");
        let sigma_poiseuille = -16.0 * nu / p.inner_diameter_m.powi(2);
        assert!(
            (sigma_quasi / sigma_poiseuille - 1.0).abs() < 0.03,
            "{sigma_quasi}"
        );
        assert!(sigma_quasi.abs() < 0.5 * sigma_exact.abs());
    }
}

#[test]
fn turbulent_steady_drop_follows_colebrook() {
    // Light oil at 2 m/s (Re = 17000): the settled pressure drop of an open line must be
    // the Darcy-Weisbach drop with Colebrook's friction factor (Haaland's explicit form,
    // used by the model, is within 2 % of it).
    let p = LineParams {
        friction: FrictionModel::Unsteady,
        ..params(FarEnd::Pressure, 1e-3)
    };
    let v = 2.0;
    let q = v * p.area_m2();
    // A slow ramp of the inflow (0.3 s, 140 wave periods) excites little ringing; the
    // drop is averaged over the last 0.1 s of a 0.6 s run.
    let mut line = DeliveryLine::new(p.clone()).unwrap();
    let steps = (0.6 / line.time_step()) as usize;
    let ramp = 0.3 / line.time_step();
    let mut tail = Vec::new();
    for k in 0..steps {
        line.step(q * (k as f64 / ramp).min(1.0), P_TANK).unwrap();
        if k * 6 >= steps * 5 {
            tail.push(line.pump_end_pressure() - P_TANK);
        }
    }
    let re = p.density_kg_m3 * v * p.inner_diameter_m / p.viscosity_pa_s;
    let rel = p.roughness_m / p.inner_diameter_m;
    // Colebrook-White: 1/sqrt(f) = -2 log10(eps/D / 3.7 + 2.51 / (Re sqrt(f))).
    let mut inv_sqrt_f: f64 = 7.0;
    for _ in 0..50 {
        inv_sqrt_f = -2.0 * (rel / 3.7 + 2.51 * inv_sqrt_f / re).log10();
    }
    let f = 1.0 / (inv_sqrt_f * inv_sqrt_f);
    let expected = f * p.length_m / p.inner_diameter_m * 0.5 * p.density_kg_m3 * v * v;
    let drop = tail.iter().sum::<f64>() / tail.len() as f64;
    println!("Re {re:.0}: drop {drop:.0} Pa, Colebrook {expected:.0} Pa (f = {f:.4})");
    assert!((drop / expected - 1.0).abs() < 0.02, "{drop} vs {expected}");
}
