// WebGL2 liquid renderer: screen-space metaballs. Pass 1 splats every
// particle as a soft kernel into an offscreen field texture (additive
// blending); pass 2 thresholds the field into one shaded surface. Or, as a
// toggle, the raw particles. Walls and labels are drawn by overlay.ts on a
// 2D canvas on top.
//
// The surface is masked on the outer side of every wall with a stencil:
// the field reaches about one spacing past the outermost particles, which
// sit half a spacing from the wall, so unmasked the liquid would seem to
// soak into the walls. Only a band along the outside of the walls is
// masked, not everything outside the container: liquid that falls out
// through the drain is drawn as it falls.

import splatVert from '../shaders/splat.vert.glsl?raw';
import splatFrag from '../shaders/splat.frag.glsl?raw';
import fullscreenVert from '../shaders/fullscreen.vert.glsl?raw';
import surfaceFrag from '../shaders/surface.frag.glsl?raw';
import pointsVert from '../shaders/points.vert.glsl?raw';
import pointsFrag from '../shaders/points.frag.glsl?raw';
import outlineVert from '../shaders/outline.vert.glsl?raw';
import outlineFrag from '../shaders/outline.frag.glsl?raw';
import type { ColourKind, ViewKind } from '../params';
import { fitCanvas } from './view';
import { createTarget, deleteTarget, fieldFormat, program } from './gl';
import type { FieldFormat, Program, Target } from './gl';
import { clipTransform } from './view';
import type { View } from './view';

/** Kernel radius of a splat, in particle spacings. */
export const SPLAT_RADIUS = 2;
/** A splat reaches this fraction of (speed × the jet's particle interval)
 * along its velocity: two kernels (1 − r²)³ sum to THRESHOLD (0.6) midway
 * between them when each reaches 0.87 of the distance between them. */
export const STRETCH = 1.4;
/** Longest splat, in kernel radii (a fast drop is a streak, not a line). */
export const MAX_STRETCH = 4;
/** Surface threshold of the summed field (a lone particle peaks at 1, the
 * interior of the liquid sums to about π with a radius of 2 spacings). */
export const THRESHOLD = 0.6;
/** The field is rendered at this fraction of the canvas resolution: it is
 * smooth, and the splat pass is the costly one. */
export const FIELD_SCALE = 0.5;
export const BACKGROUND: readonly [number, number, number] = [0.055, 0.067, 0.086];
/** Width of the masked band along the outside of the walls, in spacings. */
export const WALL_BAND = 2;

/**
 * Triangles (x, y per vertex, world m) covering a band `band` m wide on
 * the outer side of each wall segment (fluid is on the left of a → b), with
 * a wedge at each corner where one segment ends where another starts, so
 * the band has no gaps at convex corners. The open drain is no segment,
 * so nothing is masked there.
 */
export function wallBand(walls: Float32Array, band: number): Float32Array {
  const out: number[] = [];
  const n = Math.floor(walls.length / 4);
  const seg = (k: number): [number, number, number, number] => [
    walls[4 * k] ?? 0,
    walls[4 * k + 1] ?? 0,
    walls[4 * k + 2] ?? 0,
    walls[4 * k + 3] ?? 0,
  ];
  /** Outward (right-hand) normal of segment k, times band. */
  const normal = (k: number): [number, number] => {
    const [ax, ay, bx, by] = seg(k);
    const len = Math.hypot(bx - ax, by - ay) || 1;
    return [((by - ay) / len) * band, (-(bx - ax) / len) * band];
  };
  for (let k = 0; k < n; k++) {
    const [ax, ay, bx, by] = seg(k);
    const [nx, ny] = normal(k);
    out.push(ax, ay, bx, by, bx + nx, by + ny, ax, ay, bx + nx, by + ny, ax + nx, ay + ny);
  }
  const eps = 1e-6;
  for (let i = 0; i < n; i++) {
    const [, , bx, by] = seg(i);
    for (let j = 0; j < n; j++) {
      const [ax, ay] = seg(j);
      if (i === j || Math.abs(ax - bx) > eps || Math.abs(ay - by) > eps) continue;
      const [ix, iy] = normal(i);
      const [jx, jy] = normal(j);
      out.push(bx, by, bx + ix, by + iy, bx + jx, by + jy);
    }
  }
  return new Float32Array(out);
}

