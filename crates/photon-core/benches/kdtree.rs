//! The photon map's kd-tree against kiddo (the fastest maintained Rust kd-tree) and brute force.
//!
//! Points follow a clustered distribution like cornell-glass's photons: uniform on the five walls
//! of a [-1, 1]³ box and on two spheres, plus a dense caustic spot on the floor. Queries are drawn
//! from the same distribution; k = 100 within a maximum radius of 0.25, the photon-map pattern.
//! Group `knn`: functions `photon`, `kiddo`, `brute` (≤ 100 000); group `build`: `photon`,
//! `kiddo`; parameter = photon count.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use photon_core::kdtree::synthetic::cornell_like_points;
use photon_core::kdtree::{KdTree, NearestPhotons};
use photon_core::math::Rgb;
use photon_core::observe::NoObserver;
use photon_core::photon::{PathKind, Photon};
use std::hint::black_box;
use std::num::NonZero;

const K: usize = 100;
const MAX_D2: f32 = 0.25 * 0.25;
const QUERIES: usize = 1000;

fn points(n: usize, seed: u64) -> Vec<Vec3> {
    cornell_like_points(n, seed)
}

fn photons(pts: &[Vec3]) -> Vec<Photon> {
    pts.iter()
        .map(|&p| Photon::new(p, Rgb::ONE, Vec3::Y, Vec3::Y, PathKind::Indirect, 1))
        .collect()
}

fn bench_knn(c: &mut Criterion) {
    let queries = points(QUERIES, 99);
    let mut g = c.benchmark_group("knn");
    g.throughput(Throughput::Elements(QUERIES as u64));
    for n in [10_000usize, 100_000, 1_000_000] {
        let pts = points(n, 1);
        let tree = KdTree::balance(photons(&pts), &NoObserver);
        let mut out = NearestPhotons::new(K);
        g.bench_with_input(BenchmarkId::new("photon", n), &n, |b, _| {
            b.iter(|| {
                let mut s = 0.0f32;
                for q in &queries {
                    tree.locate_nearest(*q, K, MAX_D2, |_| Ok(()), &NoObserver, &mut out);
                    s += out.max_d2();
                }
                black_box(s)
            })
        });
        let arr: Vec<[f32; 3]> = pts.iter().map(|p| p.to_array()).collect();
        let kd: ImmutableKdTree<f32, 3> = ImmutableKdTree::new_from_slice(&arr).unwrap();
        g.bench_with_input(BenchmarkId::new("kiddo", n), &n, |b, _| {
            b.iter(|| {
                let mut s = 0.0f32;
                for q in &queries {
                    let r = kd
                        .query(&q.to_array())
                        .nearest_n::<SquaredEuclidean<f32>>(NonZero::new(K).unwrap())
                        .within(MAX_D2)
                        .execute();
                    s += r.last().map_or(0.0, |x| x.distance);
                }
                black_box(s)
            })
        });
        if n <= 100_000 {
            let mut d2 = vec![0f32; n];
            g.bench_with_input(BenchmarkId::new("brute", n), &n, |b, _| {
                b.iter(|| {
                    let mut s = 0.0f32;
                    for q in &queries {
                        for (d, p) in d2.iter_mut().zip(&pts) {
                            *d = p.distance_squared(*q);
                        }
                        let (_, kth, _) = d2.select_nth_unstable_by(K - 1, f32::total_cmp);
                        s += kth.min(MAX_D2);
                    }
                    black_box(s)
                })
            });
        }
    }
    g.finish();
}

fn bench_build(c: &mut Criterion) {
    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    for n in [10_000usize, 100_000, 1_000_000] {
        let pts = points(n, 1);
        let ph = photons(&pts);
        g.bench_with_input(BenchmarkId::new("photon", n), &n, |b, _| {
            b.iter(|| black_box(KdTree::balance(ph.clone(), &NoObserver)))
        });
        let arr: Vec<[f32; 3]> = pts.iter().map(|p| p.to_array()).collect();
        g.bench_with_input(BenchmarkId::new("kiddo", n), &n, |b, _| {
            b.iter(|| black_box(ImmutableKdTree::<f32, 3>::new_from_slice(&arr).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_knn, bench_build);
criterion_main!(benches);
