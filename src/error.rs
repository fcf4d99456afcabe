//! Typed errors. Every invalid input names what is wrong and, where it applies,
//! the offending disk.

use crate::math::Short;
use core::fmt;

/// Why a scene or a state supplied by the user was rejected.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneError {
    /// N = 0.
    NoDisks,
    /// A scalar parameter is NaN, infinite or outside its allowed range.
    InvalidParameter {
        /// The parameter's name as in [`crate::Scene`].
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// An array has the wrong length.
    LengthMismatch {
        /// The array's name.
        name: &'static str,
        /// Its length.
        len: usize,
        /// The length expected (N, or 2N for interleaved vectors).
        expected: usize,
    },
    /// A per-disk value is NaN, infinite or out of range.
    InvalidDisk {
        /// The disk's index.
        disk: usize,
        /// Which quantity (position, velocity, diameter, mass).
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A disk centre lies outside the box [0, Lx) × [0, Ly).
    OutsideBox {
        /// The disk's index.
        disk: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// Two disks overlap (their centres are closer than the sum of the radii).
    Overlap {
        /// The lower index of the pair.
        first: usize,
        /// The higher index of the pair.
        second: usize,
        /// Their centre distance.
        distance: f64,
        /// The contact distance (σ₁ + σ₂)/2.
        contact: f64,
    },
    /// The box is too small for a disk (side ≤ the largest diameter).
    BoxTooSmall {
        /// The box side that is too short.
        side: f64,
        /// The largest diameter.
        diameter: f64,
    },
    /// The disks do not fit on the requested regular array without overlap.
    TooDenseForLattice {
        /// The lattice spacing that would be needed.
        spacing: f64,
        /// The largest diameter.
        diameter: f64,
    },
    /// A disk centre lies closer to a wall than the disk's radius.
    BeyondWall {
        /// The disk's index.
        disk: usize,
        /// The walled axis ("x" or "y").
        axis: &'static str,
        /// The centre's coordinate along it.
        coordinate: f64,
        /// The disk's radius.
        radius: f64,
    },
    /// Two disks of a state meet before either's next predicted event: the
    /// predictions do not match the positions and velocities (a forged state).
    MissedCollision {
        /// The lower index of the pair.
        first: usize,
        /// The higher index of the pair.
        second: usize,
        /// When they would meet.
        time: f64,
    },
    /// A state breaks an invariant the event loop relies on (found when a state
    /// enters the engine: a scene's build, a restore).
    BrokenInvariant {
        /// The disk's index (0 for an invariant of the whole state).
        disk: usize,
        /// What is broken, in words.
        invariant: &'static str,
        /// The offending value.
        value: f64,
    },
    /// More disks than the engine's index type addresses.
    TooManyDisks {
        /// N asked for.
        n: usize,
        /// The largest N supported.
        max: usize,
    },
    /// The memory for the engine's arrays could not be allocated (N was within its
    /// limit): nothing was built, and the process goes on.
    OutOfMemory {
        /// The bytes of the array that could not be allocated.
        bytes: u64,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::NoDisks => write!(f, "a scene needs at least one disk (N >= 1)"),
            SceneError::InvalidParameter {
                name,
                value,
                allowed,
            } => {
                write!(
                    f,
                    "parameter `{name}` = {} is invalid: allowed {allowed}",
                    Short(*value)
                )
            }
            SceneError::LengthMismatch {
                name,
                len,
                expected,
            } => {
                write!(f, "array `{name}` has length {len}, expected {expected}")
            }
            SceneError::InvalidDisk { disk, what, value } => {
                write!(
                    f,
                    "disk {disk}: {what} = {} is invalid (must be finite{})",
                    Short(*value),
                    if *what == "diameter" || *what == "mass" {
                        " and > 0"
                    } else {
                        ""
                    }
                )
            }
            SceneError::BeyondWall {
                disk,
                axis,
                coordinate,
                radius,
            } => write!(
                f,
                "disk {disk}: centre at {axis} = {} is closer than its radius {} to a wall",
                Short(*coordinate),
                Short(*radius)
            ),
            SceneError::OutsideBox { disk, x, y } => {
                write!(
                    f,
                    "disk {disk}: centre ({}, {}) lies outside the box",
                    Short(*x),
                    Short(*y)
                )
            }
            SceneError::Overlap {
                first,
                second,
                distance,
                contact,
            } => write!(
                f,
                "disks {first} and {second} overlap: centre distance {} < contact distance {} \
                 (by {} of it)",
                Short(*distance),
                Short(*contact),
                Short(1.0 - distance / contact)
            ),
            SceneError::MissedCollision {
                first,
                second,
                time,
            } => write!(
                f,
                "disks {first} and {second} meet at t = {} before either's next predicted \
                 event: the state's predictions do not match its positions and velocities",
                Short(*time)
            ),
            SceneError::BrokenInvariant {
                disk,
                invariant,
                value,
            } => write!(f, "disk {disk}: {invariant} ({})", Short(*value)),
            SceneError::BoxTooSmall { side, diameter } => {
                write!(
                    f,
                    "box side {} is not larger than the disk diameter {}",
                    Short(*side),
                    Short(*diameter)
                )
            }
            SceneError::TooDenseForLattice { spacing, diameter } => write!(
                f,
                "disks do not fit on the regular array: spacing {} < diameter {}",
                Short(*spacing),
                Short(*diameter)
            ),
            SceneError::TooManyDisks { n, max } => {
                write!(f, "N = {n} disks is more than the supported maximum {max}")
            }
            SceneError::OutOfMemory { bytes } => write!(
                f,
                "out of memory: an array of {bytes} bytes for the disks could not be allocated"
            ),
        }
    }
}

/// Why a call that drives the simulation was refused before it started.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum AdvanceError {
    /// The target time is NaN or earlier than the current time.
    InvalidTarget {
        /// The requested target time.
        target: f64,
        /// The current time.
        now: f64,
    },
}

