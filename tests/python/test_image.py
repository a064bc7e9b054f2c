"""cvarl.image: animated GIFs of RGB frames (the report's encoder) and PNGs."""
import numpy as np
import pytest

import cvarl
from gif_format import gif_blocks


def frames(n, h=24, w=32):
    out = []
    for k in range(n):
        f = np.full((h, w, 3), 255, dtype=np.uint8)
        f[4:10, 2 + 5 * k:8 + 5 * k] = (200, 30, 30)  # a square moving right
        out.append(f)
    return out


def test_gif_has_every_frame_at_the_frames_size(tmp_path):
    path = tmp_path / "a.gif"
    cvarl.image.save_gif(path, frames(3), delay_cs=20)
    assert gif_blocks(path.read_bytes()) == (32, 24, 3)


@pytest.mark.parametrize("bad, says", [
    ([], "give at least one frame"),
    ([np.zeros((24, 32, 3), np.uint8), np.zeros((24, 30, 3), np.uint8)], "frame 1 is 24 x 30"),
    ([np.zeros((24, 32), np.uint8)], "frame 0: expected an H x W x 3 array"),
    ([np.zeros((24, 32, 3), np.float64)], "frame 0: expected uint8"),
])
def test_bad_frames_raise_and_write_nothing(tmp_path, bad, says):
    path = tmp_path / "b.gif"
    with pytest.raises(ValueError, match=says):
        cvarl.image.save_gif(path, bad)
    assert list(tmp_path.iterdir()) == []
