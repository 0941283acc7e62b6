//! The motion packet: a fixed little-endian frame carrying one tick of motion commands (and,
//! in leg-length mode, the six leg lengths of the selected hexapod) to a motion-base driver
//! (the app sends it over UDP), with a CRC-32 over everything before it; the sender's stream
//! counter that keeps one stream valid across flights; and the receiver's validation: the
//! frame, the platform envelope, and a sequence tracker that one packet cannot take over.
//! Layout, byte by byte, and the receiver rules in docs/motion-protocol.md.

use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use serde::Deserialize;
use thiserror::Error;

use crate::config::Params;
use crate::types::{FaultFlags, LimitFlags, Mode, MotionOutput};

/// "WSMP": wakesim motion packet.
pub const MAGIC: [u8; 4] = *b"WSMP";
/// Format version this crate writes.
pub const VERSION: u16 = 2;
/// The first version (no stream id, no leg lengths), still read.
pub const VERSION_1: u16 = 1;
/// Total length of a version-2 frame in bytes, CRC included.
pub const PACKET_LEN: usize = 216;
/// Total length of a version-1 frame in bytes, CRC included.
pub const PACKET_LEN_V1: usize = 164;
const CRC_OFFSET: usize = PACKET_LEN - 4;
const CRC_OFFSET_V1: usize = PACKET_LEN_V1 - 4;
/// `content` bit 0: the leg lengths at 164..212 are valid.
const CONTENT_LEGS: u8 = 1;

/// One decoded packet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionPacket {
    /// Sender's stream id, one per sender process (0 in version-1 packets).
    pub stream_id: u32,
    /// Sender's sequence number within the stream (wraps at 2^32, never goes back).
    pub sequence: u32,
    /// Sim tick of the motion sample.
    pub sim_tick: u64,
    /// Sim time (s).
    pub time_s: f64,
    /// Cab position command x, y, z (m).
    pub position_m: [f64; 3],
    /// Velocity drive x, y, z (m/s).
    pub velocity_mps: [f64; 3],
    /// Acceleration x, y, z (m/s^2).
    pub acceleration_mps2: [f64; 3],
    /// Angle commands roll, pitch, yaw (rad).
    pub angle_rad: [f64; 3],
    /// Angular rates roll, pitch, yaw (rad/s).
    pub rate_radps: [f64; 3],
    /// Mode.
    pub mode: Mode,
    /// Limit flags ([`LimitFlags`] bits).
    pub limit_flags: u32,
    /// Fault flags ([`FaultFlags`] bits).
    pub fault_flags: u32,
    /// Leg-length mode: the six leg lengths of the selected hexapod (m), from its inverse
    /// kinematics with the reach clamp; `None` in pose-only packets.
    pub leg_lengths_m: Option<[f64; 6]>,
}

impl MotionPacket {
    /// The pose-only packet for one washout output, in stream 0.
    pub fn from_output(sequence: u32, o: &MotionOutput) -> Self {
        Self {
            stream_id: 0,
            sequence,
            sim_tick: o.tick,
            time_s: o.time_s,
            position_m: o.position_m,
            velocity_mps: o.velocity_mps,
            acceleration_mps2: o.acceleration_mps2,
            angle_rad: o.angle_rad,
            rate_radps: o.rate_radps,
            mode: o.mode,
            limit_flags: o.limited.0,
            fault_flags: o.faults.0,
            leg_lengths_m: None,
        }
    }

    /// The same packet in stream `stream_id`.
    pub fn in_stream(self, stream_id: u32) -> Self {
        Self { stream_id, ..self }
    }

    /// The same packet in leg-length mode.
    pub fn with_legs(self, legs_m: [f64; 6]) -> Self {
        Self {
            leg_lengths_m: Some(legs_m),
            ..self
        }
    }

    /// Limit flags as the typed bitfield.
    pub fn limits(&self) -> LimitFlags {
        LimitFlags(self.limit_flags)
    }

    /// Fault flags as the typed bitfield.
    pub fn faults(&self) -> FaultFlags {
        FaultFlags(self.fault_flags)
    }
}

