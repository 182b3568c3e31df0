//! Reference problems with their exact (or published) answers, for tests and examples, and the
//! synthetic stiffness table of the bundled example.

use crate::error::Result;
use crate::integrate::{OdeSystem, TangentSystem};
use table::{columns, ColumnUnit, StiffnessTable, TableMeta, TableMethod};

/// The Lorenz system x' = σ(y − x), y' = x(ρ − z) − y, z' = xy − βz.
/// At σ = 10, ρ = 28, β = 8/3 its largest Lyapunov exponent is ≈ 0.9056 (Sprott, *Chaos and
/// Time-Series Analysis*, 2003, Table A.1; see also Benettin et al. 1980).
#[derive(Debug, Clone, Copy)]
pub struct Lorenz {
    /// σ.
    pub sigma: f64,
    /// ρ.
    pub rho: f64,
    /// β.
    pub beta: f64,
}

impl Lorenz {
    /// The classical parameters σ = 10, ρ = 28, β = 8/3.
    pub fn classical() -> Self {
        Self {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
    /// The published largest exponent at the classical parameters and the tolerance the
    /// project's test holds it to (finite-time estimate over ~10⁴ time units).
    pub const LARGEST_EXPONENT: (f64, f64) = (0.9056, 0.02);
}

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3], dx: &mut [f64; 3]) {
        dx[0] = self.sigma * (x[1] - x[0]);
        dx[1] = x[0] * (self.rho - x[2]) - x[1];
        dx[2] = x[0] * x[1] - self.beta * x[2];
    }
}

impl TangentSystem<3> for Lorenz {
    fn jvp(&self, _t: f64, x: &[f64; 3], d: &[f64; 3], out: &mut [f64; 3]) {
        out[0] = self.sigma * (d[1] - d[0]);
        out[1] = (self.rho - x[2]) * d[0] - d[1] - x[0] * d[2];
        out[2] = x[1] * d[0] + x[0] * d[1] - self.beta * d[2];
    }
}

/// The damped linear oscillator x'' + 2ζω_n x' + ω_n² x = F₀/m·cos(ω t), state (x, x').
///
/// ```text
/// free (F₀ = 0), ζ < 1:  x(t) = e^{−ζω_n t}(x₀ cos ω_d t + (v₀ + ζω_n x₀)/ω_d sin ω_d t),
///                        ω_d = ω_n √(1 − ζ²);   largest Lyapunov exponent = −ζω_n
/// forced steady state:   X = (F₀/m) / √((ω_n² − ω²)² + (2ζω_n ω)²)
/// ```
#[derive(Debug, Clone, Copy)]
pub struct LinearOscillator {
    /// ω_n, rad/s.
    pub omega_n: f64,
    /// ζ, dimensionless.
    pub zeta: f64,
    /// F₀/m, m/s².
    pub force_per_mass: f64,
    /// ω, rad/s.
    pub omega: f64,
}

