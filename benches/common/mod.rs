//! What the side-by-side benchmarks share.

/// Times `a` and `b` alternately for `rounds` rounds (one under `cargo test --benches`, which
/// runs every benchmark once without `--bench`), alternating which runs first so neither
/// always finds the caches warm, and prints `name: label = ` the median of the per-round
/// ratios a / b and the range of the middle half. A shared machine drifts over the minutes
/// criterion's one-after-the-other runs take; ratios of neighbouring runs do not.
pub fn interleaved(
    name: &str,
    label: &str,
    rounds: usize,
    mut a: impl FnMut(),
    mut b: impl FnMut(),
) {
    let time = |f: &mut dyn FnMut()| {
        let t = std::time::Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let rounds = if std::env::args().any(|a| a == "--bench") {
        rounds.max(1)
    } else {
        1
    };
    let mut ratios: Vec<f64> = (0..rounds)
        .map(|r| {
            if r % 2 == 0 {
                let ta = time(&mut a);
                ta / time(&mut b)
            } else {
                let tb = time(&mut b);
                time(&mut a) / tb
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let at = |q: usize| ratios[q * (rounds - 1) / 4];
    println!(
        "{name}: {label} = {:.3} (middle half {:.3}..{:.3})",
        at(2),
        at(1),
        at(3)
    );
}
