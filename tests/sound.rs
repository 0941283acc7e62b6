//! End-to-end: `wakesim sound` writes a recorded run's cockpit sound, through the real binary.
//! The WAV file is read here byte by byte (RIFF layout) and its spectrum measured here (a
//! Goertzel evaluation), independent of the crate that wrote it.

use std::f64::consts::TAU;
use std::fs;
use std::path::Path;
use wakesim_e2e::*;

const SOUND_TOML: &str = include_str!("../config/sound/learjet23.toml");

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// The format fields and the samples of a 16-bit PCM WAV file.
struct Wav {
    format: u16,
    channels: u16,
    rate_hz: u32,
    byte_rate: u32,
    block_align: u16,
    bits: u16,
    /// Interleaved samples.
    samples: Vec<i16>,
}

fn read_wav(path: &Path) -> Wav {
    let b = fs::read(path).unwrap();
    let u32_at = |i: usize| u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
    let u16_at = |i: usize| u16::from_le_bytes(b[i..i + 2].try_into().unwrap());
    assert_eq!(&b[0..4], b"RIFF");
    assert_eq!(u32_at(4) as usize, b.len() - 8, "RIFF size");
    assert_eq!(&b[8..12], b"WAVE");
    // Walk the chunks: `fmt ` then `data`.
    let (mut at, mut fmt, mut data) = (12, None, None);
    while at + 8 <= b.len() {
        let size = u32_at(at + 4) as usize;
        match &b[at..at + 4] {
            b"fmt " => fmt = Some(at + 8),
            b"data" => data = Some((at + 8, size)),
            _ => {}
        }
        at += 8 + size + size % 2;
    }
    let f = fmt.expect("a fmt chunk");
    let (d, size) = data.expect("a data chunk");
    assert_eq!(d + size, b.len(), "the data chunk ends the file");
    Wav {
        format: u16_at(f),
        channels: u16_at(f + 2),
        rate_hz: u32_at(f + 4),
        byte_rate: u32_at(f + 8),
        block_align: u16_at(f + 12),
        bits: u16_at(f + 14),
        samples: b[d..d + size]
            .chunks_exact(2)
            .map(|c| i16::from_le_bytes([c[0], c[1]]))
            .collect(),
    }
}

/// Frequency of the largest component of `x` between `lo` and `hi` (Hann window, Goertzel at one
/// bin, refined at a quarter bin).
fn peak_hz(x: &[f64], fs: f64, lo: f64, hi: f64) -> f64 {
    let n = x.len();
    let xw: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * (0.5 - 0.5 * (TAU * i as f64 / n as f64).cos()))
        .collect();
    let power = |f: f64| {
        let w = TAU * f / fs;
        let c = 2.0 * w.cos();
        let (mut s1, mut s2) = (0.0, 0.0);
        for v in &xw {
            let s0 = v + c * s1 - s2;
            s2 = s1;
            s1 = s0;
        }
        s1 * s1 + s2 * s2 - c * s1 * s2
    };
    let bin = fs / n as f64;
    let best = |from: f64, to: f64, step: f64| {
        let mut b = (from, 0.0);
        let mut f = from;
        while f <= to {
            let p = power(f);
            if p > b.1 {
                b = (f, p);
            }
            f += step;
        }
        b.0
    };
    let coarse = best(lo, hi, bin);
    best(coarse - bin, coarse + bin, bin / 4.0)
}

/// The recorded `t_s` and one column of a run's timeseries.csv.
fn column(run: &Path, name: &str) -> Vec<(f64, f64)> {
    let text = fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().unwrap(), f[k].parse().unwrap())
        })
        .collect()
}

