//! The candidate window of a loaded mesh position: which parts of the flanks must be contact
//! candidates, sized from the loaded deflection and checked after the solve.
//!
//! A mesh position is cut into units (an axial strip of one tooth pair, an edge point, a tooth
//! pair's flank): unit u has its smallest unloaded gap h_u and the rate a_u = −∂h_u/∂θ at which
//! the rigid rotation θ of the driving member closes it. With the face gear (or the spur gear)
//! held and the pinion turned to θ, the unit is rigidly closed when h_u − a_u·θ ≤ 0. Measured from
//! the first contact θ₀ = min h/a of the solved candidates, along the line of action (r_b the
//! driving member's base radius):
//!
//! ```text
//! clearance  c_u = r_b·(h_u/a_u − θ₀)            (a_u > 0; a unit that opens, a_u ≤ 0, never closes)
//! approach   Δ   = r_b·(θ − θ₀)                   (the loaded approach of the solution)
//! the candidate set is complete when  c_u > Δ  for every unit outside it.
//! ```
//!
//! This is the rigid criterion: it credits an excluded unit with none of the elastic opening
//! that the loads elsewhere give it (the deflection of a loaded flank spreads to its neighbours
//! in the same sense, opening their gaps), so it can only include more than is needed, never
//! less. Extra candidates carry no force and do not change the solution (it is unique), so the
//! criterion is exact where it passes.
//!
//! The loop ([`solve_in_window`]): include the units with c_u < w, solve, and if an excluded
//! unit has c_u ≤ Δ, widen the window to w' = [`WINDOW_GROWTH`]·Δ (≥ 1.5·w, since then Δ ≥ c_u ≥
//! w) and solve again, until nothing outside can touch or nothing is outside. The window grows
//! geometrically, so the loop ends after at most log₁.₅(max c/w₀) widenings. The first window w₀
//! is a setting (a guess of about twice the loaded approach saves the second solve); the answer
//! does not depend on it.
//!
//! Sources: Vijayakar (1991), whose contact search keeps the surface points within a separation
//! tolerance of the unloaded contact; the rigid completeness criterion and the widening loop
//! above are this crate's, and the tests check them (a 1-D spring model here, the seed drive in
//! `fem/tests/face_gear_contact_window.rs`).

use crate::error::FemError;

/// The widened window is this multiple of the loaded approach that failed the check (1.5: the
/// new solve then includes every unit within half an approach beyond the one that could touch).
pub const WINDOW_GROWTH: f64 = 1.5;

/// What a position's candidate window was and how the solution passed its check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowCheck {
    /// θ₀ = min h/a over the candidates \[rad\], from which the clearances are measured.
    pub first_contact_rad: f64,
    /// The final window on the clearance \[m\] along the line of action: units with c_u < w were
    /// candidates.
    pub window_m: f64,
    /// The loaded approach Δ = r_b·(θ − θ₀) of the solution \[m\].
    pub loaded_approach_m: f64,
    /// The smallest clearance c_u of a unit left out \[m\] (∞ when every unit was a candidate);
    /// greater than `loaded_approach_m` by construction: nothing outside can touch.
    pub min_excluded_clearance_m: f64,
    /// Units that were candidates, and units in all.
    pub units_included: usize,
    /// Units considered (candidates or not).
    pub units_total: usize,
    /// Contact solves (1 when the first window held).
    pub solves: usize,
}

/// The clearance c_u = r_b·(h_u/a_u − θ₀) of a unit \[m\]; ∞ for a unit that opens (a ≤ 0) or
/// has no gap.
pub fn clearance_m(
    gap_m: f64,
    approach_m_per_rad: f64,
    theta0_rad: f64,
    base_radius_m: f64,
) -> f64 {
    if approach_m_per_rad > 0.0 && gap_m.is_finite() {
        base_radius_m * (gap_m / approach_m_per_rad - theta0_rad)
    } else {
        f64::INFINITY
    }
}

