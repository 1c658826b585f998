//! One module per subcommand.

pub mod compare;
pub mod demo;
pub mod export;
pub mod margins;
pub mod population;
pub mod recognize;
pub mod simulate;
pub mod train;
pub mod tune;
pub mod vehicle;
pub mod vehicle_check_log;
