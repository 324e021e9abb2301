//! `hexopt plugins`: every registered plugin, or one plugin's example table.

use hexopt_core::registry;

/// The listing of all plugins, or the description of the one called `name`.
pub fn plugins(name: Option<&str>) -> Result<String, String> {
    hexopt_plugins::link();
    match name {
        None => {
            let mut out = String::new();
            for kind in registry::PluginKind::ALL {
                out.push_str(&format!("{} — [{}]\n", kind.trait_name(), kind.table()));
                for d in registry::plugins().into_iter().filter(|d| d.kind == kind) {
                    out.push_str(&format!("  {:<24} {}\n", d.name, d.summary));
                }
            }
            out.push_str("\n`hexopt plugins NAME` prints a plugin's example table with every option.\n");
            Ok(out)
        }
        Some(name) => match registry::find(name) {
            Some(d) => Ok(format!(
                "{} ({}, in [{}])\n{}\n\n[{}]\n{}",
                d.name,
                d.kind.trait_name(),
                d.kind.table(),
                d.summary,
                d.kind.table(),
                d.example
            )),
            None => Err(format!(
                "no plugin called `{name}`; registered: {}",
                registry::plugins().iter().map(|d| d.name).collect::<Vec<_>>().join(", ")
            )),
        },
    }
}