/// Why bytes were refused as a packet.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PacketError {
    /// Fewer bytes than the 8-byte header.
    #[error("motion packet truncated: {len} bytes, the header alone is 8")]
    TooShort {
        /// Bytes received.
        len: usize,
    },
    /// Wrong magic.
    #[error("not a motion packet: magic {found:02x?}, expected \"WSMP\"")]
    BadMagic {
        /// Bytes found.
        found: [u8; 4],
    },
    /// A version this decoder does not read.
    #[error(
        "motion packet version {found} not supported (this decoder reads versions {VERSION_1} and {VERSION})"
    )]
    UnsupportedVersion {
        /// Version found.
        found: u16,
    },
    /// Header length field is not the length of its version.
    #[error(
        "motion packet declares length {declared}, version {version} packets are {expected} bytes"
    )]
    BadDeclaredLength {
        /// Declared.
        declared: u16,
        /// Version in the header.
        version: u16,
        /// That version's length.
        expected: usize,
    },
    /// Byte count differs from the declared length (truncated or padded datagram).
    #[error("motion packet is {len} bytes but declares {declared}")]
    LengthMismatch {
        /// Bytes received.
        len: usize,
        /// Declared.
        declared: u16,
    },
    /// CRC mismatch: corrupted in transit.
    #[error("motion packet CRC mismatch: computed {computed:#010x}, packet says {stored:#010x}")]
    BadCrc {
        /// Over the received bytes.
        computed: u32,
        /// In the packet.
        stored: u32,
    },
    /// Unknown mode code.
    #[error("motion packet mode {0} unknown (0..=5)")]
    BadMode(u8),
    /// Reserved bytes (or unknown content bits) not zero.
    #[error("motion packet reserved bytes or content bits are not zero")]
    ReservedNotZero,
    /// A NaN or infinite value (a correct sender never sends one).
    #[error("motion packet field `{0}` is not finite")]
    NonFinite(&'static str),
}

fn put_f64s(buf: &mut [u8], at: usize, values: &[f64]) {
    for (k, v) in values.iter().enumerate() {
        buf[at + 8 * k..at + 8 * k + 8].copy_from_slice(&v.to_le_bytes());
    }
}

/// Encode a version-2 packet (stream id and, in leg-length mode, the leg lengths).
pub fn encode(p: &MotionPacket) -> [u8; PACKET_LEN] {
    let mut b = [0u8; PACKET_LEN];
    b[0..4].copy_from_slice(&MAGIC);
    b[4..6].copy_from_slice(&VERSION.to_le_bytes());
    b[6..8].copy_from_slice(&(PACKET_LEN as u16).to_le_bytes());
    b[8..12].copy_from_slice(&p.stream_id.to_le_bytes());
    b[12..16].copy_from_slice(&p.sequence.to_le_bytes());
    b[16..24].copy_from_slice(&p.sim_tick.to_le_bytes());
    b[24..32].copy_from_slice(&p.time_s.to_le_bytes());
    put_f64s(&mut b, 32, &p.position_m);
    put_f64s(&mut b, 56, &p.velocity_mps);
    put_f64s(&mut b, 80, &p.acceleration_mps2);
    put_f64s(&mut b, 104, &p.angle_rad);
    put_f64s(&mut b, 128, &p.rate_radps);
    b[152] = p.mode.code();
    // 154..156 reserved, zero.
    b[156..160].copy_from_slice(&p.limit_flags.to_le_bytes());
    b[160..164].copy_from_slice(&p.fault_flags.to_le_bytes());
    if let Some(legs) = &p.leg_lengths_m {
        b[153] = CONTENT_LEGS;
        put_f64s(&mut b, 164, legs);
    }
    let crc = crc32fast::hash(&b[..CRC_OFFSET]);
    b[CRC_OFFSET..].copy_from_slice(&crc.to_le_bytes());
    b
}

