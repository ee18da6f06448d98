//! Bisection to machine precision, the one root finder the exact states need: every
//! function bisected here is monotone on its bracket, so halving until no float lies
//! between the ends finds the root as closely as a double can.

/// Narrow the bracket [`lo`, `hi`] until `lo` and `hi` are adjacent doubles, where
/// `below(x)` says whether x lies below the root (true at `lo`, false at `hi`).
/// Returns the final bracket; the first error of `below` stops the search.
pub fn bisect<E>(
    mut lo: f64,
    mut hi: f64,
    mut below: impl FnMut(f64) -> Result<bool, E>,
) -> Result<(f64, f64), E> {
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return Ok((lo, hi));
        }
        if below(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_root_of_two_to_adjacent_doubles() {
        let (lo, hi) = bisect::<()>(1.0, 2.0, |x| Ok(x * x < 2.0)).unwrap();
        assert!(lo < hi && lo.next_up() == hi, "{lo} {hi}");
        assert!(lo <= 2f64.sqrt() && 2f64.sqrt() <= hi);
        assert_eq!(
            bisect(0.0, 1.0, |x| if x < 0.4 { Ok(true) } else { Err(x) }),
            Err(0.5)
        );
    }
}
