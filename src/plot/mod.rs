//! SVG plots of a run: the proposal's Fig. 28–31, the task's site with its obstacles, and the
//! machine's pumps and engine. Drawn with plotters' SVG backend and a shipped font (DejaVu Sans),
//! so no system font library is needed.

mod actuators;
mod arm;
mod chart;
mod comparison;
mod history;
mod legend;
mod machine;
mod paths;
mod study;
mod tip_path;
mod views;

pub use actuators::plot_actuators;
pub use arm::plot_arm;
pub use chart::{Series, Style};
pub use comparison::{plot_comparison, plot_joint_responses};
pub use history::plot_history;
pub use machine::plot_machine;
pub use paths::{Motion, plot_joint_paths};
pub use study::{plot_design_study, plot_knot_study};
pub use tip_path::plot_tip_paths;