export interface Frame {
  count: number;
  positions: Float32Array;
  velocities: Float32Array;
}

export interface Style {
  view: ViewKind;
  colour: ColourKind;
  /** Particle spacing, m. */
  spacing: number;
  /** World height of the fill level, m. */
  level: number;
  /** Depth of the darkest shade, m. */
  depthRef: number;
  /** Speed shown as "fast", m/s. */
  speedRef: number;
  /** Time between consecutive particles of the jet leaving the nozzle, s:
   * a splat reaches its speed times this along its velocity (see
   * splat.vert.glsl); 0 draws round splats. */
  stretchTime: number;
}

export class LiquidRenderer {
  readonly gl: WebGL2RenderingContext;
  readonly format: FieldFormat;
  private readonly splat: Program;
  private readonly surface: Program;
  private readonly points: Program;
  private readonly outline: Program;
  private readonly maskVao: WebGLVertexArrayObject;
  private readonly maskBuffer: WebGLBuffer;
  private maskVertices = 0;
  private readonly hasStencil: boolean;
  private readonly vao: WebGLVertexArrayObject;
  private readonly emptyVao: WebGLVertexArrayObject;
  private readonly positionBuffer: WebGLBuffer;
  private readonly velocityBuffer: WebGLBuffer;
  private target: Target | null = null;
  private count = 0;

