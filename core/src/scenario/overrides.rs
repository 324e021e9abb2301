//! `--set key=value` overrides, layered on a scenario file before it is parsed (Drake's
//! `LoadScenario(file, overrides)`): `search.knots=3`, `optimizer.inner.cooling=0.5`,
//! `costs[1].weight=0`, or a whole table as an inline table,
//! `search={ type = "temporal", steps = 6 }`.

use crate::error::HexoptError;

/// One override: a dotted key path (with `[i]` for an element of an array of tables) and a TOML
/// value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key path, as written.
    pub key: String,
    /// The value, parsed as TOML.
    pub value: toml::Value,
}

impl Override {
    /// Parses `key=value`; the value is TOML (strings need quotes).
    pub fn parse(text: &str) -> Result<Override, HexoptError> {
        let (key, value) = text.split_once('=').ok_or_else(|| {
            HexoptError::Input(format!("--set {text}: expected key=value, for example search.knots=3"))
        })?;
        let key = key.trim();
        let document: toml::Table = format!("value = {}", value.trim()).parse().map_err(|_| {
            HexoptError::Input(format!(
                "--set {text}: `{}` is not a TOML value (numbers and true/false as they are, strings in quotes, tables as {{ key = value }})",
                value.trim()
            ))
        })?;
        if key.is_empty() {
            return Err(HexoptError::Input(format!("--set {text}: the key is empty")));
        }
        Ok(Override { key: key.to_string(), value: document["value"].clone() })
    }

    /// Sets the value in `root`, creating missing tables on the way.
    pub fn apply(&self, root: &mut toml::Table) -> Result<(), HexoptError> {
        let fail = |why: String| HexoptError::Input(format!("--set {}: {why}", self.key));
        let parts: Vec<&str> = self.key.split('.').collect();
        let mut table = root;
        for (n, part) in parts.iter().enumerate() {
            let (name, index) = match part.split_once('[') {
                Some((name, rest)) => {
                    let i = rest.strip_suffix(']').and_then(|i| i.parse::<usize>().ok());
                    (name, Some(i.ok_or_else(|| fail(format!("`{part}`: an index is written [0], [1], …")))?))
                }
                None => (*part, None),
            };
            let last = n + 1 == parts.len();
            match (index, last) {
                (None, true) => {
                    table.insert(name.to_string(), self.value.clone());
                    return Ok(());
                }
                (None, false) => {
                    let entry = table.entry(name.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
                    table = entry.as_table_mut().ok_or_else(|| fail(format!("`{name}` is not a table")))?;
                }
                (Some(i), _) => {
                    let array = table
                        .get_mut(name)
                        .and_then(toml::Value::as_array_mut)
                        .ok_or_else(|| fail(format!("`{name}` is not an array of tables")))?;
                    let len = array.len();
                    let element =
                        array.get_mut(i).ok_or_else(|| fail(format!("`{name}` has {len} elements, no [{i}]")))?;
                    if last {
                        *element = self.value.clone();
                        return Ok(());
                    }
                    table = element.as_table_mut().ok_or_else(|| fail(format!("`{name}[{i}]` is not a table")))?;
                }
            }
        }
        Ok(())
    }
}

/// The scenario text with `overrides` applied (the text itself when there are none).
pub fn apply_all(text: &str, overrides: &[Override], file: &std::path::Path) -> Result<String, HexoptError> {
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let mut root: toml::Table = text.parse().map_err(|e: toml::de::Error| HexoptError::Scenario {
        file: file.to_path_buf(),
        key: "(file)".into(),
        message: format!("not valid TOML: {}", e.to_string().trim_end()),
    })?;
    for o in overrides {
        o.apply(&mut root)?;
    }
    toml::to_string(&root)
        .map_err(|e| HexoptError::Output { what: "the overridden scenario".into(), message: e.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn sets_nested_keys_array_elements_and_whole_tables() {
        let mut root = table(
            "[search]\ntype = \"joint_knots\"\nknots = 1\n[[costs]]\ntype = \"time\"\n[[costs]]\ntype = \"energy\"\n",
        );
        Override::parse("search.knots = 4").unwrap().apply(&mut root).unwrap();
        Override::parse("costs[1].weight=0.5").unwrap().apply(&mut root).unwrap();
        Override::parse("optimizer.inner.cooling=0.9").unwrap().apply(&mut root).unwrap();
        assert_eq!(root["search"]["knots"].as_integer(), Some(4));
        assert_eq!(root["costs"][1]["weight"].as_float(), Some(0.5));
        assert_eq!(root["optimizer"]["inner"]["cooling"].as_float(), Some(0.9));
        Override::parse("search={ type = \"temporal\", steps = 6 }").unwrap().apply(&mut root).unwrap();
        assert_eq!(root["search"]["type"].as_str(), Some("temporal"));
        assert!(root["search"].get("knots").is_none());
    }

    #[test]
    fn bad_overrides_say_what_is_wrong() {
        let e = Override::parse("search.knots").unwrap_err().to_string();
        assert!(e.contains("key=value"), "{e}");
        let e = Override::parse("search.type=temporal").unwrap_err().to_string();
        assert!(e.contains("not a TOML value") && e.contains("quotes"), "{e}");
        let mut root = table("seed = 1\n[[costs]]\ntype = \"time\"\n");
        let e = Override::parse("seed.x=1").unwrap().apply(&mut root).unwrap_err().to_string();
        assert!(e.contains("`seed` is not a table"), "{e}");
        let e = Override::parse("costs[3].weight=1").unwrap().apply(&mut root).unwrap_err().to_string();
        assert!(e.contains("has 1 elements, no [3]"), "{e}");
    }
}
