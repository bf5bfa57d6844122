//! Validation beyond types: schema-driven key and number checks, then semantic checks.

pub mod assets;
pub mod keys;
pub mod model;
pub mod scene;
pub mod species;
