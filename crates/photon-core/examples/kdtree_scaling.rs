//! Scaling of the photon kd-tree from 10⁴ to 10⁷ photons: build time and time per k-nearest
//! query (k = 100, max radius 0.25, the cornell-like distribution), one thread for queries.
//!
//! `cargo run --release -p photon-core --example kdtree_scaling -- [MAX_N] [CSV] [SVG]`
//! writes the table as CSV and a log-log plot as SVG (the book's figure). Run it under
//! `/usr/bin/time -v` for the peak memory.

use glam::Vec3;
use photon_core::kdtree::synthetic::cornell_like_points;
use photon_core::kdtree::{KdTree, NearestPhotons};
use photon_core::math::Rgb;
use photon_core::observe::NoObserver;
use photon_core::photon::{PathKind, Photon};
use std::fmt::Write as _;
use std::time::Instant;

const QUERIES: usize = 100_000;

struct Row {
    n: usize,
    build_s: f64,
    query_us: f64,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let max_n: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let csv = args
        .get(2)
        .cloned()
        .unwrap_or_else(|| "kdtree-scaling.csv".into());
    let svg = args
        .get(3)
        .cloned()
        .unwrap_or_else(|| "kdtree-scaling.svg".into());
    let queries = cornell_like_points(QUERIES, 99);
    let mut rows = Vec::new();
    let mut n = 10_000usize;
    while n <= max_n {
        let photons: Vec<Photon> = cornell_like_points(n, 1)
            .into_iter()
            .map(|p| Photon::new(p, Rgb::ONE, Vec3::Y, Vec3::Y, PathKind::Indirect, 1))
            .collect();
        let t = Instant::now();
        let tree = KdTree::balance(photons, &NoObserver);
        let build_s = t.elapsed().as_secs_f64();
        let mut out = NearestPhotons::new(100);
        let t = Instant::now();
        let mut found = 0usize;
        for q in &queries {
            tree.locate_nearest(*q, 100, 0.0625, |_| Ok(()), &NoObserver, &mut out);
            found += out.len();
        }
        let query_us = t.elapsed().as_secs_f64() / QUERIES as f64 * 1e6;
        println!(
            "n {n:>9}  build {build_s:>8.4} s  query {query_us:>7.3} µs  (mean found {:.1})",
            found as f64 / QUERIES as f64
        );
        rows.push(Row {
            n,
            build_s,
            query_us,
        });
        drop(tree);
        n = if n.to_string().starts_with('1') {
            n * 3
        } else {
            n / 3 * 10
        };
    }
    let mut text = String::from("photons,build_s,query_us\n");
    for r in &rows {
        writeln!(text, "{},{:.6},{:.4}", r.n, r.build_s, r.query_us).unwrap();
    }
    std::fs::write(&csv, text).expect("write CSV");
    std::fs::write(&svg, plot(&rows)).expect("write SVG");
    println!("wrote {csv} and {svg}");
}

/// A log-log plot of both series against n, with the n log n and log n reference slopes.
fn plot(rows: &[Row]) -> String {
    let (w, h, m) = (640.0, 420.0, 60.0);
    let lx = |n: f64| m + (n.log10() - 4.0) / 3.0 * (w - 2.0 * m);
    // One y axis in decades of microseconds covering both series.
    let vals: Vec<f64> = rows
        .iter()
        .flat_map(|r| [r.build_s * 1e6, r.query_us])
        .collect();
    let (lo, hi) = (
        vals.iter()
            .cloned()
            .fold(f64::MAX, f64::min)
            .log10()
            .floor(),
        vals.iter().cloned().fold(0.0, f64::max).log10().ceil(),
    );
    let ly = |v: f64| h - m - (v.log10() - lo) / (hi - lo) * (h - 2.0 * m);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#
    );
    for d in 4..=7 {
        let x = lx(10f64.powi(d));
        write!(s, r##"<line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="#ddd"/><text x="{x}" y="{}" text-anchor="middle">10^{d}</text>"##, m, h - m, h - m + 18.0).unwrap();
    }
    for e in lo as i32..=hi as i32 {
        let y = ly(10f64.powi(e));
        let label = match e {
            0..=2 => format!("{} µs", 10i64.pow(e as u32)),
            3..=5 => format!("{} ms", 10i64.pow(e as u32 - 3)),
            _ => format!("{} s", 10i64.pow(e as u32 - 6)),
        };
        write!(s, r##"<line x1="{m}" y1="{y}" x2="{}" y2="{y}" stroke="#ddd"/><text x="{}" y="{}" text-anchor="end">{label}</text>"##, w - m, m - 6.0, y + 4.0).unwrap();
    }
    let series = |pts: Vec<(f64, f64)>, color: &str| -> String {
        let d: Vec<String> = pts
            .iter()
            .map(|(n, v)| format!("{:.1},{:.1}", lx(*n), ly(*v)))
            .collect();
        let mut out = format!(
            r#"<polyline fill="none" stroke="{color}" stroke-width="2" points="{}"/>"#,
            d.join(" ")
        );
        for (n, v) in pts {
            write!(
                out,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{color}"/>"#,
                lx(n),
                ly(v)
            )
            .unwrap();
        }
        out
    };
    s += &series(
        rows.iter().map(|r| (r.n as f64, r.build_s * 1e6)).collect(),
        "#c0392b",
    );
    s += &series(
        rows.iter().map(|r| (r.n as f64, r.query_us)).collect(),
        "#2471a3",
    );
    // Reference slopes through the 10⁵ point (at 10⁴ fewer than k photons lie within the radius):
    // n log n for the build, log n for the query.
    if let Some(f) = rows.iter().find(|r| r.n >= 100_000).or(rows.first()) {
        let nl = |n: f64| n * n.log2();
        s += &format!(
            r##"<polyline fill="none" stroke="#c0392b" stroke-dasharray="4 4" points="{}"/>"##,
            rows.iter()
                .map(|r| format!(
                    "{:.1},{:.1}",
                    lx(r.n as f64),
                    ly(f.build_s * 1e6 * nl(r.n as f64) / nl(f.n as f64))
                ))
                .collect::<Vec<_>>()
                .join(" ")
        );
        s += &format!(
            r##"<polyline fill="none" stroke="#2471a3" stroke-dasharray="4 4" points="{}"/>"##,
            rows.iter()
                .map(|r| format!(
                    "{:.1},{:.1}",
                    lx(r.n as f64),
                    ly(f.query_us * (r.n as f64).log2() / (f.n as f64).log2())
                ))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    write!(s, r##"<text x="{}" y="24" text-anchor="middle" font-size="14">photon kd-tree: build (red) and one k=100 query (blue) vs photons; dashed: n log n and log n</text><text x="{}" y="{}" text-anchor="middle">photons</text></svg>"##, w / 2.0, w / 2.0, h - 12.0).unwrap();
    s
}
