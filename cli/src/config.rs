//! Reading the keys of a config file that no library section owns (`[operating]`, `[fem]`,
//! `[torque_split]`, `[run]`), with the file, the section and the key named in every error; and
//! the typed view of `[modification]` (owned by `geometry`, which validates it with the design)
//! for the commands that must know whether the flanks are modified.

use anyhow::{anyhow, bail, Context, Result};
use std::path::{Path, PathBuf};

/// A parsed TOML config file.
#[derive(Debug, Clone)]
pub struct ConfigFile {
    /// Where it was read from.
    pub path: PathBuf,
    value: toml::Value,
    text: String,
}

impl ConfigFile {
    /// Reads and parses the file.
    ///
    /// # Errors
    /// The file cannot be read or is not TOML.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::io::read_text(path)?;
        // A UTF-8 byte-order mark (editors on Windows) is not part of the TOML.
        let text = text
            .strip_prefix('\u{feff}')
            .map(str::to_string)
            .unwrap_or(text);
        let value: toml::Value =
            toml::from_str(&text).with_context(|| format!("parsing {} as TOML", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            value,
            text,
        })
    }

    /// The file's text (for the library sections that parse it themselves).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// `[modification]` as `geometry` reads it (`[modification.pinion]`, `[modification.shaper]`,
    /// unknown keys refused), or `None` when the file has none. Its values are validated with
    /// the design ([`geometry::Design::from_file`]); a command that cannot use modified flanks
    /// asks this and refuses the file rather than ignore the section.
    ///
    /// # Errors
    /// The section is not a table of the known subsections and keys.
    pub fn modification(&self) -> Result<Option<geometry::modification::ModificationSection>> {
        match self.value.get("modification") {
            None => Ok(None),
            Some(v) => v
                .clone()
                .try_into()
                .map(Some)
                .with_context(|| format!("{}: [modification]", self.path.display())),
        }
    }

    /// Whether the file modifies any flank (a non-zero amount in `[modification]`).
    ///
    /// # Errors
    /// As [`ConfigFile::modification`].
    pub fn has_modification(&self) -> Result<bool> {
        let Some(m) = self.modification()? else {
            return Ok(false);
        };
        let nonzero = |c: &geometry::ModificationConfig| {
            c.tip_relief_m != 0.0
                || c.root_relief_m != 0.0
                || c.crowning_m != 0.0
                || c.lead_slope_m != 0.0
        };
        Ok(m.pinion.as_ref().is_some_and(nonzero) || m.shaper.as_ref().is_some_and(nonzero))
    }

    /// `[section] key` as a whole number ≥ `min`, or `None` when absent.
    ///
    /// # Errors
    /// The key is present but not an integer ≥ `min`.
    pub fn count(&self, section: &str, key: &str, min: usize) -> Result<Option<usize>> {
        match self.value.get(section).and_then(|s| s.get(key)) {
            None => Ok(None),
            Some(v) => v
                .as_integer()
                .and_then(|i| usize::try_from(i).ok())
                .filter(|&n| n >= min)
                .map(Some)
                .ok_or_else(|| {
                    anyhow!(
                        "{}: [{section}] {key} = {v} must be a whole number >= {min}",
                        self.path.display()
                    )
                }),
        }
    }

    /// `[section] key` as a finite number (integers accepted), or `None` when absent.
    ///
    /// # Errors
    /// The key is present but not a finite number.
    pub fn number(&self, section: &str, key: &str) -> Result<Option<f64>> {
        match self.value.get(section).and_then(|s| s.get(key)) {
            None => Ok(None),
            Some(v) => v
                .as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| {
                    anyhow!(
                        "{}: [{section}] {key} = {v} is not a finite number",
                        self.path.display()
                    )
                }),
        }
    }

    /// `[section] key` as a number > 0, required.
    ///
    /// # Errors
    /// Missing, not a number, or not positive.
    pub fn positive(&self, section: &str, key: &str) -> Result<f64> {
        let v = self.number(section, key)?.ok_or_else(|| {
            anyhow!(
                "{}: [{section}] {key} is missing (a positive number is required)",
                self.path.display()
            )
        })?;
        if v <= 0.0 {
            bail!(
                "{}: [{section}] {key} = {v} must be > 0",
                self.path.display()
            );
        }
        Ok(v)
    }

    /// `[section] key` as a number > 0, or `default` when absent.
    ///
    /// # Errors
    /// Present but not a positive number.
    pub fn positive_or(&self, section: &str, key: &str, default: f64) -> Result<f64> {
        match self.number(section, key)? {
            None => Ok(default),
            Some(v) if v > 0.0 => Ok(v),
            Some(v) => bail!(
                "{}: [{section}] {key} = {v} must be > 0",
                self.path.display()
            ),
        }
    }

    /// The text of the file with `[section] key` set to `value` (the key, and the section, are
    /// added when absent). Everything else of the user's file stays as it was: comments, key
    /// order, formatting (`toml_edit`).
    ///
    /// # Errors
    /// The section exists but is not a table.
    pub fn with_number(&self, section: &str, key: &str, value: f64) -> Result<String> {
        let mut doc: toml_edit::DocumentMut = self
            .text
            .parse()
            .with_context(|| format!("parsing {} as TOML", self.path.display()))?;
        let sec = doc
            .entry(section)
            .or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
        let table = sec
            .as_table_like_mut()
            .ok_or_else(|| anyhow!("{}: [{section}] is not a table", self.path.display()))?;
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
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(text: &str) -> ConfigFile {
        ConfigFile {
            path: PathBuf::from("c.toml"),
            value: toml::from_str(text).expect("toml"),
            text: text.to_string(),
        }
    }

    #[test]
    fn counts_are_whole_numbers_at_least_the_minimum() {
        let c = config(
            "[fem]
positions = 20
bad = 1
real = 2.5
",
        );
        assert_eq!(c.count("fem", "positions", 2).expect("valid"), Some(20));
        assert_eq!(c.count("fem", "absent", 2).expect("absent"), None);
        let e = c.count("fem", "bad", 2).expect_err("below min").to_string();
        assert!(
            e.contains("c.toml") && e.contains("[fem] bad") && e.contains(">= 2"),
            "{e}"
        );
        assert!(c.count("fem", "real", 2).is_err());
    }

    #[test]
    fn errors_name_the_file_section_and_key() {
        let c = config("[a]\nx = 2\ny = -1.0\nz = \"s\"\n");
        assert_eq!(c.number("a", "x").expect("int as number"), Some(2.0));
        assert_eq!(c.number("a", "w").expect("absent"), None);
        let e = c.positive("a", "y").expect_err("negative").to_string();
        assert!(e.contains("c.toml") && e.contains("[a] y"), "{e}");
        let e = c.number("a", "z").expect_err("string").to_string();
        assert!(e.contains("[a] z"), "{e}");
        let e = c.positive("b", "q").expect_err("missing").to_string();
        assert!(e.contains("missing"), "{e}");
    }

    #[test]
    fn a_copy_keeps_the_comments_and_the_order_of_the_file() {
        let text = "# the design\n[pinion]\nteeth = 25 # N1\n\n[misalignment]\n# the float\nfloat_offset_m = 1e-4 # toward the lower face gear\noffset_m = 0.0\n";
        let c = config(text);
        let copy = c
            .with_number("misalignment", "float_offset_m", 4.21e-5)
            .expect("copy");
        assert_eq!(
            copy,
            text.replace("float_offset_m = 1e-4 ", "float_offset_m = 4.21e-5 ")
        );
        let added = c
            .with_number("torque_split", "max_float_m", 3e-4)
            .expect("copy");
        assert!(added.starts_with(text) && added.contains("[torque_split]\nmax_float_m = 3e-4"));
    }

    #[test]
    fn the_modification_section_is_read_typed_and_unknown_keys_are_refused() {
        let c = config(
            "[modification.pinion]\ntip_relief_m = 1e-5\ntip_relief_start_diameter_m = 0.0628\n",
        );
        let m = c.modification().expect("valid").expect("present");
        assert_eq!(m.pinion.expect("pinion").tip_relief_m, 1e-5);
        assert!(c.has_modification().expect("valid"));
        assert!(!config("[fem]\npositions = 2\n")
            .has_modification()
            .expect("valid"));
        let e = config("[modification.pinion]\ntip_releif_m = 1e-5\n")
            .modification()
            .expect_err("typo");
        let e = format!("{e:#}");
        assert!(e.contains("c.toml") && e.contains("tip_releif_m"), "{e}");
        let e = format!(
            "{:#}",
            config("[modification.gear]\ncrowning_m = 1e-6\n")
                .modification()
                .expect_err("no such member")
        );
        assert!(e.contains("gear"), "{e}");
    }

    #[test]
    fn a_key_can_be_set_in_a_copy() {
        let c = config("[misalignment]\nfloat_offset_m = 0.0001\n");
        let text = c
            .with_number("misalignment", "float_offset_m", 2.5e-5)
            .expect("copy");
        let back: toml::Value = toml::from_str(&text).expect("toml");
        assert_eq!(
            back["misalignment"]["float_offset_m"].as_float(),
            Some(2.5e-5)
        );
    }
}
