//! Hashi's writers: every file a run, study or comparison leaves behind, made from
//! `hashi-engine`'s typed results: output folders with their lock, atomic writes, CSV and NPY
//! tables, plots (PNG/SVG), VTK files, the offline HTML report, and the text tables the
//! command line prints (`terminal`).

pub mod bitmap_text;
pub mod chart_style;
pub mod comparison_folder;
pub mod comparison_plots;
pub mod design_loads;
pub mod labels;
pub mod manifest;
pub mod modes_folder;
pub mod output_folder;
pub mod plots;
pub mod report;
pub mod ride_folder;
pub mod run_folder;
pub mod study_folder;
pub mod study_run;
pub mod tables;
pub mod terminal;
pub mod vtk;
pub mod writers;