/// Encode a version-1 packet (164 bytes: no stream id, no leg lengths), for receivers that
/// read only version 1.
pub fn encode_v1(p: &MotionPacket) -> [u8; PACKET_LEN_V1] {
    let mut b = [0u8; PACKET_LEN_V1];
    b[0..4].copy_from_slice(&MAGIC);
    b[4..6].copy_from_slice(&VERSION_1.to_le_bytes());
    b[6..8].copy_from_slice(&(PACKET_LEN_V1 as u16).to_le_bytes());
    b[8..12].copy_from_slice(&p.sequence.to_le_bytes());
    b[12..20].copy_from_slice(&p.sim_tick.to_le_bytes());
    b[20..28].copy_from_slice(&p.time_s.to_le_bytes());
    put_f64s(&mut b, 28, &p.position_m);
    put_f64s(&mut b, 52, &p.velocity_mps);
    put_f64s(&mut b, 76, &p.acceleration_mps2);
    put_f64s(&mut b, 100, &p.angle_rad);
    put_f64s(&mut b, 124, &p.rate_radps);
    b[148] = p.mode.code();
    b[152..156].copy_from_slice(&p.limit_flags.to_le_bytes());
    b[156..160].copy_from_slice(&p.fault_flags.to_le_bytes());
    let crc = crc32fast::hash(&b[..CRC_OFFSET_V1]);
    b[CRC_OFFSET_V1..].copy_from_slice(&crc.to_le_bytes());
    b
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    f64::from_bits(u64_at(b, at))
}

fn f64s_at<const N: usize>(
    b: &[u8],
    at: usize,
    name: &'static str,
) -> Result<[f64; N], PacketError> {
    let v: [f64; N] = std::array::from_fn(|k| f64_at(b, at + 8 * k));
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(PacketError::NonFinite(name))
    }
}

/// Decode and validate the frame: magic, version (1 or 2), declared and actual length, CRC,
/// then fields (mode, reserved bytes, every float finite). Says nothing about whether the
/// values are plausible: see [`Envelope::check`] and [`Receiver`].
pub fn decode(b: &[u8]) -> Result<MotionPacket, PacketError> {
    if b.len() < 8 {
        return Err(PacketError::TooShort { len: b.len() });
    }
    let magic = [b[0], b[1], b[2], b[3]];
    if magic != MAGIC {
        return Err(PacketError::BadMagic { found: magic });
    }
    let version = u16_at(b, 4);
    let expected = match version {
        VERSION => PACKET_LEN,
        VERSION_1 => PACKET_LEN_V1,
        found => return Err(PacketError::UnsupportedVersion { found }),
    };
    let declared = u16_at(b, 6);
    if usize::from(declared) != expected {
        return Err(PacketError::BadDeclaredLength {
            declared,
            version,
            expected,
        });
    }
    if b.len() != expected {
        return Err(PacketError::LengthMismatch {
            len: b.len(),
            declared,
        });
    }
    let crc_at = expected - 4;
    let computed = crc32fast::hash(&b[..crc_at]);
    let stored = u32_at(b, crc_at);
    if computed != stored {
        return Err(PacketError::BadCrc { computed, stored });
    }
    // Version 1 has no stream id: its fields sit 4 bytes earlier.
    let (stream_id, o) = if version == VERSION {
        (u32_at(b, 8), 4)
    } else {
        (0, 0)
    };
    let mode_at = 148 + o;
    let mode = Mode::from_code(b[mode_at]).ok_or(PacketError::BadMode(b[mode_at]))?;
    let legs = if version == VERSION {
        let content = b[153];
        if content & !CONTENT_LEGS != 0 || b[154..156] != [0, 0] {
            return Err(PacketError::ReservedNotZero);
        }
        if content & CONTENT_LEGS != 0 {
            Some(f64s_at::<6>(b, 164, "leg_lengths_m")?)
        } else {
            if b[164..212].iter().any(|x| *x != 0) {
                return Err(PacketError::ReservedNotZero);
            }
            None
        }
    } else {
        if b[149..152] != [0, 0, 0] {
            return Err(PacketError::ReservedNotZero);
        }
        None
    };
    let time_s = f64_at(b, 20 + o);
    if !time_s.is_finite() {
        return Err(PacketError::NonFinite("time_s"));
    }
    Ok(MotionPacket {
        stream_id,
        sequence: u32_at(b, 8 + o),
        sim_tick: u64_at(b, 12 + o),
        time_s,
        position_m: f64s_at(b, 28 + o, "position_m")?,
        velocity_mps: f64s_at(b, 52 + o, "velocity_mps")?,
        acceleration_mps2: f64s_at(b, 76 + o, "acceleration_mps2")?,
        angle_rad: f64s_at(b, 100 + o, "angle_rad")?,
        rate_radps: f64s_at(b, 124 + o, "rate_radps")?,
        mode,
        limit_flags: u32_at(b, 152 + o),
        fault_flags: u32_at(b, 156 + o),
        leg_lengths_m: legs,
    })
}

