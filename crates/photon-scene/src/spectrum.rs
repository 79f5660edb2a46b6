//! `<spectrum>` values, converted to linear sRGB as Mitsuba 3's RGB variants convert them: a
//! single number is a flat spectrum (a grey reflectance; for an emitter the colour of equal
//! energy in sRGB, slightly purple); wavelength:value pairs (nm) are interpolated linearly,
//! integrated against the CIE 1931 colour-matching functions (reflectances under D65, so a
//! flat 1 is white) and mapped from XYZ to sRGB; a reflectance is clamped to [0, 1], an
//! emission to ≥ 0.

use crate::cie::{D65, MAX_NM, MIN_NM, STEP_NM, XYZ_BAR};
use glam::{DMat3, DVec3, Vec3};

/// What a spectrum stands for, which decides how it becomes RGB (as in Mitsuba 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meaning {
    /// A reflectance or other fraction: seen under D65, clamped to [0, 1].
    Fraction,
    /// A coefficient without bound (a medium's σ): seen under D65, clamped to ≥ 0.
    Coefficient,
    /// Emitted radiance or intensity: integrated as it is, clamped to ≥ 0.
    Emission,
}

/// A spectrum as a file gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Flat(f64),
    /// Values at increasing wavelengths in nm (at least two).
    Sampled(Vec<(f64, f64)>),
}

/// CIE XYZ to linear sRGB (D65 white), the matrix of IEC 61966-2-1.
const XYZ_TO_SRGB: DMat3 = DMat3::from_cols_array(&[
    3.240479, -0.969256, 0.055648, -1.537150, 1.875991, -0.204043, -0.498535, 0.041556, 1.057311,
]);

/// 1 / ∫ ȳ(λ) dλ over 360–830 nm: an emission spectrum of 1 everywhere has luminance 1.
const CIE_Y_NORMALIZATION: f64 = 1.0 / 106.856895;

/// Points the conversion samples over 360–830 nm.
const STEPS: usize = 1000;

/// The tables' values at `nm`, interpolated linearly (0 outside 360–830 nm).
fn cie_at(nm: f64) -> (DVec3, f64) {
    let x = (nm - MIN_NM) / STEP_NM;
    if !(0.0..=(XYZ_BAR.len() - 1) as f64).contains(&x) {
        return (DVec3::ZERO, 0.0);
    }
    let i = (x as usize).min(XYZ_BAR.len() - 2);
    let t = x - i as f64;
    let lerp = |a: f64, b: f64| a + (b - a) * t;
    let xyz = DVec3::from(XYZ_BAR[i]).lerp(DVec3::from(XYZ_BAR[i + 1]), t);
    (xyz, lerp(D65[i], D65[i + 1]))
}

/// ∫ ȳ D65 dλ with the conversion's own quadrature, so a flat reflectance of 1 has Y = 1.
fn d65_y() -> f64 {
    let dl = (MAX_NM - MIN_NM) / STEPS as f64;
    (0..STEPS)
        .map(|i| {
            let (xyz, d65) = cie_at(MIN_NM + (i as f64 + 0.5) * dl);
            xyz.y * d65 * dl
        })
        .sum()
}

impl Spectrum {
    /// Reads Mitsuba's text form: one number, or `λ:value` pairs separated by commas or
    /// spaces with wavelengths increasing; the reason if it is neither.
    pub fn parse(text: &str) -> Result<Spectrum, String> {
        let tokens: Vec<&str> = text
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .collect();
        let number = |t: &str| t.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        if let [one] = tokens.as_slice()
            && !one.contains(':')
        {
            return number(one)
                .map(Spectrum::Flat)
                .ok_or_else(|| format!("'{one}' is not a number"));
        }
        let mut pairs = Vec::with_capacity(tokens.len());
        for t in &tokens {
            let pair = t
                .split_once(':')
                .and_then(|(w, v)| Some((number(w)?, number(v)?)));
            let Some((w, v)) = pair else {
                return Err(format!("'{t}' is not a wavelength:value pair (nm:value)"));
            };
            if pairs.last().is_some_and(|&(last, _)| w <= last) {
                return Err(format!("wavelength {w} does not increase"));
            }
            pairs.push((w, v));
        }
        if pairs.len() < 2 {
            return Err("a sampled spectrum needs at least two wavelength:value pairs".into());
        }
        Ok(Spectrum::Sampled(pairs))
    }

