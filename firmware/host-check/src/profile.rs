//! `host-check profile`: where the per-pixel instructions go, from a QEMU execution trace.
//!
//! Input: QEMU's `-d in_asm,exec,nochain` log of a `BENCH_ONLY` firmware run (every
//! translated block's instructions once, then one line per executed block), the run's own
//! semihosting output (its `CASE` lines, for the pixel counts), and `llvm-nm -S --radix=d -C`
//! of the image (function ranges). The trace is cut where `bench_mark` runs (once before each
//! case). For each stretch-1 / stretch-2 pair of patch cases, the difference of the executed
//! counts of every instruction over the difference of the pixels gives its per-pixel count:
//! per function, per instruction class, and the listing of the hot instructions.

use std::collections::{BTreeMap, HashMap};

struct Insn {
    addr: u32,
    text: String,
}

/// Per-address execution counts of one segment of the trace.
type Counts = HashMap<u32, u64>;

fn parse_hex(s: &str) -> Option<u32> {
    u32::from_str_radix(s.trim_start_matches("0x"), 16).ok()
}

/// Reads the trace into per-segment counts and the text of every instruction seen.
fn read_trace(
    path: &str,
    mark: u32,
    end: u32,
) -> Result<(Vec<Counts>, HashMap<u32, String>), String> {
    use std::io::BufRead;
    let file = std::fs::File::open(path).map_err(|e| format!("{path}: {e}"))?;
    let mut blocks: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let mut pending: Option<Vec<Insn>> = None;
    let mut reading: Option<Vec<Insn>> = None;
    let mut texts: HashMap<u32, String> = HashMap::new();
    let mut segs: Vec<Counts> = Vec::new();
    let mut cur: Counts = HashMap::new();
    let mut active = false;
    for line in std::io::BufReader::new(file).lines() {
        let line = line.map_err(|e| format!("{path}: {e}"))?;
        let line = line.as_str();
        if let Some(r) = reading.as_mut() {
            // "0x000003c0:  b580       push     {r7, lr}"
            if let Some((a, rest)) = line.split_once(':') {
                if let Some(addr) = parse_hex(a.trim()) {
                    let rest = rest.trim();
                    // Drop the encoding column (hex digits and spaces up to the mnemonic).
                    let mut parts = rest.splitn(2, "  ");
                    let _bytes = parts.next();
                    let asm = parts.next().unwrap_or("").trim().to_string();
                    r.push(Insn { addr, text: asm });
                    continue;
                }
            }
            if line.trim().is_empty() {
                pending = reading.take();
            }
            continue;
        }
        if line.starts_with("IN:") {
            reading = Some(Vec::new());
            continue;
        }
        if let Some(rest) = line.strip_prefix("Trace ") {
            // "Trace 0: 0x7f.. [00000000/0000a6b4/00000080/ff000000] sym"
            let Some(inner) = rest
                .split_once('[')
                .and_then(|(_, r)| r.split_once(']'))
                .map(|(i, _)| i)
            else {
                continue;
            };
            let f: Vec<&str> = inner.split('/').collect();
            if f.len() < 4 {
                continue;
            }
            let (Some(pc), Some(cflags)) = (parse_hex(f[1]), parse_hex(f[3])) else {
                continue;
            };
            if let Some(p) = pending.take() {
                if p.first().map(|i| i.addr) == Some(pc) {
                    for i in &p {
                        texts.entry(i.addr).or_insert_with(|| i.text.clone());
                    }
                    blocks.insert((pc, cflags), p.iter().map(|i| i.addr).collect());
                } else {
                    pending = Some(p);
                }
            }
            if pc == mark {
                active = true;
                continue;
            }
            if pc == end {
                active = false;
                segs.push(std::mem::take(&mut cur));
                continue;
            }
            if !active {
                continue;
            }
            match blocks.get(&(pc, cflags)) {
                Some(b) => {
                    for &a in b {
                        *cur.entry(a).or_insert(0) += 1;
                    }
                }
                None => {
                    return Err(format!(
                        "{path}: block at {pc:#x} executed before it was logged"
                    ))
                }
            }
        }
    }
    Ok((segs, texts))
}

