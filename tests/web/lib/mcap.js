// Reading hexnav's MCAP recordings with the MCAP project's own reader (@mcap/core) and decoding
// their CDR with Foxglove's OMG IDL parser and CDR reader, from the IDL text in each schema.
import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

// Every record, in file order, through the streaming reader with CRC checks (chunks, data section,
// summary): throws on a malformed file.
export function streamRecords(path) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(new Uint8Array(readFileSync(path)));
  const records = [];
  for (let r; (r = reader.nextRecord()) !== undefined; ) records.push(r);
  if (!reader.done()) throw new Error(`${path}: the stream reader did not reach the end (${reader.bytesRemaining()} bytes left)`);
  return records;
}

// The indexed reader (footer, summary, chunk indexes, message indexes): its messages in log-time
// order, each decoded, grouped by topic: { topic: [{logTime, publishTime, value, schemaName}] }.
export async function readDecoded(path) {
  const fh = await open(path, "r");
  const readable = {
    size: async () => BigInt((await fh.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      await fh.read(buf, 0, Number(size), Number(offset));
      return buf;
    },
  };
  try {
    const reader = await McapIndexedReader.Initialize({ readable });
    const decoders = new Map();
    for (const [id, ch] of reader.channelsById) {
      const schema = reader.schemasById.get(ch.schemaId);
      if (schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr")
        throw new Error(`${ch.topic}: schema ${schema.encoding}, messages ${ch.messageEncoding}`);
      const text = new TextDecoder().decode(schema.data);
      decoders.set(id, { topic: ch.topic, schemaName: schema.name, reader: new MessageReader(schema.name, parseIDL(text)) });
    }
    const byTopic = {};
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const d = decoders.get(m.channelId);
      (byTopic[d.topic] ??= []).push({ logTime: m.logTime, publishTime: m.publishTime, value: d.reader.readMessage(m.data), raw: m.data });
    }
    return { reader, byTopic };
  } finally {
    await fh.close();
  }
}

// trajectory.csv (docs/cli.md) as rows of numbers by column name.
export function readTrajectory(path) {
  const [head, ...lines] = readFileSync(path, "utf8").trim().split("\n");
  const cols = head.split(",");
  return lines.map((l) => Object.fromEntries(l.split(",").map((v, i) => [cols[i], cols[i] === "mode" ? v : Number(v)])));
}
