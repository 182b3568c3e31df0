//! The integration tests of `geometry`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test geometry_tests <file>::`.

mod design_reader_fuzz;
mod errors;
mod export;
mod face_gear;
mod gap_against_parry;
mod modification;
mod spur_profile;
mod tca;
