//! The values of list flags (`--float-mm 0,0.1`, `--torque-n-m 100, 200`, `--only 6,0`): clap
//! splits the flag at its commas and hands each piece here, so a space after a comma
//! (`--float-mm "0, 0.1"`, as people type lists) is accepted and a bad piece is named.

/// One number of a comma-separated list, spaces around it allowed.
///
/// # Errors
/// The piece is not a number (the message quotes it).
pub fn number(piece: &str) -> Result<f64, String> {
    let t = piece.trim();
    t.parse::<f64>()
        .map_err(|_| format!("`{t}` is not a number (a comma-separated list, e.g. 0,0.05,0.1)"))
}

/// One count or index of a comma-separated list, spaces around it allowed.
///
/// # Errors
/// The piece is not a non-negative integer (the message quotes it).
pub fn index(piece: &str) -> Result<usize, String> {
    let t = piece.trim();
    t.parse::<usize>().map_err(|_| {
        format!("`{t}` is not a non-negative integer (a comma-separated list, e.g. 6,0,2)")
    })
}
