//! YAML -> validated typed structs. Errors name the file, the line, the key path and
//! what was expected. File reading happens here, never in `model`.

pub mod command_limits;
pub mod embedded;
pub mod environment;
pub mod error;
pub mod fleet;
pub mod limits;
pub mod rao_files;
pub mod ros;
pub mod scenario;
pub mod sensors;
pub mod vessel;

pub use error::ConfigError;
