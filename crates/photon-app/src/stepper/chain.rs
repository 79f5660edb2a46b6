//! Adaptive tracing's decisions in words: what the stepper says at each proposal of the chain.

use photon_core::photon::chain::{ChainStep, Proposal};

/// The shown form of a chain's acceptance draw (the test that steps one mutation reads it).
pub fn draw_text(draw: f32) -> String {
    format!("ξ = {draw:.4}")
}

/// The acceptance test of one of the visible chain's own proposals, in words.
fn verdict(c: &ChainStep) -> String {
    format!(
        "Acceptance a = min(1, V(new) / V(old)) = {:.0}; the draw {} {} a, so it is {}.",
        c.acceptance,
        draw_text(c.draw),
        if c.draw < c.acceptance { "<" } else { "≥" },
        if c.accepted {
            "accepted: the chain moves to the new path"
        } else {
            "rejected: the chain stays, and its path counts once more"
        }
    )
}

/// What adaptive tracing's chain decided on a proposal, in words.
pub fn chain_text(c: &ChainStep) -> String {
    let seen = if c.visible {
        "one of its photons lands where the camera's estimates read (V = 1)"
    } else {
        "none of its photons lands where the camera's estimates read (V = 0)"
    };
    match c.proposal {
        Proposal::Uniform => format!(
            "Adaptive tracing, chain {}: that was the uniform chain's fresh path (every number \
             drawn anew); {seen}. {}",
            c.chain,
            if c.accepted {
                "The two chains exchange: the visible chain jumps to it (an exchange is \
                 accepted whenever the fresh path is visible), and it counts toward N_v / N_u, \
                 the share of all paths that are visible."
            } else {
                "It only counts toward N_u; the visible chain now mutates its own path or draws it \
                 a fresh tail instead."
            }
        ),
        Proposal::Tail { bounce } => format!(
            "Adaptive tracing, chain {}: that was a fresh tail of the visible chain's path, its \
             numbers from segment {bounce} (a bounce, or in a medium a stretch of flight) on drawn \
             anew and those before kept; {seen}. {} A path that came through the gap before \
             segment {bounce} stays visible, so such tails are accepted and move the photons the \
             camera sees far at once.",
            c.chain,
            verdict(c)
        ),
        Proposal::Mutation => format!(
            "Adaptive tracing, chain {}: that was a mutation of the visible chain's path, every \
             number moved by up to d = {:.4}; {seen}. {} The size d adapts toward 23.4 % \
             accepted.",
            c.chain,
            c.size,
            verdict(c)
        ),
    }
}
