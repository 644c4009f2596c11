//! FMU states (`fmi2GetFMUstate` & co.) and their serialized form.
//!
//! Byte format, version 3 (little endian):
//! `magic "FMI2SNAP"` · `u16 format version` · `u16 guid length` · guid (UTF-8) ·
//! `u32 frame length` · frame (postcard: phase, time, values with their set flags, experiment) ·
//! `u32 model length` · model state (postcard of the model's `State`) · `u32 CRC-32 of all before`.
//! Decoding checks length, magic, version and checksum before it parses anything, then the GUID, so a
//! truncated or corrupt buffer, or one from another model or model version, is refused with a reason.

use std::any::Any;

use serde::{Deserialize, Serialize};

use crate::machine::Phase;
use crate::model::{Experiment, Values};
use crate::registry::DynModel;

const MAGIC: &[u8; 8] = b"FMI2SNAP";
pub const FORMAT_VERSION: u16 = 3;
/// Marks a live `StateBox`; cleared when it is freed.
pub(crate) const LIVE_STATE: u64 = 0x4d52_5345_4154_5354;

/// Everything the runtime itself keeps per instance, besides the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Frame {
    pub phase: Phase,
    pub time: f64,
    pub last_successful_time: f64,
    pub values: Values,
    pub experiment: Experiment,
}

/// What an `fmi2FMUstate` points to.
pub(crate) struct StateBox {
    pub magic: u64,
    pub guid: String,
    pub frame: Frame,
    pub model: Box<dyn Any + Send>,
}

pub(crate) fn encode(state: &StateBox, model: &dyn DynModel) -> Result<Vec<u8>, String> {
    let frame = postcard::to_stdvec(&state.frame)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let model_bytes = model.encode(state.model.as_ref())?;
    let mut out = Vec::with_capacity(32 + state.guid.len() + frame.len() + model_bytes.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    let guid_len = u16::try_from(state.guid.len()).map_err(|_| "GUID too long")?;
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(state.guid.as_bytes());
    for part in [&frame, &model_bytes] {
        let len = u32::try_from(part.len()).map_err(|_| "FMU state too large")?;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(part);
    }
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| format!("serialized FMU state truncated in the {what}"))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u16(&mut self, what: &str) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.take(2, what)?.try_into().unwrap()))
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }
}

pub(crate) fn decode(bytes: &[u8], guid: &str, model: &dyn DynModel) -> Result<StateBox, String> {
    if bytes.len() < MAGIC.len() + 2 + 2 + 4 + 4 + 4 {
        return Err(format!(
            "serialized FMU state too short ({} bytes)",
            bytes.len()
        ));
    }
    if &bytes[..8] != MAGIC {
        return Err("not a serialized FMU state of this runtime (bad magic)".into());
    }
    let (body, crc) = bytes.split_at(bytes.len() - 4);
    if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().unwrap()) {
        return Err("serialized FMU state is corrupt (checksum mismatch)".into());
    }
    let mut r = Reader { bytes: body, at: 8 };
    let version = r.u16("header")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads {FORMAT_VERSION}"
        ));
    }
    let n = r.u16("header")? as usize;
    let their_guid = std::str::from_utf8(r.take(n, "GUID")?).map_err(|_| "GUID is not UTF-8")?;
    if their_guid != guid {
        return Err(format!(
            "serialized FMU state is from another model or model version (GUID {their_guid}, this FMU is {guid})"
        ));
    }
    let n = r.u32("frame")? as usize;
    let frame: Frame = postcard::from_bytes(r.take(n, "frame")?)
        .map_err(|e| format!("serialized FMU state frame does not decode: {e}"))?;
    let n = r.u32("model state")? as usize;
    let model_state = model.decode(r.take(n, "model state")?)?;
    if r.at != body.len() {
        return Err("serialized FMU state has trailing bytes".into());
    }
    Ok(StateBox {
        magic: LIVE_STATE,
        guid: guid.to_owned(),
        frame,
        model: model_state,
    })
}