impl LinearOscillator {
    /// The exact free response (F₀ = 0, ζ < 1) from (x₀, v₀).
    pub fn free_response(&self, x0: f64, v0: f64, t: f64) -> [f64; 2] {
        let wn = self.omega_n;
        let z = self.zeta;
        let wd = wn * (1.0 - z * z).sqrt();
        let a = x0;
        let b = (v0 + z * wn * x0) / wd;
        let e = (-z * wn * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let x = e * (a * c + b * s);
        let v = -z * wn * x + e * wd * (-a * s + b * c);
        [x, v]
    }

    /// The steady-state amplitude X and phase lag φ (x = X cos(ωt − φ)).
    pub fn steady_state(&self) -> (f64, f64) {
        let wn = self.omega_n;
        let w = self.omega;
        let den = ((wn * wn - w * w).powi(2) + (2.0 * self.zeta * wn * w).powi(2)).sqrt();
        let phase = (2.0 * self.zeta * wn * w).atan2(wn * wn - w * w);
        (self.force_per_mass / den, phase)
    }

    /// The largest Lyapunov exponent −ζω_n (ζ < 1), 1/s.
    pub fn largest_exponent(&self) -> f64 {
        -self.zeta * self.omega_n
    }
}

impl OdeSystem<2> for LinearOscillator {
    fn rhs(&self, t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = self.force_per_mass * (self.omega * t).cos()
            - 2.0 * self.zeta * self.omega_n * x[1]
            - self.omega_n * self.omega_n * x[0];
    }
}

impl TangentSystem<2> for LinearOscillator {
    fn jvp(&self, _t: f64, _x: &[f64; 2], d: &[f64; 2], out: &mut [f64; 2]) {
        out[0] = d[1];
        out[1] = -2.0 * self.zeta * self.omega_n * d[1] - self.omega_n * self.omega_n * d[0];
    }
}

/// The Hénon map (a, b) = (1.4, 0.3): x' = 1 − a x² + y, y' = b x. Its attractor's largest
/// Lyapunov exponent is ≈ 0.4192 per iteration (Sprott 2003, Table A.1).
pub fn henon(x: &[f64; 2]) -> [f64; 2] {
    [1.0 - 1.4 * x[0] * x[0] + x[1], 0.3 * x[0]]
}

/// The Hénon map's Jacobian times d.
pub fn henon_jacobian_times(x: &[f64; 2], d: &[f64; 2]) -> [f64; 2] {
    [-2.8 * x[0] * d[0] + d[1], 0.3 * d[0]]
}

/// `n` points of the Hénon attractor (after 1000 transient iterations from (0.1, 0.1)).
pub fn henon_points(n: usize) -> Vec<[f64; 2]> {
    let mut x = [0.1, 0.1];
    for _ in 0..1000 {
        x = henon(&x);
    }
    (0..n)
        .map(|_| {
            x = henon(&x);
            x
        })
        .collect()
}

/// `n` points of an irrational rotation on the circle of radius `r` about `centre` (a
/// quasi-periodic Poincaré set; rotation number the golden mean, exponent exactly 0).
pub fn circle_points(n: usize, centre: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let rho = (5f64.sqrt() - 1.0) / 2.0;
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * rho * k as f64;
            [centre[0] + r * a.cos(), centre[1] + r * a.sin()]
        })
        .collect()
}

/// The parameters of the synthetic double/single-contact stiffness shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticMeshStiffness {
    /// k_mean, N/m: the mean of the table's interpolant.
    pub mean_n_per_m: f64,
    /// ε, the contact ratio, in (1, 2): the share ε − 1 of a mesh period has two pairs.
    pub contact_ratio: f64,
    /// k_double / k_single (two pairs over one pair), > 1.
    pub double_over_single: f64,
    /// Phase width of each ramp between the zones (tip relief softens the change), in (0, min zone).
    pub ramp_phase: f64,
    /// Rows of the table (uniform phase grid).
    pub rows: usize,
}

impl SyntheticMeshStiffness {
    /// The parameters of the bundled example's table, and why:
    ///
    /// - k_mean = 8.1e8 N/m: ISO 6336-1 Method B for the pinion (z = 25, x = 0, α = 25°) against
    ///   a z = 160 mate: q' = 0.04723 + 0.15551/25 + 0.25791/160 = 0.05506 mm·µm/N, c'th = 18.16,
    ///   c' = c'th·C_M·C_R·C_B = 18.16·0.8·1·1.0725 = 15.58 N/(mm·µm), ε = 1.6:
    ///   c_γα = c'(0.75ε + 0.25) = 22.6 N/(mm·µm), times face width 36 mm = 8.1e8 N/m. The face
    ///   gear is treated as a z = 160 spur gear here: an approximation, not facegear's FE result.
    /// - ε = 1.6: assumed (typical for a face-gear drive with a 25-tooth spur pinion).
    /// - k_double/k_single = 2: two equal pairs in parallel.
    /// - ramps of 0.05 of a mesh period between the zones, 200 rows.
    pub fn bundled_example() -> Self {
        Self {
            mean_n_per_m: 8.1e8,
            contact_ratio: 1.6,
            double_over_single: 2.0,
            ramp_phase: 0.05,
            rows: 200,
        }
    }

