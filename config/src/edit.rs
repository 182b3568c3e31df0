//! `--write-config`: a copy of the user's file with one key set, everything else kept
//! (comments, key order, formatting) by editing the text with `toml_edit`.

use crate::Result;
use anyhow::{anyhow, Context};

use super::ConfigFile;

impl ConfigFile {
    /// The text of the file with `[section] key` set to `value`, as [`set_number`].
    ///
    /// # Errors
    /// As [`set_number`].
    pub fn with_number(&self, section: &str, key: &str, value: f64) -> Result<String> {
        set_number(
            self.text(),
            &self.path.display().to_string(),
            section,
            key,
            value,
        )
    }
}

/// The text of the file with `[section] key` set to `value` (the key, and the section, are
/// added when absent). Everything else of the user's file stays as it was: comments, key
/// order, formatting (`toml_edit`).
///
/// # Errors
/// The text is not TOML, or the section exists but is not a table.
pub fn set_number(text: &str, file: &str, section: &str, key: &str, value: f64) -> Result<String> {
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .with_context(|| format!("parsing {file} as TOML"))?;
    let sec = doc
        .entry(section)
        .or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
    let table = sec
        .as_table_like_mut()
        .ok_or_else(|| anyhow!("{file}: [{section}] is not a table"))?;
    // Shortest round-trip text in exponent form (4.21e-5, as a user writes it), a valid
    // TOML float.
    let new_value: toml_edit::Value = format!("{value:e}")
        .parse()
        .with_context(|| format!("writing [{section}] {key} = {value:e}"))?;
    match table.get_mut(key).and_then(|item| item.as_value_mut()) {
        // Keep the comment that trails the old value.
        Some(old) => {
            let decor = old.decor().clone();
            *old = new_value;
            *old.decor_mut() = decor;
        }
        None => {
            table.insert(key, toml_edit::Item::Value(new_value));
        }
    }
    Ok(doc.to_string())
}
