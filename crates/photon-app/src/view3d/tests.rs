//! Unit tests of the 3D view.

use super::coprime_stride;

#[test]
fn the_stride_visits_every_photon_once() {
    for n in [1usize, 2, 3, 10, 97, 1000, 4096] {
        let s = coprime_stride(n);
        let mut seen = vec![false; n];
        let mut i = 0;
        for _ in 0..n {
            assert!(!seen[i]);
            seen[i] = true;
            i = (i + s) % n;
        }
    }
}
