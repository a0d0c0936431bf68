//! An MCAP file writer (<https://mcap.dev/spec>), the subset rosbag2 writes: header,
//! schemas and channels, messages in uncompressed chunks with their message indexes, one
//! metadata record, and the summary (schemas, channels, chunk indexes, metadata index,
//! statistics, summary offsets) that readers use to find it all without a scan.
//!
//! CRCs are written as 0, which the spec defines as "not computed". A few hundred lines
//! of records instead of the `mcap` crate and its dependencies (see docs/batch.md).

use std::collections::BTreeMap;
use std::io::Write;

const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";
/// Bytes of message records after which a chunk is closed (rosbag2 uses 768 KiB-4 MiB).
const CHUNK_BYTES: usize = 1 << 20;

mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

fn u16le(b: &mut Vec<u8>, v: u16) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn u32le(b: &mut Vec<u8>, v: u32) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn u64le(b: &mut Vec<u8>, v: u64) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn string(b: &mut Vec<u8>, s: &str) {
    u32le(b, s.len() as u32);
    b.extend_from_slice(s.as_bytes());
}
/// A `Map<string, string>`: its byte length, then the pairs.
fn string_map(b: &mut Vec<u8>, pairs: &[(String, String)]) {
    let mut m = Vec::new();
    for (k, v) in pairs {
        string(&mut m, k);
        string(&mut m, v);
    }
    u32le(b, m.len() as u32);
    b.extend_from_slice(&m);
}
/// One record: opcode, content length, content.
fn record(b: &mut Vec<u8>, opcode: u8, content: &[u8]) {
    b.push(opcode);
    u64le(b, content.len() as u64);
    b.extend_from_slice(content);
}

struct Schema {
    id: u16,
    name: String,
    encoding: String,
    data: String,
}

impl Schema {
    fn record(&self, b: &mut Vec<u8>) {
        let mut c = Vec::new();
        u16le(&mut c, self.id);
        string(&mut c, &self.name);
        string(&mut c, &self.encoding);
        string(&mut c, &self.data);
        record(b, op::SCHEMA, &c);
    }
}

struct Channel {
    id: u16,
    schema_id: u16,
    topic: String,
    message_encoding: String,
    metadata: Vec<(String, String)>,
}

impl Channel {
    fn record(&self, b: &mut Vec<u8>) {
        let mut c = Vec::new();
        u16le(&mut c, self.id);
        u16le(&mut c, self.schema_id);
        string(&mut c, &self.topic);
        string(&mut c, &self.message_encoding);
        string_map(&mut c, &self.metadata);
        record(b, op::CHANNEL, &c);
    }
}

/// Writes an MCAP file to `out` as messages come (it needs no `Seek`); `finish` writes
/// the summary and footer.
pub struct McapWriter<W: Write> {
    out: W,
    /// Bytes written to `out` so far: the offsets the indexes point at.
    pos: u64,
    schemas: Vec<Schema>,
    channels: Vec<Channel>,
    /// The open chunk's records, its time range, and per channel (log time, offset in it).
    chunk: Vec<u8>,
    chunk_times: Option<(u64, u64)>,
    chunk_index: BTreeMap<u16, Vec<(u64, u64)>>,
    chunk_indexes: Vec<Vec<u8>>,
    metadata: Vec<(String, Vec<(String, String)>)>,
    times: Option<(u64, u64)>,
    counts: BTreeMap<u16, u64>,
}

impl<W: Write> McapWriter<W> {
    /// Starts the file: magic and header with `profile` (rosbag2: "ros2") and `library`.
    pub fn new(mut out: W, profile: &str, library: &str) -> std::io::Result<Self> {
        let mut b = MAGIC.to_vec();
        let mut c = Vec::new();
        string(&mut c, profile);
        string(&mut c, library);
        record(&mut b, op::HEADER, &c);
        out.write_all(&b)?;
        Ok(Self {
            out,
            pos: b.len() as u64,
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk: Vec::with_capacity(CHUNK_BYTES + 4096),
            chunk_times: None,
            chunk_index: BTreeMap::new(),
            chunk_indexes: Vec::new(),
            metadata: Vec::new(),
            times: None,
            counts: BTreeMap::new(),
        })
    }

