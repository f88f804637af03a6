/**
 * One mechanism toggles every view layer (STYLE.md: one renderer module per kind of layer,
 * each with its settings, draw step and dispose). The registry knows nothing about canvases:
 * it keeps order and on/off state, so it is unit-tested without a DOM.
 */
export interface LayerInfo {
  /** Stable id, used in storage and by tests (`data-layer`). */
  id: string;
  /** Label on the toggle. */
  label: string;
  /** Shown when the app starts. */
  defaultOn: boolean;
}

export interface Layer<C> extends LayerInfo {
  draw(ctx: C): void;
  dispose?(): void;
}

export class LayerRegistry<C> {
  private readonly layers: Layer<C>[] = [];
  private readonly on = new Set<string>();
  private readonly listeners: ((id: string, on: boolean) => void)[] = [];

  register(layer: Layer<C>): void {
    if (this.layers.some((l) => l.id === layer.id)) throw new Error(`layer '${layer.id}' is registered twice`);
    this.layers.push(layer);
    if (layer.defaultOn) this.on.add(layer.id);
  }

  list(): readonly Layer<C>[] {
    return this.layers;
  }

  isOn(id: string): boolean {
    return this.on.has(id);
  }

  set(id: string, on: boolean): void {
    if (!this.layers.some((l) => l.id === id)) throw new Error(`no layer '${id}'`);
    if (this.on.has(id) === on) return;
    if (on) this.on.add(id);
    else this.on.delete(id);
    for (const fn of this.listeners) fn(id, on);
  }

  toggle(id: string): void {
    this.set(id, !this.isOn(id));
  }

  onChange(fn: (id: string, on: boolean) => void): void {
    this.listeners.push(fn);
  }

  /** The layers that are on, in registration order (bottom first). */
  visible(): Layer<C>[] {
    return this.layers.filter((l) => this.on.has(l.id));
  }

  /** Applies a saved state (ids → on); unknown ids are ignored so old saves don't break. */
  restore(state: Record<string, boolean>): void {
    for (const l of this.layers) if (typeof state[l.id] === 'boolean') this.set(l.id, state[l.id]!);
  }

  snapshot(): Record<string, boolean> {
    return Object.fromEntries(this.layers.map((l) => [l.id, this.on.has(l.id)]));
  }

  dispose(): void {
    for (const l of this.layers) l.dispose?.();
  }
}
