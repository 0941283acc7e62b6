//! Motion packet: round trip (version 2, pose-only and leg-length mode; version 1 still
//! read), CRC rejection, truncation, header checks, the committed fixtures (decoded by the
//! Python example in docs/motion-protocol.md), loss and reorder counting, the sender's stream
//! across flights and the receiver's validation (envelope, jumps, new streams, watchdog).

use washout::packet::{Arrival, MAGIC, PACKET_LEN_V1, PacketError, SequenceTracker, VERSION};
use washout::{
    Envelope, Hexapod, HexapodConfig, Mode, MotionPacket, PACKET_LEN, Pose, Received, Receiver,
    ReceiverConfig, S01Config, StreamCounter, decode, encode, encode_v1,
};

const CRC_AT: usize = PACKET_LEN - 4;

fn sample() -> MotionPacket {
    MotionPacket {
        stream_id: 0x5eed_0001,
        sequence: 4_000_000_123,
        sim_tick: 123_456_789_012,
        time_s: 1234.567,
        position_m: [0.125, -0.5, 1.0 / 3.0],
        velocity_mps: [-0.25, 0.75, 1e-9],
        acceleration_mps2: [1.5, -2.0, 0.0],
        angle_rad: [0.1, -0.2, 0.3],
        rate_radps: [-1.0, 0.5, 2.5],
        mode: Mode::Active,
        limit_flags: (1 << 9) | (1 << 20),
        fault_flags: 0,
        leg_lengths_m: Some([1.75, 1.8, 1.85, 1.7, 1.9, 1.791970]),
    }
}

