//! The Shoal runtime.
