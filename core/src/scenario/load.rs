//! Parsing a scenario file into its schema, with errors that name the file, the key path and
//! what is allowed.

use std::path::Path;

use super::ScenarioFile;
use crate::error::HexoptError;
use crate::registry::{self, PluginKind};

/// Parses `text` (the contents of `file`, with `--set` overrides applied when `overridden`).
pub fn parse(text: &str, file: &Path, overridden: bool) -> Result<ScenarioFile, HexoptError> {
    let deserializer = toml::de::Deserializer::parse(text).map_err(|e| HexoptError::Scenario {
        file: file.to_path_buf(),
        key: "(file)".into(),
        message: format!("not valid TOML: {}", e.to_string().trim_end()),
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let message = e.inner().to_string();
        // Inside a plugin's table typetag hides the path; find the key the message is about.
        let key =
            text.parse::<toml::Table>().ok().and_then(|root| locate(&root, &path, &message)).unwrap_or(path.clone());
        // The toml crate's snippet shows the text it parsed: not the user's file when overrides
        // were applied, and the table's header rather than the key inside a plugin's table. The
        // key path says where; keep serde's own words.
        let message = if overridden || key != path { last_line(&message) } else { message };
        let key = if key == "." { "(top level)".to_string() } else { key };
        let message = explain(&key, &plain_types(&message));
        HexoptError::Scenario { file: file.to_path_buf(), key, message }
    })
}

/// The full key path of what a serde `message` about the table at `path` names: an unknown
/// field, a plugin `type` that is not registered, or a value of the wrong type.
fn locate(root: &toml::Table, path: &str, message: &str) -> Option<String> {
    let mut table = root;
    let mut prefix = String::new();
    for part in path.split('.').filter(|p| !p.is_empty() && *p != "?") {
        let (name, index) = match part.split_once('[') {
            Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let value = table.get(name)?;
        table = match (value, index) {
            (toml::Value::Table(t), None) => t,
            (toml::Value::Array(a), Some(i)) => a.get(i)?.as_table()?,
            _ => return None,
        };
        prefix = if prefix.is_empty() { part.to_string() } else { format!("{prefix}.{part}") };
    }
    // The toml crate puts the line and a snippet first; serde's own words are the last line.
    let message = last_line(message);
    let message = message.as_str();
    let quoted = message.split('`').nth(1);
    let found = if message.starts_with("unknown field") {
        quoted.and_then(|field| find(table, &|k, _| k == field))
    } else if message.starts_with("unknown variant") {
        // A plugin's `type`, or else any choice-of-names value (`moves = "lokal"`).
        quoted.and_then(|name| {
            find(table, &|k, v| k == "type" && v.as_str() == Some(name))
                .or_else(|| find(table, &|_, v| v.as_str() == Some(name)))
        })
    } else if let Some(rest) =
        message.strip_prefix("invalid type: ").or_else(|| message.strip_prefix("invalid value: "))
    {
        // "invalid type: string \"yes\", expected a boolean": find the value shown.
        let shown = rest.split(", expected").next().unwrap_or(rest);
        find(table, &|_, v| describe(v).as_deref() == Some(shown))
    } else {
        None
    }?;
    Some(if prefix.is_empty() { found } else { format!("{prefix}.{found}") })
}

/// Depth-first search for a key whose (key, value) satisfies `matches`; returns its path.
fn find(table: &toml::Table, matches: &dyn Fn(&str, &toml::Value) -> bool) -> Option<String> {
    for (key, value) in table {
        if matches(key, value) {
            return Some(key.clone());
        }
        if let toml::Value::Table(inner) = value {
            if let Some(path) = find(inner, matches) {
                return Some(format!("{key}.{path}"));
            }
        }
    }
    None
}

/// How serde shows a scalar in an "invalid type" message.
fn describe(value: &toml::Value) -> Option<String> {
    match value {
        toml::Value::String(s) => Some(format!("string {s:?}")),
        toml::Value::Integer(i) => Some(format!("integer `{i}`")),
        toml::Value::Float(f) => Some(format!("floating point `{f}`")),
        toml::Value::Boolean(b) => Some(format!("boolean `{b}`")),
        _ => None,
    }
}

/// The last line of a message (serde's words after the toml crate's snippet).
fn last_line(message: &str) -> String {
    message.trim_end().lines().last().unwrap_or_default().to_string()
}

/// Serde's Rust type names in a message, in the words of a scenario file.
fn plain_types(message: &str) -> String {
    let mut out = message.to_string();
    for (rust, plain) in [
        ("expected usize", "expected a whole number, 0 or more"),
        ("expected u64", "expected a whole number, 0 or more"),
        ("expected u32", "expected a whole number, 0 or more"),
        ("expected i64", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
    ] {
        out = out.replace(rust, plain);
    }
    // "expected struct MachineSection": a table.
    while let Some(at) = out.find("expected struct ") {
        let end = out[at + 16..].find(|c: char| !c.is_alphanumeric() && c != '_').map_or(out.len(), |e| at + 16 + e);
        out.replace_range(at..end, "expected a table");
    }
    out
}

/// Adds what is allowed to a serde message where serde does not say it: the registered plugin
/// names for a table that picks a plugin but has no `type`.
fn explain(key: &str, message: &str) -> String {
    let message = message.trim_end().to_string();
    if message.contains("missing field `type`") {
        if let Some(kind) = kind_of_table(key) {
            return format!(
                "{message}; this table picks a {} plugin with `type = \"...\"`, one of: {}",
                kind.trait_name(),
                registry::names(kind).join(", ")
            );
        }
    }
    message
}

fn kind_of_table(key: &str) -> Option<PluginKind> {
    let head = key.split('[').next().unwrap_or(key);
    PluginKind::ALL.into_iter().find(|k| k.table() == head)
}