fn reseal(b: &mut [u8; PACKET_LEN]) {
    let crc = crc32fast::hash(&b[..CRC_AT]);
    b[CRC_AT..].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn round_trip_is_exact() {
    let p = sample();
    let b = encode(&p);
    assert_eq!(b.len(), PACKET_LEN);
    assert_eq!(&b[0..4], &MAGIC);
    assert_eq!(u16::from_le_bytes([b[4], b[5]]), VERSION);
    assert_eq!(decode(&b), Ok(p));
    let pose_only = MotionPacket {
        leg_lengths_m: None,
        ..p
    };
    assert_eq!(decode(&encode(&pose_only)), Ok(pose_only));
    for mode in [
        Mode::Park,
        Mode::Engage,
        Mode::Active,
        Mode::Pause,
        Mode::Parking,
        Mode::Fault,
    ] {
        let q = MotionPacket {
            mode,
            fault_flags: 0x101,
            ..p
        };
        assert_eq!(decode(&encode(&q)), Ok(q));
    }
}

/// A version-1 packet (164 bytes, no stream id, no legs) still decodes, as stream 0.
#[test]
fn version_1_packets_are_still_read() {
    let p = MotionPacket {
        stream_id: 0,
        leg_lengths_m: None,
        ..sample()
    };
    let b = encode_v1(&p);
    assert_eq!(b.len(), PACKET_LEN_V1);
    assert_eq!(decode(&b), Ok(p));
    // The version-1 fixture the old encoder wrote (docs/motion-protocol.md, version 1).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/packet_v1.bin");
    let old = std::fs::read(path).expect("tests/data/packet_v1.bin is committed");
    assert_eq!(old, b.to_vec(), "encode_v1 writes what version 1 wrote");
}

#[test]
fn every_single_bit_flip_is_rejected() {
    let b = encode(&sample());
    for byte in 0..PACKET_LEN {
        for bit in 0..8 {
            let mut c = b;
            c[byte] ^= 1 << bit;
            let e = decode(&c).expect_err("a flipped bit must not decode");
            match byte {
                0..=3 => assert!(
                    matches!(e, PacketError::BadMagic { .. }),
                    "byte {byte}: {e}"
                ),
                4..=5 => assert!(
                    matches!(e, PacketError::UnsupportedVersion { .. }),
                    "byte {byte}: {e}"
                ),
                6..=7 => assert!(
                    matches!(e, PacketError::BadDeclaredLength { .. }),
                    "byte {byte}: {e}"
                ),
                _ => assert!(matches!(e, PacketError::BadCrc { .. }), "byte {byte}: {e}"),
            }
        }
    }
}

#[test]
fn truncated_and_padded_packets_are_rejected() {
    let b = encode(&sample());
    for len in 0..PACKET_LEN {
        let e = decode(&b[..len]).expect_err("truncated");
        if len < 8 {
            assert_eq!(e, PacketError::TooShort { len });
        } else {
            assert_eq!(
                e,
                PacketError::LengthMismatch {
                    len,
                    declared: PACKET_LEN as u16
                }
            );
        }
    }
    let mut padded = b.to_vec();
    padded.push(0);
    assert_eq!(
        decode(&padded),
        Err(PacketError::LengthMismatch {
            len: PACKET_LEN + 1,
            declared: PACKET_LEN as u16
        })
    );
    let msg = decode(&b[..20]).expect_err("truncated").to_string();
    assert!(msg.contains("20 bytes") && msg.contains("216"), "{msg}");
}

#[test]
fn sealed_but_invalid_fields_are_rejected() {
    let mut b = encode(&sample());
    b[152] = 9;
    reseal(&mut b);
    assert_eq!(decode(&b), Err(PacketError::BadMode(9)));
    for at in [154, 155] {
        let mut b = encode(&sample());
        b[at] = 1;
        reseal(&mut b);
        assert_eq!(decode(&b), Err(PacketError::ReservedNotZero), "byte {at}");
    }
    let mut b = encode(&sample());
    b[153] |= 2; // an unknown content bit
    reseal(&mut b);
    assert_eq!(decode(&b), Err(PacketError::ReservedNotZero));
    let mut b = encode(&MotionPacket {
        leg_lengths_m: None,
        ..sample()
    });
    b[170] = 1; // leg bytes must be zero without the legs bit
    reseal(&mut b);
    assert_eq!(decode(&b), Err(PacketError::ReservedNotZero));
    let mut b = encode(&sample());
    b[56..64].copy_from_slice(&f64::NAN.to_le_bytes());
    reseal(&mut b);
    assert_eq!(decode(&b), Err(PacketError::NonFinite("velocity_mps")));
    let mut b = encode(&sample());
    b[172..180].copy_from_slice(&f64::INFINITY.to_le_bytes());
    reseal(&mut b);
    assert_eq!(decode(&b), Err(PacketError::NonFinite("leg_lengths_m")));
    let mut b = encode(&sample());
    b[4] = 3;
    assert_eq!(
        decode(&b),
        Err(PacketError::UnsupportedVersion { found: 3 })
    );
}

/// `tests/data/packet.bin` is `encode(sample())`; docs/motion-protocol.md's Python decoder
/// was run against it. Regenerate with `WASHOUT_WRITE_FIXTURE=1`.
#[test]
fn committed_fixture_matches_the_encoder() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/packet.bin");
    let bytes = encode(&sample());
    if std::env::var_os("WASHOUT_WRITE_FIXTURE").is_some() {
        std::fs::write(path, bytes).expect("write fixture");
    }
    let fixture = std::fs::read(path).expect("tests/data/packet.bin is committed");
    assert_eq!(
        fixture,
        bytes.to_vec(),
        "encoder output changed: the wire format is versioned"
    );
    assert_eq!(decode(&fixture), Ok(sample()));
}

#[test]
fn tracker_counts_loss_reorder_and_duplicates() {
    let mut t = SequenceTracker::new();
    assert_eq!(t.observe(10), Arrival::InOrder);
    assert_eq!(t.observe(11), Arrival::InOrder);
    assert_eq!(t.observe(14), Arrival::InOrder); // 12, 13 missing
    assert_eq!(t.lost(), 2);
    assert_eq!(t.observe(12), Arrival::Late); // 12 arrives late
    assert_eq!((t.lost(), t.reordered()), (1, 1));
    assert_eq!(t.observe(12), Arrival::Duplicate);
    assert_eq!(t.observe(14), Arrival::Duplicate);
    assert_eq!(t.duplicates(), 2);
    assert_eq!(t.observe(15), Arrival::InOrder);
    assert_eq!(
        (t.received(), t.lost(), t.reordered(), t.duplicates()),
        (7, 1, 1, 2)
    );
}

