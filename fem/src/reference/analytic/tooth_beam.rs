//! The compliance terms of the potential-energy method: a tooth as a non-uniform cantilever
//! (bending, shear, axial compression), the Hertzian contact of Yang & Lin, and the
//! fillet-foundation term of Sainsot, Velex & Duverger.
//!
//! # The tooth as a cantilever (Yang & Lin 1987; Tian 2004)
//!
//! x runs along the tooth's centre line from the root (x₀) toward the tip; h(x) is the half
//! thickness, A = 2h·b, I = (2h)³·b/12, G = E/(2(1 + ν)). A normal force F at the contact point
//! (x_c, h_c) makes the angle α₁ (the load angle) with the perpendicular to the centre line;
//! its components F_b = F cos α₁ (bending, shear) and F_a = F sin α₁ (compression) give
//! M(x) = F_b (x_c − x) − F_a h_c. The strain energies U = F²/(2k) give
//!
//! ```text
//! 1/k_b = ∫ [cos α₁ (x_c − x) − sin α₁ h_c]² / (E I(x)) dx
//! 1/k_s = ∫ 1.2 cos² α₁ / (G A(x)) dx
//! 1/k_a = ∫ sin² α₁ / (E A(x)) dx                 (x from x₀ to x_c)
//! ```
//!
//! For a tooth of constant thickness loaded at its tip with α₁ = 0 these are the cantilever
//! closed forms L³/(3EI) and 1.2 L/(GA) (tests). The integrals are evaluated by 4-point
//! Gauss–Legendre quadrature on each segment of a piecewise-linear h(x), so a uniform beam is
//! integrated exactly.
//!
//! # Hertzian contact (Yang & Lin 1987)
//!
//! ```text
//! 1/k_h = 4 (1 − ν²) / (π E b)
//! ```
//!
//! independent of the contact position and the load (Yang, D. C. H., Lin, J. Y., "Hertzian damping,
//! tooth friction and bending elasticity in gear impact dynamics", ASME J. Mech. Trans. Autom.
//! Des. 109 (1987) 189–196; as used by Tian 2004 and Ma et al. 2014).
//!
//! # Fillet foundation (Sainsot, Velex, Duverger 2004)
//!
//! ```text
//! 1/k_f = cos² α₁/(E b) · [ L*(u_f/S_f)² + M*(u_f/S_f) + P*(1 + Q* tan² α₁) ]
//! X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F       (X = L, M, P, Q)
//! ```
//!
//! u_f: distance from the root circle to the point where the load line crosses the centre
//! line; S_f: tooth thickness at the root circle; h_f = r_f/r_int (root over bore radius);
//! θ_f: half angle of the tooth at the root circle. Coefficients A..F: Sainsot, P., Velex, P.,
//! Duverger, O., "Contribution of gear body to tooth deflections — a new bidimensional
//! analytical formula", ASME J. Mech. Des. 126 (2004) 748–752, table 1.

/// Sainsot et al. (2004) coefficients (A, B, C, D, E, F) of L*, M*, P*, Q*, in that order.
pub const SAINSOT_COEFFICIENTS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Shear correction factor of a rectangular section used by the potential-energy method.
pub const SHEAR_FACTOR: f64 = 1.2;

/// Elastic constants and the face width a compliance is computed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Face width b, m.
    pub width_m: f64,
}

impl Elastic {
    /// Shear modulus G = E/(2(1 + ν)), Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// A tooth as a cantilever: half thickness h at stations x along its centre line.
#[derive(Debug, Clone, PartialEq)]
pub struct ToothBeam {
    /// Stations along the centre line from the root, strictly increasing, m.
    pub x_m: Vec<f64>,
    /// Half thickness at each station, > 0, m (linear between stations).
    pub half_thickness_m: Vec<f64>,
}

/// A normal load on a tooth: where it acts and at what angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamLoad {
    /// Station of the contact point on the centre line, m.
    pub x_contact_m: f64,
    /// Half thickness at the contact point (lever arm of the axial component), m.
    pub half_thickness_contact_m: f64,
    /// Load angle α₁ between the force and the perpendicular to the centre line, rad.
    pub load_angle_rad: f64,
}

/// The three beam compliances of one tooth, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct BeamCompliance {
    /// Bending, 1/k_b.
    pub bending_m_per_n: f64,
    /// Shear, 1/k_s.
    pub shear_m_per_n: f64,
    /// Axial compression, 1/k_a.
    pub axial_m_per_n: f64,
}

impl BeamCompliance {
    /// Sum of the three, m/N.
    pub fn total_m_per_n(&self) -> f64 {
        self.bending_m_per_n + self.shear_m_per_n + self.axial_m_per_n
    }
}

const GAUSS4_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GAUSS4_W: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

impl ToothBeam {
    /// Half thickness at `x_m` by linear interpolation (clamped to the end stations).
    pub fn half_thickness_at(&self, x_m: f64) -> f64 {
        let xs = &self.x_m;
        let hs = &self.half_thickness_m;
        if x_m <= xs[0] {
            return hs[0];
        }
        let n = xs.len();
        if x_m >= xs[n - 1] {
            return hs[n - 1];
        }
        let i = xs
            .partition_point(|&x| x <= x_m)
            .saturating_sub(1)
            .min(n - 2);
        let t = (x_m - xs[i]) / (xs[i + 1] - xs[i]);
        hs[i] + t * (hs[i + 1] - hs[i])
    }

