//! The contact problem of two elastic bodies by influence coefficients (Conry & Seireg 1971;
//! Vijayakar 1991).
//!
//! | item | what it is |
//! |---|---|
//! | [`ContactProblem`] | C (summed normal compliance), h (initial gaps), a (approach per unit δ), load L |
//! | [`solve_contact`] | the exact active-set solution, with its residuals as proof |
//! | [`active_factor`] | the Cholesky factor of the active block, updated as points join and leave |
//! | [`ContactSolution`], [`ContactResiduals`] | forces, approach, gaps after deformation, residuals |
//! | [`half_space`] | analytic near-field influence coefficients (plane-strain strips, Love rectangles, Boussinesq) |
//! | [`HertzLineContact`] | the Hertz reference for two cylinders |
//! | [`FlankCompliance`] | a spur body's compliance on a coarse flank grid, interpolated with the near-field correction ([`flank_fe`] computes it) |
//! | [`FaceFlankCompliance`] | the face gear's compliance at its flank facets, the face-gear cycle's grid ([`face_flank_fe`] computes it) |
//! | [`candidate_compliance`] | the compliance of a position's candidates from both bodies' grids, with the near field |
//! | [`candidate_window`] | which flank units are candidates: the window sized from the loaded approach, checked after the solve |
//!
//! Conventions: forces in N along the contact normal, positive in compression; gaps in m,
//! positive open; the approach δ moves the bodies together (δ > 0 closes every gap with a > 0).

pub mod active_factor;
mod active_set;
mod candidate_compliance;
pub mod candidate_window;
pub mod cylinders;
pub mod face_flank;
pub mod face_flank_fe;
mod flank;
pub mod flank_fe;
pub mod half_space;
mod hertz;
mod problem;

pub use active_set::{solve_contact, ContactSettings};
pub use candidate_compliance::{candidate_compliance, BodyGridCompliance, CandidateOnGrids};
pub use face_flank::FaceFlankCompliance;
pub(crate) use flank::linear_weights;
pub use flank::FlankCompliance;
pub use hertz::HertzLineContact;
pub use problem::{ContactProblem, ContactResiduals, ContactSolution};
