//! Serialized FMU states: a versioned, GUID-stamped, checksummed byte blob.
//!
//! Layout (little endian): magic `FMI2SLST`, format version (u32), GUID length (u16) and
//! bytes, payload length (u32), payload, FNV-1a 64 checksum of everything before it. The
//! payload holds the state-machine state, every parameter and input in variable-table
//! order, the input derivatives, the continuous states, then the step bookkeeping (format 3
//! adds the stop time and the model-exchange times that bound fmi3SetTime). Reals are
//! stored as raw bits, so a round trip is bit-identical. The GUID ties a blob to one model
//! and one build of its table.

use crate::instance::{table, Clock, Core, Phase, Standard};
use crate::model::{guid, token, Model, States};
use crate::types::Fmi2Status;
use crate::variables::Access;

/// First bytes of every blob.
pub const MAGIC: &[u8; 8] = b"FMI2SLST";
/// Version of the layout; bump it whenever the payload changes.
pub const FORMAT_VERSION: u32 = 3;

fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

/// What stamps a blob of a standard: the GUID (FMI 2.0) or the instantiation token
/// (FMI 3.0), with its name for messages.
fn stamp<M: Model>(standard: Standard) -> (String, &'static str) {
    match standard {
        Standard::Fmi2 => (guid::<M>(), "GUID"),
        Standard::Fmi3 => (token::<M>(), "instantiation token"),
    }
}

/// Serializes a core (an FMI 2.0 state, stamped with the GUID).
pub fn encode<M: Model>(core: &Core<M>) -> Vec<u8> {
    encode_for::<M>(core, Standard::Fmi2)
}

/// Serializes a core of an instance of `standard` (stamped with its GUID or instantiation
/// token, so that neither standard's FMU takes the other's blob).
pub fn encode_for<M: Model>(core: &Core<M>, standard: Standard) -> Vec<u8> {
    let mut p = Vec::new();
    p.push(core.phase.to_byte());
    let mut inputs = core.inputs.iter();
    for v in M::variables() {
        match v.access {
            Access::RealParameter { get, .. } => {
                p.extend(get(&core.settings).to_bits().to_le_bytes())
            }
            Access::IntegerParameter { get, .. } => p.extend(get(&core.settings).to_le_bytes()),
            Access::BooleanParameter { get, .. } => p.push(u8::from(get(&core.settings))),
            Access::RealInput { .. } => {
                let u = inputs.next().copied().unwrap_or(0.0);
                p.extend(u.to_bits().to_le_bytes())
            }
            Access::RealOutput { .. } | Access::RealDerivative { .. } => {}
        }
    }
    let c = &core.clock;
    for x in core
        .input_derivatives
        .iter()
        .chain(core.x.as_slice())
        .chain(&[
            c.start,
            c.base,
            c.step,
            core.time,
            core.h_next,
            core.last_successful_time,
        ])
    {
        p.extend(x.to_bits().to_le_bytes());
    }
    p.extend(c.n.to_le_bytes());
    p.push(u8::from(core.tolerance.is_some()));
    p.extend(core.tolerance.unwrap_or(0.0).to_bits().to_le_bytes());
    p.push(core.last_step_status as u8);
    for t in [
        core.stop_time,
        core.last_integrator_step,
        core.previous_integrator_step,
        core.last_event,
    ] {
        p.push(u8::from(t.is_some()));
        p.extend(t.unwrap_or(0.0).to_bits().to_le_bytes());
    }

    let (guid, _) = stamp::<M>(standard);
    let mut out = Vec::with_capacity(p.len() + 64);
    out.extend(MAGIC);
    out.extend(FORMAT_VERSION.to_le_bytes());
    out.extend((guid.len() as u16).to_le_bytes());
    out.extend(guid.as_bytes());
    out.extend((p.len() as u32).to_le_bytes());
    out.extend(&p);
    let sum = fnv1a_64(&out);
    out.extend(sum.to_le_bytes());
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| {
            format!("serialized FMU state is truncated: {what} needs {n} bytes at offset {}, but the blob has {} bytes", self.at, self.bytes.len())
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(u64::from_le_bytes(self.array(what)?)))
    }
}

/// Reads a blob made by [`encode`]; a foreign, corrupted or truncated one is refused with a
/// message saying what was expected.
pub fn decode<M: Model>(bytes: &[u8]) -> Result<Core<M>, String> {
    decode_for::<M>(bytes, Standard::Fmi2)
}

