//! The points along a fibre that the outputs `fibre<f>.<x|y>[i]` show: the
//! fraction `i/INTERVALS` of the fibre's `n + 1` segments from D, on a node
//! or between two. [`crate::chains`] uses it for the dependencies of those outputs and
//! the library (`physics::model`) for their values, so the grid is defined once for the
//! values and their declaration.

/// Intervals of the grid: its points `i = 1..=10` are the ten point masses
/// of the default build (n = 10).
pub const INTERVALS: usize = 11;

/// `(j, rem)`: point `i` of a fibre with `n` masses lies `rem/INTERVALS` of
/// the way from node `j` to node `j + 1` (on node `j` when `rem = 0`).
pub fn point(n: usize, i: usize) -> (usize, usize) {
    let scaled = i * (n + 1);
    (scaled / INTERVALS, scaled % INTERVALS)
}