  constructor(readonly canvas: HTMLCanvasElement) {
    const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, premultipliedAlpha: true, stencil: true });
    if (gl === null) throw new Error('WebGL2 is not available in this browser');
    this.gl = gl;
    this.splat = program(gl, splatVert, splatFrag, 'splat');
    this.surface = program(gl, fullscreenVert, surfaceFrag, 'surface');
    this.points = program(gl, pointsVert, pointsFrag, 'points');
    this.outline = program(gl, outlineVert, outlineFrag, 'outline');
    this.format = this.pickFormat();
    this.hasStencil = gl.getContextAttributes()?.stencil === true;

    this.vao = gl.createVertexArray();
    gl.bindVertexArray(this.vao);
    const corners = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, corners);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    this.positionBuffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 2, gl.FLOAT, false, 0, 0);
    gl.vertexAttribDivisor(1, 1);
    this.velocityBuffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.velocityBuffer);
    gl.enableVertexAttribArray(2);
    gl.vertexAttribPointer(2, 2, gl.FLOAT, false, 0, 0);
    gl.vertexAttribDivisor(2, 1);
    gl.bindVertexArray(null);
    this.emptyVao = gl.createVertexArray();

    this.maskVao = gl.createVertexArray();
    gl.bindVertexArray(this.maskVao);
    this.maskBuffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.maskBuffer);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
  }

  /** The walls the surface is masked along (world m, the engine's
   * segments at the current pose), `spacing` m the particle spacing. */
  setWalls(walls: Float32Array, spacing: number): void {
    const gl = this.gl;
    const band = wallBand(walls, WALL_BAND * spacing);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.maskBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, band, gl.DYNAMIC_DRAW);
    this.maskVertices = band.length / 2;
  }

  /** Stencil = 1 on the band along the outside of the walls. */
  private stencilWalls(t: ReturnType<typeof clipTransform>): void {
    const gl = this.gl;
    if (!this.hasStencil) return; // unmasked, still correct inside
    gl.enable(gl.STENCIL_TEST);
    gl.clearStencil(0);
    gl.clear(gl.STENCIL_BUFFER_BIT);
    if (this.maskVertices >= 3) {
      gl.colorMask(false, false, false, false);
      gl.stencilFunc(gl.ALWAYS, 1, 0xff);
      gl.stencilOp(gl.KEEP, gl.KEEP, gl.REPLACE);
      const o = this.outline;
      gl.useProgram(o.program);
      gl.uniform2f(o.uniform('u_scale'), t.scale[0], t.scale[1]);
      gl.uniform2f(o.uniform('u_offset'), t.offset[0], t.offset[1]);
      gl.bindVertexArray(this.maskVao);
      gl.drawArrays(gl.TRIANGLES, 0, this.maskVertices);
      gl.bindVertexArray(null);
      gl.colorMask(true, true, true, true);
    }
    gl.stencilFunc(gl.EQUAL, 0, 0xff);
    gl.stencilOp(gl.KEEP, gl.KEEP, gl.KEEP);
  }

  /** RGBA16F if it is renderable here, else RGBA8. */
  private pickFormat(): FieldFormat {
    const f = fieldFormat(this.gl);
    if (f.name === 'RGBA8') return f;
    try {
      deleteTarget(this.gl, createTarget(this.gl, f, 4, 4));
      return f;
    } catch {
      return { internalFormat: this.gl.RGBA8, type: this.gl.UNSIGNED_BYTE, name: 'RGBA8', gain: 1 / 6 };
    }
  }

  /** Canvas size in device pixels from its CSS size and devicePixelRatio. */
  resize(cssWidth: number, cssHeight: number, dpr: number): void {
    const [w, h] = fitCanvas(this.canvas, cssWidth, cssHeight, dpr);
    const fw = Math.max(1, Math.round(w * FIELD_SCALE));
    const fh = Math.max(1, Math.round(h * FIELD_SCALE));
    if (this.target?.width !== fw || this.target.height !== fh) {
      if (this.target !== null) deleteTarget(this.gl, this.target);
      this.target = createTarget(this.gl, this.format, fw, fh);
    }
  }

  upload(frame: Frame): void {
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, frame.positions, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.velocityBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, frame.velocities, gl.DYNAMIC_DRAW);
    this.count = frame.count;
  }

  draw(view: View, style: Style): void {
    const gl = this.gl;
    const t = clipTransform(view);
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.clearColor(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    if (this.count === 0) return;
    if (style.view === 'particles') {
      this.drawPoints(t, style);
    } else {
      this.drawSurface(t, style);
    }
  }

  private drawPoints(t: ReturnType<typeof clipTransform>, style: Style): void {
    const gl = this.gl;
    const p = this.points;
    gl.useProgram(p.program);
    gl.uniform2f(p.uniform('u_scale'), t.scale[0], t.scale[1]);
    gl.uniform2f(p.uniform('u_offset'), t.offset[0], t.offset[1]);
    gl.uniform1f(p.uniform('u_radius'), 0.45 * style.spacing);
    gl.uniform1f(p.uniform('u_speedRef'), style.speedRef);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
    gl.bindVertexArray(this.vao);
    gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, this.count);
    gl.bindVertexArray(null);
    gl.disable(gl.BLEND);
  }

  private drawSurface(t: ReturnType<typeof clipTransform>, style: Style): void {
    const gl = this.gl;
    const target = this.target;
    if (target === null) return;
    // Pass 1: splat into the field.
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    gl.viewport(0, 0, target.width, target.height);
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT);
    const s = this.splat;
    gl.useProgram(s.program);
    gl.uniform2f(s.uniform('u_scale'), t.scale[0], t.scale[1]);
    gl.uniform2f(s.uniform('u_offset'), t.offset[0], t.offset[1]);
    gl.uniform1f(s.uniform('u_radius'), SPLAT_RADIUS * style.spacing);
    gl.uniform1f(s.uniform('u_speedRef'), style.speedRef);
    gl.uniform1f(s.uniform('u_stretchTime'), STRETCH * style.stretchTime);
    gl.uniform1f(s.uniform('u_maxStretch'), MAX_STRETCH);
    gl.uniform1f(s.uniform('u_gain'), this.format.gain);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.ONE, gl.ONE);
    gl.bindVertexArray(this.vao);
    gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, this.count);
    // Pass 2: threshold onto the screen, blended over the background,
    // except on the outer side of the walls.
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    gl.disable(gl.BLEND);
    this.stencilWalls(t);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
    const q = this.surface;
    gl.useProgram(q.program);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, target.texture);
    gl.uniform1i(q.uniform('u_field'), 0);
    gl.uniform1f(q.uniform('u_gain'), this.format.gain);
    gl.uniform1f(q.uniform('u_threshold'), THRESHOLD);
    gl.uniform2f(q.uniform('u_scale'), t.scale[0], t.scale[1]);
    gl.uniform2f(q.uniform('u_offset'), t.offset[0], t.offset[1]);
    gl.uniform1f(q.uniform('u_level'), style.level);
    gl.uniform1f(q.uniform('u_depthRef'), style.depthRef);
    gl.uniform1i(q.uniform('u_mode'), style.colour === 'depth' ? 0 : 1);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindVertexArray(null);
    gl.disable(gl.BLEND);
    gl.disable(gl.STENCIL_TEST);
  }
}
