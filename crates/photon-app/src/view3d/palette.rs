//! Colours of the path events, the verdicts and the kd-tree levels (also the legend's).

use photon_core::estimate::Verdict;
use photon_core::observe::BounceEvent;
use photon_core::photon::chain::{ChainStep, Proposal};
use photon_core::photon::{MapKind, PathKind};

/// A path segment's colour: the event at its end.
pub fn event(e: BounceEvent) -> [u8; 4] {
    match e {
        BounceEvent::Reflect => [90, 150, 255, 255],
        BounceEvent::Refract => [0, 230, 230, 255],
        BounceEvent::Diffuse => [110, 230, 90, 255],
        BounceEvent::Scatter => [250, 170, 60, 255],
        BounceEvent::Absorb => [240, 70, 50, 255],
        BounceEvent::Escape => [140, 140, 140, 255],
        BounceEvent::BackFace | BounceEvent::MaxDepth => [90, 90, 90, 255],
    }
}

/// An adaptive-tracing proposal's colour: exchanged in from the uniform chain, a mutation or
/// fresh tail the chain moved to, or rejected (the chain stayed where it was).
pub fn proposal(step: &ChainStep) -> [u8; 4] {
    match (step.accepted, step.proposal) {
        (true, Proposal::Uniform) => EXCHANGED,
        (true, Proposal::Mutation | Proposal::Tail { .. }) => MUTATED,
        (false, _) => REJECTED,
    }
}

/// A uniform proposal the visible chain took (an exchange).
pub const EXCHANGED: [u8; 4] = [60, 235, 90, 255];
/// A mutation or fresh tail the chain accepted.
pub const MUTATED: [u8; 4] = [255, 190, 40, 255];
/// A rejected proposal.
pub const REJECTED: [u8; 4] = [200, 60, 60, 255];

/// Where a path stored a photon.
pub const STORE: [u8; 4] = [255, 230, 60, 255];

/// A gather-sphere photon's colour.
pub fn verdict(v: Verdict) -> [u8; 4] {
    use Verdict::*;
    match v {
        Used => [60, 235, 90, 255],
        WrongSide => [255, 160, 30, 255],
        BehindWall => [40, 220, 235, 255],
        NormalDisagrees => [255, 40, 40, 255],
        OtherKind => [125, 95, 175, 255],
        OutsideRadius => [150, 150, 150, 255],
    }
}

/// A photon's colour by path kind.
pub fn kind(k: PathKind) -> [u8; 4] {
    match k {
        PathKind::Direct => [255, 240, 180, 255],
        PathKind::Indirect => [110, 170, 255, 255],
        PathKind::Caustic => [255, 80, 200, 255],
    }
}

/// A volume photon's colour in the by-map view, whatever its path kind: orange, apart from
/// every surface kind (a volume caustic photon a deeper orange).
pub fn volume(map: MapKind) -> [u8; 4] {
    if map == MapKind::VolumeCaustic {
        [255, 120, 40, 255]
    } else {
        [250, 170, 60, 255]
    }
}

/// A photon's colour by bounce count (8 and more share the last): white for direct light,
/// then yellow through red and violet to blue and cyan.
#[rustfmt::skip]
pub fn bounce(b: u32) -> [u8; 4] {
    const P: [[u8; 4]; 8] = [
        [255, 255, 255, 255], [255, 220, 60, 255], [255, 140, 40, 255], [240, 60, 60, 255],
        [220, 60, 200, 255], [130, 80, 255, 255], [60, 140, 255, 255], [60, 220, 220, 255],
    ];
    P[(b as usize).min(7)]
}

/// kd-tree split planes by depth (away from the path colours, so both read at once).
#[rustfmt::skip]
pub fn level(d: u32) -> [u8; 4] {
    const P: [[u8; 4]; 6] = [
        [255, 90, 255, 255], [255, 165, 40, 255], [245, 245, 120, 255],
        [120, 255, 215, 255], [190, 150, 255, 255], [255, 130, 165, 255],
    ];
    P[d as usize % 6]
}

/// The highlighted kd-tree cell.
pub const SELECTED: [u8; 4] = [255, 255, 255, 255];