// ---------------------------------------------------------------------------------------
// Sender side: one stream per sender process, across flights.
// ---------------------------------------------------------------------------------------

/// The sequence state of one sender's stream. It outlives the flights: every flight's
/// packets take the next numbers, so the sequence never goes back while the stream lives
/// (a receiver that drops late and duplicate packets keeps every flight's). Clones share
/// the same counter (a flight's sender borrows the process's stream).
#[derive(Debug, Clone)]
pub struct StreamCounter {
    stream_id: u32,
    next: Arc<AtomicU32>,
    flights: Arc<AtomicU32>,
}

impl StreamCounter {
    /// A stream with this id, starting at sequence 0, no flight yet.
    pub fn new(stream_id: u32) -> Self {
        Self {
            stream_id,
            next: Arc::new(AtomicU32::new(0)),
            flights: Arc::new(AtomicU32::new(0)),
        }
    }

    /// The stream id.
    pub fn stream_id(&self) -> u32 {
        self.stream_id
    }

    /// Take the next sequence number (wraps at 2^32).
    pub fn next_sequence(&self) -> u32 {
        self.next.fetch_add(1, Ordering::Relaxed)
    }

    /// The number the next packet will carry.
    pub fn peek_sequence(&self) -> u32 {
        self.next.load(Ordering::Relaxed)
    }

    /// A new flight begins on this stream (reset, a campaign's next run): the sequence
    /// carries on; returns the flight's number (1 for the first).
    pub fn new_flight(&self) -> u32 {
        self.flights.fetch_add(1, Ordering::Relaxed).wrapping_add(1)
    }

    /// Flights begun on this stream.
    pub fn flights(&self) -> u32 {
        self.flights.load(Ordering::Relaxed)
    }
}

// ---------------------------------------------------------------------------------------
// Receiver side.
// ---------------------------------------------------------------------------------------

/// What the tracker made of one arriving sequence number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arrival {
    /// The first packet, or newer than every packet before: use it.
    InOrder,
    /// Older than the newest seen, not seen before: a reordered packet; do not apply it
    /// (it is stale), but it is no longer counted as lost.
    Late,
    /// Seen before.
    Duplicate,
}

/// Counts lost, reordered and duplicated packets from sequence numbers (wrapping u32),
/// remembering the last 64 sequence numbers for late arrivals.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SequenceTracker {
    newest: Option<u32>,
    /// Bit k set: packet `newest - k` was received.
    window: u64,
    received: u64,
    lost: u64,
    reordered: u64,
    duplicates: u64,
}

impl SequenceTracker {
    /// A tracker that has seen nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// The newest sequence number seen.
    pub fn newest(&self) -> Option<u32> {
        self.newest
    }

    /// Record one arriving sequence number.
    pub fn observe(&mut self, seq: u32) -> Arrival {
        self.received += 1;
        let Some(newest) = self.newest else {
            self.newest = Some(seq);
            self.window = 1;
            return Arrival::InOrder;
        };
        // Signed distance in wrapping arithmetic: positive when `seq` is newer.
        let ahead = seq.wrapping_sub(newest) as i32;
        if ahead > 0 {
            let gap = u64::from(ahead.unsigned_abs());
            self.lost += gap - 1;
            self.window = if gap >= 64 { 0 } else { self.window << gap };
            self.window |= 1;
            self.newest = Some(seq);
            Arrival::InOrder
        } else if ahead == 0 {
            self.duplicates += 1;
            Arrival::Duplicate
        } else {
            let behind = u64::from(ahead.unsigned_abs());
            if behind < 64 {
                let bit = 1u64 << behind;
                if self.window & bit != 0 {
                    self.duplicates += 1;
                    return Arrival::Duplicate;
                }
                self.window |= bit;
                self.lost = self.lost.saturating_sub(1);
            }
            // Older than the window: counted as reordered, cannot tell duplicates apart.
            self.reordered += 1;
            Arrival::Late
        }
    }

