//! Vehicle models (issue 3). Under construction.
