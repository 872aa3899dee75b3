// Pixel counts of a page screenshot, shared by the headless tests (view-test.mjs,
// contact-test.mjs). The PNGs are decoded by the page itself (an <img> drawn on a canvas), so
// the tests need no image library.

// Of screenshot pngA (a data: URL), compared with pngB (another, or null) and the background
// colour bg (0xRRGGBB, or null): n pixels; notBg of them differ from bg and diff from pngB's
// pixel at the same place (by more than 24 in the sum of |dR|, |dG|, |dB|); magenta are
// r, b > 150 and g < 90 (contact-test.mjs's contact tint lit from any side; the Panda's white
// and grey, the wood and the grey fixture and the dark background are all far from it).
export async function pixelStats(page, pngA, pngB, bg = null) {
  return page.evaluate(
    async ({ a, b, bg }) => {
      const load = (src) =>
        new Promise((res, rej) => {
          const img = new Image();
          img.onload = () => res(img);
          img.onerror = () => rej(new Error('cannot decode screenshot'));
          img.src = src;
        });
      const pixels = (img) => {
        const c = document.createElement('canvas');
        c.width = img.width;
        c.height = img.height;
        const g = c.getContext('2d');
        g.drawImage(img, 0, 0);
        return g.getImageData(0, 0, c.width, c.height).data;
      };
      const A = pixels(await load(a));
      const B = b ? pixels(await load(b)) : null;
      const bgRGB = bg === null ? null : [(bg >> 16) & 255, (bg >> 8) & 255, bg & 255];
      let notBg = 0, diff = 0, magenta = 0;
      const n = A.length / 4;
      for (let i = 0; i < A.length; i += 4) {
        if (bgRGB) {
          const d = Math.abs(A[i] - bgRGB[0]) + Math.abs(A[i + 1] - bgRGB[1]) + Math.abs(A[i + 2] - bgRGB[2]);
          if (d > 24) notBg++;
        }
        if (A[i] > 150 && A[i + 2] > 150 && A[i + 1] < 90) magenta++;
        if (B && B.length === A.length) {
          const e = Math.abs(A[i] - B[i]) + Math.abs(A[i + 1] - B[i + 1]) + Math.abs(A[i + 2] - B[i + 2]);
          if (e > 24) diff++;
        }
      }
      return { n, notBg, diff, magenta };
    },
    { a: pngA, b: pngB, bg },
  );
}
