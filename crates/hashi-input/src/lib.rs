//! Hashi's input layer: every file format (scenario, model, vehicle, road profile CSV
//! ([`road_profile_file`]), Gmsh mesh, history CSV, and the field paths that studies and
//! comparisons vary) parsed and validated into `hashi-core` types, with errors that name the
//! file, line, column and field ([`InputError`], or a format's own enum that converts into it,
//! such as [`road_profile_file::RoadProfileError`]). Nothing here computes a response; the
//! engine (`hashi-engine`) does.

pub mod comparison_file;
pub mod design_loads;
pub mod error;
pub mod girder_input;
pub mod gmsh;
pub mod history_csv;
pub mod limits;
pub mod locate;
pub mod model_file;
pub mod ride_file;
pub mod road_profile_file;
pub mod scenario;
pub mod static_loads;
pub mod study_file;
pub mod toml_path;
pub mod vehicle_file;

pub use error::InputError;
pub use model_file::{DampingInput, ModelFile, ModesInput, load_model_file, parse_model_file};
