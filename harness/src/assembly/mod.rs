//! Thesis Ch. 4 pieces still to be folded into the one pipeline.

pub mod gains;
pub mod plot;
