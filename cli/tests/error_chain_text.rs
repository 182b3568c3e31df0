//! Tests of `cli::error_chain`, the error line the binary prints.

use anyhow::Context;
use cli::error_chain;

/// An error that quotes its source in its message, as the libraries' errors do.
#[derive(Debug)]
struct Quoting(std::io::Error);

impl std::fmt::Display for Quoting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "outer: {}", self.0)
    }
}

impl std::error::Error for Quoting {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.0)
    }
}

#[test]
fn a_cause_the_message_already_quotes_is_said_once() {
    let io = std::io::Error::other("disk full");
    let err: anyhow::Result<()> = Err(Quoting(io)).context("writing k.csv");
    let err = err.expect_err("an error");
    assert_eq!(error_chain(&err), "writing k.csv: outer: disk full");
    // A cause that is not quoted is kept.
    let plain: anyhow::Result<()> = Err(anyhow::anyhow!("root cause")).context("ctx");
    assert_eq!(
        error_chain(&plain.expect_err("an error")),
        "ctx: root cause"
    );
}

#[test]
fn a_path_the_context_names_is_not_repeated_by_its_cause() {
    let inner: anyhow::Result<()> = Err(anyhow::anyhow!("k.csv: line 2: `abc` is not a number"));
    let err = inner
        .context("reading the stiffness table k.csv")
        .expect_err("an error");
    assert_eq!(
        error_chain(&err),
        "reading the stiffness table k.csv: line 2: `abc` is not a number"
    );
    // The case: the design's path said once.
    let toml: anyhow::Result<()> = Err(anyhow::anyhow!("d.toml: TOML parse error at line 2"));
    let err = toml
        .context("loading the design d.toml")
        .expect_err("an error");
    assert_eq!(
        error_chain(&err),
        "loading the design d.toml: TOML parse error at line 2"
    );
    // Another file of a similar name is not taken for the one named.
    let other: anyhow::Result<()> = Err(anyhow::anyhow!("k.csv: missing column"));
    let err = other
        .context("reading old-k.csv.bak")
        .expect_err("an error");
    assert_eq!(
        error_chain(&err),
        "reading old-k.csv.bak: k.csv: missing column"
    );
}
