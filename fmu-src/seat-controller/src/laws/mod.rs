//! The control laws, one module each; [`crate::strategy`] says which strategy builds which.

pub(crate) mod adrc;
pub(crate) mod lqr;
pub(crate) mod mpc;
pub(crate) mod on_off;
pub(crate) mod passive;