#[test]
fn tracker_handles_wraparound_and_big_gaps() {
    let mut t = SequenceTracker::new();
    for s in [u32::MAX - 2, u32::MAX - 1, u32::MAX, 0, 1, 2] {
        assert_eq!(t.observe(s), Arrival::InOrder, "{s}");
    }
    assert_eq!(t.lost(), 0);
    t.observe(1002); // 999 lost
    assert_eq!(t.lost(), 999);
    assert_eq!(t.observe(3), Arrival::Late); // far behind the 64-packet window
    assert_eq!(
        t.lost(),
        999,
        "outside the window a late packet cannot be matched"
    );
    assert_eq!(t.observe(1001), Arrival::Late);
    assert_eq!(t.lost(), 998);
}

#[test]
fn tracker_matches_a_shuffled_stream() {
    // A deterministic shuffle: each block of 8 sent in a scrambled order, one packet of
    // every 16 dropped. Loss and reorder counts follow from the construction.
    let mut t = SequenceTracker::new();
    let order = [0u32, 2, 1, 3, 5, 4, 7, 6];
    let mut sent = 0;
    let mut expected_late = 0;
    for block in 0..100u32 {
        let mut newest_in_block = None::<u32>;
        for o in order {
            let seq = block * 8 + o;
            if seq % 16 == 9 {
                continue; // dropped
            }
            sent += 1;
            let arrival = t.observe(seq);
            let late = newest_in_block.is_some_and(|n| seq < n);
            if late {
                expected_late += 1;
                assert_eq!(arrival, Arrival::Late, "{seq}");
            }
            newest_in_block = Some(newest_in_block.map_or(seq, |n| n.max(seq)));
        }
    }
    assert_eq!(t.received(), sent);
    assert_eq!(t.reordered(), expected_late);
    assert_eq!(t.lost(), 50, "one in sixteen of 800");
}

#[test]
fn packet_from_washout_output() {
    let c = washout::S01Config::from_toml_str(include_str!("../../../config/washout/s01.toml"))
        .expect("config");
    let mut w = washout::Washout::new(&c, 0.01).expect("washout");
    let mut i = washout::MotionInput::level(0);
    i.specific_force_mps2[0] = 2.0;
    let mut out = w.step(0, &i, None, washout::MotionCommand::Engage);
    for k in 1..500 {
        i.sim_tick = k;
        out = w.step(k, &i, None, washout::MotionCommand::None);
    }
    let p = MotionPacket::from_output(7, &out);
    let d = decode(&encode(&p)).expect("decodes");
    assert_eq!(d.position_m, out.position_m);
    assert_eq!(d.angle_rad, out.angle_rad);
    assert_eq!(d.sim_tick, 499);
    assert_eq!(d.mode, Mode::Active);
    assert_eq!(d.limits(), out.limited);
}

fn s01() -> S01Config {
    S01Config::from_toml_str(include_str!("../../../config/washout/s01.toml")).expect("config")
}

fn receiver_config() -> ReceiverConfig {
    ReceiverConfig::from_toml_str(include_str!("../../../config/motion/receiver.toml"))
        .expect("config/motion/receiver.toml")
}

fn receiver() -> Receiver {
    Receiver::new(Envelope::from_params(&s01().params()), receiver_config())
}

/// A flight's packets: `n` ticks of a modest in-envelope motion, numbered by the stream.
fn flight(stream: &StreamCounter, n: u64) -> Vec<[u8; PACKET_LEN]> {
    stream.new_flight();
    (0..n)
        .map(|tick| {
            let t = tick as f64 * 0.02;
            let p = MotionPacket {
                stream_id: stream.stream_id(),
                sequence: stream.next_sequence(),
                sim_tick: tick,
                time_s: t,
                position_m: [0.1 * t.sin(), 0.0, 0.0],
                velocity_mps: [0.1 * t.cos(), 0.0, 0.0],
                acceleration_mps2: [-0.1 * t.sin(), 0.0, 0.0],
                angle_rad: [0.0; 3],
                rate_radps: [0.0; 3],
                mode: Mode::Active,
                limit_flags: 0,
                fault_flags: 0,
                leg_lengths_m: None,
            };
            encode(&p)
        })
        .collect()
}

