//! Files written whole or not at all.

use std::path::Path;

use crate::error::HexoptError;

/// Writes `text` to `path`, naming the path in the error.
pub fn write_text(path: &Path, text: &str) -> Result<(), HexoptError> {
    // Atomically: a temporary file beside it, then a rename, so that a reader (or an interrupt)
    // never sees half a file.
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    std::fs::write(&temporary, text).map_err(|e| HexoptError::io(path, e))?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        HexoptError::io(path, e)
    })
}
