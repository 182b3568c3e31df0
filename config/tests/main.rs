//! The integration tests of `config`, built as one test binary with each file a module: one
//! compile and link step instead of one per file, so that the README's test command builds
//! quickly after its first command. Run one file's tests with
//! `cargo test --release --workspace --test config_tests <file>::`.

mod config_file;
mod defaults;
mod edit;
mod parse_messages;
mod schema;
