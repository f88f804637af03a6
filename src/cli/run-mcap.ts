/**
 * The CLI's MCAP output: a RunMcapWriter on a file (src/io/mcap/node.ts), with errors turned
 * into one CliError naming the file. Shared by `rumbo sim --mcap` and `rumbo slam --mcap`.
 */
import { RunMcapWriter, type GridSource, type RunMcapOptions, type RunStep } from '../io/mcap/run-writer.js';
import { McapFileSink } from '../io/mcap/node.js';
import { CliError } from './errors.js';

export interface McapOutput {
  /** Encodes the step now; the write completes in order (errors surface at close). */
  step(s: RunStep, map?: GridSource): void;
  close(map?: GridSource): Promise<RunMcapWriter['counts']>;
}

function fail(path: string, e: unknown): never {
  const err = e as NodeJS.ErrnoException;
  throw new CliError(`${path}: cannot write the MCAP file (${err.code ?? err.message})`);
}

export async function openMcapOutput(path: string, o: RunMcapOptions = {}): Promise<McapOutput> {
  if (!/\.mcap$/i.test(path)) throw new CliError(`--mcap: expected a .mcap file name, got '${path}'`);
  let sink: McapFileSink;
  let writer: RunMcapWriter;
  try {
    sink = new McapFileSink(path);
    writer = await RunMcapWriter.create(sink, o);
  } catch (e) {
    fail(path, e);
  }
  return {
    step(s, map) {
      void writer.step(s, map).catch(() => undefined);
    },
    async close(map) {
      try {
        await writer.close(map);
        sink.close();
      } catch (e) {
        fail(path, e);
      }
      return writer.counts;
    },
  };
}
