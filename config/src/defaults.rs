//! `facegear config --defaults`: every section and key with its default, as a config file.
//!
//! The defaults are not written here: each key's default is what its owner's struct fills in
//! when the key is left out (read back through [`super::schema::SectionSchema::normalize`]).
//! A key without a default is shown with the bundled seed example's value and marked
//! required; an optional key without a default (`Option`) is shown commented out. The text is
//! itself a valid config (the seed face-gear design), which a test checks.

use std::fmt::Write as _;

use anyhow::anyhow;

use crate::Result;

use super::schema::{sections, SectionSchema};

const SEED: &str = include_str!("../../examples/seed-helicopter.toml");

/// The full commented default config.
///
/// # Errors
/// The bundled example is not valid TOML or a section struct cannot be written back (broken
/// invariants of the repository).
pub fn defaults_toml() -> Result<String> {
    let seed: toml::Table = toml::from_str(SEED).map_err(|e| anyhow!("the seed example: {e}"))?;
    let mut out = String::from(
        "# facegear config: every section and key, with its default.\n\
         # `default`: the value used when the key is left out. `required`: no default; the value\n\
         # shown is the bundled seed example's (examples/seed-helicopter.toml). A commented-out key\n\
         # has no default (see its note). SI units, the unit in the key's name. This file is a\n\
         # valid config of the seed face-gear design.\n",
    );
    for sec in sections() {
        if sec.name == "gear" {
            out.push_str(
                "\n# [gear] (read by geometry): the spur gear of a spur pair ([pair] kind = \"spur\"),\n\
                 # with the keys of [pinion]; a face-gear drive has [shaper] and [face_gear] instead.\n",
            );
            continue;
        }
        let example = seed.get(sec.name).cloned();
        if sec.subsections.is_empty() {
            write_section(&mut out, &sec, sec.name, example.as_ref())?;
        } else {
            for sub in &sec.subsections {
                let ex = example.as_ref().and_then(|e| e.get(sub.name)).cloned();
                write_section(
                    &mut out,
                    sub,
                    &format!("{}.{}", sec.name, sub.name),
                    ex.as_ref(),
                )?;
            }
        }
    }
    Ok(out)
}

fn write_section(
    out: &mut String,
    sec: &SectionSchema,
    path: &str,
    example: Option<&toml::Value>,
) -> Result<()> {
    let example = example
        .and_then(toml::Value::as_table)
        .cloned()
        .unwrap_or_default();
    let _ = writeln!(out, "\n# {} (read by {})\n[{path}]", sec.about, sec.owner);
    for key in &sec.keys {
        let mut reduced = example.clone();
        reduced.remove(*key);
        let seed_value = example.get(*key);
        match (sec.normalize)(&toml::Value::Table(reduced)) {
            Err(_) => {
                let v = seed_value.ok_or_else(|| {
                    anyhow!("[{path}] {key} is required but the seed example has none")
                })?;
                let _ = writeln!(out, "{key} = {v}  # required");
            }
            Ok(filled) => match filled.get(*key) {
                Some(d) => {
                    let _ = writeln!(out, "{key} = {d}  # default");
                }
                None => match seed_value {
                    Some(v) => {
                        let _ = writeln!(
                            out,
                            "# {key} = {v}  # no default: required only where it is used"
                        );
                    }
                    None => {
                        let _ = writeln!(out, "# {key} =  # no default: optional");
                    }
                },
            },
        }
    }
    Ok(())
}
