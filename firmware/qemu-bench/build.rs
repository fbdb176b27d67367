//! Picks the QEMU machine's memory map by target: thumbv6m -> micro:bit (with feature
//! `frame240`: MPS2-AN385, which runs the same ARMv6-M code with 4 MB of RAM; feature
//! `bands` stays on the micro:bit), thumbv7em -> MPS2-AN386; and links with cortex-m-rt's
//! link.x.

use std::{env, fs, path::PathBuf};

fn main() {
    let target = env::var("TARGET").unwrap_or_default();
    let frame240 = env::var_os("CARGO_FEATURE_FRAME240").is_some();
    let bands = env::var_os("CARGO_FEATURE_BANDS").is_some();
    if frame240 && bands {
        panic!("features `frame240` and `bands` are two images: build one at a time");
    }
    let memory: &[u8] = if target.starts_with("thumbv6m") && frame240 {
        include_bytes!("memory-an385.x")
    } else if target.starts_with("thumbv6m") {
        include_bytes!("memory-microbit.x")
    } else if target.starts_with("thumbv7em") {
        include_bytes!("memory-an386.x")
    } else {
        // A host `cargo check --workspace` builds this script too; it never links there.
        b""
    };
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    fs::write(out.join("memory.x"), memory).expect("write memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    if target.starts_with("thumbv") {
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
    }
    println!("cargo:rerun-if-changed=memory-microbit.x");
    println!("cargo:rerun-if-changed=memory-an386.x");
    println!("cargo:rerun-if-changed=memory-an385.x");
    println!("cargo:rerun-if-changed=build.rs");
}
