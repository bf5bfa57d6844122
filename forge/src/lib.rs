//! Shoal's validation findings in the formats forges show by themselves: GitHub
//! workflow commands (annotations on a pull request), SARIF 2.1.0 (GitHub code scanning
//! and most security dashboards) and GitLab Code Quality JSON (merge request widgets).
//!
//! Every format is made from the same [`Finding`]s, with paths relative to the working
//! directory, as the forges expect.

pub mod files;
mod finding;
pub mod github;
pub mod gitlab;
pub mod sarif;

pub use finding::{Finding, findings, relative_path};
