//! Jobs: what a command of `facegear` computes, as a library function from a typed request to
//! results in memory, so that the CLI only parses flags, calls the job, writes files and draws
//! plots, and the end-to-end tests call the same job.
//!
//! | job | what it is |
//! |---|---|
//! | [`stiffness::run_stiffness`] | the stiffness tables of a design over floats × torques, FE or analytic |
//! | [`lte_summary::lte_summary_row`] | a torque's loaded TE with its peak-to-peak refined between the positions |
//! | [`float_study::float_study`] | the stiffness job's cases at several floats summarized, one row per case (`float_summary.csv`) |

pub mod float_study;
pub mod lte_summary;
pub mod stiffness;
