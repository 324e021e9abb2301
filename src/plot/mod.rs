//! SVG plots of a run: the proposal's Fig. 28–31. Drawn with plotters' SVG backend and a shipped
//! font (DejaVu Sans), so no system font library is needed.

mod actuators;
mod arm;
mod chart;
mod comparison;
mod history;
mod paths;
mod study;

pub use actuators::plot_actuators;
pub use arm::plot_arm;
pub use chart::{Series, Style};
pub use comparison::plot_comparison;
pub use history::plot_history;
pub use paths::{Motion, plot_joint_paths};
pub use study::{plot_design_study, plot_knot_study};
