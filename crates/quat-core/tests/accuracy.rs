//! The accuracy contract (ACCURACY.md), enforced per operation and band in f32 and f64.
//! `cargo test -p quat-core --test accuracy -- --nocapture --test-threads 1` prints one row per
//! operation, band and type; `python3 scripts/accuracy_table.py` runs it and writes ACCURACY.md.

mod common;

#[path = "accuracy/algebra.rs"]
mod algebra;
#[path = "accuracy/align.rs"]
mod align;
#[path = "accuracy/euler.rs"]
mod euler;
#[path = "accuracy/interp.rs"]
mod interp;
#[path = "accuracy/matrix.rs"]
mod matrix;
#[path = "accuracy/mean.rs"]
mod mean;
