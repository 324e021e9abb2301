//! # hexopt-plugins
//!
//! The concrete models, search spaces, cost terms and optimizers, one module per plugin, grouped
//! by the trait they implement. Each registers its configuration with typetag (the `type = "..."`
//! name) and its descriptor with inventory.

mod registration;

pub mod actuators;
pub mod controllers;
pub mod costs;
pub mod linkages;
pub mod optimizers;
pub mod search;

#[cfg(test)]
mod test_functions;

/// Names every plugin so the linker keeps this crate, and with it every registration. Every
/// binary, test and bench calls it (through the `hexopt` facade) before it loads a scenario.
pub fn link() {
    std::hint::black_box(registration::ANCHOR);
}
