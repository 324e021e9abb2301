//! The one macro every plugin registers itself with.

/// Something for `crate::link` to name, so that the linker keeps this crate.
pub(crate) static ANCHOR: u8 = 0;

/// Registers a plugin's descriptor: kind, `type` name, one-line summary, example table.
macro_rules! register_plugin {
    ($kind:ident, $name:literal, $summary:literal, $example:expr) => {
        hexopt_core::inventory::submit! {
            hexopt_core::PluginDescriptor {
                kind: hexopt_core::PluginKind::$kind,
                name: $name,
                summary: $summary,
                example: $example,
            }
        }
    };
}
