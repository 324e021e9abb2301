//! Studies split into independent shards (`--shard I/N`, one per job of a Slurm array or a
//! Kubernetes indexed job) and `hexopt study merge`, which combines the shards' files into the
//! files the unsharded study writes.

use std::path::{Path, PathBuf};

use hexopt_core::HexoptError;
use hexopt_core::output::write_text;
use serde::{Deserialize, Serialize};

/// Shard `index` (1-based) of `count`: the study's items `index - 1`, `index - 1 + count`, ….
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1 to `count`.
    pub index: usize,
    /// How many shards the study is split into.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (1 ≤ I ≤ N).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {text}: expected I/N with 1 <= I <= N, as `--shard 2/4`");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether item `i` (0-based, in the study's order) is this shard's.
    pub fn takes(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }

    /// The file this shard's rows go to in the study's directory.
    pub fn file_name(&self, study: &str) -> String {
        format!("{study}.shard-{}-of-{}.json", self.index, self.count)
    }
}

/// What a shard writes: which study, its settings (every shard of one study shares them), and
/// its rows, each with its place in the study's order.
#[derive(Debug, Serialize, Deserialize)]
pub struct ShardFile<Row> {
    /// The study's kind (`design_study`, `knot_study`).
    pub study: String,
    /// The study's settings, as given to every shard.
    pub settings: String,
    /// This shard.
    pub index: usize,
    /// Of how many.
    pub count: usize,
    /// The rows, each with its place in the study.
    pub rows: Vec<(usize, Row)>,
}

/// Writes `rows` as shard `shard` of study `study` into `dir`.
pub fn write_shard<Row: Serialize>(
    dir: &Path,
    study: &str,
    settings: &str,
    shard: Shard,
    rows: Vec<(usize, Row)>,
) -> Result<PathBuf, HexoptError> {
    let file =
        ShardFile { study: study.into(), settings: settings.into(), index: shard.index, count: shard.count, rows };
    let path = dir.join(shard.file_name(study));
    let text = serde_json::to_string_pretty(&file)
        .map_err(|e| HexoptError::Output { what: path.display().to_string(), message: e.to_string() })?;
    write_text(&path, &text)?;
    Ok(path)
}

/// The shard files of `dir`, by study kind: each `<study>.shard-I-of-N.json`.
pub fn shard_files(dir: &Path) -> Result<Vec<(String, PathBuf)>, HexoptError> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| HexoptError::io(dir, e))? {
        let path = entry.map_err(|e| HexoptError::io(dir, e))?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let is_json = path.extension().is_some_and(|e| e == "json");
        if let Some((study, _)) = name.split_once(".shard-").filter(|_| is_json) {
            found.push((study.to_string(), path));
        }
    }
    found.sort();
    Ok(found)
}

/// Reads every shard of study `study` in `files`, checks that they are the shards 1 to N of one
/// study with the same settings, and returns the settings and all rows in the study's order.
pub fn gather<Row: for<'de> Deserialize<'de>>(
    study: &str,
    files: &[PathBuf],
) -> Result<(String, Vec<Row>), HexoptError> {
    let mut shards: Vec<ShardFile<Row>> = Vec::with_capacity(files.len());
    for path in files {
        let text = std::fs::read_to_string(path).map_err(|e| HexoptError::io(path, e))?;
        let shard: ShardFile<Row> = serde_json::from_str(&text)
            .map_err(|e| HexoptError::Input(format!("{}: not a {study} shard file: {e}", path.display())))?;
        shards.push(shard);
    }
    let first = shards.first().ok_or_else(|| HexoptError::Input(format!("no {study} shard files")))?;
    let (settings, count) = (first.settings.clone(), first.count);
    for (shard, path) in shards.iter().zip(files) {
        if shard.settings != settings || shard.count != count {
            return Err(HexoptError::Input(format!(
                "{}: shard {}/{} of another study ({}; the first shard's is {settings}, of {count})",
                path.display(),
                shard.index,
                shard.count,
                shard.settings
            )));
        }
    }
    let missing: Vec<String> =
        (1..=count).filter(|i| !shards.iter().any(|s| s.index == *i)).map(|i| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        return Err(HexoptError::Input(format!(
            "{study}: shards {} are missing; run them, then merge",
            missing.join(", ")
        )));
    }
    let mut rows: Vec<(usize, Row)> = shards.into_iter().flat_map(|s| s.rows).collect();
    rows.sort_by_key(|(i, _)| *i);
    Ok((settings, rows.into_iter().map(|(_, r)| r).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_items_between_them_once_each() {
        for count in 1..6 {
            let shards: Vec<Shard> = (1..=count).map(|index| Shard { index, count }).collect();
            for item in 0..20 {
                assert_eq!(shards.iter().filter(|s| s.takes(item)).count(), 1);
            }
        }
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["0/4", "5/4", "2", "a/b", "2/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