#[test]
fn receiver_config_is_checked() {
    let c = receiver_config();
    assert!(c.resync_packets >= 2 && c.max_jump_packets >= 1 && c.watchdog_s > 0.0);
    let bad = "max_jump_packets = 50\nresync_packets = 1\nwatchdog_s = 0.1\n";
    let e = ReceiverConfig::from_toml_str(bad).expect_err("one packet must not take over");
    assert!(e.to_string().contains("resync_packets"), "{e}");
    assert!(ReceiverConfig::from_toml_str("max_jump_packets = 5\n").is_err());
}

/// Issue 13: after a reset (or a campaign's next run) the sequence restarted at 0 and a
/// receiver dropped the new flight as late. One stream across the flights: all applied.
#[test]
fn twelve_hundred_packets_across_a_reset_none_dropped() {
    let stream = StreamCounter::new(0x0bad_cafe);
    let mut rx = receiver();
    let mut now = 0.0;
    let mut applied = 0;
    for f in [flight(&stream, 600), flight(&stream, 600)] {
        for b in f {
            now += 0.02;
            let r = rx.receive(&b, now);
            assert!(r.applied().is_some(), "{r:?}");
            applied += 1;
        }
    }
    assert_eq!(applied, 1200);
    assert_eq!(rx.applied(), 1200);
    assert_eq!((rx.late(), rx.duplicates(), rx.held()), (0, 0, 0));
    assert_eq!(rx.streams(), 1);
    assert_eq!(stream.flights(), 2);
    assert_eq!(stream.peek_sequence(), 1200);
    // What the old sender did: a new counter at 0 for the second flight, same stream. The
    // version-1 rules (a sequence tracker alone) refuse the whole second flight as late, so
    // the cab stays put (issue 13); the receiver refuses it only until its watchdog runs out
    // (the stream looks dead), then follows it as a new stream.
    let old = [
        flight(&StreamCounter::new(7), 600),
        flight(&StreamCounter::new(7), 600),
    ];
    let mut tracker = SequenceTracker::new();
    let dropped = old
        .iter()
        .flatten()
        .filter(|b| tracker.observe(decode(&b[..]).expect("valid").sequence) != Arrival::InOrder)
        .count();
    assert_eq!(dropped, 600, "the restarted sequence is what issue 13 saw");
    let mut rx = receiver();
    let mut now = 0.0;
    let mut late = 0;
    for b in old.iter().flatten() {
        now += 0.02;
        if rx.receive(b, now).applied().is_none() {
            late += 1;
        }
    }
    let watchdog_packets = (receiver_config().watchdog_s / 0.02).round() as usize;
    assert_eq!(late, watchdog_packets);
    assert_eq!(rx.streams(), 2);
}

/// A new sender process (new stream id) after the old one went quiet is followed at once; while
/// the old one is live a new stream needs `resync_packets` in-order packets.
#[test]
fn a_new_stream_is_accepted() {
    let cfg = receiver_config();
    let mut rx = receiver();
    let a = StreamCounter::new(1);
    let b = StreamCounter::new(2);
    let mut now = 0.0;
    for p in flight(&a, 100) {
        now += 0.02;
        assert!(rx.receive(&p, now).applied().is_some());
    }
    // Process A ends; process B starts after more than the watchdog.
    now += 2.0 * cfg.watchdog_s;
    assert!(rx.expired(now));
    let fb = flight(&b, 100);
    assert!(matches!(rx.receive(&fb[0], now), Received::NewStream(_)));
    assert_eq!(rx.stream_id(), Some(2));
    for p in &fb[1..] {
        now += 0.02;
        assert!(matches!(rx.receive(p, now), Received::Apply(_)));
    }
    // Stream 3 appears while 2 is live: held for resync_packets - 1 packets, then followed.
    let c = StreamCounter::new(3);
    let fc = flight(&c, 10);
    for (k, p) in fc.iter().enumerate() {
        now += 0.01;
        let r = rx.receive(p, now);
        if (k as u32) + 1 < cfg.resync_packets {
            assert!(matches!(r, Received::Held { .. }), "{k}: {r:?}");
        } else if (k as u32) + 1 == cfg.resync_packets {
            assert!(matches!(r, Received::NewStream(_)), "{k}: {r:?}");
        } else {
            assert!(matches!(r, Received::Apply(_)), "{k}: {r:?}");
        }
    }
    assert_eq!(rx.stream_id(), Some(3));
    assert_eq!(rx.streams(), 3);
}

