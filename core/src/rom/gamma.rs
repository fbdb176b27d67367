//! Phong's compensation table (thesis, appendix I): linear intensity to display code,
//! `code = round(c^(1/gamma) * M)` exactly as the contract's Output section says (`round`
//! rounds halves up; M = 255, or 63 and 31 for rgb565's channels).
//!
//! # Design
//!
//! Instead of evaluating a power per pixel, [`Compensation`] stores the M thresholds
//! `t_k = min { c : code(c) >= k } = ceil(2^24 ((2k - 1) / 2M)^gamma)`; then `code(c)` is the
//! number of thresholds at or below `c`. A direct index on `c >> 15` (512 buckets over
//! [0, 1)) gives the code at the bucket's start and how many thresholds fall inside it; a
//! binary search over those finishes the job. In the bright range a bucket holds 0 or 1
//! threshold: `code()` is a compare, a shift, one `u16` load and at most one threshold load
//! and compare. Where the curve is steep (the dark end for gamma > 1) the search takes
//! `ceil(log2(n + 1))` steps in a bucket with n thresholds, never more than 8. Measured
//! ([`Compensation::max_search_steps`], and the mean over uniform `c`): gamma 2.2, M = 255:
//! 4 steps at worst (first bucket), at most 1 from c = 0.049 on, 0.46 on average; gamma 1.0:
//! 1 / 0.50; 1/3 and 0.45: 2 / 0.50; 4.0: 6 / 0.37; 10.0: 8 / 0.22; M = 63 and 31 at gamma
//! 2.2: 3 and 2 at worst, 0.12 and 0.06 on average.
//!
//! # Exactness
//!
//! Each threshold is `ceil(2^Y)` with `Y = 24 + gamma (log2(2k - 1) - log2(2M))`, from the
//! integer shift-and-add `log2_int` (error below 2^-57) and `exp2_frac` (2^-58 relative) of
//! the private `rom::exact`, in 128-bit arithmetic; the product `gamma * log2` is exact. A
//! threshold can only be off by one where `c^(1/gamma) M` lies within about
//! `2^-55 + 2^-58/gamma` (relative) of a rounding boundary `k - 1/2`: for gamma >= 1/8 that is
//! below f64's own resolution (2^-52), which the tests use as the reference (they find no
//! such case). Exact ties, `c^(1/gamma) M = k - 1/2` exactly, happen only for odd M, integer
//! gamma <= 24, k = (M + 1)/2 and c = 2^(24 - gamma) (for gamma = p/q any other tie needs
//! `c^q (2M)^p = (2k - 1)^p 2^(24 q)`, whose powers of 2 cannot match when M is odd); there
//! the two logs share their mantissa, so `Y` is an exact integer, `2^Y` is exact, and the tie
//! rounds up as the contract says. An even `max_code` (not used by the contract) can create
//! other exact ties, which may round down.
//!
//! Size: 2052 bytes per instance (`[u32; 256]` thresholds, `[u16; 512]` index, `max_code`),
//! in flash when built in a `static` (`new` is a `const fn`), in RAM when built at run time.
//! [`ROM_BYTES`] counts the shared log table that `new` reads when it runs on the target.

use crate::fixed_point::{Gamma, RATIO_ONE};

use super::exact::{exp2_frac, log2_int};

/// Worst error of [`Compensation::code`] in codes: none, outside the near-ties of the module
/// docs (the unit tests find none for any tested gamma and code range).
pub const COMPENSATION_MAX_ERR: u32 = 0;

/// Bytes of static tables that [`Compensation::new`] reads at run time (the shift-and-add
/// log table it shares with the table builders; 0 if it only ever runs at compile time).
pub const ROM_BYTES: usize = super::exact::ROM_BYTES;