    /// Packets received (all arrivals).
    pub fn received(&self) -> u64 {
        self.received
    }

    /// Sequence numbers skipped and not (yet) arrived.
    pub fn lost(&self) -> u64 {
        self.lost
    }

    /// Packets that arrived after a newer one.
    pub fn reordered(&self) -> u64 {
        self.reordered
    }

    /// Packets seen twice.
    pub fn duplicates(&self) -> u64 {
        self.duplicates
    }
}

/// The platform envelope a receiver holds every packet to: no value a correct sender can
/// produce lies outside it, so a packet outside it is refused whole (it came from a bad
/// sender or a forger; the CRC cannot tell).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// |x|, |y|, |z| (m).
    pub position_m: [f64; 3],
    /// |velocity drive| (m/s).
    pub velocity_mps: [f64; 3],
    /// |acceleration| (m/s^2).
    pub acceleration_mps2: [f64; 3],
    /// |roll|, |pitch|, |yaw| (rad).
    pub angle_rad: [f64; 3],
    /// |angular rate| (rad/s).
    pub rate_radps: [f64; 3],
    /// Leg-length range (m), when the receiver knows its hexapod.
    pub leg_range_m: Option<(f64, f64)>,
}

/// Why a well-formed packet was refused by the envelope.
#[derive(Debug, Error, Clone, PartialEq)]
#[error(
    "motion packet field `{field}`[{index}] = {value} is outside the platform envelope (|value| <= {limit})"
)]
pub struct EnvelopeError {
    /// Field.
    pub field: &'static str,
    /// Component.
    pub index: usize,
    /// Value received.
    pub value: f64,
    /// Limit (for leg lengths: the bound crossed).
    pub limit: f64,
}

impl Envelope {
    /// The Table I hardware envelope of a washout configuration (what the washout's
    /// last-resort clamp holds every exported command to).
    pub fn from_params(p: &Params) -> Self {
        Self {
            position_m: std::array::from_fn(|i| p.trans[i].env_pos_m),
            velocity_mps: std::array::from_fn(|i| p.trans[i].env_vel_mps),
            acceleration_mps2: std::array::from_fn(|i| p.trans[i].env_accel_mps2),
            angle_rad: std::array::from_fn(|j| p.rot[j].env_angle_rad),
            rate_radps: std::array::from_fn(|j| p.rot[j].env_rate_radps),
            leg_range_m: None,
        }
    }

    /// The same envelope with a hexapod's leg range.
    pub fn with_legs(self, min_m: f64, max_m: f64) -> Self {
        Self {
            leg_range_m: Some((min_m, max_m)),
            ..self
        }
    }

    /// Every value inside the envelope (NaN is outside).
    pub fn check(&self, p: &MotionPacket) -> Result<(), EnvelopeError> {
        let groups: [(&'static str, &[f64; 3], &[f64; 3]); 5] = [
            ("position_m", &p.position_m, &self.position_m),
            ("velocity_mps", &p.velocity_mps, &self.velocity_mps),
            (
                "acceleration_mps2",
                &p.acceleration_mps2,
                &self.acceleration_mps2,
            ),
            ("angle_rad", &p.angle_rad, &self.angle_rad),
            ("rate_radps", &p.rate_radps, &self.rate_radps),
        ];
        for (field, values, limits) in groups {
            for (index, (v, lim)) in values.iter().zip(limits).enumerate() {
                // NaN-safe: a NaN is outside.
                let inside = v.abs() <= *lim;
                if !inside {
                    return Err(EnvelopeError {
                        field,
                        index,
                        value: *v,
                        limit: *lim,
                    });
                }
            }
        }
        if let (Some(legs), Some((lo, hi))) = (&p.leg_lengths_m, self.leg_range_m) {
            for (index, l) in legs.iter().enumerate() {
                let inside = *l >= lo && *l <= hi;
                if !inside {
                    return Err(EnvelopeError {
                        field: "leg_lengths_m",
                        index,
                        value: *l,
                        limit: if *l < lo { lo } else { hi },
                    });
                }
            }
        }
        Ok(())
    }
}

/// How a receiver follows streams, as written in `config/motion/receiver.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReceiverConfig {
    /// A packet more than this many sequence numbers ahead of the newest applied one does
    /// not take over the stream by itself.
    pub max_jump_packets: u32,
    /// A jump ahead, or another stream while the current one is live, is followed only
    /// after this many consecutive in-order packets of it.
    pub resync_packets: u32,
    /// No valid packet applied for this long: the stream is dead (park the cab), and the
    /// next valid packet of any stream starts a new one at once (s).
    pub watchdog_s: f64,
}

