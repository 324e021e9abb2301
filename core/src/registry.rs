//! The plugin registry: every plugin announces itself with a descriptor (trait, name, one-line
//! summary, an example TOML block) through `inventory`, so `hexopt plugins`, error messages and
//! the book's reference come from one source.

use serde::Serialize;

use crate::error::BuildError;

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

/// The configuration traits a plugin implements, each with the kind it registers as; the
/// [`plugin!`](crate::plugin) macro reads the kind from the trait it is given.
pub trait PluginTrait {
    /// The kind of plugin whose configuration implements this trait.
    const KIND: PluginKind;
}

macro_rules! plugin_traits {
    ($($config:ident => $kind:ident),* $(,)?) => {
        $(impl PluginTrait for dyn crate::traits::$config {
            const KIND: PluginKind = PluginKind::$kind;
        })*
    };
}

plugin_traits!(
    LinkageConfig => Linkage,
    ActuatorConfig => Actuator,
    ControllerConfig => Controller,
    SearchSpaceConfig => SearchSpace,
    CostTermConfig => CostTerm,
    OptimizerConfig => Optimizer,
);

/// Registers a plugin under one name: it wraps the plugin's configuration impl, which it
/// registers with typetag under `name` (the scenario's `type = "..."`) and gives the trait's
/// `name()`, and it submits the descriptor that `hexopt plugins` and the book's reference list.
///
/// ```
/// use hexopt_core::error::BuildError;
/// use hexopt_core::simulate::Rollout;
/// use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
/// use serde::{Deserialize, Serialize};
///
/// #[derive(Debug, Serialize, Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct SamplesConfig {}
///
/// hexopt_core::plugin! {
///     name: "samples",
///     summary: "The number of samples a rollout took",
///     example: "type = \"samples\"\nweight = 1.0\n",
///     impl CostTermConfig for SamplesConfig {
///         fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
///             Ok(Box::new(Samples))
///         }
///     }
/// }
///
/// struct Samples;
///
/// impl CostTerm for Samples {
///     fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
///         rollout.len() as f64
///     }
/// }
///
/// assert_eq!(SamplesConfig {}.name(), "samples");
/// let descriptor = hexopt_core::registry::find("samples").unwrap();
/// assert_eq!(descriptor.kind, hexopt_core::PluginKind::CostTerm);
/// ```
///
/// The crate that calls it depends on `typetag` and `serde` itself (typetag's expansion names
/// them); `examples/plugin_template` is a complete crate that does, with one plugin per trait.
#[macro_export]
macro_rules! plugin {
    (
        name: $name:literal,
        summary: $summary:literal,
        example: $example:expr,
        impl $config_trait:ident for $config:ty { $($body:tt)* }
    ) => {
        #[::typetag::serde(name = $name)]
        impl $config_trait for $config {
            fn name(&self) -> &'static str {
                $name
            }
            $($body)*
        }
        $crate::inventory::submit! {
            $crate::PluginDescriptor {
                kind: <dyn $config_trait as $crate::registry::PluginTrait>::KIND,
                name: $name,
                summary: $summary,
                example: $example,
            }
        }
    };
}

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

/// The optimizer registered as `name`, with every option at its default, built for a
/// `dimension`-dimensional box: how one optimizer uses another (the annealing's polish) without
/// reaching into its module.
pub fn default_optimizer(name: &str, dimension: usize) -> Result<Box<dyn crate::traits::Optimizer>, BuildError> {
    let table = format!("type = {name:?}");
    let config: Box<dyn crate::traits::OptimizerConfig> =
        toml::from_str(&table).map_err(|e| BuildError::new("type", format!("no optimizer `{name}`: {e}")))?;
    config.build(dimension)
}

/// The descriptor of the plugin called `name`, if any.
pub fn find(name: &str) -> Option<&'static PluginDescriptor> {
    plugins().into_iter().find(|d| d.name == name)
}
