//! The few building blocks of the synthesizer: parameter smoothing, a band-pass filter that
//! stays stable while its centre moves, a phase accumulator and seeded noise.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::f64::consts::{PI, TAU};

/// Amplitude of a level in dB relative to full scale (AES17: 0 dB is a full-scale sine), as the
/// peak of a tone.
pub fn tone_peak(level_db: f64) -> f64 {
    10f64.powf(level_db / 20.0)
}

/// The RMS that a level in dB means (a full-scale sine's RMS at 0 dB).
pub fn rms_of_level(level_db: f64) -> f64 {
    tone_peak(level_db) / std::f64::consts::SQRT_2
}

/// Per-sample coefficient of a one-pole lag with time constant `tau_s` (exact discretization).
pub fn one_pole_coefficient(tau_s: f64, sample_rate_hz: f64) -> f64 {
    1.0 - (-1.0 / (tau_s * sample_rate_hz)).exp()
}

/// A first-order lag towards a target: what makes a per-tick value continuous per sample.
#[derive(Debug, Clone, Copy)]
pub struct Smoother {
    pub value: f64,
    pub target: f64,
    k: f64,
}

impl Smoother {
    pub fn new(value: f64, k: f64) -> Smoother {
        Smoother {
            value,
            target: value,
            k,
        }
    }

    pub fn step(&mut self) -> f64 {
        self.value += (self.target - self.value) * self.k;
        self.value
    }
}

/// An envelope with separate attack and release lags (a sound switched on and off by a state).
#[derive(Debug, Clone, Copy)]
pub struct Envelope {
    pub value: f64,
    pub on: bool,
    attack: f64,
    release: f64,
}

impl Envelope {
    pub fn new(attack_s: f64, release_s: f64, sample_rate_hz: f64) -> Envelope {
        Envelope {
            value: 0.0,
            on: false,
            attack: one_pole_coefficient(attack_s, sample_rate_hz),
            release: one_pole_coefficient(release_s, sample_rate_hz),
        }
    }

    pub fn step(&mut self) -> f64 {
        let (target, k) = if self.on {
            (1.0, self.attack)
        } else {
            (0.0, self.release)
        };
        self.value += (target - self.value) * k;
        self.value
    }
}

/// A phase in cycles, `[0, 1)`, advanced by a frequency that may change every sample: the
/// waveform stays continuous however the pitch moves.
#[derive(Debug, Clone, Copy, Default)]
pub struct Phase(f64);

impl Phase {
    /// Starting at `cycles` (taken modulo 1).
    pub fn at(cycles: f64) -> Phase {
        Phase(cycles - cycles.floor())
    }

    /// Advance by `f_hz` for one sample and return the sine of the new phase.
    pub fn sine(&mut self, f_hz: f64, sample_rate_hz: f64) -> f64 {
        self.0 += f_hz / sample_rate_hz;
        self.0 -= self.0.floor();
        (TAU * self.0).sin()
    }
}

/// Gain that fades a tone out before it would alias: 1 below 0.4 of the sample rate, 0 above
/// 0.45 of it.
pub fn alias_gain(f_hz: f64, sample_rate_hz: f64) -> f64 {
    let x = f_hz / sample_rate_hz;
    ((0.45 - x) / 0.05).clamp(0.0, 1.0)
}

/// A band-pass of unit gain at its centre: the topology-preserving state-variable filter
/// (Zavalishin, "The Art of VA Filter Design"; Simper's trapezoidal SVF), which stays stable and
/// quiet while its centre frequency changes every sample. `normalized` gives unit-variance output
/// for unit-variance white input, so a noise band's level does not depend on its width or the
/// sample rate.
#[derive(Debug, Clone, Copy, Default)]
pub struct BandPass {
    ic1: f64,
    ic2: f64,
}

