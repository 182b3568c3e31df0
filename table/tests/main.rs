//! The integration tests of `table`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test table_tests <file>::`.

mod legacy_format;
mod stiffness_table;
