//! The `g3motion` application: the editor and the command line, as a library so that tests can
//! drive them.

pub mod commands;
pub mod editor;
pub mod pose_source;
pub mod scene;
