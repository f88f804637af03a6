/**
 * The CLI's MCAP output: a RunMcapWriter on a file (src/io/mcap/node.ts), with errors turned
 * into one CliError naming the file. Shared by `rumbo sim --mcap` and `rumbo slam --mcap`.
 */
import { RunMcapWriter, type GridSource, type RunMcapOptions, type RunStep } from '../io/mcap/run-writer.js';
import { McapFileSink } from '../io/mcap/node.js';
import { describeFsError, type OutputBatch } from '../io/files/node.js';
import { CliError } from './errors.js';

export interface McapOutput {
  /** Encodes the step now; the write completes in order (errors surface at close). */
  step(s: RunStep, map?: GridSource): void;
  /** Finishes the file; it is put in place by the batch's commit. */
  close(map?: GridSource): Promise<RunMcapWriter['counts']>;
}

function fail(path: string, e: unknown): never {
  throw new CliError(`${path}: cannot write the MCAP file (${describeFsError(e)})`);
}

/** `--mcap` must name a .mcap file: checked with the other options, before any work. */
export function checkMcapName(path: string | undefined): void {
  if (path !== undefined && !/\.mcap$/i.test(path)) throw new CliError(`--mcap: expected a .mcap file name, got '${path}'`);
}

export async function openMcapOutput(path: string, batch: OutputBatch, o: RunMcapOptions = {}): Promise<McapOutput> {
  checkMcapName(path);
  let sink: McapFileSink;
  let writer: RunMcapWriter;
  try {
    sink = new McapFileSink(path, batch);
    writer = await RunMcapWriter.create(sink, o);
  } catch (e) {
    fail(path, e);
  }
  let failed: unknown = null;
  return {
    step(s, map) {
      void writer.step(s, map).catch((e: unknown) => (failed ??= e));
    },
    async close(map) {
      try {
        if (failed) throw failed;
        await writer.close(map);
        sink.close();
      } catch (e) {
        fail(path, e);
      }
      return writer.counts;
    },
  };
}
