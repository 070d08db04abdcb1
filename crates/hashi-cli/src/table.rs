//! The terminal tables, made by `hashi_output::terminal` (kept under this name for the
//! commands that print their own rows).

pub(crate) use hashi_output::terminal::aligned;
