/**
 * An error meant for the user: main() prints its message as one line and exits non-zero,
 * never a stack trace. Say what and where: "scene.json: walls[3][2]: expected a number".
 */
export class CliError extends Error {
  constructor(
    message: string,
    readonly exitCode = 2,
  ) {
    super(message);
    this.name = 'CliError';
  }
}
