//! Road surfaces (see issue 4). Under construction.