/// One solve of the window loop: the solution, its first contact θ₀ and its rotation θ \[rad\].
pub struct WindowSolve<T> {
    /// Whatever the caller keeps of the solve.
    pub solution: T,
    /// θ₀ = min h/a over the candidates \[rad\].
    pub theta0_rad: f64,
    /// The loaded rotation θ \[rad\].
    pub theta_rad: f64,
}

/// One unit of a position's flanks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowUnit {
    /// The unit's smallest unloaded gap h_u \[m\].
    pub gap_m: f64,
    /// Its closing rate a_u = −∂h_u/∂θ \[m/rad\].
    pub approach_m_per_rad: f64,
    /// Whether it can be a candidate (its teeth lie on both bodies' compliance grids); a unit
    /// that cannot must never be able to touch.
    pub eligible: bool,
}

/// Solves a position in the smallest window that the loaded approach allows (see the module
/// doc). `solve(included)` solves the contact with the units whose flags are set. The units'
/// clearances are taken from the θ₀ of each solve.
///
/// # Errors
/// [`FemError::InvalidSetting`] for a window that is not positive and finite;
/// [`FemError::InvalidContactProblem`] (at `position`) when a unit that is not eligible could
/// touch (the compliance grids do not cover every tooth that bears); the errors of `solve`.
pub fn solve_in_window<T>(
    units: &[WindowUnit],
    base_radius_m: f64,
    initial_window_m: f64,
    position: usize,
    mut solve: impl FnMut(&[bool]) -> Result<WindowSolve<T>, FemError>,
) -> Result<(T, WindowCheck), FemError> {
    if !(initial_window_m.is_finite() && initial_window_m > 0.0) {
        return Err(FemError::InvalidSetting {
            key: "initial_window_m",
            value: initial_window_m,
            valid: "finite and > 0",
        });
    }
    // The units' clearances before any solve, from their own first contact (the solve's θ₀ is
    // that of its candidate points, which lie at most a profile step off the units' minima).
    let theta0_units = units
        .iter()
        .filter(|u| u.eligible && u.approach_m_per_rad > 0.0 && u.gap_m.is_finite())
        .map(|u| u.gap_m / u.approach_m_per_rad)
        .fold(f64::INFINITY, f64::min);
    let mut theta0 = if theta0_units.is_finite() {
        theta0_units
    } else {
        0.0
    };
    let mut window = initial_window_m;
    let mut solves = 0;
    let clearance = |u: &WindowUnit, theta0: f64| {
        clearance_m(u.gap_m, u.approach_m_per_rad, theta0, base_radius_m)
    };
    loop {
        let included: Vec<bool> = units
            .iter()
            .map(|u| u.eligible && clearance(u, theta0) < window)
            .collect();
        let s = solve(&included)?;
        solves += 1;
        theta0 = s.theta0_rad;
        let approach = base_radius_m * (s.theta_rad - s.theta0_rad);
        let min_excluded = units
            .iter()
            .zip(&included)
            .filter(|(_, &inc)| !inc)
            .map(|(u, _)| clearance(u, theta0))
            .fold(f64::INFINITY, f64::min);
        if let Some(u) = units
            .iter()
            .find(|u| !u.eligible && clearance(u, theta0) <= approach)
        {
            return Err(FemError::InvalidContactProblem {
                position,
                reason: format!(
                    "a flank unit outside the compliance grids could touch: clearance {:.3e} m against the loaded approach {approach:.3e} m (mesh more teeth: raise [fem] fine_teeth, the teeth of both compliance grids, or face_sector_teeth for the sector body)",
                    clearance(u, theta0)
                ),
            });
        }
        if min_excluded > approach {
            let check = WindowCheck {
                first_contact_rad: theta0,
                window_m: window,
                loaded_approach_m: approach,
                min_excluded_clearance_m: min_excluded,
                units_included: included.iter().filter(|&&i| i).count(),
                units_total: units.len(),
                solves,
            };
            return Ok((s.solution, check));
        }
        // min_excluded ≤ Δ and every excluded unit had c ≥ w (up to the θ₀ update), so the new
        // window is at least 1.5·w, and includes the unit that could touch.
        window = (WINDOW_GROWTH * approach).max(WINDOW_GROWTH * window);
    }
}
