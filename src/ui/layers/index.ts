import { LayerRegistry } from './registry.js';
import type { DrawContext } from './draw-context.js';
import { backgroundGridLayer } from './background-grid.js';
import { occupancyGridLayer } from './occupancy-grid.js';
import { wallsLayer } from './walls.js';
import { lineMapLayer } from './line-map.js';
import { ldsRaysLayer } from './lds-rays.js';
import { ldsPointsLayer } from './lds-points.js';
import { clustersLayer } from './clusters.js';
import { segmentsLayer } from './segments.js';
import { plannedPathLayer } from './planned-path.js';
import { estTrajectoryLayer, odomTrajectoryLayer, trueTrajectoryLayer } from './trajectory.js';
import { markersLayer } from './markers.js';
import { robotLayer } from './robot.js';
import { scaleBarLayer } from './scale-bar.js';

/** Every 2D layer, bottom to top. */
export function createLayerRegistry(): LayerRegistry<DrawContext> {
  const r = new LayerRegistry<DrawContext>();
  for (const l of [
    backgroundGridLayer,
    occupancyGridLayer,
    wallsLayer,
    lineMapLayer,
    ldsRaysLayer,
    ldsPointsLayer,
    clustersLayer,
    segmentsLayer,
    plannedPathLayer,
    trueTrajectoryLayer,
    odomTrajectoryLayer,
    estTrajectoryLayer,
    markersLayer,
    robotLayer,
    scaleBarLayer,
  ]) r.register(l);
  return r;
}
