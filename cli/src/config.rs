//! Reading the keys of a config file that no library section owns (`[operating]`, `[fem]`,
//! `[torque_split]`, `[run]`), with the file, the section and the key named in every error.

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

    /// The text of the file with `[section] key` set to `value` (the key is added when absent).
    ///
    /// # Errors
    /// The section exists but is not a table.
    pub fn with_number(&self, section: &str, key: &str, value: f64) -> Result<String> {
        let mut v = self.value.clone();
        let table = v
            .as_table_mut()
            .ok_or_else(|| anyhow!("{}: not a TOML table", self.path.display()))?;
        let sec = table
            .entry(section.to_string())
            .or_insert_with(|| toml::Value::Table(toml::map::Map::new()));
        let sec = sec
            .as_table_mut()
            .ok_or_else(|| anyhow!("{}: [{section}] is not a table", self.path.display()))?;
        sec.insert(key.to_string(), toml::Value::Float(value));
        toml::to_string(&v).with_context(|| format!("writing a copy of {}", self.path.display()))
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
