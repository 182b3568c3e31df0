//! The shape of a config file: every section, who owns it and its keys, read from the owners'
//! serde structs, and the check that refuses an unknown section or key with the nearest valid
//! name ("unknown key `position` in [fem]; did you mean `positions`?").
//!
//! The key lists are not typed here: [`field_names`] asks each section's `Deserialize` impl
//! for the fields it knows (serde hands them to `deserialize_struct`), so a key added to a
//! section struct is known at once. `[fem]` reads `positions` beside the mesh keys and is not a
//! plain serde struct; its owner lists its keys ([`fem::params::FemSection::keys`]) and checks
//! them against a serialized default.

use crate::Result;
use serde::de::{self, DeserializeOwned, Visitor};
use serde::Serialize;

/// One section of the file.
#[derive(Debug, Clone)]
pub struct SectionSchema {
    /// The section's name, `[name]`.
    pub name: &'static str,
    /// The crate whose struct reads it.
    pub owner: &'static str,
    /// What it holds, in a few words (the heading of `config --defaults`).
    pub about: &'static str,
    /// Its keys (empty for a section of subsections).
    pub keys: Vec<&'static str>,
    /// Keys of earlier versions refused with a reason (what replaces them).
    pub retired: &'static [(&'static str, &'static str)],
    /// Its subsections, `[name.sub]`.
    pub subsections: Vec<SectionSchema>,
    /// Reads the section into its owner's struct and writes it back: the typed error (a wrong
    /// type, a missing key) of this section alone, so the message can name it, or the section
    /// with every default filled in.
    pub normalize: fn(&toml::Value) -> Result<toml::Value, String>,
    /// The same reading from the file's text, where the error carries the line, the column and
    /// the key as the user wrote them (`None` if it reads there).
    pub located: fn(&str, &'static str) -> Option<String>,
}

/// `[name]` of the document `text` read as `T`, the other sections skipped: serde's error
/// here carries toml's span (line, column, the offending line).
fn located<T: DeserializeOwned>(text: &str, name: &'static str) -> Option<String> {
    struct Only<T>(&'static str, std::marker::PhantomData<T>);
    impl<'de, T: DeserializeOwned> Visitor<'de> for Only<T> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a table with [{}]", self.0)
        }
        fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
            while let Some(k) = map.next_key::<String>()? {
                if k == self.0 {
                    map.next_value::<T>()?;
                } else {
                    map.next_value::<de::IgnoredAny>()?;
                }
            }
            Ok(())
        }
    }
    let d = toml::Deserializer::parse(text).ok()?;
    de::Deserializer::deserialize_map(d, Only::<T>(name, std::marker::PhantomData))
        .err()
        .map(|e| e.to_string())
}

fn normalize<T: DeserializeOwned + Serialize>(v: &toml::Value) -> Result<toml::Value, String> {
    let typed: T = v.clone().try_into().map_err(|e| e.to_string())?;
    toml::Value::try_from(typed).map_err(|e| e.to_string())
}

impl SectionSchema {
    fn of<T: DeserializeOwned + Serialize>(
        name: &'static str,
        owner: &'static str,
        about: &'static str,
    ) -> Self {
        Self {
            name,
            owner,
            about,
            keys: field_names::<T>().to_vec(),
            retired: &[],
            subsections: Vec::new(),
            normalize: normalize::<T>,
            located: located::<T>,
        }
    }
}

/// Every section a facegear config may hold, with its owner and keys.
pub fn sections() -> Vec<SectionSchema> {
    use geometry::params::{FaceGearConfig, PairConfig, ShaperConfig, SpurGearConfig, ToothConfig};
    let g = "geometry";
    vec![
        SectionSchema::of::<PairConfig>("pair", g, "the kind of pair: \"face_gear\" or \"spur\""),
        SectionSchema::of::<ToothConfig>(
            "tooth",
            g,
            "what every member shares: module, pressure angle, shaft angle",
        ),
        SectionSchema::of::<SpurGearConfig>("pinion", g, "the spur pinion, cut by a rack"),
        SectionSchema::of::<SpurGearConfig>("gear", g, "the spur gear of a spur pair"),
        SectionSchema::of::<ShaperConfig>("shaper", g, "the shaper that generates the face gear"),
        SectionSchema::of::<FaceGearConfig>(
            "face_gear",
            g,
            "the face gear: teeth, toothed annulus, tooth depth",
        ),
        SectionSchema::of::<geometry::Misalignment>(
            "misalignment",
            g,
            "the pinion off its ideal position: float, offset, shaft-angle error, axial shift",
        ),
        SectionSchema::of::<geometry::Material>("material", g, "the steel of both members"),
        SectionSchema {
            subsections: vec![
                SectionSchema::of::<geometry::ModificationConfig>(
                    "pinion",
                    g,
                    "the pinion flank's relief, crowning and lead slope",
                ),
                SectionSchema::of::<geometry::ModificationConfig>(
                    "shaper",
                    g,
                    "the shaper flank's modification, carried into the face gear",
                ),
            ],
            ..SectionSchema::of::<geometry::modification::ModificationSection>(
                "modification",
                g,
                "tooth modifications",
            )
        },
        SectionSchema::of::<geometry::ErrorsConfig>(
            "errors",
            g,
            "manufacturing errors: single pitch deviations (a list, or an ISO 1328-1:2013 class) and runout of either member",
        ),
        SectionSchema::of::<dynamics::OperatingSection>(
            "operating",
            "dynamics",
            "the operating point: pinion speed and torque",
        ),
        SectionSchema {
            retired: dynamics::DynamicsSection::RETIRED_KEYS,
            ..SectionSchema::of::<dynamics::DynamicsSection>(
                "dynamics",
                "dynamics",
                "the lumped parameters of the 6-DOF model (docs/dynamics-model.md)",
            )
        },
        SectionSchema {
            keys: fem::params::FemSection::keys(),
            ..SectionSchema::of::<fem::params::FemSection>(
                "fem",
                "fem",
                "the mesh cycle's positions and the FE mesh",
            )
        },
        SectionSchema::of::<fem::mesh::blank::FaceGearBlank>(
            "face_gear_blank",
            "fem",
            "the whole face-gear body's ring, web and hub, and where it is held (m)",
        ),
        SectionSchema::of::<fem::params::TorqueSplitSection>(
            "torque_split",
            "fem",
            "the concentric torque split of float-equilibrium",
        ),
        SectionSchema::of::<super::RunSection>("run", "cli", "the sweeps of facegear run"),
    ]
}

