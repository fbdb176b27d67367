//! Random and mutated scene files: the loader must give a clear error or a scene, never a
//! panic; a scene that loads must convert or fail with a clear error, and then render with
//! the core and the reference without panicking (overflow checks on).
#![no_main]

use libfuzzer_sys::fuzz_target;
use phong_sim::{convert::CoreScene, core_render, reference, scene};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut s) = scene::parse_scene(text, Path::new("/nonexistent"), "fuzz.json") else {
        return;
    };
    // Keep a case fast: the picture's size does not change the arithmetic per pixel.
    s.width = s.width.min(48);
    s.height = s.height.min(48);
    if s.objects.iter().map(|o| o.mesh.faces.len()).sum::<usize>() > 4096 {
        return;
    }
    let Ok(core) = CoreScene::new(&s) else { return };
    for tier in [
        core_render::TierChoice::Exact,
        core_render::TierChoice::Fast,
    ] {
        if let Ok(img) = core_render::render(&s, &core, tier) {
            assert_eq!(img.out_of_bounds, 0);
            let _ = reference::render_on(&s, &img.coverage);
        }
    }
});