/// Why a receiver configuration was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ReceiverConfigError {
    /// TOML did not parse into the structure.
    #[error("receiver config does not parse: {0}")]
    Parse(String),
    /// A value is impossible.
    #[error("receiver config: `{field}` = {value}: expected {expected}")]
    Invalid {
        /// Key.
        field: &'static str,
        /// Offending value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
}

impl ReceiverConfig {
    /// Parse TOML text and validate it.
    pub fn from_toml_str(text: &str) -> Result<Self, ReceiverConfigError> {
        let c: ReceiverConfig =
            toml::from_str(text).map_err(|e| ReceiverConfigError::Parse(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// Refuse impossible values.
    pub fn validate(&self) -> Result<(), ReceiverConfigError> {
        if self.max_jump_packets == 0 || self.max_jump_packets > 1 << 30 {
            return Err(ReceiverConfigError::Invalid {
                field: "max_jump_packets",
                value: f64::from(self.max_jump_packets),
                expected: "1 to 2^30",
            });
        }
        if self.resync_packets < 2 {
            return Err(ReceiverConfigError::Invalid {
                field: "resync_packets",
                value: f64::from(self.resync_packets),
                expected: "at least 2 (one packet alone must never take over)",
            });
        }
        if !(self.watchdog_s.is_finite() && self.watchdog_s > 0.0) {
            return Err(ReceiverConfigError::Invalid {
                field: "watchdog_s",
                value: self.watchdog_s,
                expected: "a finite time > 0",
            });
        }
        Ok(())
    }
}

/// What a receiver did with one datagram.
#[derive(Debug, Clone, PartialEq)]
pub enum Received {
    /// Valid and newest: drive the platform with it.
    Apply(MotionPacket),
    /// Valid, and the first of a stream the receiver now follows (a new sender process, or
    /// after the watchdog, or a confirmed resynchronisation): drive the platform with it.
    NewStream(MotionPacket),
    /// Valid but older than the newest applied (reordered): not applied.
    Late,
    /// Seen before: not applied.
    Duplicate,
    /// Valid frame, but a jump ahead or another stream while the current one is live: held
    /// until `resync_packets` consecutive in-order packets confirm it; not applied.
    Held {
        /// Stream of the candidate.
        stream_id: u32,
        /// Its sequence number.
        sequence: u32,
        /// Consecutive in-order packets of the candidate so far.
        confirmations: u32,
    },
    /// Refused: not a valid frame.
    BadFrame(PacketError),
    /// Refused: a value outside the platform envelope.
    OutOfEnvelope(EnvelopeError),
}

impl Received {
    /// The packet to drive the platform with, if any.
    pub fn applied(&self) -> Option<&MotionPacket> {
        match self {
            Received::Apply(p) | Received::NewStream(p) => Some(p),
            _ => None,
        }
    }
}

/// The documented receiver (docs/motion-protocol.md, "Validation by a receiver"): frame,
/// envelope, then streams and sequence numbers, with a watchdog. Pure: the caller passes
/// its clock (`now_s`, any monotonic seconds).
#[derive(Debug, Clone)]
pub struct Receiver {
    envelope: Envelope,
    config: ReceiverConfig,
    /// The stream being followed and its tracker.
    current: Option<(u32, SequenceTracker)>,
    last_applied_s: Option<f64>,
    /// A candidate stream: id, its last sequence number, consecutive in-order count.
    candidate: Option<(u32, u32, u32)>,
    applied: u64,
    bad_frames: u64,
    out_of_envelope: u64,
    held: u64,
    streams: u64,
    late: u64,
    duplicates: u64,
    lost: u64,
}

impl Receiver {
    /// A receiver following no stream yet.
    pub fn new(envelope: Envelope, config: ReceiverConfig) -> Self {
        Self {
            envelope,
            config,
            current: None,
            last_applied_s: None,
            candidate: None,
            applied: 0,
            bad_frames: 0,
            out_of_envelope: 0,
            held: 0,
            streams: 0,
            late: 0,
            duplicates: 0,
            lost: 0,
        }
    }

    /// Whether the watchdog has run out at `now_s`: no packet applied for `watchdog_s`
    /// (or none ever). The platform should park.
    pub fn expired(&self, now_s: f64) -> bool {
        self.last_applied_s.is_none_or(|t| {
            // NaN-safe: a broken clock (NaN) counts as expired.
            let fresh = now_s - t <= self.config.watchdog_s;
            !fresh
        })
    }

    /// Validate one datagram received at `now_s`.
    pub fn receive(&mut self, bytes: &[u8], now_s: f64) -> Received {
        let p = match decode(bytes) {
            Ok(p) => p,
            Err(e) => {
                self.bad_frames += 1;
                return Received::BadFrame(e);
            }
        };
        if let Err(e) = self.envelope.check(&p) {
            self.out_of_envelope += 1;
            return Received::OutOfEnvelope(e);
        }
        let live = !self.expired(now_s);
        match &mut self.current {
            Some((id, tracker)) if live && *id == p.stream_id => {
                let newest = tracker.newest().unwrap_or(p.sequence);
                let ahead = p.sequence.wrapping_sub(newest) as i32;
                if ahead > 0 && ahead.unsigned_abs() <= self.config.max_jump_packets {
                    tracker.observe(p.sequence);
                    self.lost += u64::from(ahead.unsigned_abs() - 1);
                    self.candidate = None;
                    self.applied += 1;
                    self.last_applied_s = Some(now_s);
                    Received::Apply(p)
                } else if ahead > 0 {
                    self.hold_or_resync(p, now_s)
                } else {
                    match tracker.observe(p.sequence) {
                        Arrival::Duplicate => {
                            self.duplicates += 1;
                            Received::Duplicate
                        }
                        _ => {
                            self.late += 1;
                            Received::Late
                        }
                    }
                }
            }
            Some(_) if live => self.hold_or_resync(p, now_s),
            _ => self.start_stream(p, now_s),
        }
    }

    fn start_stream(&mut self, p: MotionPacket, now_s: f64) -> Received {
        let mut t = SequenceTracker::new();
        t.observe(p.sequence);
        self.current = Some((p.stream_id, t));
        self.candidate = None;
        self.streams += 1;
        self.applied += 1;
        self.last_applied_s = Some(now_s);
        Received::NewStream(p)
    }

    fn hold_or_resync(&mut self, p: MotionPacket, now_s: f64) -> Received {
        let confirmations = match self.candidate {
            Some((id, last, n)) if id == p.stream_id && p.sequence == last.wrapping_add(1) => n + 1,
            _ => 1,
        };
        if confirmations >= self.config.resync_packets {
            return self.start_stream(p, now_s);
        }
        self.candidate = Some((p.stream_id, p.sequence, confirmations));
        self.held += 1;
        Received::Held {
            stream_id: p.stream_id,
            sequence: p.sequence,
            confirmations,
        }
    }

    /// Packets applied (in order, or the first of a stream).
    pub fn applied(&self) -> u64 {
        self.applied
    }
    /// Datagrams refused as frames (magic, version, length, CRC, mode, non-finite).
    pub fn bad_frames(&self) -> u64 {
        self.bad_frames
    }
    /// Valid frames refused by the envelope.
    pub fn out_of_envelope(&self) -> u64 {
        self.out_of_envelope
    }
    /// Valid packets held as resynchronisation candidates (never applied unless confirmed).
    pub fn held(&self) -> u64 {
        self.held
    }
    /// Streams followed so far.
    pub fn streams(&self) -> u64 {
        self.streams
    }
    /// Late (reordered) packets.
    pub fn late(&self) -> u64 {
        self.late
    }
    /// Duplicates.
    pub fn duplicates(&self) -> u64 {
        self.duplicates
    }
    /// Sequence numbers skipped within the followed streams.
    pub fn lost(&self) -> u64 {
        self.lost
    }
    /// The stream being followed.
    pub fn stream_id(&self) -> Option<u32> {
        self.current.as_ref().map(|(id, _)| *id)
    }
}
