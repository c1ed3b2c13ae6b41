// Small WebGL2 helpers: shader programs and the field render target.

export function compile(gl: WebGL2RenderingContext, type: GLenum, source: string, name: string): WebGLShader {
  const s = gl.createShader(type);
  if (s === null) throw new Error(`cannot create shader ${name}`);
  gl.shaderSource(s, source);
  gl.compileShader(s);
  if (gl.getShaderParameter(s, gl.COMPILE_STATUS) !== true) {
    const log = gl.getShaderInfoLog(s) ?? '';
    gl.deleteShader(s);
    throw new Error(`shader ${name}: ${log}`);
  }
  return s;
}

export interface Program {
  program: WebGLProgram;
  uniform(name: string): WebGLUniformLocation | null;
}

export function program(gl: WebGL2RenderingContext, vs: string, fs: string, name: string): Program {
  const p = gl.createProgram();
  const v = compile(gl, gl.VERTEX_SHADER, vs, `${name}.vert`);
  const f = compile(gl, gl.FRAGMENT_SHADER, fs, `${name}.frag`);
  gl.attachShader(p, v);
  gl.attachShader(p, f);
  gl.linkProgram(p);
  gl.deleteShader(v);
  gl.deleteShader(f);
  if (gl.getProgramParameter(p, gl.LINK_STATUS) !== true) {
    throw new Error(`program ${name}: ${gl.getProgramInfoLog(p) ?? ''}`);
  }
  const cache = new Map<string, WebGLUniformLocation | null>();
  return {
    program: p,
    uniform(u: string) {
      if (!cache.has(u)) cache.set(u, gl.getUniformLocation(p, u));
      return cache.get(u) ?? null;
    },
  };
}

/** How the field is stored: half floats where the GPU can render to them,
 * else 8-bit (then the splats are scaled down so sums stay below 1). */
export interface FieldFormat {
  internalFormat: GLenum;
  type: GLenum;
  name: 'RGBA16F' | 'RGBA8';
  gain: number;
}

export function fieldFormat(gl: WebGL2RenderingContext): FieldFormat {
  const float = gl.getExtension('EXT_color_buffer_float') ?? gl.getExtension('EXT_color_buffer_half_float');
  if (float !== null) return { internalFormat: gl.RGBA16F, type: gl.HALF_FLOAT, name: 'RGBA16F', gain: 1 };
  // An interior point of the liquid sums to about π (kernel radius 2 dx):
  // 1/6 keeps it below the 8-bit ceiling of 1.
  return { internalFormat: gl.RGBA8, type: gl.UNSIGNED_BYTE, name: 'RGBA8', gain: 1 / 6 };
}

export interface Target {
  texture: WebGLTexture;
  framebuffer: WebGLFramebuffer;
  width: number;
  height: number;
}

export function createTarget(gl: WebGL2RenderingContext, f: FieldFormat, width: number, height: number): Target {
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texImage2D(gl.TEXTURE_2D, 0, f.internalFormat, width, height, 0, gl.RGBA, f.type, null);
  // Linear filtering: the field is smooth, so a lower-resolution target
  // upsamples without blocks (half floats are filterable in WebGL2).
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  const framebuffer = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
  const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  if (status !== gl.FRAMEBUFFER_COMPLETE) {
    gl.deleteFramebuffer(framebuffer);
    gl.deleteTexture(texture);
    throw new Error(`field target ${f.name} incomplete (0x${status.toString(16)})`);
  }
  return { texture, framebuffer, width, height };
}

export function deleteTarget(gl: WebGL2RenderingContext, t: Target): void {
  gl.deleteFramebuffer(t.framebuffer);
  gl.deleteTexture(t.texture);
}
