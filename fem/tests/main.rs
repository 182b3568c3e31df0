//! The integration tests of `fem`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test fem_tests <file>::`.

mod analytic_face_gear_contact;
mod calculix;
mod calculix_contact;
mod calculix_face_gear;
mod face_gear_contact_window;
mod face_gear_fine_teeth_load;
mod face_gear_lumping;
mod face_gear_modified;
mod face_gear_whole_body;
mod loaded_flank_misaligned;
mod loaded_te_over_load;
mod lte_summary_refined;
mod manufacturing_errors;
mod modified_gaps;
mod position_fields;
mod rack_tooth_root_stress;
mod relief_map;
mod root_stress;
mod spur_contact_convergence;
mod stiffness_job_refusals;
mod thin_ring;
