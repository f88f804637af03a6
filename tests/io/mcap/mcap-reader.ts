/** Test helper: an MCAP file read back with @mcap/core and decoded from its own schemas. */
import { McapStreamReader } from '@mcap/core';
import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';

export interface ReadBack {
  header: { profile: string; library: string };
  /** topic → { schema name, schema encoding, message encoding } */
  channels: Map<string, { schema: string; schemaEncoding: string; messageEncoding: string; metadata: Map<string, string> }>;
  /** Every message in file order, decoded. */
  messages: { topic: string; logTime: bigint; sequence: number; msg: Record<string, unknown> }[];
  metadata: Map<string, Map<string, string>>;
  /** Whether the file ended with a summary and the closing magic (an indexed, complete file). */
  complete: boolean;
}

export function readMcap(bytes: Uint8Array): ReadBack {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const schemas = new Map<number, { name: string; encoding: string; data: Uint8Array }>();
  const byId = new Map<number, { topic: string; decode: MessageReader }>();
  const out: ReadBack = { header: { profile: '', library: '' }, channels: new Map(), messages: [], metadata: new Map(), complete: false };
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === 'Header') out.header = { profile: r.profile, library: r.library };
    else if (r.type === 'Schema') schemas.set(r.id, { name: r.name, encoding: r.encoding, data: r.data });
    else if (r.type === 'Channel') {
      if (byId.has(r.id)) continue; // repeated in the summary
      const s = schemas.get(r.schemaId)!;
      out.channels.set(r.topic, { schema: s.name, schemaEncoding: s.encoding, messageEncoding: r.messageEncoding, metadata: r.metadata });
      byId.set(r.id, { topic: r.topic, decode: new MessageReader(parse(new TextDecoder().decode(s.data), { ros2: true })) });
    } else if (r.type === 'Message') {
      const c = byId.get(r.channelId)!;
      out.messages.push({ topic: c.topic, logTime: r.logTime, sequence: r.sequence, msg: c.decode.readMessage(r.data) as Record<string, unknown> });
    } else if (r.type === 'Metadata') out.metadata.set(r.name, r.metadata);
    else if (r.type === 'Footer') out.complete = true;
  }
  out.complete &&= reader.done();
  return out;
}
