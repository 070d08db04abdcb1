//! Vehicle files (issue 3). Under construction.
