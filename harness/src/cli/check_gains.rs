//! `slung check-gains SCENARIO`: the stability conditions of the scenario's controller
//! (Props. 2.2 and 2.3 for a geometric controller, the eigenvalues of 𝔸 for the
//! flexible-cable controller (Prop. 3.2) and the payload-assembly controller (Prop. 4.2)),
//! each with its numbers, from `control::gain_check::check_gains` whichever kind the
//! scenario is. Exit 0 when all hold, 1 otherwise.

use std::path::PathBuf;

use clap::Args;

use crate::control::gain_check::{check_gains, DomainOverrides};
use crate::HarnessError;

/// Arguments of `slung check-gains`.
#[derive(Debug, Args)]
pub struct CheckGainsArgs {
    /// The scenario file (TOML) with a `[controller]`.
    pub scenario: PathBuf,
    /// ψ₁ of Prop. 2.3 (default: Ψ at the start of the position phase + 0.01).
    #[arg(long, allow_negative_numbers = true)]
    pub psi1: Option<f64>,
    /// ψ₂ of Prop. 2.2 (default: (Ψ at the phase start + 2)/2).
    #[arg(long, allow_negative_numbers = true)]
    pub psi2: Option<f64>,
    /// e_x,max of Prop. 2.3, m (default: sup ‖e_x‖ over the phase).
    #[arg(long = "ex-max", allow_negative_numbers = true)]
    pub ex_max: Option<f64>,
}

/// Runs it; true when every condition holds.
pub fn execute(a: CheckGainsArgs) -> Result<bool, HarnessError> {
    let report = check_gains(
        &a.scenario,
        &DomainOverrides {
            psi1: a.psi1,
            psi2: a.psi2,
            ex_max: a.ex_max,
        },
    )?;
    outln!("{report}")?;
    Ok(report.all_hold())
}
