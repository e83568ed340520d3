// Decodes a scene's images with the browser's own decoders (PNG, JPEG, WebP, AVIF) for the wasm,
// which carries none (less to download, and the browser decodes faster and off the main thread). Runs on the page and in the scene worker (web/scene-worker.js).
//
// In: api_scene_images' array, per image `{mime, bytes}` or the reason its bytes are missing.
// Out: `{sizes, pixels, errors}` (width and height per image, RGBA, '' where decoded) for
// api_load_scene / api_parse_scene. glTF takes pixels as stored, so colour profiles and gamma
// are ignored (`colorSpaceConversion: 'none'`) and alpha is never premultiplied.

export async function decodeImages(images) {
  const sizes = [];
  const pixels = [];
  const errors = [];
  // All decode at once (the browser decodes on its own threads); read back in order.
  const decoded = await Promise.all(images.map(async (image) => {
    if (typeof image === 'string') return { error: image };
    try {
      // The decoder sniffs the format; the type only labels the blob.
      const blob = new Blob([image.bytes], { type: image.mime || '' });
      return { bitmap: await createImageBitmap(blob, { premultiplyAlpha: 'none', colorSpaceConversion: 'none' }) };
    } catch (e) {
      return { error: `the browser cannot decode it as ${image.mime || 'an image'} (${e.message})` };
    }
  }));
  for (const { bitmap, error } of decoded) {
    let rgba = null;
    let why = error || '';
    const { width = 0, height = 0 } = bitmap || {}; // (a closed bitmap's size reads 0)
    if (bitmap) {
      try {
        rgba = readPixels(bitmap);
      } catch (e) {
        why = `its pixels could not be read (${e.message})`;
      } finally {
        bitmap.close();
      }
    }
    sizes.push(rgba ? width : 0, rgba ? height : 0);
    pixels.push(rgba || new Uint8Array(0));
    errors.push(rgba ? '' : why);
  }
  return { sizes, pixels, errors };
}

/** The bitmap's RGBA bytes, rows top first. A 2D canvas is the quick way, and exact for opaque
 *  pixels; it keeps its pixels premultiplied, which loses the colour of transparent ones (an
 *  alpha-masked leaf's edge would filter towards black), so an image with any alpha below 255
 *  is read again through WebGL, which uploads it unpremultiplied. */
function readPixels(bitmap) {
  const { width, height } = bitmap;
  const ctx = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(bitmap, 0, 0);
  const data = ctx.getImageData(0, 0, width, height).data;
  const rgba = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  if (opaque(rgba)) return rgba;
  return throughWebGL(bitmap) || rgba;
}

function opaque(rgba) {
  for (let i = 3; i < rgba.length; i += 4) if (rgba[i] !== 255) return false;
  return true;
}

let gl; // one context for every image (a page may only have a few)

function throughWebGL(bitmap) {
  if (gl === undefined) {
    gl = new OffscreenCanvas(1, 1).getContext('webgl2', { premultipliedAlpha: false, antialias: false, depth: false }) || null;
  }
  const { width, height } = bitmap;
  if (!gl || gl.isContextLost() || Math.max(width, height) > gl.getParameter(gl.MAX_TEXTURE_SIZE)) return null;
  const texture = gl.createTexture();
  const framebuffer = gl.createFramebuffer();
  try {
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) return null;
    const out = new Uint8Array(width * height * 4);
    // Row 0 of the framebuffer is row 0 of the upload: the image's top row.
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return gl.getError() === gl.NO_ERROR ? out : null;
  } finally {
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.deleteFramebuffer(framebuffer);
    gl.deleteTexture(texture);
  }
}

const NONE = { sizes: [], pixels: [], errors: [] };

/** A scene's images decoded, as api_load_scene / api_parse_scene take them; `wasm` lists them.
 *  A file with no images, or one the reader cannot read (its load says why), has none. */
export async function sceneImages(wasm, bytes, names, files, unfetched = []) {
  let images;
  try {
    images = wasm.api_scene_images(bytes, names, files);
  } catch (_) {
    return NONE;
  }
  // An image whose file the page could not fetch: what the server said, not the reader's advice
  // to load from a URL (which the user did).
  images = images.map((image, i) => (typeof image === 'string' && unfetched[i] ? unfetched[i] : image));
  return images.length ? decodeImages(images) : NONE;
}