    /// Bending, shear and compression compliance under `load` (integrals of the module doc
    /// from the root station to the contact station).
    pub fn compliance(&self, load: &BeamLoad, elastic: &Elastic) -> BeamCompliance {
        let e = elastic.youngs_modulus_pa;
        let g = elastic.shear_modulus_pa();
        let b = elastic.width_m;
        let (s, c) = load.load_angle_rad.sin_cos();
        let xc = load.x_contact_m;
        let hc = load.half_thickness_contact_m;
        let mut out = BeamCompliance::default();
        for i in 0..self.x_m.len().saturating_sub(1) {
            let x0 = self.x_m[i];
            if x0 >= xc {
                break;
            }
            let x1 = self.x_m[i + 1].min(xc);
            let h0 = self.half_thickness_m[i];
            let slope = (self.half_thickness_m[i + 1] - h0) / (self.x_m[i + 1] - x0);
            let half = 0.5 * (x1 - x0);
            let mid = 0.5 * (x1 + x0);
            for (gx, gw) in GAUSS4_X.iter().zip(GAUSS4_W) {
                let x = mid + half * gx;
                let h = h0 + slope * (x - x0);
                let area = 2.0 * h * b;
                let inertia = (2.0 * h).powi(3) * b / 12.0;
                let moment_arm = c * (xc - x) - s * hc;
                let w = gw * half;
                out.bending_m_per_n += w * moment_arm * moment_arm / (e * inertia);
                out.shear_m_per_n += w * SHEAR_FACTOR * c * c / (g * area);
                out.axial_m_per_n += w * s * s / (e * area);
            }
        }
        out
    }
}

/// Hertzian contact compliance of Yang & Lin (1987), 1/k_h = 4(1 − ν²)/(π E b), m/N.
pub fn hertz_compliance_m_per_n(elastic: &Elastic) -> f64 {
    4.0 * (1.0 - elastic.poisson_ratio.powi(2))
        / (std::f64::consts::PI * elastic.youngs_modulus_pa * elastic.width_m)
}

/// Hertz line contact of two parallel cylinders of the same material (Johnson, *Contact
/// Mechanics*, 1985, §4.2): half-width and peak pressure.
///
/// ```text
/// E* = E / (2 (1 − ν²)),   1/R = 1/R₁ + 1/R₂
/// a  = √(4 F R / (π b E*)),   p₀ = 2F / (π a b) = √(F E* / (π R b))
/// ```
///
/// Returns `(a_m, p0_pa)` for the normal force `force_n` (N) and the radii of curvature (m).
pub fn hertz_line_contact(
    force_n: f64,
    radius_1_m: f64,
    radius_2_m: f64,
    elastic: &Elastic,
) -> (f64, f64) {
    let e_star = elastic.youngs_modulus_pa / (2.0 * (1.0 - elastic.poisson_ratio.powi(2)));
    let r = 1.0 / (1.0 / radius_1_m + 1.0 / radius_2_m);
    let a = (4.0 * force_n * r / (std::f64::consts::PI * elastic.width_m * e_star)).sqrt();
    let p0 = 2.0 * force_n / (std::f64::consts::PI * a * elastic.width_m);
    (a, p0)
}

/// Sainsot's polynomials (L*, M*, P*, Q*) at h_f = r_f/r_int and θ_f (rad).
pub fn sainsot_polynomials(h_f: f64, theta_f_rad: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, [a, b, c, d, e, f]) in out.iter_mut().zip(SAINSOT_COEFFICIENTS) {
        *o = a / (theta_f_rad * theta_f_rad)
            + b * h_f * h_f
            + c * h_f / theta_f_rad
            + d / theta_f_rad
            + e * h_f
            + f;
    }
    out
}

/// The geometry Sainsot's fillet-foundation formula needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilletFoundation {
    /// Root radius r_f, m.
    pub root_radius_m: f64,
    /// Bore (hub) radius r_int, m.
    pub bore_radius_m: f64,
    /// Tooth thickness at the root circle S_f, m.
    pub root_thickness_m: f64,
    /// Half angle of the tooth at the root circle θ_f, rad.
    pub root_half_angle_rad: f64,
}

impl FilletFoundation {
    /// 1/k_f of Sainsot et al. (2004) for the load line crossing the centre line at u_f above
    /// the root circle, at load angle α₁, m/N.
    pub fn compliance_m_per_n(&self, u_f_m: f64, load_angle_rad: f64, elastic: &Elastic) -> f64 {
        let h_f = self.root_radius_m / self.bore_radius_m;
        let [l, m, p, q] = sainsot_polynomials(h_f, self.root_half_angle_rad);
        let ratio = u_f_m / self.root_thickness_m;
        let (s, c) = load_angle_rad.sin_cos();
        let tan2 = (s / c).powi(2);
        c * c / (elastic.youngs_modulus_pa * elastic.width_m)
            * (l * ratio * ratio + m * ratio + p * (1.0 + q * tan2))
    }
}
