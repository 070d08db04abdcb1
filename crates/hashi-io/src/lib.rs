//! Hashi input and output: TOML model files parsed and validated into `hashi-core` types, with
//! errors that name the file, line and field; and writers (Matrix Market, JSON) that write
//! atomically (to a temporary name, then renamed).

pub mod compare;
pub mod error;
pub mod girder_input;
pub mod gmsh;
pub mod history_csv;
pub mod limits;
pub mod locate;
pub mod model_file;
pub mod output_folder;
pub mod plots;
pub mod report;
pub mod ride;
pub mod run_folder;
pub mod scenario;
pub mod study;
pub mod toml_path;
pub mod transit_run;
pub mod vehicle_file;
pub mod vtk;
pub mod writers;

pub use error::InputError;
pub use model_file::{DampingInput, ModelFile, ModesInput, load_model_file, parse_model_file};
