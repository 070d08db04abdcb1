//! Verification tests of the road module.
#![allow(clippy::unwrap_used)]
