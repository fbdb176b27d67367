//! Criterion benchmarks of the shading on the host: every variant of
//! `phong_tests::variants` (the core's four models, both tiers, three pixel formats; the f32
//! version of the same algorithm with std or micromath maths; euc; the f64 reference) on the
//! same scenes.
//!
//! One frame is what is timed: `Frame::new` and one `Canvas::draw` into a `Framebuffer`, no
//! depth buffer, for the core; a whole frame for the others. Throughput is in pixels shaded
//! per frame (`stats.pixels`), so criterion's `thrpt` inverted is the time per pixel; on
//! `dense-sphere-96` it is in triangles drawn (`stats.drawn`), the per-triangle cost. The
//! counts of each variant are printed first. Time is the thread's CPU time (see
//! `phong_tests::measure`): on a shared machine wall time counts other processes too.
//!
//! `cargo bench --bench shading` (about 2 minutes), `-- --quick`, or a filter such as
//! `-- phong-exact`. `scripts/bench-host.sh` makes the report from the same code.

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use phong_tests::variants::{all, scenes, Variant};
use std::time::Duration;

/// Thread CPU time as a criterion measurement (values in ns, formatted as durations).
struct ThreadCpu;

static WALL: WallTime = WallTime;

impl Measurement for ThreadCpu {
    type Intermediate = ThreadTime;
    type Value = Duration;
    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }
    fn end(&self, t: ThreadTime) -> Duration {
        t.elapsed()
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}

fn shading(c: &mut Criterion<ThreadCpu>) {
    for (scene_name, scene) in scenes() {
        let per_triangle = scene_name.starts_with("dense");
        let mut group = c.benchmark_group(scene_name);
        for v in all() {
            let mut r = match v.prepare(&scene) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("{scene_name}: {} left out: {e}", v.name());
                    continue;
                }
            };
            let counts = r.frame();
            println!(
                "{scene_name}/{}: {} px, {} triangles per frame",
                v.name(),
                counts.pixels,
                counts.triangles
            );
            let n = if per_triangle {
                counts.triangles
            } else {
                counts.pixels
            };
            group.throughput(Throughput::Elements(n.max(1) as u64));
            if v == Variant::Reference {
                // About 1 ms per 10 kpx: ten samples are plenty.
                group.sample_size(10);
            }
            group.bench_function(v.name(), |b| b.iter(|| r.frame()));
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .with_measurement(ThreadCpu)
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = shading
}
criterion_main!(benches);
