//! `phong-sim tables`: every ROM table of the core, measured against f64 at run time.
//!
//! One line per table: its name, its size (flash bytes, or bytes per instance for the tables
//! built per material or per gamma), its domain and formats, and the worst error found, in
//! the output's own LSB and, where the value ends up on the display, in 8-bit LSB. The sweeps
//! are sparser than the core's unit tests (which sweep every input or a dense grid and
//! assert the bounds) so the report takes about a second in release; the header says how
//! sparse.

#![allow(clippy::float_arithmetic, reason = "f64 is the reference")]

use std::fmt::Write;

use phong::rom::{gamma, pow, recip, reflect, rsqrt, sine};
use phong::{Angle, Gamma};

const Q30: f64 = 1_073_741_824.0;
const Q15: f64 = 32_768.0;

/// One report line: name, bytes, domain, worst error.
fn line(out: &mut String, name: &str, bytes: &str, domain: &str, worst: &str) {
    let _ = writeln!(out, "{name:<17} {bytes:<16} {domain:<42} {worst}");
}

fn rsqrt_lines(out: &mut String) {
    let (mut worst, mut rel) = (0.0f64, 0.0f64);
    let mut m: u32 = 1 << 29;
    while m < 1 << 31 {
        let want = 2f64.powi(45) / (m as f64).sqrt();
        let e = (rsqrt::rsqrt(m) as f64 - want).abs();
        worst = worst.max(e);
        rel = rel.max(e / want);
        m += 1021;
    }
    line(
        out,
        "rsqrt",
        &format!("{} B ROM", rsqrt::ROM_BYTES),
        "m in [1/2, 2), Q2.30 -> Q2.30",
        &format!("{worst:.3} LSB (2^{:.1} relative)", rel.log2()),
    );
    let mut worst = 0.0f64;
    for m in 1u32 << 13..1 << 15 {
        let want = 2f64.powi(21) / (m as f64).sqrt();
        worst = worst.max((rsqrt::rsqrt_fast(m) as f64 - want).abs());
    }
    line(
        out,
        "rsqrt_fast",
        "(re-cut, in it)",
        "m in [1/2, 2), Q2.14 -> Q2.14, 32-bit",
        &format!("{worst:.3} LSB"),
    );
}

fn pow_lines(out: &mut String) {
    // Per exponent: 257 points uniform over [0, 1] and 1025 on the visible part of the
    // curve, x = 1 - t/n for t in [0, 16].
    let mut ranges = [(16u32, 0.0f64), (256, 0.0), (1024, 0.0)];
    for n in 1..=1024u32 {
        let lo = (1u32 << 30) - ((16u64 << 30) / n as u64).min(1 << 30) as u32;
        let step = (((1u32 << 30) - lo) / 1024).max(1);
        let xs = (0..=256u32).map(|i| (i << 22).min(1 << 30));
        let xs = xs.chain((0..=1024u32).map(|i| (lo + i * step).min(1 << 30)));
        let mut worst = 0.0f64;
        for x in xs {
            let want = (x as f64 / Q30).powf(n as f64);
            worst = worst.max((pow::pow_unit(x, n) as f64 / Q30 - want).abs());
        }
        let r = ranges.iter_mut().find(|r| n <= r.0).expect("n <= 1024");
        r.1 = r.1.max(worst);
    }
    let fmt = |w: f64| format!("{:.0} LSB = {:.4} 8-bit LSB", w * Q30, w * 255.0);
    line(
        out,
        "pow_unit n<=16",
        &format!("{} B ROM", pow::ROM_BYTES),
        "x^n, x in [0, 1] Q2.30 -> Q2.30",
        &fmt(ranges[0].1),
    );
    line(out, "pow_unit n<=256", "", "", &fmt(ranges[1].1));
    line(out, "pow_unit n<=1024", "", "", &fmt(ranges[2].1));

    // PowTable: every exponent; per exponent 129 points over [0, 1] and every input (up to
    // 2048) on the visible part of the curve.
    let mut worst = (0.0f64, 0u32);
    for n in 1..=1024u32 {
        let t = pow::PowTable::new(n);
        let lo = (1u32 << 15).saturating_sub((16u32 << 15) / n);
        let step = (((1u32 << 15) - lo) / 2048).max(1);
        let xs = (0..=128u32).map(|i| i << 8);
        for x in xs.chain((lo..=1 << 15).step_by(step as usize)) {
            let want = (x as f64 / Q15).powf(n as f64);
            let e = (t.eval(x) as f64 / Q15 - want).abs();
            if e > worst.0 {
                worst = (e, n);
            }
        }
    }
    line(
        out,
        "PowTable n<=1024",
        &format!("{} B RAM each", core::mem::size_of::<pow::PowTable>()),
        "x^n, x in [0, 1] Q1.15 -> Q1.15, 32-bit",
        &format!(
            "{:.2} LSB = {:.4} 8-bit LSB (at n = {})",
            worst.0 * Q15,
            worst.0 * 255.0,
            worst.1
        ),
    );
}

