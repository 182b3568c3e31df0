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

#[cfg(test)]
mod tests {
    use super::*;

    fn seed() -> ConfigFile {
        ConfigFile::from_text(
            include_str!("../../examples/seed-helicopter.toml"),
            std::path::Path::new("seed.toml"),
        )
        .expect("the bundled example")
    }

    #[test]
    fn a_copy_keeps_the_comments_and_the_order_of_the_file() {
        let c = seed();
        let copy = c
            .with_number("misalignment", "float_offset_m", 4.21e-5)
            .expect("copy");
        assert_eq!(
            copy,
            c.text()
                .replace("float_offset_m = 1.0e-4\n", "float_offset_m = 4.21e-5\n")
        );
        // The copy is itself a valid config with the new value.
        let back = ConfigFile::from_text(&copy, std::path::Path::new("copy.toml")).expect("valid");
        let geometry::Design::FaceGear(d) = back.design() else {
            panic!("a face-gear design")
        };
        assert_eq!(d.misalignment.float_offset_m, 4.21e-5);
    }

    #[test]
    fn a_missing_key_and_section_are_added_at_the_end() {
        let text = "# the design\n[misalignment]\n# the float\nfloat_offset_m = 1e-4 # toward the lower face gear\n";
        let copy =
            set_number(text, "c.toml", "misalignment", "float_offset_m", 2.5e-5).expect("copy");
        assert_eq!(copy, text.replace("1e-4 ", "2.5e-5 "));
        let added = set_number(text, "c.toml", "torque_split", "max_float_m", 3e-4).expect("copy");
        assert!(added.starts_with(text) && added.contains("[torque_split]\nmax_float_m = 3e-4"));
    }
}