/// One forged datagram with a valid CRC and x = 1e300 m: refused by the envelope, and it does
/// not move the sequence; NaN never decodes; infinities neither.
#[test]
fn forged_and_non_finite_packets_are_refused() {
    let stream = StreamCounter::new(11);
    let mut rx = receiver();
    let packets = flight(&stream, 20);
    let mut now = 0.0;
    for p in &packets[..10] {
        now += 0.02;
        assert!(rx.receive(p, now).applied().is_some());
    }
    let mut forged = decode(&packets[10]).expect("valid");
    forged.position_m[0] = 1e300;
    forged.sequence = forged.sequence.wrapping_add(1_000_000);
    let bytes = encode(&forged); // a valid CRC: the CRC cannot tell
    assert_eq!(decode(&bytes), Ok(forged));
    let r = rx.receive(&bytes, now);
    assert!(
        matches!(&r, Received::OutOfEnvelope(e) if e.field == "position_m" && e.index == 0),
        "{r:?}"
    );
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        let mut b = packets[10];
        b[32..40].copy_from_slice(&bad.to_le_bytes());
        reseal(&mut b);
        assert_eq!(
            rx.receive(&b, now),
            Received::BadFrame(PacketError::NonFinite("position_m"))
        );
    }
    // Slightly outside Table I on one axis, each field in turn: refused.
    let env = Envelope::from_params(&s01().params());
    let base = decode(&packets[10]).expect("valid");
    let variants = [
        MotionPacket {
            velocity_mps: [0.0, env.velocity_mps[1] * 1.001, 0.0],
            ..base
        },
        MotionPacket {
            acceleration_mps2: [0.0, 0.0, -env.acceleration_mps2[2] * 1.001],
            ..base
        },
        MotionPacket {
            angle_rad: [env.angle_rad[0] * 1.001, 0.0, 0.0],
            ..base
        },
        MotionPacket {
            rate_radps: [0.0, 0.0, env.rate_radps[2] * 1.001],
            ..base
        },
    ];
    for v in variants {
        assert!(matches!(
            rx.receive(&encode(&v), now),
            Received::OutOfEnvelope(_)
        ));
    }
    // The genuine stream carries on as if nothing happened.
    for p in &packets[10..] {
        now += 0.02;
        assert!(matches!(rx.receive(p, now), Received::Apply(_)));
    }
    assert_eq!(rx.out_of_envelope(), 5);
    assert_eq!(rx.bad_frames(), 3);
    assert_eq!(rx.applied(), 20);
}

