//! Random and mutated OBJ files: a mesh or a clear error (file and line), never a panic; a
//! mesh that loads gives its triangles and normals by every method without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use phong_sim::scene::{self, NormalMethod};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match scene::parse_obj(text, "fuzz.obj") {
        Ok(mesh) => {
            let _ = mesh.triangles();
            for m in [
                NormalMethod::File,
                NormalMethod::Average,
                NormalMethod::Area,
                NormalMethod::Edges,
            ] {
                let _ = mesh.corner_normals(m);
            }
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.obj: ")),
    }
});
