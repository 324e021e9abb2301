//! Parsing a scenario file into its schema, with errors that name the file, the key path and
//! what is allowed.

use std::path::Path;

use super::ScenarioFile;
use crate::error::HexoptError;
use crate::registry::{self, PluginKind};

/// Parses `text` (the contents of `file`).
pub fn parse(text: &str, file: &Path) -> Result<ScenarioFile, HexoptError> {
    let deserializer = toml::de::Deserializer::parse(text).map_err(|e| HexoptError::Scenario {
        file: file.to_path_buf(),
        key: "(file)".into(),
        message: format!("not valid TOML: {}", e.to_string().trim_end()),
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." { "(top level)".to_string() } else { key };
        let message = explain(&key, e.inner().to_string());
        HexoptError::Scenario { file: file.to_path_buf(), key, message }
    })
}

/// Adds what is allowed to a serde message where serde does not say it: the registered plugin
/// names for a table that picks a plugin but has no `type`.
fn explain(key: &str, message: String) -> String {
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