    /// The value at `nm`: linear between samples, 0 outside them (as Mitsuba integrates).
    fn at(pairs: &[(f64, f64)], nm: f64) -> f64 {
        let (first, last) = (pairs[0], pairs[pairs.len() - 1]);
        if nm < first.0 || nm > last.0 {
            return 0.0;
        }
        let i = pairs
            .partition_point(|&(w, _)| w <= nm)
            .clamp(1, pairs.len() - 1);
        let ((w0, v0), (w1, v1)) = (pairs[i - 1], pairs[i]);
        v0 + (v1 - v0) * (nm - w0) / (w1 - w0)
    }

    /// Linear sRGB, as what `meaning` says.
    pub fn to_rgb(&self, meaning: Meaning) -> Vec3 {
        let emission = meaning == Meaning::Emission;
        let rgb = match self {
            Spectrum::Flat(v) if emission => XYZ_TO_SRGB * DVec3::splat(*v),
            Spectrum::Flat(v) => DVec3::splat(*v),
            Spectrum::Sampled(pairs) => {
                let dl = (MAX_NM - MIN_NM) / STEPS as f64;
                let mut xyz = DVec3::ZERO;
                for i in 0..STEPS {
                    let nm = MIN_NM + (i as f64 + 0.5) * dl;
                    let (bar, d65) = cie_at(nm);
                    let weight = if emission { 1.0 } else { d65 };
                    xyz += bar * (Self::at(pairs, nm) * weight * dl);
                }
                let norm = if emission {
                    CIE_Y_NORMALIZATION
                } else {
                    1.0 / d65_y()
                };
                XYZ_TO_SRGB * (xyz * norm)
            }
        };
        let rgb = match meaning {
            Meaning::Fraction => rgb.clamp(DVec3::ZERO, DVec3::ONE),
            _ => rgb.max(DVec3::ZERO),
        };
        rgb.as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mitsuba 3.9.1's own conversions (scalar_rgb, read back with `mi.traverse`) of the
    /// same spectra: the tables differ in their last digits, so 0.3 % apart at most.
    #[test]
    fn spectra_convert_as_mitsubas_rgb_variants_do() {
        let ramp = Spectrum::parse("400:0.3, 500:0.5, 600:0.7, 700:0.2").unwrap();
        let flat = Spectrum::parse("360:1, 830:1").unwrap();
        let cases = [
            (&ramp, Meaning::Fraction, [0.634291, 0.596873, 0.38169]),
            (&ramp, Meaning::Emission, [0.74972, 0.571047, 0.341116]),
            (&Spectrum::Flat(0.5), Meaning::Fraction, [0.5, 0.5, 0.5]),
            (
                &Spectrum::Flat(0.5),
                Meaning::Emission,
                [0.602397, 0.474146, 0.454458],
            ),
            (&flat, Meaning::Fraction, [0.998985, 0.998874, 0.998802]),
            (&flat, Meaning::Emission, [1.20488, 0.948228, 0.909267]),
        ];
        for (s, meaning, want) in cases {
            let got = s.to_rgb(meaning);
            let want = Vec3::from(want);
            let err = ((got - want).abs() / want).max_element();
            assert!(err < 3e-3, "{s:?} ({meaning:?}): {got} vs Mitsuba's {want}");
        }
    }

    #[test]
    fn bad_spectra_are_refused_with_the_reason() {
        for (text, why) in [
            ("red", "not a number"),
            ("400:0.5", "at least two"),
            ("500:0.5, 400:0.2", "does not increase"),
            ("400-0.5, 500:1", "wavelength:value pair"),
            ("400:0.5, 500:inf", "wavelength:value pair"),
        ] {
            let e = Spectrum::parse(text).unwrap_err();
            assert!(e.contains(why), "{text}: {e}");
        }
    }
}