/// Buckets of the direct index, over [0, 2^24) in steps of 2^15.
const BUCKET_BITS: u32 = 15;
/// Whether [`Compensation::code`] answers a bucket of at most one threshold with one
/// branch-free compare instead of the search. Off on Arm: Cortex-M has no branch predictor
/// to miss (M0) or a short pipeline (M4F), and there the compare costs more than the loop it
/// replaces (`firmware/bench.sh`: the Phong fast loop 241 -> 279 instructions a pixel on
/// Cortex-M0, Gouraud 85 -> 115). On a host CPU the search's data-dependent trip count
/// mispredicted 1.7 branches a pixel (callgrind, the demo sphere in rgb888: 0.27 with it),
/// which cost more than everything else in the Gouraud loop (`scripts/bench-host.sh`:
/// 19.6 -> 7.3 ns a pixel). Both give the same code for every input (tested).
const SHORT_WITHOUT_BRANCH: bool = !cfg!(target_arch = "arm");
const BUCKETS: usize = 1 << (24 - BUCKET_BITS);

/// A compensation table for one display gamma and one code range (see the module docs).
///
/// 2052 bytes (the same on every target), in flash when it is a `static` (as below: built by
/// the compiler, nothing at run time); built at run time it is 2052 bytes of RAM and one log2
/// and one exp2 per code. `firmware/bench.sh`'s Cortex-M images hold two (5 and 6 bits for
/// Rgb565, 4104 bytes of `.rodata`). A lookup ([`Compensation::code`]) is part of every span
/// loop's per-pixel figure ([`crate::Shading`]).
///
/// ```
/// use phong::{Compensation, Gamma};
/// static C8: Compensation = Compensation::new(Gamma::lit("2.2"), 255);
/// assert_eq!(C8.code(0), 0);
/// assert_eq!(C8.code(1 << 24), 255); // 1.0 in Ratio bits
/// assert_eq!(core::mem::size_of::<Compensation>(), 2052);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Compensation {
    /// `thresh[k]` = the smallest `c` with `code(c) >= k`, for k in 1..=max_code;
    /// `thresh[0] = 0`; unused entries `u32::MAX`.
    thresh: [u32; 256],
    /// Per bucket: the code at its first `c` (low byte) and how many thresholds lie in the
    /// rest of it (high byte).
    index: [u16; BUCKETS],
    max_code: u8,
}

impl Compensation {
    /// Builds the table for display gamma `gamma` (Q16.16; 0 is taken as the smallest
    /// positive gamma, 2^-16) and codes 0..=`max_code`. Integer arithmetic only: one log2
    /// and one exp2 per code (shift-and-add loops of 32 steps plus two 128-bit products),
    /// so it can run at compile time into a `static`, or at set-up on the target.
    pub const fn new(gamma: Gamma, max_code: u8) -> Compensation {
        let g = gamma.to_bits();
        let g = (if g == 0 { 1 } else { g }) as i128;
        let m = max_code as usize;
        let mut thresh = [u32::MAX; 256];
        thresh[0] = 0;
        let log_2m = if m == 0 { 0 } else { log2_int(2 * m as u64) };
        let mut k = 1;
        while k <= m {
            // log2((2k - 1) / 2M) in Q.64, in [-9, 0): times g (Q16.16, < 2^32) it stays
            // below 2^100 in magnitude; Y is Q.80.
            let l = log2_int(2 * k as u64 - 1) - log_2m;
            let y = (24i128 << 80) + l * g;
            let t = if y <= 0 {
                1 // 2^Y <= 1: every c >= 1 reaches code k (c = 0 gives 0)
            } else {
                let int = (y >> 80) as u32; // 0..=23
                let x = exp2_frac((y >> 16) as u64) as u128; // 2^frac(Y) in Q1.63
                let sh = 63 - int;
                ((x + (1 << sh) - 1) >> sh) as u32 // ceil(x 2^(int - 63)) <= 2^24
            };
            // Mathematically non-decreasing already; the guard keeps the search sound.
            thresh[k] = if t < thresh[k - 1] { thresh[k - 1] } else { t };
            k += 1;
        }
        let mut index = [0u16; BUCKETS];
        let mut code = 0; // the code at the current bucket's start
        let mut b = 0;
        while b < BUCKETS {
            let start = (b as u32) << BUCKET_BITS;
            let end = start + (1 << BUCKET_BITS) - 1;
            while code < m && thresh[code + 1] <= start {
                code += 1;
            }
            let mut last = code;
            while last < m && thresh[last + 1] <= end {
                last += 1;
            }
            index[b] = (code | (last - code) << 8) as u16;
            b += 1;
        }
        Compensation {
            thresh,
            index,
            max_code,
        }
    }

