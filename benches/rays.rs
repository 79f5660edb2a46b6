//! Closest-hit and shadow rays per second against the cornell-box triangles and a ~100k-triangle mesh, on
//! two threads. Throughput is reported in elements (rays).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use photon_core::World;
use photon_core::geometry::Ray;
use photon_core::math::{Rng, sample_uniform_sphere};
use photon_core::scene::{ShapeGeometry, TriMesh};
use rayon::prelude::*;
use std::path::Path;

const RAYS: usize = 1 << 18;

/// A bumpy UV sphere of `2 · n · n` triangles.
fn bumpy_sphere(n: u32) -> TriMesh {
    let mut m = TriMesh::default();
    for i in 0..=n {
        for j in 0..=n {
            let th = std::f32::consts::PI * i as f32 / n as f32;
            let ph = std::f32::consts::TAU * j as f32 / n as f32;
            let r = 0.5 + 0.03 * (7.0 * th).sin() * (5.0 * ph).cos();
            m.positions
                .push(Vec3::new(th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()) * r);
        }
    }
    for i in 0..n {
        for j in 0..n {
            let a = i * (n + 1) + j;
            let b = a + n + 1;
            m.indices.push([a, b, a + 1]);
            m.indices.push([a + 1, b, b + 1]);
        }
    }
    m
}

fn rays(seed: u64) -> Vec<Ray> {
    // Origins inside the box, random directions: incoherent, like photon paths.
    let mut rng = Rng::stream(seed, 0, 0);
    (0..RAYS)
        .map(|_| {
            let o = Vec3::new(
                rng.next_f32() * 1.6 - 0.8,
                rng.next_f32() * 1.6 - 0.8,
                rng.next_f32() * 1.6 - 0.8,
            );
            Ray::new(o, sample_uniform_sphere(rng.next_2d()))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cornell = photon_scene::load_file(&root.join("scenes/cornell-box.xml"), &[]).unwrap();
    let mut big = cornell.clone();
    let mesh = bumpy_sphere(224);
    big.shapes.push(photon_core::scene::Shape {
        name: "mesh".into(),
        geometry: ShapeGeometry::Mesh(mesh),
        bsdf: 0,
        emission: None,
        interior: None,
        exterior: None,
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let rs = rays(1);
    let mut g = c.benchmark_group("rays");
    g.throughput(Throughput::Elements(RAYS as u64));
    g.sample_size(20);
    for (name, scene) in [("cornell-box", cornell), ("mesh-100k", big)] {
        let world = World::new(scene);
        println!("{name}: {} primitives", world.geometry.primitive_count());
        g.bench_function(name, |b| {
            b.iter(|| {
                pool.install(|| {
                    rs.par_iter()
                        .filter(|r| world.geometry.intersect(r).is_some())
                        .count()
                })
            })
        });
        // Shadow rays: the same rays cut to length 1, any hit ends the search (as in
        // tools/mitsuba_rays.py's `ray_test`).
        let shadow: Vec<Ray> = rs.iter().map(|r| Ray { t_max: 1.0, ..*r }).collect();
        g.bench_function(format!("{name}/shadow"), |b| {
            b.iter(|| {
                pool.install(|| {
                    shadow
                        .par_iter()
                        .filter(|r| world.geometry.unoccluded(r))
                        .count()
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
