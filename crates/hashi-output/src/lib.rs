//! Hashi's writers: every file a run, study or comparison leaves behind, made from the engine's
//! typed results (`hashi-io` today; `hashi-engine` once it is renamed): output folders with their
//! lock, atomic writes, plots (PNG/SVG), VTK files and the offline HTML report.

pub mod bitmap_text;
pub mod chart_style;
pub mod comparison_plots;
pub mod labels;
pub mod manifest;
pub mod output_folder;
pub mod plots;
pub mod report;
pub mod ride_folder;
pub mod run_folder;
pub mod study_folder;
pub mod study_run;
pub mod tables;
pub mod vtk;
pub mod writers;