    /// The display code of the linear intensity `c` in [`crate::fixed_point::Ratio`] bits (1.0 =
    /// 2^24; anything at or above gives `max_code`): exactly
    /// `round_half_up((c / 2^24)^(1/gamma) * max_code)` (see the module docs for the limit
    /// of "exactly").
    #[inline]
    pub const fn code(&self, c: u32) -> u8 {
        if c >= RATIO_ONE {
            return self.max_code;
        }
        let e = self.index[(c >> BUCKET_BITS) as usize];
        let (lo, n) = ((e & 0xFF) as usize, (e >> 8) as usize);
        if SHORT_WITHOUT_BRANCH && n <= 1 {
            return self.next_or_not(c, lo);
        }
        // Most buckets hold no threshold: their code is `lo`. The others search out of line,
        // so that the search's registers are not the pixel loops' (inlined into the Cortex-M0
        // loops, the search made them keep their steppers on the stack around each lookup).
        if n == 0 {
            return lo as u8;
        }
        self.search(c, lo, n)
    }

    /// The code of `c` in a bucket starting at code `lo` that holds at most one threshold:
    /// `lo`, or one more where `c` reaches the next threshold (the bucket's only one, or one
    /// past its end where it has none, so the test is exact either way). One compare, no
    /// loop: whether a bucket holds no threshold or one then takes no branch.
    #[inline(always)]
    const fn next_or_not(&self, c: u32, lo: usize) -> u8 {
        let next = if lo < 255 {
            self.thresh[lo + 1]
        } else {
            u32::MAX
        };
        (lo + (next <= c) as usize) as u8
    }