/// Function ranges from `llvm-nm -S --radix=d -C`.
fn read_symbols(path: &str) -> Result<Vec<(u32, u32, String)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut v = Vec::new();
    for line in text.lines() {
        let mut it = line.splitn(4, ' ');
        let (Some(a), Some(s), Some(kind), Some(name)) =
            (it.next(), it.next(), it.next(), it.next())
        else {
            continue;
        };
        if !kind.eq_ignore_ascii_case("t") {
            continue;
        }
        let (Ok(a), Ok(s)) = (a.parse::<u32>(), s.parse::<u32>()) else {
            continue;
        };
        let name = match name.rfind("::h") {
            Some(i) if name.len() - i == 19 => &name[..i],
            _ => name,
        };
        v.push((a & !1, s, name.to_string()));
    }
    v.sort();
    Ok(v)
}

fn symbol_of(syms: &[(u32, u32, String)], addr: u32) -> String {
    let i = syms.partition_point(|s| s.0 <= addr);
    if i > 0 {
        let (a, s, n) = &syms[i - 1];
        if addr < a + s.max(&1) {
            return n.clone();
        }
    }
    format!("?{addr:#x}")
}

fn class(text: &str) -> &'static str {
    let m = text.split_whitespace().next().unwrap_or("");
    let m = m.trim_end_matches(".w").trim_end_matches(".n");
    if m.starts_with("bl")
        && !m.starts_with("bls")
        && !m.starts_with("blt")
        && !m.starts_with("ble")
    {
        "call"
    } else if m == "bx" || m == "blx" || m.starts_with("pop") && text.contains("pc") {
        "return"
    } else if m.starts_with('b') && !m.starts_with("bic") {
        "branch"
    } else if m.starts_with("ldr")
        || m.starts_with("ldm")
        || m.starts_with("pop")
        || m.starts_with("vldr")
        || m.starts_with("vpop")
    {
        "load"
    } else if m.starts_with("str")
        || m.starts_with("stm")
        || m.starts_with("push")
        || m.starts_with("vstr")
        || m.starts_with("vpush")
    {
        "store"
    } else if m.contains("mul")
        || m.starts_with("mla")
        || m.starts_with("mls")
        || m.starts_with("smla")
        || m.starts_with("umla")
        || m.starts_with("vmul")
    {
        "multiply"
    } else if m.starts_with("cmp")
        || m.starts_with("cmn")
        || m.starts_with("tst")
        || m.starts_with("it")
        || m.starts_with("vcmp")
        || m.starts_with("vmrs")
    {
        "compare"
    } else if m.starts_with("mov") || m.starts_with("mvn") || m.starts_with("vmov") || m == "cpy" {
        "move"
    } else if m.starts_with('v') {
        "fpu"
    } else {
        "alu"
    }
}

