//! Reading project files for the command line: [`project`] is
//! [`crate::editor::files::read_project`], whose errors name the file, the position and the field.

pub use crate::editor::files::read_project as project;