    /// k(φ) before scaling to the mean: 1 in the single zone, r in the double zone, linear
    /// ramps of width w centred on the zone edges. The double zone is φ ∈ [0, ε − 1).
    fn shape(&self, phase: f64) -> f64 {
        let r = self.double_over_single;
        let d = self.contact_ratio - 1.0;
        let w = self.ramp_phase;
        let u = phase - phase.floor();
        // Signed phase from the double zone's start, in (−(1 − d)/2, (1 + d)/2].
        let s = if u > 0.5 * (1.0 + d) { u - 1.0 } else { u };
        let ramp = |x: f64| (x / w + 0.5).clamp(0.0, 1.0); // 0 → single, 1 → double
        let a = ramp(s).min(ramp(d - s));
        1.0 + (r - 1.0) * a
    }

    /// The table: a uniform phase grid of `rows` rows, k scaled so that its interpolant's mean
    /// is `mean_n_per_m`, metadata saying it is synthetic and giving the parameters.
    ///
    /// # Errors
    /// The table validation (only if the parameters give a non-positive stiffness).
    pub fn table(&self) -> Result<StiffnessTable> {
        let n = self.rows.max(2);
        let phases: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let raw: Vec<f64> = phases.iter().map(|&p| self.shape(p)).collect();
        let mean_raw = crate::PeriodicLinear::new(&phases, &raw).mean();
        let k: Vec<f64> = raw
            .iter()
            .map(|v| v * self.mean_n_per_m / mean_raw)
            .collect();
        let mut meta = TableMeta::new(TableMethod::Synthetic);
        meta.source = Some(format!(
                    "SYNTHETIC double/single-contact shape from dynamics::samples::SyntheticMeshStiffness (not an FE or analytic result): mean stiffness {:e} N/m (ISO 6336-1 Method B c_gamma_alpha x face width for z = 25/160, x = 0, alpha = 25 deg, 36 mm), contact ratio {} (assumed), double/single stiffness ratio {}, ramp width {} of a mesh period",
                    self.mean_n_per_m, self.contact_ratio, self.double_over_single, self.ramp_phase
                ));
        meta.tool_version = Some(format!("facegear-dynamics {}", env!("CARGO_PKG_VERSION")));
        meta.contact_ratio = Some(self.contact_ratio);
        meta.units = vec![
            ColumnUnit::of(columns::MESH_PHASE),
            ColumnUnit::of(columns::K_MESH),
        ];
        Ok(StiffnessTable::new(meta, phases, k, None, vec![])?)
    }
}

/// What the bundled seed design (`examples/seed-helicopter.toml`) gives the dynamics: N_p = 25,
/// R_p = m·N_p/2 = 2.5 mm · 25 / 2 = 31.25 mm, γ = the 25° pressure angle. `geometry` derives
/// these from the design file for the CLI; the dynamics crate does not depend on `geometry`, so
/// its own tests take them from here, and the CLI's tests check that the two agree.
pub fn seed_mesh_geometry() -> crate::params::MeshGeometry {
    crate::params::MeshGeometry {
        pinion_teeth: 25,
        pinion_pitch_radius_m: 0.0025 * 25.0 / 2.0,
        mesh_angle_rad: 25f64.to_radians(),
    }
}

/// The bundled seed example's parameters: its `[operating]` and `[dynamics]` sections, the
/// design quantities of [`seed_mesh_geometry`] and R_g from `[dynamics]
/// gear_mean_contact_radius_m` (the bundled synthetic table has no load centre).
///
/// # Errors
/// The bundled config is invalid (a broken invariant of the repository).
pub fn seed_params() -> Result<crate::params::DynamicsParams> {
    let file = "examples/seed-helicopter.toml";
    let s = crate::params::DynamicsSections::from_toml_str(
        include_str!("../../examples/seed-helicopter.toml"),
        file,
    )?;
    let table = SyntheticMeshStiffness::bundled_example().table()?;
    let (rg, _) = crate::gear_radius::gear_radius(&table, "synthetic", &s.dynamics, file)?;
    crate::params::DynamicsParams::new(&seed_mesh_geometry(), &s.operating, &s.dynamics, rg, file)
}
