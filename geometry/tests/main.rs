//! The integration tests of `geometry`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test geometry_tests <file>::`.

mod atomic_write;
mod design_reader_fuzz;
mod errors;
mod errors_config;
mod export;
mod face_gear;
mod flank;
mod gap_against_parry;
mod involute;
mod minimum;
mod modification;
mod modification_config;
mod spur_profile;
mod tca;