    /// Adds a schema (ids from 1); its record goes into the data section now.
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &str) -> u16 {
        let s = Schema {
            id: self.schemas.len() as u16 + 1,
            name: name.to_string(),
            encoding: encoding.to_string(),
            data: data.to_string(),
        };
        s.record(&mut self.chunk);
        self.schemas.push(s);
        self.schemas.len() as u16
    }

    /// Adds a channel on `schema_id` (ids from 1).
    pub fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
        metadata: Vec<(String, String)>,
    ) -> u16 {
        let c = Channel {
            id: self.channels.len() as u16 + 1,
            schema_id,
            topic: topic.to_string(),
            message_encoding: message_encoding.to_string(),
            metadata,
        };
        c.record(&mut self.chunk);
        self.counts.insert(c.id, 0);
        self.channels.push(c);
        self.channels.len() as u16
    }

    /// One message on `channel` logged (and published) at `time_ns`.
    pub fn write(&mut self, channel: u16, time_ns: u64, data: &[u8]) -> std::io::Result<()> {
        let offset = self.chunk.len() as u64;
        self.chunk.push(op::MESSAGE);
        u64le(&mut self.chunk, (2 + 4 + 8 + 8 + data.len()) as u64);
        u16le(&mut self.chunk, channel);
        u32le(&mut self.chunk, 0); // sequence: not tracked, as rosbag2 does
        u64le(&mut self.chunk, time_ns);
        u64le(&mut self.chunk, time_ns);
        self.chunk.extend_from_slice(data);
        self.chunk_index
            .entry(channel)
            .or_default()
            .push((time_ns, offset));
        *self.counts.entry(channel).or_default() += 1;
        let widen = |r: &mut Option<(u64, u64)>| {
            *r = Some(match *r {
                Some((a, b)) => (a.min(time_ns), b.max(time_ns)),
                None => (time_ns, time_ns),
            })
        };
        widen(&mut self.chunk_times);
        widen(&mut self.times);
        if self.chunk.len() >= CHUNK_BYTES {
            self.close_chunk()?;
        }
        Ok(())
    }

    /// A metadata record, written with the summary (rosbag2 writes "rosbag2").
    pub fn add_metadata(&mut self, name: &str, pairs: Vec<(String, String)>) {
        self.metadata.push((name.to_string(), pairs));
    }

    fn emit(&mut self, b: &[u8]) -> std::io::Result<()> {
        self.out.write_all(b)?;
        self.pos += b.len() as u64;
        Ok(())
    }

    fn close_chunk(&mut self) -> std::io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let (start, end) = self.chunk_times.unwrap_or((0, 0));
        let records = std::mem::take(&mut self.chunk);
        let mut head = Vec::with_capacity(64);
        head.push(op::CHUNK);
        u64le(&mut head, (8 + 8 + 8 + 4 + 4 + 8 + records.len()) as u64);
        u64le(&mut head, start);
        u64le(&mut head, end);
        u64le(&mut head, records.len() as u64);
        u32le(&mut head, 0); // uncompressed CRC: not computed
        string(&mut head, ""); // no compression
        u64le(&mut head, records.len() as u64);
        let chunk_start = self.pos;
        self.emit(&head)?;
        self.emit(&records)?;
        let chunk_length = self.pos - chunk_start;
        // Message indexes, one per channel, after the chunk.
        let index = std::mem::take(&mut self.chunk_index);
        let mut offsets = Vec::new();
        let indexes_start = self.pos;
        for (channel, entries) in &index {
            let mut c = Vec::with_capacity(6 + entries.len() * 16);
            u16le(&mut c, *channel);
            u32le(&mut c, (entries.len() * 16) as u32);
            for (t, o) in entries {
                u64le(&mut c, *t);
                u64le(&mut c, *o);
            }
            let mut b = Vec::with_capacity(c.len() + 9);
            record(&mut b, op::MESSAGE_INDEX, &c);
            offsets.push((*channel, self.pos));
            self.emit(&b)?;
        }
        let mut ci = Vec::new();
        u64le(&mut ci, start);
        u64le(&mut ci, end);
        u64le(&mut ci, chunk_start);
        u64le(&mut ci, chunk_length);
        u32le(&mut ci, (offsets.len() * 10) as u32);
        for (channel, at) in offsets {
            u16le(&mut ci, channel);
            u64le(&mut ci, at);
        }
        u64le(&mut ci, self.pos - indexes_start);
        string(&mut ci, "");
        u64le(&mut ci, records.len() as u64); // compressed size
        u64le(&mut ci, records.len() as u64); // uncompressed size
        self.chunk_indexes.push(ci);
        self.chunk = records;
        self.chunk.clear();
        self.chunk_times = None;
        Ok(())
    }

    /// Closes the last chunk, writes the metadata, data end, summary and footer, and
    /// returns the output.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.close_chunk()?;
        let mut metadata_index = Vec::new();
        for (name, pairs) in std::mem::take(&mut self.metadata) {
            let mut c = Vec::new();
            string(&mut c, &name);
            string_map(&mut c, &pairs);
            let mut b = Vec::new();
            record(&mut b, op::METADATA, &c);
            let mut mi = Vec::new();
            u64le(&mut mi, self.pos);
            u64le(&mut mi, b.len() as u64);
            string(&mut mi, &name);
            metadata_index.push(mi);
            self.emit(&b)?;
        }
        let mut b = Vec::new();
        record(&mut b, op::DATA_END, &0u32.to_le_bytes());
        self.emit(&b)?;

        // The summary: one group per record kind, then its offsets.
        let summary_start = self.pos;
        let mut groups: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |w: &mut Self, opcode: u8, bytes: Vec<u8>| -> std::io::Result<()> {
            if !bytes.is_empty() {
                groups.push((opcode, w.pos, bytes.len() as u64));
                w.emit(&bytes)?;
            }
            Ok(())
        };
        let mut b = Vec::new();
        for s in &self.schemas {
            s.record(&mut b);
        }
        group(&mut self, op::SCHEMA, b)?;
        let mut b = Vec::new();
        for c in &self.channels {
            c.record(&mut b);
        }
        group(&mut self, op::CHANNEL, b)?;
        let mut b = Vec::new();
        for ci in &self.chunk_indexes {
            record(&mut b, op::CHUNK_INDEX, ci);
        }
        group(&mut self, op::CHUNK_INDEX, b)?;
        let mut b = Vec::new();
        for mi in &metadata_index {
            record(&mut b, op::METADATA_INDEX, mi);
        }
        group(&mut self, op::METADATA_INDEX, b)?;
        let (start, end) = self.times.unwrap_or((0, 0));
        let mut st = Vec::new();
        u64le(&mut st, self.counts.values().sum());
        u16le(&mut st, self.schemas.len() as u16);
        u32le(&mut st, self.channels.len() as u32);
        u32le(&mut st, 0); // attachments
        u32le(&mut st, metadata_index.len() as u32);
        u32le(&mut st, self.chunk_indexes.len() as u32);
        u64le(&mut st, start);
        u64le(&mut st, end);
        u32le(&mut st, (self.counts.len() * 10) as u32);
        for (channel, n) in &self.counts {
            u16le(&mut st, *channel);
            u64le(&mut st, *n);
        }
        let mut b = Vec::new();
        record(&mut b, op::STATISTICS, &st);
        group(&mut self, op::STATISTICS, b)?;
        let summary_offset_start = self.pos;
        let mut b = Vec::new();
        for (opcode, at, len) in &groups {
            let mut c = vec![*opcode];
            u64le(&mut c, *at);
            u64le(&mut c, *len);
            record(&mut b, op::SUMMARY_OFFSET, &c);
        }
        let mut f = Vec::new();
        u64le(&mut f, summary_start);
        u64le(&mut f, summary_offset_start);
        u32le(&mut f, 0); // summary CRC: not computed
        record(&mut b, op::FOOTER, &f);
        b.extend_from_slice(MAGIC);
        self.emit(&b)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Walks the records of `b` from `at` to `end`: (opcode, content).
    fn records(b: &[u8], mut at: usize, end: usize) -> Vec<(u8, &[u8])> {
        let mut v = Vec::new();
        while at < end {
            let len = u64::from_le_bytes(b[at + 1..at + 9].try_into().unwrap()) as usize;
            v.push((b[at], &b[at + 9..at + 9 + len]));
            at += 9 + len;
        }
        v
    }

    #[test]
    fn footer_and_summary_offsets_point_at_their_records() {
        let mut w = McapWriter::new(Vec::new(), "ros2", "test").unwrap();
        let s = w.add_schema("std_msgs/msg/Float64", "ros2msg", "float64 data");
        let c = w.add_channel(s, "/x", "cdr", vec![]);
        for k in 0..3u64 {
            w.write(c, 10 + k, &[0, 1, 0, 0, k as u8]).unwrap();
        }
        w.add_metadata("rosbag2", vec![("k".into(), "v".into())]);
        let b = w.finish().unwrap();
        assert_eq!(&b[..8], MAGIC);
        assert_eq!(&b[b.len() - 8..], MAGIC);
        let footer = &b[b.len() - 8 - 29..b.len() - 8];
        assert_eq!(footer[0], op::FOOTER);
        let summary_start = u64::from_le_bytes(footer[9..17].try_into().unwrap()) as usize;
        let offsets_start = u64::from_le_bytes(footer[17..25].try_into().unwrap()) as usize;
        // Each summary offset names a group made of records of its opcode only.
        let mut kinds = Vec::new();
        for (opcode, c) in records(&b, offsets_start, b.len() - 8 - 29) {
            assert_eq!(opcode, op::SUMMARY_OFFSET);
            let at = u64::from_le_bytes(c[1..9].try_into().unwrap()) as usize;
            let len = u64::from_le_bytes(c[9..17].try_into().unwrap()) as usize;
            assert!(at >= summary_start);
            let group = records(&b, at, at + len);
            assert!(!group.is_empty() && group.iter().all(|(o, _)| *o == c[0]));
            kinds.push(c[0]);
        }
        assert_eq!(
            kinds,
            [
                op::SCHEMA,
                op::CHANNEL,
                op::CHUNK_INDEX,
                op::METADATA_INDEX,
                op::STATISTICS
            ]
        );
        // The data section: header, chunk, message index, metadata, data end.
        let data: Vec<u8> = records(&b, 8, summary_start).iter().map(|r| r.0).collect();
        assert_eq!(
            data,
            [
                op::HEADER,
                op::CHUNK,
                op::MESSAGE_INDEX,
                op::METADATA,
                op::DATA_END
            ]
        );
    }
}