impl BandPass {
    /// One sample through the filter at centre `fc_hz` and quality factor `q`; returns the band
    /// output scaled to unit output variance for unit-variance white input (the discrete
    /// filter's exact noise power gain, so at any centre and sample rate).
    pub fn normalized(&mut self, x: f64, fc_hz: f64, q: f64, sample_rate_hz: f64) -> f64 {
        let fc = fc_hz.clamp(1.0, 0.45 * sample_rate_hz);
        let g = (PI * fc / sample_rate_hz).tan();
        let k = 1.0 / q;
        let a1 = 1.0 / (1.0 + g * (g + k));
        let a2 = g * a1;
        let a3 = g * a2;
        let v3 = x - self.ic2;
        let v1 = a1 * self.ic1 + a2 * v3;
        let v2 = self.ic2 + a2 * self.ic1 + a3 * v3;
        self.ic1 = 2.0 * v1 - self.ic1;
        self.ic2 = 2.0 * v2 - self.ic2;
        // k v1 has unit gain at the centre. Its output variance for unit white input is the
        // filter's noise power gain, sum h[n]^2 of H(z) = k g (1 - z^-2) / D(z) (the bilinear
        // band-pass): 2 b0^2 / (1 - a2) = k g / (1 + g k + g^2) = k g a1. At a low centre it is
        // the analog equivalent noise bandwidth over the Nyquist band, (pi/2 fc/Q) / (fs/2).
        let variance = k * g * a1;
        k * v1 / variance.sqrt()
    }
}

/// White noise of unit variance from ChaCha8 (the generator the turbulence uses): uniform on
/// `[-sqrt 3, sqrt 3)` from the top 53 bits of each `u64`, so a seed gives the same samples on
/// every platform.
#[derive(Debug, Clone)]
pub struct Noise {
    rng: ChaCha8Rng,
}

impl Noise {
    pub fn new(seed: u64) -> Noise {
        Noise {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    pub fn sample(&mut self) -> f64 {
        const TWO_POW_NEG_53: f64 = 1.0 / 9_007_199_254_740_992.0;
        let u = (self.rng.next_u64() >> 11) as f64 * TWO_POW_NEG_53;
        (2.0 * u - 1.0) * 3f64.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normalized_band_pass_keeps_unit_variance_for_white_noise() {
        let fs = 48_000.0;
        for (fc, q) in [
            (200.0, 0.7),
            (500.0, 0.5),
            (2000.0, 1.0),
            (90.0, 0.8),
            (15_000.0, 2.0),
        ] {
            let mut noise = Noise::new(1);
            let mut bp = BandPass::default();
            let n = 400_000;
            let mut sum2 = 0.0;
            for i in 0..n {
                let y = bp.normalized(noise.sample(), fc, q, fs);
                if i >= 10_000 {
                    sum2 += y * y;
                }
            }
            let var = sum2 / (n - 10_000) as f64;
            let db = 10.0 * var.log10();
            // The estimate's own scatter: a band of noise bandwidth B seen for T s has about
            // B T independent values, a relative standard deviation of 1/sqrt(B T); 4 of them.
            let b_hz = std::f64::consts::FRAC_PI_2 * fc / q;
            let t_s = (n - 10_000) as f64 / fs;
            let tol_db = 0.05 + 4.0 * 4.343 / (b_hz * t_s).sqrt();
            assert!(
                db.abs() < tol_db,
                "fc {fc} Q {q}: output variance {db:.2} dB (+-{tol_db:.2})"
            );
        }
    }

    #[test]
    fn noise_has_unit_variance_and_zero_mean() {
        let mut n = Noise::new(7);
        let (mut s, mut s2) = (0.0, 0.0);
        let count = 200_000;
        for _ in 0..count {
            let x = n.sample();
            s += x;
            s2 += x * x;
        }
        let mean = s / count as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((s2 / count as f64 - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_one_pole_lag_reaches_63_percent_in_one_time_constant() {
        let fs = 48_000.0;
        let mut s = Smoother::new(0.0, one_pole_coefficient(0.02, fs));
        s.target = 1.0;
        for _ in 0..(0.02 * fs) as usize {
            s.step();
        }
        assert!(
            (s.value - (1.0 - (-1f64).exp())).abs() < 1e-3,
            "{}",
            s.value
        );
    }
}