/// Reads a blob made by [`encode_for`] for `standard`.
pub fn decode_for<M: Model>(bytes: &[u8], standard: Standard) -> Result<Core<M>, String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(8, "the magic number")? != MAGIC {
        return Err(format!(
            "not a serialized {} FMU state (wrong magic number)",
            M::MODEL_IDENTIFIER
        ));
    }
    let version = u32::from_le_bytes(r.array("format version")?);
    if version != FORMAT_VERSION {
        return Err(format!("serialized FMU state has format version {version}; this build reads version {FORMAT_VERSION}"));
    }
    let (ours, what) = stamp::<M>(standard);
    let n = u16::from_le_bytes(r.array("GUID length")?) as usize;
    let guid = String::from_utf8_lossy(r.take(n, what)?).into_owned();
    if guid != ours {
        return Err(format!(
            "serialized FMU state was made by an FMU with {what} {guid}; this FMU's {what} is {ours}"
        ));
    }
    let len = u32::from_le_bytes(r.array("payload length")?) as usize;
    let payload_at = r.at;
    r.take(len, "payload")?;
    let body_end = r.at;
    let sum = u64::from_le_bytes(r.array("checksum")?);
    if r.at != bytes.len() {
        return Err(format!(
            "serialized FMU state has {} trailing bytes after the checksum",
            bytes.len() - r.at
        ));
    }
    if sum != fnv1a_64(&bytes[..body_end]) {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }

    let mut p = Reader {
        bytes: &bytes[payload_at..body_end],
        at: 0,
    };
    let phase_byte = p.u8("state")?;
    let phase = Phase::from_byte(phase_byte)
        .ok_or_else(|| format!("serialized FMU state has unknown machine state {phase_byte}"))?;
    let mut settings = M::Settings::default();
    let mut inputs = Vec::new();
    for v in M::variables() {
        match v.access {
            Access::RealParameter { set, .. } => set(&mut settings, p.f64(v.name)?),
            Access::IntegerParameter { set, .. } => {
                set(&mut settings, i32::from_le_bytes(p.array(v.name)?))?
            }
            Access::BooleanParameter { set, .. } => set(&mut settings, p.u8(v.name)? != 0),
            Access::RealInput { .. } => inputs.push(p.f64(v.name)?),
            Access::RealOutput { .. } | Access::RealDerivative { .. } => {}
        }
    }
    let inputs_vars = table::<M>().inputs();
    let mut input_derivatives = Vec::with_capacity(inputs.len());
    for v in &inputs_vars {
        input_derivatives.push(p.f64(&format!("derivative of {}", v.name))?);
    }
    let mut x = M::States::zeros();
    for (i, name) in table::<M>().state_names().iter().enumerate() {
        if let Some(xi) = x.as_mut_slice().get_mut(i) {
            *xi = p.f64(name)?;
        }
    }
    let (start, base, step, time) = (
        p.f64("start time")?,
        p.f64("clock base")?,
        p.f64("clock step")?,
        p.f64("model-exchange time")?,
    );
    let h_next = p.f64("next step size")?;
    let last_successful_time = p.f64("last successful time")?;
    let n = u64::from_le_bytes(p.array("step count")?);
    let has_tol = p.u8("tolerance flag")? != 0;
    let tol = p.f64("tolerance")?;
    let status = match p.u8("last step status")? {
        0 => Fmi2Status::Ok,
        1 => Fmi2Status::Warning,
        2 => Fmi2Status::Discard,
        s => {
            return Err(format!(
                "serialized FMU state has an invalid step status {s}"
            ))
        }
    };
    let mut optional = |what: &str| -> Result<Option<f64>, String> {
        let defined = p.u8(&format!("{what} flag"))?;
        let t = p.f64(what)?;
        match defined {
            0 => Ok(None),
            1 => Ok(Some(t)),
            b => Err(format!(
                "serialized FMU state has an invalid {what} flag {b}"
            )),
        }
    };
    let stop_time = optional("stop time")?;
    let last_integrator_step = optional("time of the last completed integrator step")?;
    let previous_integrator_step = optional("time of the completed integrator step before")?;
    let last_event = optional("time of the last event")?;
    if p.at != len {
        return Err(format!(
            "serialized FMU state payload has {len} bytes; {} were expected",
            p.at
        ));
    }
    let core = Core {
        phase,
        settings,
        inputs,
        input_derivatives,
        x,
        clock: Clock {
            start,
            base,
            step,
            n,
        },
        time,
        h_next,
        last_successful_time,
        tolerance: has_tol.then_some(tol),
        last_step_status: status,
        stop_time,
        last_integrator_step,
        previous_integrator_step,
        last_event,
    };
    core.validate_content_for(standard)
        .map_err(|e| format!("serialized FMU state is invalid: {e}"))?;
    Ok(core)
}
