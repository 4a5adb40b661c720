//! Nothing to call: this crate exists for the archives its build script links.