impl fmt::Display for AdvanceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdvanceError::InvalidTarget { target, now } => write!(
                f,
                "target time {} is invalid: it must be a number not earlier than the current time {}",
                Short(*target), Short(*now)
            ),
        }
    }
}

/// Why a checkpoint could not be restored.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The buffer ended before the checkpoint did.
    Truncated,
    /// The buffer does not start with the checkpoint magic bytes.
    BadMagic,
    /// The checkpoint was written by an incompatible format version.
    UnsupportedVersion(u32),
    /// The checksum does not match: the bytes were corrupted.
    ChecksumMismatch,
    /// The bytes are intact but describe an impossible state.
    Invalid(&'static str),
    /// The state inside is well formed but not a valid scene.
    Scene(SceneError),
    /// The stream a checkpoint was read from failed (other than by ending early).
    Read(alloc::string::String),
    /// The memory for the restored state could not be allocated.
    OutOfMemory {
        /// The bytes of the array that could not be allocated.
        bytes: u64,
    },
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckpointError::Truncated => write!(f, "checkpoint is truncated"),
            CheckpointError::BadMagic => {
                write!(f, "not a libgranular checkpoint (bad magic bytes)")
            }
            CheckpointError::UnsupportedVersion(v @ (1 | 2)) => write!(
                f,
                "checkpoint format version {v} was written by libgranular 0.1, whose \
                 trajectories differ from this build's: it cannot be continued \
                 bit-identically, so it is not restored"
            ),
            CheckpointError::UnsupportedVersion(v) => {
                write!(
                    f,
                    "checkpoint format version {v} is not supported by this build"
                )
            }
            CheckpointError::ChecksumMismatch => {
                write!(f, "checkpoint checksum mismatch: the data is corrupt")
            }
            CheckpointError::Invalid(why) => {
                write!(f, "checkpoint describes an invalid state: {why}")
            }
            CheckpointError::Scene(e) => write!(f, "checkpoint holds an invalid scene: {e}"),
            CheckpointError::Read(e) => write!(f, "reading the checkpoint failed: {e}"),
            CheckpointError::OutOfMemory { bytes } => write!(
                f,
                "out of memory: an array of {bytes} bytes for the restored state could not \
                 be allocated"
            ),
        }
    }
}

impl core::error::Error for SceneError {}
impl core::error::Error for AdvanceError {}
impl core::error::Error for CheckpointError {}
