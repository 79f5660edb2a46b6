//! Gather: the k nearest admitted photons for an estimate, from every tree of a map, with a
//! first guess of the radius from the query before (see [`gather_with_hint`]).

use super::GatherQuery;
use crate::kdtree::NearestPhotons;
use crate::observe::{Observer, Rejection};
use crate::photon::{Photon, PhotonMap, encode_normal_code};

/// Gather: the k nearest admitted photons of the wanted kind(s) from the map's trees.
pub fn gather<O: Observer>(
    map: &PhotonMap,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
) {
    gather_among(map, q, obs, scratch, |_| Ok(()));
}

/// [`gather`] among the photons `more` also admits (after the query's own tests): the
/// visibility test's ([`super::sight`]).
pub(crate) fn gather_among<O: Observer>(
    map: &PhotonMap,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    more: impl Fn(&Photon) -> Result<(), Rejection>,
) {
    scratch.reset(q.k);
    let code = encode_normal_code(q.n);
    for part in &map.parts {
        if q.kind.is_none_or(|k| k == part.kind) {
            part.tree.locate_nearest_more(
                q.p,
                q.max_d2,
                q.stretch(),
                |ph| q.admit_coded(ph, code).and_then(|()| more(ph)),
                obs,
                scratch,
                part.offset,
            );
        }
    }
}

/// Gathers with a first guess of the radius: `hint` is the squared radius the previous nearby
/// query needed (0 for none). If k photons lie within the guess they are exactly the k nearest
/// (everything outside is farther); otherwise the search is repeated with the full radius. The
/// guess saves most of the work of a search that starts with a far too large sphere. `hint` is
/// updated for the next query; the eye pass resets it at every tile, so results do not depend on
/// how tiles are spread over threads.
pub fn gather_with_hint<O: Observer>(
    map: &PhotonMap,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
) {
    gather_with_hint_among(map, q, obs, scratch, hint, |_| Ok(()));
}

/// [`gather_with_hint`] among the photons `more` also admits (see [`gather_among`]).
pub(crate) fn gather_with_hint_among<O: Observer>(
    map: &PhotonMap,
    q: &GatherQuery,
    obs: &O,
    scratch: &mut NearestPhotons,
    hint: &mut f32,
    more: impl Fn(&Photon) -> Result<(), Rejection>,
) {
    let mut done = false;
    let mut guess = *hint;
    // A guess that falls short is grown once by what it found (on a surface the count grows
    // with r²) before the whole maximum radius is searched: a search with a radius far too
    // large keeps and selects many more candidates than it needs (a quarter of the guesses
    // fall short, at the silhouettes and corners a walk of pixels crosses).
    for _ in 0..2 {
        if !(guess > 0.0 && guess < q.max_d2) {
            break;
        }
        gather_among(
            map,
            &GatherQuery {
                max_d2: guess,
                ..*q
            },
            obs,
            scratch,
            &more,
        );
        done = scratch.is_full();
        if done {
            break;
        }
        let found = scratch.len().max(1) as f32;
        guess *= (HINT_GROWTH * q.k as f32 / found).max(2.0);
    }
    if !done {
        gather_among(map, q, obs, scratch, &more);
    }
    *hint = next_hint(scratch, q.max_d2);
}

/// The next nearby query's first guess of r² over the last query's r² (1.1², so 1.1 × the
/// radius). Measured on the render bench and at one sample per pixel: 1.1², 1.15 and 1.3
/// within 1–2 % of it.
pub(crate) const HINT_GROWTH: f32 = 1.21;

/// The radius guess for the next nearby query after a gather left `scratch`: 1.1 × this radius.
/// Neighbouring queries need nearly the same radius; a larger margin gathers more candidates
/// than it saves retries (measured: 1.5× took 25 % longer).
pub(crate) fn next_hint(scratch: &NearestPhotons, max_d2: f32) -> f32 {
    if scratch.is_full() {
        (scratch.max_d2() * HINT_GROWTH).min(max_d2)
    } else {
        max_d2
    }
}
