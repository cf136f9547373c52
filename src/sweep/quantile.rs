//! Exact order statistics in bounded memory: the value of rank `k` among values read in any
//! order, by radix selection on the values' order-preserving 64-bit keys, 16 bits per pass
//! (four passes over the data, 65,536 counters per wanted rank). Memory does not grow with the
//! number of values, and the answer does not depend on their order, so a merged sweep and a
//! one-process sweep give the same percentiles. (Hand-written: the quantile crates found
//! either keep every value or approximate.)

/// A key whose unsigned order is the total order of `f64` (IEEE 754 `totalOrder`).
pub fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

/// The inverse of [`key`].
pub fn value(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// Selects the values at 0-based ranks `ranks` (each below the number of values); `pass`
/// calls its argument once per value, in any order, each time it is called.
pub fn select(ranks: &[u64], mut pass: impl FnMut(&mut dyn FnMut(f64))) -> Vec<f64> {
    let mut prefix = vec![0u64; ranks.len()];
    let mut remaining = ranks.to_vec();
    for level in 0..4u32 {
        let shift = 48 - 16 * level;
        let mut counts = vec![vec![0u64; 1 << 16]; ranks.len()];
        pass(&mut |x| {
            let k = key(x);
            for (i, c) in counts.iter_mut().enumerate() {
                let matches = level == 0 || k >> (shift + 16) == prefix[i] >> (shift + 16);
                if matches {
                    c[((k >> shift) & 0xffff) as usize] += 1;
                }
            }
        });
        for (i, c) in counts.iter().enumerate() {
            let mut below = 0u64;
            for (digit, &n) in c.iter().enumerate() {
                if below + n > remaining[i] {
                    prefix[i] |= (digit as u64) << shift;
                    remaining[i] -= below;
                    break;
                }
                below += n;
            }
        }
    }
    prefix.into_iter().map(value).collect()
}

/// 0-based index of the nearest-rank `p`-quantile of `n` values (`n > 0`).
pub fn nearest_rank(p: f64, n: u64) -> u64 {
    ((p * n as f64).ceil() as u64).clamp(1, n) - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_keep_the_order_of_floats() {
        let mut v = vec![-1e300, -2.5, -0.0, 0.0, 1e-300, 3.0, 1e300, f64::INFINITY];
        let keys: Vec<u64> = v.iter().map(|&x| key(x)).collect();
        assert!(keys.windows(2).all(|w| w[0] < w[1]));
        for x in v.drain(..) {
            assert_eq!(value(key(x)).to_bits(), x.to_bits());
        }
    }

    #[test]
    fn selection_equals_sorting_in_any_order() {
        let mut data: Vec<f64> = (0..1001)
            .map(|i| ((i * 7919) % 1001) as f64 * 0.37 - 50.0)
            .collect();
        data.push(0.000_123);
        let n = data.len() as u64;
        let ranks = [nearest_rank(0.5, n), nearest_rank(0.95, n), 0, n - 1];
        let got = select(&ranks, |f| data.iter().for_each(|&x| f(x)));
        let mut sorted = data.clone();
        sorted.sort_by(f64::total_cmp);
        let want: Vec<f64> = ranks.iter().map(|&r| sorted[r as usize]).collect();
        assert_eq!(got, want);
        let reversed = select(&ranks, |f| data.iter().rev().for_each(|&x| f(x)));
        assert_eq!(reversed, want);
    }

    #[test]
    fn nearest_rank_matches_its_definition() {
        assert_eq!((nearest_rank(0.5, 100), nearest_rank(0.95, 100)), (49, 94));
        assert_eq!(nearest_rank(0.95, 1), 0);
    }
}
