//! What keeps this crate's registrations in the binary.

/// Something for `crate::link` to name, so that the linker keeps this crate.
pub(crate) static ANCHOR: u8 = 0;