/// Runs the analysis; prints the report.
pub fn profile(args: &[String]) -> Result<(), String> {
    let [trace, stdout, nm, ..] = args else {
        return Err("usage: host-check profile TRACE.log STDOUT.log NM.txt".into());
    };
    let syms = read_symbols(nm)?;
    let find = |name: &str| {
        syms.iter()
            .find(|s| s.2 == name)
            .map(|s| s.0)
            .ok_or(format!("no {name} symbol"))
    };
    let (segs, texts) = read_trace(trace, find("bench_mark")?, find("bench_mark_end")?)?;
    let out = std::fs::read_to_string(stdout).map_err(|e| format!("{stdout}: {e}"))?;
    let cases: Vec<(String, u64)> = out
        .lines()
        .filter(|l| l.starts_with("CASE "))
        .map(|l| {
            let key: Vec<&str> = l.split_whitespace().skip(1).take(4).collect();
            let px = l
                .split_whitespace()
                .find_map(|kv| kv.strip_prefix("px="))
                .and_then(|v| v.parse().ok())
                .unwrap_or(0);
            (key.join(" "), px)
        })
        .collect();
    if segs.len() != cases.len() {
        return Err(format!(
            "{} trace segments for {} cases",
            segs.len(),
            cases.len()
        ));
    }
    let seg = |i: usize| &segs[i];
    for (i, (key, px1)) in cases.iter().enumerate() {
        if !key.contains("scene=patch-w1-") {
            continue;
        }
        let partner = key.replace("patch-w1-", "patch-w2-");
        let Some(j) = cases.iter().position(|c| c.0 == partner) else {
            continue;
        };
        let px2 = cases[j].1;
        let dpx = px2 as f64 - *px1 as f64;
        let (a, b) = (seg(i), seg(j));
        let mut per: BTreeMap<u32, f64> = BTreeMap::new();
        for (&addr, &n2) in b {
            let n1 = *a.get(&addr).unwrap_or(&0);
            let d = (n2 as f64 - n1 as f64) / dpx;
            if d != 0.0 {
                per.insert(addr, d);
            }
        }
        for (&addr, &n1) in a {
            if !b.contains_key(&addr) {
                per.insert(addr, -(n1 as f64) / dpx);
            }
        }
        let total: f64 = per.values().sum();
        println!(
            "\n## {} (stretch 2 minus stretch 1: {dpx} px): {total:.2} instructions per pixel",
            partner.replace("scene=patch-w2-", "patch-")
        );
        let mut by_fn: HashMap<String, f64> = HashMap::new();
        let mut by_class: BTreeMap<&str, f64> = BTreeMap::new();
        let mut calls: BTreeMap<String, f64> = BTreeMap::new();
        for (&addr, &d) in &per {
            let f = symbol_of(&syms, addr);
            *by_fn.entry(f.clone()).or_insert(0.0) += d;
            let t = texts.get(&addr).map(String::as_str).unwrap_or("?");
            *by_class.entry(class(t)).or_insert(0.0) += d;
            if class(t) == "call" {
                // Name the callee: "bl #0x1234" / "bl 0x1234".
                let target = t
                    .split_whitespace()
                    .nth(1)
                    .map(|s| s.trim_start_matches('#'));
                let callee = target
                    .and_then(parse_hex)
                    .map_or(t.to_string(), |a| symbol_of(&syms, a));
                *calls.entry(callee).or_insert(0.0) += d;
            }
        }
        let mut fns: Vec<_> = by_fn.into_iter().filter(|(_, d)| d.abs() >= 0.05).collect();
        fns.sort_by(|x, y| y.1.partial_cmp(&x.1).unwrap_or(std::cmp::Ordering::Equal));
        println!("  per function (instructions per pixel):");
        for (f, d) in &fns {
            println!("    {d:8.2}  {f}");
        }
        println!(
            "  per class: {}",
            by_class
                .iter()
                .filter(|(_, d)| d.abs() >= 0.05)
                .map(|(c, d)| format!("{c} {d:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !calls.is_empty() {
            println!(
                "  calls per pixel: {}",
                calls
                    .iter()
                    .filter(|(_, d)| d.abs() >= 0.01)
                    .map(|(c, d)| format!("{c} {d:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        println!("  hot instructions (executed at least 0.25 times per pixel), by address:");
        let mut last_fn = String::new();
        for (&addr, &d) in &per {
            if d < 0.25 {
                continue;
            }
            let f = symbol_of(&syms, addr);
            if f != last_fn {
                println!("    -- {f}");
                last_fn = f;
            }
            println!(
                "    {addr:08x} {d:6.2}  {}",
                texts.get(&addr).map(String::as_str).unwrap_or("?")
            );
        }
    }
    Ok(())
}
