//! # Plugin templates
//!
//! One working plugin per hexopt trait, each in its own file, written against the public API
//! only, as a crate outside hexopt would be. Copy the file of the trait you need, rename the
//! plugin, and change what is marked `REQUIRED` (the pieces every plugin has) and `YOURS` (what
//! this plugin does). `scenarios/template.toml` runs all six together; `tests/` runs it.
//!
//! The six: a two-slider gantry linkage (`xy_gantry`), an actuator that moves each joint toward
//! its target at a limited speed (`speed_limited`), a controller that passes the target on
//! (`target_passthrough`), a search space with one via point (`via_point`), a cost term for one
//! joint's travel (`joint_travel`) and random search (`random_search`).

pub mod actuator;
pub mod controller;
pub mod cost_term;
pub mod linkage;
pub mod optimizer;
pub mod search_space;

/// Links this crate's plugins (and hexopt's) into the program that calls it. REQUIRED in a
/// plugin crate: call it before loading a scenario, or the linker may drop the registrations.
pub fn link() {
    hexopt::plugins::link();
    std::hint::black_box(&linkage::XyGantryConfig::default());
}
