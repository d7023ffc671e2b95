// A spectrogram of a take's sound, drawn by the page from the decoded samples: one short-time
// spectrum (Hann window of about 30 ms, radix-2 FFT) per pixel column, 0 to 8 kHz, in dB
// against the take's loudest bin over a 70 dB range.
//
//   const image = spectrogram(samples, sampleRate, durationS, width, height);  // ImageData
const TOP_HZ = 8000;
const RANGE_DB = 70;

// In place: re[] and im[] of length 2^k.
function fft(re, im) {
  const n = re.length;
  for (let i = 1, j = 0; i < n; ++i) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      [re[i], re[j]] = [re[j], re[i]];
      [im[i], im[j]] = [im[j], im[i]];
    }
  }
  for (let size = 2; size <= n; size <<= 1) {
    const step = (-2 * Math.PI) / size;
    for (let start = 0; start < n; start += size) {
      for (let k = 0; k < size / 2; ++k) {
        const wr = Math.cos(step * k), wi = Math.sin(step * k);
        const a = start + k, b = a + size / 2;
        const tr = re[b] * wr - im[b] * wi, ti = re[b] * wi + im[b] * wr;
        re[b] = re[a] - tr;
        im[b] = im[a] - ti;
        re[a] += tr;
        im[a] += ti;
      }
    }
  }
}

export function spectrogram(samples, sampleRate, durationS, width, height) {
  let n = 256;
  while (n < 0.03 * sampleRate) n <<= 1;
  const window = Float32Array.from({ length: n }, (_, i) => 0.5 - 0.5 * Math.cos((2 * Math.PI * i) / n));
  const bins = Math.min(n / 2, Math.ceil((TOP_HZ / sampleRate) * n));
  const power = new Float32Array(width * bins);
  const re = new Float32Array(n), im = new Float32Array(n);
  let loudest = 1e-12;
  for (let x = 0; x < width; ++x) {
    const centre = Math.round(((x + 0.5) / width) * durationS * sampleRate);
    for (let i = 0; i < n; ++i) {
      const at = centre - n / 2 + i;
      re[i] = at >= 0 && at < samples.length ? samples[at] * window[i] : 0;
      im[i] = 0;
    }
    fft(re, im);
    for (let b = 0; b < bins; ++b) {
      const p = re[b] * re[b] + im[b] * im[b];
      power[x * bins + b] = p;
      if (p > loudest) loudest = p;
    }
  }
  const image = new ImageData(width, height);
  for (let x = 0; x < width; ++x) {
    for (let y = 0; y < height; ++y) {
      const b = Math.min(bins - 1, Math.floor(((height - 1 - y) / height) * bins));
      const db = 10 * Math.log10(power[x * bins + b] / loudest + 1e-12);
      const shade = 255 - Math.round(255 * Math.min(1, Math.max(0, (db + RANGE_DB) / RANGE_DB)));
      const at = 4 * (y * width + x);
      image.data[at] = shade;
      image.data[at + 1] = shade;
      image.data[at + 2] = shade;
      image.data[at + 3] = 255;
    }
  }
  return image;
}
