import type { LayerRegistry } from '../layers/registry.js';
import { byId } from './dom.js';

/** One checkbox per view layer, kept in step with the registry both ways. */
export class LayerPanel<C> {
  constructor(layers: LayerRegistry<C>) {
    const host = byId('layers');
    const boxes = new Map<string, HTMLInputElement>();
    for (const l of layers.list()) {
      const label = document.createElement('label');
      const cb = document.createElement('input');
      cb.type = 'checkbox';
      cb.checked = layers.isOn(l.id);
      cb.dataset.layer = l.id;
      cb.addEventListener('change', () => layers.set(l.id, cb.checked));
      label.append(cb, l.label);
      host.appendChild(label);
      boxes.set(l.id, cb);
    }
    layers.onChange((id, on) => {
      const cb = boxes.get(id);
      if (cb) cb.checked = on;
    });
  }
}
