"""Pictures without a plotting library: PNG files (libpng) and animated
GIFs (giflib, the report's encoder), written atomically, and line plots
rasterised with numpy."""
import numpy as np

from . import _cvarl

__all__ = ["save_png", "save_gif", "line_plot"]

_COLOURS = ((30, 90, 200), (220, 80, 40), (40, 160, 70), (150, 60, 190))


def save_png(path, image):
    """Writes an H x W x 3 uint8 RGB array as a PNG file."""
    image = np.asarray(image)
    if image.dtype != np.uint8:
        raise ValueError(f"image: expected uint8 RGB bytes, got {image.dtype}")
    _cvarl.save_png(str(path), image)


def save_gif(path, frames, delay_cs=10):
    """Writes a sequence of H x W x 3 uint8 RGB frames of one size as an
    animated GIF that loops, delay_cs hundredths of a second per frame (256
    colours chosen over all frames)."""
    frames = [np.asarray(f) for f in frames]
    for k, f in enumerate(frames):
        if f.dtype != np.uint8:
            raise ValueError(f"save_gif: frame {k}: expected uint8 RGB bytes, got {f.dtype}")
    _cvarl.save_gif(str(path), frames, int(delay_cs))


def line_plot(*series, width=640, height=240, margin=12):
    """The series (1-D arrays over the same samples) as coloured lines on white,
    sharing one vertical scale; an H x W x 3 uint8 array."""
    if not series:
        raise ValueError("line_plot: give at least one series")
    ys = [np.asarray(s, dtype=np.float64).reshape(-1) for s in series]
    lo = min(float(np.min(y)) for y in ys)
    hi = max(float(np.max(y)) for y in ys)
    span = hi - lo if hi > lo else 1.0
    img = np.full((height, width, 3), 255, dtype=np.uint8)
    img[height - margin, margin:width - margin] = (0, 0, 0)
    img[margin:height - margin, margin] = (0, 0, 0)
    for k, y in enumerate(ys):
        n = len(y)
        # Dense samples along the polyline, one per pixel column at least.
        t = np.linspace(0, n - 1, max(4 * (width - 2 * margin), n))
        v = np.interp(t, np.arange(n), y)
        px = np.round(margin + t / max(n - 1, 1) * (width - 2 * margin - 1)).astype(int)
        py = np.round(height - margin - 1 - (v - lo) / span * (height - 2 * margin - 1)).astype(int)
        img[py, px] = _COLOURS[k % len(_COLOURS)]
    return img
