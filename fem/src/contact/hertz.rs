//! Hertz's closed forms for two parallel cylinders (line contact, plane strain): the reference
//! the contact solver is validated against.
//!
//! ```text
//! 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂,   1/R* = 1/R₁ + 1/R₂
//! b    = √(4 P R* / (π E*))          contact half-width        (P: force per unit length, N/m)
//! p₀   = 2 P / (π b)                 peak pressure
//! p(x) = p₀ √(1 − x²/b²)
//! h(x) ≈ x² / (2 R*)                 initial separation near the line of contact
//! ```
//!
//! Source: K. L. Johnson, *Contact Mechanics*, Cambridge University Press, 1985, §4.2, eq. 4.43.

/// Hertz line contact of two parallel cylinders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzLineContact {
    /// Effective radius R* \[m\].
    pub effective_radius_m: f64,
    /// Contact modulus E* \[Pa\].
    pub contact_modulus_pa: f64,
    /// Load per unit length P [N/m].
    pub load_per_length_n_per_m: f64,
}

impl HertzLineContact {
    /// Two cylinders of radii r1, r2 \[m\] of the same material (E \[Pa\], ν), loaded with P \[N/m\].
    pub fn same_material(
        r1_m: f64,
        r2_m: f64,
        youngs_pa: f64,
        poisson: f64,
        load_per_length_n_per_m: f64,
    ) -> Self {
        let effective_radius_m = 1.0 / (1.0 / r1_m + 1.0 / r2_m);
        let contact_modulus_pa = youngs_pa / (2.0 * (1.0 - poisson * poisson));
        Self {
            effective_radius_m,
            contact_modulus_pa,
            load_per_length_n_per_m,
        }
    }

    /// Contact half-width b \[m\].
    pub fn half_width_m(&self) -> f64 {
        (4.0 * self.load_per_length_n_per_m * self.effective_radius_m
            / (std::f64::consts::PI * self.contact_modulus_pa))
            .sqrt()
    }

    /// Peak pressure p₀ \[Pa\].
    pub fn peak_pressure_pa(&self) -> f64 {
        2.0 * self.load_per_length_n_per_m / (std::f64::consts::PI * self.half_width_m())
    }

    /// Hertz pressure p(x) \[Pa\] at distance x \[m\] from the centre line.
    pub fn pressure_pa(&self, x_m: f64) -> f64 {
        let b = self.half_width_m();
        if x_m.abs() >= b {
            0.0
        } else {
            self.peak_pressure_pa() * (1.0 - (x_m / b).powi(2)).sqrt()
        }
    }
}