/// The nearest of `candidates` to `word`, if near enough to be a misspelling: at most a third
/// of the longer name's letters edited (Damerau–Levenshtein, at least one edit allowed), or
/// one name a prefix of the other (`max_float` for `max_float_m`).
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|(d, c)| {
            let longest = word.chars().count().max(c.chars().count());
            *d <= (longest / 3).max(1)
                || (word.len() >= 3 && (c.starts_with(word) || word.starts_with(c)))
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The refusal of `key` (a section, or `section.key`) with its message.
fn refused(key: &str, message: String) -> crate::ConfigError {
    crate::SchemaError {
        key: key.to_string(),
        message,
    }
    .into()
}

fn did_you_mean(found: Option<&str>, open: &str, close: &str) -> String {
    match found {
        Some(s) => format!("; did you mean {open}{s}{close}?"),
        None => String::new(),
    }
}

/// Checks the sections and keys of a parsed file against [`sections`]: an unknown section, an
/// unknown or retired key, or a section that is not a table is an error naming `file`.
///
/// # Errors
/// The first such problem, with the nearest valid name when there is one.
pub fn check(root: &toml::Table, text: &str, file: &str) -> Result<()> {
    let schema = sections();
    for (name, value) in root {
        let Some(sec) = schema.iter().find(|s| s.name == name) else {
            if !value.is_table() {
                // A key written above every section header.
                let owner = schema.iter().find(|s| s.keys.contains(&name.as_str()));
                let hint = match owner {
                    Some(s) => format!("; it belongs in a section: [{}] {name}", s.name),
                    None => String::new(),
                };
                return Err(refused(
                    name,
                    format!("{file}: key `{name}` outside every section{hint}"),
                ));
            }
            let hint = did_you_mean(nearest(name, schema.iter().map(|s| s.name)), "[", "]");
            let all: Vec<String> = schema.iter().map(|s| format!("[{}]", s.name)).collect();
            return Err(refused(
                name,
                format!(
                    "{file}: unknown section [{name}]{hint} (the sections are {})",
                    all.join(", ")
                ),
            ));
        };
        check_section(sec, value, name, file)?;
        if let Err(e) = (sec.normalize)(value) {
            // The typed error of this section: a missing key in the reader's words, any other
            // from the text, where it carries the line, the column and the key.
            let msg = if e.trim().starts_with("missing field") {
                e
            } else {
                (sec.located)(text, sec.name).unwrap_or(e)
            };
            let key = match crate::error::key_in_parse_message(&msg) {
                Some(field) => format!("{name}.{field}"),
                None => name.clone(),
            };
            return Err(refused(
                &key,
                format!("{file}: [{name}] {}", super::key_message(&msg)),
            ));
        }
    }
    Ok(())
}

fn check_section(sec: &SectionSchema, value: &toml::Value, path: &str, file: &str) -> Result<()> {
    let Some(table) = value.as_table() else {
        return Err(refused(
            path,
            format!("{file}: [{path}] must be a table of keys (a section), found `{value}`"),
        ));
    };
    for (key, v) in table {
        if let Some(sub) = sec.subsections.iter().find(|s| s.name == key) {
            check_section(sub, v, &format!("{path}.{key}"), file)?;
            continue;
        }
        if sec.keys.contains(&key.as_str()) {
            continue;
        }
        if let Some((_, why)) = sec.retired.iter().find(|(k, _)| k == key) {
            return Err(refused(
                &format!("{path}.{key}"),
                format!("{file}: [{path}] {key} is no longer read: {why}"),
            ));
        }
        let names = sec
            .keys
            .iter()
            .copied()
            .chain(sec.subsections.iter().map(|s| s.name));
        let hint = did_you_mean(nearest(key, names), "`", "`");
        let valid: Vec<&str> = sec
            .keys
            .iter()
            .copied()
            .chain(sec.subsections.iter().map(|s| s.name))
            .collect();
        return Err(refused(
            &format!("{path}.{key}"),
            format!(
                "{file}: unknown key `{key}` in [{path}]{hint} (the keys of [{path}], read by {}, are {})",
                sec.owner,
                valid.join(", ")
            ),
        ));
    }
    Ok(())
}

/// The field names a serde struct knows, asked of its `Deserialize` impl: serde's derive passes
/// them to `deserialize_struct`, where this probe records them and stops. A type that is not a
/// struct gives none.
pub fn field_names<T: DeserializeOwned>() -> &'static [&'static str] {
    let mut fields = None;
    let _ = T::deserialize(Probe(&mut fields));
    fields.unwrap_or(&[])
}

struct Probe<'a>(&'a mut Option<&'static [&'static str]>);

impl<'de> de::Deserializer<'de> for Probe<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, Self::Error> {
        *self.0 = Some(fields);
        Err(de::Error::custom("probed"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}