    /// The code of `c` in a bucket starting at code `lo` that holds `n` thresholds: a binary
    /// search of `ceil(log2(n + 1))` steps. Out of line (see [`Self::code`]; not `#[cold]`:
    /// that moved the Cortex-M0 Phong fast loop's blocks about, 196 -> 209 instructions a
    /// pixel).
    #[inline(never)]
    const fn search(&self, c: u32, mut lo: usize, n: usize) -> u8 {
        // Invariant: thresh[lo] <= c < thresh[hi].
        let mut hi = lo + n + 1;
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            // mid < hi <= max_code + 1, so mid <= 255: the mask only drops the bounds check.
            if self.thresh[mid & 0xFF] <= c {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo as u8
    }

    /// The largest code, given at and above 1.0.
    pub const fn max_code(&self) -> u8 {
        self.max_code
    }

    /// The smallest intensity (Ratio bits) that gives at least code `k`, for k in
    /// 1..=max_code (0 for k = 0, `u32::MAX` above max_code).
    pub const fn threshold(&self, k: u8) -> u32 {
        self.thresh[k as usize]
    }

    /// The most binary-search steps any `code()` call takes for this table (0 to 8).
    pub const fn max_search_steps(&self) -> u32 {
        let mut worst = 0;
        let mut b = 0;
        while b < BUCKETS {
            let n = (self.index[b] >> 8) as u32;
            // ceil(log2(n + 1)) steps for n + 1 candidates.
            let steps = 32 - n.leading_zeros();
            if steps > worst {
                worst = steps;
            }
            b += 1;
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    extern crate std;

    use super::*;
    use std::vec::Vec;

    const ONE: f64 = 16777216.0;

    /// The contract's formula in f64: (code, the unrounded value).
    fn reference(c: u32, gamma: f64, m: u8) -> (u32, f64) {
        let x = (c as f64 / ONE).min(1.0);
        let v = x.powf(1.0 / gamma) * m as f64;
        ((v + 0.5).floor() as u32, v)
    }

    fn gamma(g: f64) -> Gamma {
        Gamma::from_num(g)
    }

    /// A disagreement is allowed only where f64 is within 1e-12 (relative) of a boundary.
    fn allowed(ours: u32, f64_code: u32, v: f64) -> bool {
        let k = ours.max(f64_code) as f64;
        ours.abs_diff(f64_code) == 1 && ((v - (k - 0.5)) / (k - 0.5)).abs() < 1e-12
    }

    const GAMMAS: [f64; 10] = [1.0, 1.8, 2.0, 2.2, 2.4, 2.8, 0.45, 1.0 / 3.0, 4.0, 10.0];

    /// Every c in [0, 2^24] (and a few above) against f64, for max code `m`.
    fn every_input(m: u8) {
        for &g in &GAMMAS {
            let gq = gamma(g);
            let gf = gq.to_num::<f64>(); // the core sees the Q16.16 gamma
            let t = Compensation::new(gq, m);
            let mut near = 0;
            let mut prev = 0;
            for c in 0..=(1u32 << 24) + 2 {
                let got = t.code(c) as u32;
                assert!(got >= prev, "monotone");
                prev = got;
                let (want, v) = reference(c, gf, m);
                if got.abs_diff(want) > COMPENSATION_MAX_ERR {
                    assert!(
                        allowed(got, want, v),
                        "gamma {g} M {m} c {c}: {got} vs {want}"
                    );
                    near += 1;
                }
            }
            assert_eq!(near, 0, "no near-ties expected for gamma {g}");
            assert_eq!(t.code(u32::MAX), m);
        }
    }

    #[test]
    fn every_input_8_bit() {
        every_input(255);
    }

    #[test]
    fn every_input_6_bit() {
        every_input(63);
    }

    #[test]
    fn every_input_5_bit() {
        every_input(31);
    }

    /// Checks each threshold against f64 on both sides: with f64's monotonicity this pins
    /// `code` everywhere. Returns the number of near-tie disagreements.
    fn thresholds_match(g_bits: u32, m: u8) -> usize {
        let gq = Gamma::from_bits(g_bits);
        let gf = gq.to_num::<f64>();
        let t = Compensation::new(gq, m);
        let mut near = 0;
        for k in 1..=m {
            let tk = t.threshold(k);
            assert!((1..=1 << 24).contains(&tk) && tk >= t.threshold(k - 1));
            let (at, v) = reference(tk, gf, m);
            if at < k as u32 {
                assert!(
                    allowed(k as u32, at, v),
                    "g {g_bits:#x} M {m} k {k}: t {tk}"
                );
                near += 1;
            }
            let (below, v) = reference(tk - 1, gf, m);
            if below >= k as u32 && tk > 1 {
                assert!(allowed(k as u32 - 1, below, v), "g {g_bits:#x} M {m} k {k}");
                near += 1;
            }
            assert!(t.code(tk) >= k && t.code(tk - 1) < k);
        }
        near
    }

    #[test]
    fn thresholds_for_many_gammas() {
        let mut gs: Vec<u32> = [1u32, 0x100, 0x4000, 0x10000, 0x30000, 0x180000, u32::MAX].into();
        let mut x: u32 = 0x1234_5678;
        for _ in 0..200 {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            gs.push((x >> 12) + 0x1000); // 1/16 .. 16
        }
        let mut near = 0;
        for g in gs {
            for m in [255u8, 63, 31, 1] {
                near += thresholds_match(g, m);
            }
        }
        assert_eq!(near, 0);
    }

    /// `code` is the number of thresholds at or below its input, for every input of the
    /// domain and past it, in tables whose buckets hold none, one (the path without a
    /// search) and many thresholds (the search); and so are both of its paths, the search
    /// (Arm's for every bucket) and the one compare (the host's for short buckets).
    #[test]
    fn code_counts_the_thresholds_for_every_input() {
        for (g, m) in [
            (0x23333u32, 255u8),
            (0x23333, 63),
            (0x23333, 31),
            (0x10000, 255),
            (0x7333, 255),
            (0x40000, 1),
        ] {
            let t = Compensation::new(Gamma::from_bits(g), m);
            let mut k = 0u32; // thresholds at or below c so far
            for c in 0..=(RATIO_ONE + 4) {
                while k < m as u32 && t.threshold(k as u8 + 1) <= c {
                    k += 1;
                }
                let want = if c >= RATIO_ONE { m as u32 } else { k };
                assert_eq!(t.code(c) as u32, want, "gamma {g:#x} max {m} c {c}");
                // Both ways to a code, whichever this target's `code` takes.
                if c < RATIO_ONE {
                    let e = t.index[(c >> BUCKET_BITS) as usize];
                    let (lo, n) = ((e & 0xFF) as usize, (e >> 8) as usize);
                    assert_eq!(t.search(c, lo, n) as u32, want, "search {g:#x} {m} {c}");
                    if n <= 1 {
                        let one = t.next_or_not(c, lo) as u32;
                        assert_eq!(one, want, "one compare {g:#x} {m} {c}");
                    }
                }
            }
        }
    }

    #[test]
    fn exact_ties_round_up() {
        // Integer gamma g: c = 2^(24 - g) gives c^(1/g) = 1/2 exactly, and M/2 = k - 1/2.
        for g in [1u32, 2, 3, 4, 10, 23, 24] {
            for m in [255u8, 63, 31] {
                let t = Compensation::new(Gamma::from_num(g), m);
                let c = 1u32 << (24 - g);
                assert_eq!(t.code(c) as u32, (m as u32).div_ceil(2), "gamma {g} M {m}");
                assert!(
                    t.code(c - 1) as u32 <= (m as u32 - 1) / 2,
                    "gamma {g} M {m}"
                );
            }
        }
    }

    #[test]
    fn linear_and_extremes() {
        let t = Compensation::new(Gamma::from_num(1), 255);
        for c in (0..1u32 << 24).step_by(4099) {
            // round(c * 255 / 2^24) in integers, halves up.
            assert_eq!(t.code(c) as u64, (c as u64 * 510 + (1 << 24)) >> 25);
        }
        assert_eq!(t.max_code(), 255);
        // Gamma 0 behaves as 2^-16: everything below 1.0 is (almost) black.
        assert_eq!(
            Compensation::new(Gamma::ZERO, 255),
            Compensation::new(Gamma::DELTA, 255)
        );
        assert_eq!(
            Compensation::new(Gamma::DELTA, 255).code((1 << 24) - (1 << 14)),
            0
        );
        // Huge gamma: everything above 0 is (almost) white.
        let t = Compensation::new(Gamma::MAX, 255);
        assert_eq!((t.code(0), t.code(1)), (0, 255));
        let t = Compensation::new(Gamma::from_num(2.2), 0);
        assert_eq!((t.code(0), t.code(1 << 23), t.code(u32::MAX)), (0, 0, 0));
    }

    #[test]
    fn const_and_costs() {
        static COMP: Compensation = Compensation::new(Gamma::from_bits(144_179), 255);
        assert_eq!(COMP, Compensation::new(Gamma::from_num(2.2), 255));
        assert_eq!(core::mem::size_of::<Compensation>(), 2052);
        assert_eq!(COMP.max_search_steps(), 4);
        // From c = 25/512 (0.049) on, at most one step (one threshold per bucket).
        assert!(COMP.index[25..].iter().all(|&e| e >> 8 <= 1));
        assert!(COMP.index[24] >> 8 > 1);
        for (g, m) in [(1.0 / 3.0, 255u8), (10.0, 255), (0.45, 63)] {
            assert!(Compensation::new(gamma(g), m).max_search_steps() <= 8);
        }
    }
}
