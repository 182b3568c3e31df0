//! The error of the config crate: an invalid or unreadable config file, its message chain
//! naming the file, the section, the key, the value and what is valid (`seed.toml: unknown key
//! `position` in [fem]; did you mean `positions`? …`), and the key it is about where one is
//! known ([`ConfigError::key`]: `fem.position`, `pinion.teeth`, `dynamics.pinion_mass_kg`), for
//! a caller that points at it (the Python binding's `DesignError.key`).
//!
//! The chain's links are the owners' typed errors ([`geometry::GeometryError`],
//! [`dynamics::DynamicsError`], [`fem::error::FemError`]) and this crate's [`SchemaError`] (an
//! unknown section or key, a retired key, a value of the wrong type), each with the context
//! the reader added: [`std::error::Error::source`] walks it.

use std::fmt;

/// A refused section or key of a config file ([`crate::schema::check`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchemaError {
    /// The key (`section.key`, `section.sub.key`) or the section it is about.
    pub key: String,
    /// What is wrong, naming the file.
    pub message: String,
}

impl fmt::Display for SchemaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SchemaError {}

/// An invalid or unreadable config file.
pub struct ConfigError(anyhow::Error);

impl ConfigError {
    /// The key the error is about, where the chain names one: a refused section or key, a
    /// design value out of range, a missing or out-of-range `[operating]`/`[dynamics]`/`[fem]`
    /// value.
    pub fn key(&self) -> Option<String> {
        self.0.chain().find_map(|e| {
            if let Some(s) = e.downcast_ref::<SchemaError>() {
                return Some(s.key.clone());
            }
            if let Some(g) = e.downcast_ref::<geometry::GeometryError>() {
                return geometry_key(g);
            }
            if let Some(d) = e.downcast_ref::<dynamics::DynamicsError>() {
                return dynamics_key(d);
            }
            match e.downcast_ref::<fem::error::FemError>() {
                Some(fem::error::FemError::InvalidSetting { key, .. }) => Some((*key).to_string()),
                _ => None,
            }
        })
    }
}

impl From<SchemaError> for ConfigError {
    fn from(e: SchemaError) -> Self {
        Self(anyhow::Error::new(e))
    }
}

impl From<dynamics::DynamicsError> for ConfigError {
    fn from(e: dynamics::DynamicsError) -> Self {
        Self(anyhow::Error::new(e))
    }
}

impl From<anyhow::Error> for ConfigError {
    fn from(e: anyhow::Error) -> Self {
        Self(e)
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl fmt::Debug for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self.0, f)
    }
}

impl std::error::Error for ConfigError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// An error and its sources in one line, `a: b: c`, as the `facegear` CLI prints it: a source
/// whose text the line already holds is left out, and a source that starts with a word the
/// line already names (a path: `seed.toml: …` under a context that names seed.toml) loses that
/// head.
pub fn chain_message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut msg = e.to_string();
    let mut src = e.source();
    while let Some(cause) = src {
        let text = cause.to_string();
        if !msg.contains(&text) {
            let rest = match text.split_once(": ") {
                Some((head, rest))
                    if !head.is_empty() && !head.contains(' ') && names(&msg, head) =>
                {
                    rest
                }
                _ => text.as_str(),
            };
            msg.push_str(": ");
            msg.push_str(rest);
        }
        src = cause.source();
    }
    msg
}

/// Whether `msg` names `word` as a whole word (a path, a flag), not as a part of a longer one.
fn names(msg: &str, word: &str) -> bool {
    let boundary = |c: Option<char>| c.is_none_or(|c| c.is_whitespace() || "`'\"([:,".contains(c));
    msg.match_indices(word).any(|(i, _)| {
        boundary(msg[..i].chars().next_back()) && boundary(msg[i + word.len()..].chars().next())
    })
}

/// The table a TOML parser message quotes as its source line (`1 | [dynamics]`), if it does.
pub fn section_in_parse_message(message: &str) -> Option<String> {
    let start = message.find("| [")? + 3;
    let rest = &message[start..];
    let name = &rest[..rest.find(']')?];
    (!name.is_empty() && !name.contains(['[', '\n'])).then(|| name.to_string())
}

/// The key a TOML parser message names (`unknown field `modul``, `missing field `teeth``).
pub fn key_in_parse_message(message: &str) -> Option<String> {
    ["unknown field `", "missing field `", "invalid type"]
        .iter()
        .find_map(|lead| {
            let start = message.find(lead)? + lead.len();
            let rest = &message[start..];
            rest.find('`').map(|end| rest[..end].to_string())
        })
        .filter(|k| !k.is_empty())
}

/// The key of a geometry error, looking through `InFile`.
pub fn geometry_key(e: &geometry::GeometryError) -> Option<String> {
    use geometry::GeometryError as G;
    match e {
        G::OutOfRange { key, .. }
        | G::MissingKey { key, .. }
        | G::Unsupported { key, .. }
        | G::DesignLimit { key, .. } => Some(key.clone()),
        G::MissingSection { section, .. } => Some(section.clone()),
        G::InFile { source, .. } => geometry_key(source),
        G::Parse { message, .. } => key_in_parse_message(message),
        _ => None,
    }
}

/// The key of a dynamics error about the config (`section.key`).
pub fn dynamics_key(e: &dynamics::DynamicsError) -> Option<String> {
    use dynamics::DynamicsError as D;
    match e {
        D::ConfigMissing { key, .. }
        | D::ConfigNotANumber { key, .. }
        | D::ConfigOutOfRange { key, .. } => Some(key.clone()),
        // The TOML parser names the field and quotes the table's header line (`1 | [dynamics]`).
        D::ConfigSyntax { message, .. } => {
            key_in_parse_message(message).map(|field| match section_in_parse_message(message) {
                Some(section) => format!("{section}.{field}"),
                None => field,
            })
        }
        D::Setting { name, .. } => Some((*name).to_string()),
        _ => None,
    }
}