#[test]
fn the_sound_of_a_run_follows_its_recorded_rpm_through_a_throttle_change() {
    let d = tmp();
    // Trim until 3 s, then both throttles to full.
    fs::write(
        d.path().join("throttle.csv"),
        "t_s,throttle_left,throttle_right\n3.0,1,1\n",
    )
    .unwrap();
    let o = wakesim(
        d.path(),
        &[
            "run",
            "--inputs",
            "throttle.csv",
            "--duration-s",
            "15",
            "--out",
            "a",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = wakesim(d.path(), &["sound", "a", "--out", "a.wav"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!d.path().join("a.wav.partial").exists());

    let w = read_wav(&d.path().join("a.wav"));
    assert_eq!(
        (w.format, w.channels, w.bits),
        (1, 2, 16),
        "PCM stereo 16-bit"
    );
    assert_eq!(w.rate_hz, 48_000, "the sound model's default rate");
    assert_eq!(w.block_align, 4);
    assert_eq!(w.byte_rate, 48_000 * 4);
    assert_eq!(w.samples.len(), 2 * 15 * 48_000, "duration x rate frames");

    // The whine's blade-pass tone: rpm% / 100 x shaft frequency x blades, from the sound model.
    let cfg = audio::SoundConfig::from_toml_str(SOUND_TOML, "learjet23.toml").unwrap();
    let per_pct_hz = cfg.engines.shaft_hz_at_100_pct * cfg.engines.tones[0].order as f64 / 100.0;
    let fs = w.rate_hz as f64;
    let mut seen = Vec::new();
    for (from_s, to_s) in [(1.0, 1.5), (14.0, 14.5)] {
        for (side, ch, col) in [("left", 0, "rpm_left_pct"), ("right", 1, "rpm_right_pct")] {
            let rpm: Vec<f64> = column(&d.path().join("a"), col)
                .into_iter()
                .filter(|(t, _)| (from_s..to_s).contains(t))
                .map(|(_, r)| r)
                .collect();
            let mean = rpm.iter().sum::<f64>() / rpm.len() as f64;
            let spread = rpm.iter().fold(0.0f64, |m, r| m.max((r - mean).abs()));
            let want = per_pct_hz * mean;
            let (a, b) = ((from_s * fs) as usize, (to_s * fs) as usize);
            let x: Vec<f64> = (a..b).map(|i| w.samples[2 * i + ch] as f64).collect();
            let got = peak_hz(&x, fs, 0.85 * want, 1.15 * want);
            let tolerance = fs / x.len() as f64 + per_pct_hz * spread;
            assert!(
                (got - want).abs() <= tolerance,
                "{side} at {from_s}-{to_s} s: whine peak {got:.1} Hz, recorded rpm {mean:.2} % gives {want:.1} Hz (+-{tolerance:.1})"
            );
            seen.push((mean, got));
        }
    }
    // The throttle change moved the rpm, and the whine with it.
    assert!(
        seen[2].0 > seen[0].0 + 10.0,
        "rpm before {:.1} %, after {:.1} %",
        seen[0].0,
        seen[2].0
    );
    assert!(seen[2].1 > seen[0].1 * 1.1);

    // The same run gives the same bytes; another rate, its own length.
    let o = wakesim(d.path(), &["sound", "a", "--out", "b.wav"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(fs::read(d.path().join("a.wav")).unwrap() == fs::read(d.path().join("b.wav")).unwrap());
    let o = wakesim(
        d.path(),
        &["sound", "a", "--out", "c.wav", "--sample-rate-hz", "22050"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let c = read_wav(&d.path().join("c.wav"));
    assert_eq!(c.rate_hz, 22_050);
    assert_eq!(c.samples.len(), 2 * 15 * 22_050);
}

#[test]
fn a_damaged_or_missing_run_gives_exit_2_and_no_wav() {
    let d = tmp();
    let o = wakesim(d.path(), &["run", "--duration-s", "2", "--out", "a"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Cut the recording in the middle of a row, as a killed writer leaves it.
    let ts = d.path().join("a/timeseries.csv");
    let text = fs::read_to_string(&ts).unwrap();
    let cut = text[..text.len() / 2].rfind('\n').unwrap() + 10;
    fs::write(&ts, &text[..cut]).unwrap();
    let o = wakesim(d.path(), &["sound", "a", "--out", "a.wav"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("timeseries.csv:") && e.contains("truncated"),
        "{e}"
    );
    assert!(!d.path().join("a.wav").exists());
    assert!(!d.path().join("a.wav.partial").exists());

    let o = wakesim(d.path(), &["sound", "nothing-here", "--out", "b.wav"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nothing-here"), "{}", stderr(&o));
    assert!(!d.path().join("b.wav").exists());

    let o = wakesim(
        d.path(),
        &["sound", "a", "--out", "c.wav", "--sample-rate-hz", "1000"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("sample rate 1000 Hz"), "{}", stderr(&o));
    assert!(!d.path().join("c.wav").exists());
}

#[test]
fn sound_help_explains_the_command() {
    let o = wakesim(Path::new("."), &["sound", "--help"]);
    assert!(o.status.success());
    let h = stdout(&o);
    for w in [
        "WAV",
        "--out",
        "--sample-rate-hz",
        "stereo",
        "exit status 2",
    ] {
        assert!(h.contains(w), "`{w}` not in:\n{h}");
    }
}
