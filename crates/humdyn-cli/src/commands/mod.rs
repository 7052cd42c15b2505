//! One module per subcommand.

pub mod bench;
pub mod bench_ode;
pub mod compare;
pub mod eval;
pub mod export;
pub mod gait;
pub mod human;
pub mod info;
pub mod inverse;
pub mod key_figures;
pub mod outcome;
pub mod picture;
pub mod prescribed;
pub mod simulate;
pub mod view;