fn reflect_lines(out: &mut String) {
    let mut worst = 0.0f64;
    let mut c = 0u32;
    while c <= 1 << 30 {
        let want = (1.0 - c as f64 / Q30).powi(5);
        worst = worst.max((reflect::fresnel5(c) as f64 / Q30 - want).abs());
        c += 997;
    }
    line(
        out,
        "fresnel5",
        &format!("{} B ROM", reflect::ROM_BYTES),
        "(1 - c)^5, c in [0, 1] Q2.30 -> Q2.30",
        &format!("{:.2} LSB = {:.1e} 8-bit LSB", worst * Q30, worst * 255.0),
    );
    let mut worst = 0.0f64;
    for c in 0..=1u32 << 15 {
        let want = (1.0 - c as f64 / Q15).powi(5);
        worst = worst.max((reflect::fresnel5_fast(c) as f64 / Q15 - want).abs());
    }
    line(
        out,
        "fresnel5_fast",
        "0 B ROM",
        "(1 - c)^5, Q1.15 -> Q1.15, 32-bit",
        &format!("{:.2} LSB = {:.4} 8-bit LSB", worst * Q15, worst * 255.0),
    );
}

fn gamma_lines(out: &mut String) {
    for m in [255u8, 63, 31] {
        let g = Gamma::from_num(2.2);
        let gf = g.to_num::<f64>();
        let t = gamma::Compensation::new(g, m);
        let mut wrong = 0u32;
        for c in 0..=1u32 << 24 {
            let v = (c as f64 / 16_777_216.0).powf(1.0 / gf) * m as f64;
            if t.code(c) as u32 != (v + 0.5).floor() as u32 {
                wrong += 1;
            }
        }
        line(
            out,
            &format!("Compensation {m}"),
            &format!("{} B each", core::mem::size_of::<gamma::Compensation>()),
            &format!("gamma 2.2, c in [0, 1] Q8.24 -> 0..={m}"),
            &format!(
                "{wrong} of {} codes differ from f64; <= {} search steps",
                (1u32 << 24) + 1,
                t.max_search_steps()
            ),
        );
    }
}

fn recip_line(out: &mut String) {
    let (mut worst, mut rel) = (0.0f64, 0.0f64);
    let mut d: u32 = 1 << 31;
    loop {
        let (m, e) = recip::recip(d);
        let got = m as f64 * (-(e as f64)).exp2();
        let want = 1.0 / d as f64;
        worst = worst.max((got - want).abs() * (e as f64).exp2());
        rel = rel.max((got / want - 1.0).abs());
        match d.checked_add(1021) {
            Some(n) => d = n,
            None => break,
        }
    }
    line(
        out,
        "recip",
        &format!("{} B ROM", recip::ROM_BYTES),
        "x in [1, 2^32) -> mantissa Q0.32, shift",
        &format!("{worst:.3} LSB (2^{:.2} relative)", rel.log2()),
    );
}

fn sine_line(out: &mut String) {
    let mut worst = 0.0f64;
    for i in 0..1u32 << 22 {
        let a = (i << 10) | (i.wrapping_mul(0x9E37) & 0x3FF);
        let x = a as f64 / 4_294_967_296.0 * std::f64::consts::TAU;
        let s = sine::sin(Angle(a)).to_bits() as f64 - x.sin() * Q30;
        let c = sine::cos(Angle(a)).to_bits() as f64 - x.cos() * Q30;
        worst = worst.max(s.abs()).max(c.abs());
    }
    line(
        out,
        "sin, cos",
        &format!("{} B ROM", sine::ROM_BYTES),
        "Angle (2^32 a turn) -> Unit Q2.30",
        &format!("{worst:.3} LSB (2^{:.1})", (worst / Q30).log2()),
    );
}

/// The report printed by `phong-sim tables`.
pub fn report() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "ROM tables of phong, measured now against f64. Total ROM: {} bytes.\n\
         Sparser sweeps than the unit tests: rsqrt and recip every 1021st input, fresnel5\n\
         every 997th, sin/cos 2^22 angles, pow_unit 1282 points and PowTable up to 2177\n\
         points for every exponent 1..=1024; every input for rsqrt_fast, fresnel5_fast and\n\
         the compensation tables.",
        phong::rom::ROM_BYTES
    );
    line(
        &mut out,
        "table",
        "size",
        "domain and formats",
        "worst error",
    );
    rsqrt_lines(&mut out);
    pow_lines(&mut out);
    reflect_lines(&mut out);
    gamma_lines(&mut out);
    recip_line(&mut out);
    sine_line(&mut out);
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn report_has_a_line_per_table() {
        let r = super::report();
        for name in [
            "rsqrt_fast",
            "PowTable",
            "fresnel5",
            "Compensation 31",
            "recip",
            "sin",
        ] {
            assert!(r.contains(name), "{name}");
        }
    }
}
