//! The plugin registry: every plugin announces itself with a descriptor (trait, name, one-line
//! summary, an example TOML block) through `inventory`, so `hexopt plugins`, error messages and
//! the book's reference come from one source.

use serde::Serialize;

/// Which trait a plugin implements, and so where its table goes in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PluginKind {
    /// `[machine.linkage]`
    Linkage,
    /// `[machine.actuator]`
    Actuator,
    /// `[machine.controller]`
    Controller,
    /// `[search]`
    SearchSpace,
    /// `[[costs]]`
    CostTerm,
    /// `[optimizer]`
    Optimizer,
}

impl PluginKind {
    /// Every kind, in scenario order.
    pub const ALL: [PluginKind; 6] = [
        PluginKind::Linkage,
        PluginKind::Actuator,
        PluginKind::Controller,
        PluginKind::SearchSpace,
        PluginKind::CostTerm,
        PluginKind::Optimizer,
    ];

    /// The scenario table that holds a plugin of this kind.
    pub fn table(self) -> &'static str {
        match self {
            PluginKind::Linkage => "machine.linkage",
            PluginKind::Actuator => "machine.actuator",
            PluginKind::Controller => "machine.controller",
            PluginKind::SearchSpace => "search",
            PluginKind::CostTerm => "costs",
            PluginKind::Optimizer => "optimizer",
        }
    }

    /// The trait's name, for listings.
    pub fn trait_name(self) -> &'static str {
        match self {
            PluginKind::Linkage => "LinkageModel",
            PluginKind::Actuator => "ActuatorModel",
            PluginKind::Controller => "Controller",
            PluginKind::SearchSpace => "SearchSpace",
            PluginKind::CostTerm => "CostTerm",
            PluginKind::Optimizer => "Optimizer",
        }
    }
}

/// A plugin's registration.
#[derive(Debug, Serialize)]
pub struct PluginDescriptor {
    /// The trait it implements.
    pub kind: PluginKind,
    /// Its `type = "..."` name.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// A complete example of its table, with every option and its default.
    pub example: &'static str,
}

inventory::collect!(PluginDescriptor);

/// Every registered plugin, sorted by kind and name.
pub fn plugins() -> Vec<&'static PluginDescriptor> {
    let mut all: Vec<_> = inventory::iter::<PluginDescriptor>.into_iter().collect();
    all.sort_by_key(|d| (d.kind, d.name));
    all
}

/// The registered plugin names of one kind, sorted.
pub fn names(kind: PluginKind) -> Vec<&'static str> {
    plugins().into_iter().filter(|d| d.kind == kind).map(|d| d.name).collect()
}

/// The descriptor of the plugin called `name`, if any.
pub fn find(name: &str) -> Option<&'static PluginDescriptor> {
    plugins().into_iter().find(|d| d.name == name)
}