/// A valid in-envelope packet far ahead does not take over: the stream goes on, and the jump is
/// followed only after `resync_packets` consecutive packets from there (a real loss burst).
#[test]
fn a_jump_far_ahead_does_not_take_over() {
    let cfg = receiver_config();
    let stream = StreamCounter::new(21);
    let mut rx = receiver();
    let packets = flight(&stream, 40);
    let mut now = 0.0;
    for p in &packets[..10] {
        now += 0.02;
        assert!(rx.receive(p, now).applied().is_some());
    }
    let mut jump = decode(&packets[10]).expect("valid");
    jump.sequence = jump.sequence.wrapping_add(1 << 30);
    let r = rx.receive(&encode(&jump), now);
    assert!(
        matches!(
            r,
            Received::Held {
                confirmations: 1,
                ..
            }
        ),
        "{r:?}"
    );
    // Next genuine packets: in order, applied (the jump did not move the sequence).
    for p in &packets[10..20] {
        now += 0.02;
        assert!(matches!(rx.receive(p, now), Received::Apply(_)));
    }
    // A jump inside the window (packets lost) is applied at once.
    now += 0.02;
    assert!(matches!(
        rx.receive(&packets[20 + cfg.max_jump_packets.min(19) as usize], now),
        Received::Apply(_)
    ));
    // A genuine loss burst longer than the window: held, then followed after resync_packets.
    let far = StreamCounter::new(21);
    for _ in 0..(stream.peek_sequence() + 10 * cfg.max_jump_packets) {
        far.next_sequence();
    }
    let burst = flight(&far, 10);
    let mut followed_at = None;
    for (k, p) in burst.iter().enumerate() {
        now += 0.02;
        match rx.receive(p, now) {
            Received::Held { .. } => assert!(followed_at.is_none()),
            Received::NewStream(_) => followed_at = Some(k + 1),
            Received::Apply(_) => assert!(followed_at.is_some()),
            r => panic!("{k}: {r:?}"),
        }
    }
    assert_eq!(followed_at, Some(cfg.resync_packets as usize));
}

/// The watchdog: no packet applied for watchdog_s means park.
#[test]
fn watchdog_runs_out_without_packets() {
    let cfg = receiver_config();
    let mut rx = receiver();
    assert!(rx.expired(0.0), "nothing received yet: parked");
    let stream = StreamCounter::new(5);
    let p = flight(&stream, 1);
    assert!(rx.receive(&p[0], 10.0).applied().is_some());
    assert!(!rx.expired(10.0 + 0.5 * cfg.watchdog_s));
    assert!(rx.expired(10.0 + 1.01 * cfg.watchdog_s));
    assert!(rx.expired(f64::NAN), "a broken clock parks");
}

/// Leg-length mode: the six lengths are the selected hexapod's inverse kinematics of the
/// packet's pose, and survive the round trip bit for bit; a receiver that knows its hexapod
/// refuses lengths outside the actuator range.
#[test]
fn leg_length_mode_carries_the_inverse_kinematics() {
    let hc =
        HexapodConfig::from_toml_str(include_str!("../../../config/platforms/generic-6-6.toml"))
            .expect("hexapod");
    let hex = Hexapod::new(&hc).expect("hexapod");
    let c = s01();
    let mut w = washout::Washout::new(&c, 0.01).expect("washout");
    let mut i = washout::MotionInput::level(0);
    i.specific_force_mps2[1] = 1.5;
    i.body_accel_radps2[0] = 0.4;
    let mut rx = Receiver::new(
        Envelope::from_params(&c.params()).with_legs(hc.min_leg_length_m, hc.max_leg_length_m),
        receiver_config(),
    );
    for k in 0..400u64 {
        i.sim_tick = k;
        let cmd = if k == 0 {
            washout::MotionCommand::Engage
        } else {
            washout::MotionCommand::None
        };
        let out = w.step(k, &i, None, cmd);
        let ik = hex.solve(&Pose::from_output(&out));
        let p = MotionPacket::from_output(k as u32, &out)
            .in_stream(9)
            .with_legs(ik.legs_m);
        let d = decode(&encode(&p)).expect("decodes");
        assert_eq!(d.leg_lengths_m, Some(hex.leg_lengths(&ik.pose)));
        assert!(rx.receive(&encode(&p), k as f64 * 0.01).applied().is_some());
    }
    let out = w.step(400, &i, None, washout::MotionCommand::None);
    let mut legs = hex.solve(&Pose::from_output(&out)).legs_m;
    legs[3] = hc.max_leg_length_m + 0.01;
    let p = MotionPacket::from_output(400, &out)
        .in_stream(9)
        .with_legs(legs);
    assert!(matches!(
        rx.receive(&encode(&p), 4.0),
        Received::OutOfEnvelope(e) if e.field == "leg_lengths_m" && e.index == 3
    ));
}
