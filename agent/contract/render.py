"""Frames of what the policy sees: the 3 x 175 tile grid as an RGB image, in numpy alone.

Both envs draw their ``render_mode="rgb_array"`` frames here, from the grid they hand the policy
and the action they last carried out, so a video of either simulator shows the same picture:
the lane left of the ego on top, every sensed vehicle coloured by its speed (the tiles carry it;
a vehicle at a standstill reads 0, free road, to the policy and here too), the ego in red with
the last action marked on it, off-road tiles dark, and a status line (action, ego speed, time)
with the colour scale. A frame, 96 x 704 pixels, costs about a quarter of a millisecond (about
a step of our simulator). :class:`Window` shows frames on a display (``render_mode="human"``).
"""

import functools
import os

import numpy as np

from agent.contract.actions import BRAKES, SUPERVISOR_ACTION_NAMES, Action
from agent.contract.config import DrivingConfig, GridSpec

_DEFAULT = DrivingConfig()
#: Pixels per 1 m tile along the road and per lane across it.
TILE_PX = 4
LANE_PX = 24
#: Blank columns left and right of the road (704 px wide: a multiple of 16, as video codecs
#: like it), and the status line's height below the road (3 x 24 + 24 = 96 px).
MARGIN_PX = 2
STATUS_PX = 24
#: Speeds are coloured on [0, this] m/s (the fast drivers' 25 m/s included).
SPEED_SCALE_MPS = 30.0
#: A vehicle leaves this much of its lane's band blank above and below it.
_INSET_PX = 5

OFF_ROAD = (24, 24, 24)
ROAD = (112, 112, 112)
MARKING = (230, 230, 230)
EGO = (228, 26, 28)
GLYPH = (255, 255, 255)
STATUS_BG = (0, 0, 0)
_EDGE = (20, 20, 20)

#: Viridis at nine evenly spaced points, dark purple (slow) to yellow (fast).
_VIRIDIS = np.array(
    [
        (68, 1, 84),
        (71, 45, 123),
        (59, 82, 139),
        (44, 114, 142),
        (33, 145, 140),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ],
    dtype=np.float64,
)
#: 256 colours from 0 to SPEED_SCALE_MPS.
SPEED_LUT = np.stack(
    [np.interp(np.linspace(0, 1, 256), np.linspace(0, 1, len(_VIRIDIS)), c) for c in _VIRIDIS.T],
    axis=1,
).astype(np.uint8)


def speed_colours(speed_mps: np.ndarray) -> np.ndarray:
    """The RGB colour (..., 3) uint8 of each speed on the frames' scale."""
    idx = np.clip(np.asarray(speed_mps) / SPEED_SCALE_MPS * 255.0, 0, 255).astype(np.intp)
    return SPEED_LUT[idx]


# -- a 3 x 5 pixel font (drawn at twice the size) and the action markers -----------------------
_FONT_ROWS = {
    "0": "111101101101111",
    "1": "010110010010111",
    "2": "111001111100111",
    "3": "111001111001111",
    "4": "101101111001001",
    "5": "111100111001111",
    "6": "111100111101111",
    "7": "111001010010010",
    "8": "111101111101111",
    "9": "111101111001111",
    "A": "010101111101101",
    "B": "110101110101110",
    "C": "011100100100011",
    "D": "110101101101110",
    "E": "111100110100111",
    "F": "111100110100100",
    "G": "011100101101011",
    "H": "101101111101101",
    "I": "111010010010111",
    "J": "001001001101010",
    "K": "101101110101101",
    "L": "100100100100111",
    "M": "101111111101101",
    "N": "110101101101101",
    "O": "010101101101010",
    "P": "110101110100100",
    "Q": "010101101110011",
    "R": "110101110101101",
    "S": "011100010001110",
    "T": "111010010010010",
    "U": "101101101101111",
    "V": "101101101101010",
    "W": "101101111111101",
    "X": "101101010101101",
    "Y": "101101010010010",
    "Z": "111001010100111",
    " ": "000000000000000",
    "_": "000000000000111",
    ".": "000000000000010",
    ",": "000000000010100",
    ":": "000010000010000",
    "/": "001001010100100",
    "-": "000000111000000",
    "+": "000010111010000",
    "%": "101001010100101",
    "(": "010100100100010",
    ")": "010001001001010",
    "=": "000111000111000",
    "?": "111001010000010",
}
_FONT = {
    ch: np.array([int(b) for b in bits], dtype=bool).reshape(5, 3).repeat(2, 0).repeat(2, 1)
    for ch, bits in _FONT_ROWS.items()
}
_CHAR_PX = 8  # 6 px glyph + 2 px space

_MARKER_ROWS = {
    "up": ["0001000", "0011100", "0111110", "1111111", "0011100", "0011100", "0011100"],
    "down": ["0011100", "0011100", "0011100", "1111111", "0111110", "0011100", "0001000"],
    "right": ["1100000", "0110000", "0011000", "0001100", "0011000", "0110000", "1100000"],
    "left": ["0000011", "0000110", "0001100", "0011000", "0001100", "0000110", "0000011"],
    "keep": ["0000000", "0000000", "1111111", "0000000", "1111111", "0000000", "0000000"],
}
_MARKERS = {k: np.array([[c == "1" for c in r] for r in v]) for k, v in _MARKER_ROWS.items()}
#: Each action's marker on the ego, repeated (accelerate / decelerate by 2: two chevrons; the
#: supervisor's brakes, any step: three).
ACTION_MARKERS: dict[int, tuple[str, int]] = {
    Action.LANE_LEFT: ("up", 1),  # the left lane is the top row
    Action.LANE_RIGHT: ("down", 1),
    Action.ACCELERATE_1: ("right", 1),
    Action.ACCELERATE_2: ("right", 2),
    Action.DECELERATE_1: ("left", 1),
    Action.DECELERATE_2: ("left", 2),
    Action.KEEP: ("keep", 1),
    **{brake: ("left", 3) for brake in BRAKES},
}


def _blit(img: np.ndarray, mask: np.ndarray, y: int, x: int, colour) -> None:
    """Paint ``mask``'s pixels at (y, x), clipped to the image."""
    h, w = mask.shape
    y0, x0 = max(y, 0), max(x, 0)
    y1, x1 = min(y + h, img.shape[0]), min(x + w, img.shape[1])
    if y1 > y0 and x1 > x0:
        img[y0:y1, x0:x1][mask[y0 - y : y1 - y, x0 - x : x1 - x]] = colour


def text_mask(text: str) -> np.ndarray:
    """The pixels (10, 8 per character) of ``text``, upper-cased, unknown characters as ``?``."""
    if not text:
        return np.zeros((10, 0), dtype=bool)
    return np.hstack([_CELLS.get(ch, _CELLS["?"]) for ch in text.upper()])


_CELLS = {ch: np.pad(m, ((0, 0), (0, _CHAR_PX - m.shape[1]))) for ch, m in _FONT.items()}


def draw_text(img: np.ndarray, text: str, y: int, x: int, colour=GLYPH) -> int:
    """Write ``text`` at (y, x) (see :func:`text_mask`); returns the x after it."""
    mask = text_mask(text)
    _blit(img, mask, y, x, colour)
    return x + mask.shape[1]


def frame_shape(spec: GridSpec = _DEFAULT.grid, rows: int | None = None) -> tuple[int, int, int]:
    """(H, W, 3) of every frame of a grid of this shape (or of ``rows`` lanes)."""
    rows = spec.rows if rows is None else rows
    return (rows * LANE_PX + STATUS_PX, spec.tiles * TILE_PX + 2 * MARGIN_PX, 3)


@functools.lru_cache(maxsize=8)
def _status_template(spec: GridSpec) -> np.ndarray:
    """The status line without its text: the colour scale at the right."""
    _, w, _ = frame_shape(spec)
    status = np.zeros((STATUS_PX, w, 3), dtype=np.uint8)
    status[:] = STATUS_BG
    top = f"{SPEED_SCALE_MPS:g} m/s"
    bar_w, bar_x1 = 120, w - 6 - len(top) * _CHAR_PX - 4
    bar_x0 = bar_x1 - bar_w
    status[8:16, bar_x0:bar_x1] = SPEED_LUT[np.linspace(0, 255, bar_w).astype(np.intp)]
    draw_text(status, "0", 7, bar_x0 - _CHAR_PX - 2)
    draw_text(status, top, 7, bar_x1 + 4)
    status.flags.writeable = False
    return status


def _action_mark(action: int) -> np.ndarray:
    name, count = ACTION_MARKERS[int(action)]
    mark = _MARKERS[name]
    return np.hstack([mark[:, :5]] * (count - 1) + [mark]) if count > 1 else mark


def render_grid(
    grid: np.ndarray,
    action: int | None = None,
    text: str = "",
    cfg: DrivingConfig = _DEFAULT,
) -> np.ndarray:
    """The frame (H, W, 3) uint8 of one tile grid (525 or 3 x 175 values) and the last action.

    :param action: the action the ego last carried out, marked on it and named in the status
        line (``None``: none yet, or one of SUMO's drivers drives).
    :param text: more for the status line, e.g. ``"t 12 s"``.
    """
    tiles = np.asarray(grid, dtype=np.float32).reshape(cfg.grid.shape)
    return render_tiles(tiles, 1, action, text, cfg)


def render_tiles(
    g: np.ndarray,
    ego_row: int,
    action: int | None = None,
    text: str = "",
    cfg: DrivingConfig = _DEFAULT,
) -> np.ndarray:
    """:func:`render_grid` of any number of lanes (rows, top = leftmost), the ego in ``ego_row``
    (its tiles just behind the grid's ego front, as in the contract's grid)."""
    spec = cfg.grid
    rows, tiles = g.shape
    h, w, _ = frame_shape(spec, rows)
    img = np.zeros((h, w, 3), dtype=np.uint8)
    road = img[: rows * LANE_PX, MARGIN_PX : MARGIN_PX + tiles * TILE_PX]

    # one line of pixels per lane, without and with its vehicles (each tile with a speed, in its
    # speed's colour, a dark seam where two meet), stretched over the lane's band
    off = g == spec.off_road_value
    vehicle = g > spec.free_value
    ground = np.where(off[..., None], np.uint8(OFF_ROAD), np.uint8(ROAD)).astype(np.uint8)
    cars = np.where(vehicle[..., None], speed_colours(g), ground)
    seam = np.zeros((rows, tiles), dtype=bool)
    seam[:, 1:] = (g[:, 1:] != g[:, :-1]) & vehicle[:, 1:] & vehicle[:, :-1]
    ground_px = ground.repeat(TILE_PX, axis=1)
    cars_px = cars.repeat(TILE_PX, axis=1)
    cars_px[:, ::TILE_PX][seam] = _EDGE
    for r in range(rows):
        band = road[r * LANE_PX : (r + 1) * LANE_PX]
        band[:] = ground_px[r]
        if vehicle[r].any():
            band[_INSET_PX : LANE_PX - _INSET_PX] = cars_px[r]

    # lane markings between two lanes (dashed) and along the road's edge (solid)
    on = ~off
    dashes = (np.arange(tiles) // 3) % 2 == 0
    for r in range(rows - 1):
        line = (on[r] & on[r + 1] & dashes) | (on[r] ^ on[r + 1])
        road[(r + 1) * LANE_PX - 1 : (r + 1) * LANE_PX + 1, line.repeat(TILE_PX)] = MARKING

    # the ego: its row's tiles just behind its front, in red, the last action on it
    front = int(round(spec.behind_m / spec.tile_m))
    rear = max(front - int(np.ceil(cfg.vehicle_length_m / spec.tile_m)), 0)
    y0, y1 = ego_row * LANE_PX + _INSET_PX - 1, (ego_row + 1) * LANE_PX - _INSET_PX + 1
    x0, x1 = rear * TILE_PX, front * TILE_PX
    road[y0:y1, x0 - 1 : x1 + 1] = GLYPH
    road[y0 + 1 : y1 - 1, x0:x1] = EGO
    if action is not None:
        mark = _action_mark(action)
        my, mx = (y0 + y1 - mark.shape[0]) // 2, (x0 + x1 - mark.shape[1]) // 2
        _blit(road, mark, my, mx, GLYPH)

    # the status line: the action, the ego's speed (from its own tile), ``text``; the scale
    status = img[rows * LANE_PX :]
    status[:] = _status_template(spec)
    label = SUPERVISOR_ACTION_NAMES[int(action)] if action is not None else "-"
    line = f"{label}  v {float(g[ego_row, front - 1]):.1f} m/s" + (f"  {text}" if text else "")
    draw_text(status, line, 7, 6)
    return img


# -- a window (render_mode="human") -----------------------------------------------------------
class NoDisplayError(RuntimeError):
    """``render_mode="human"`` (or sumo-gui) where there is no display to show a window on."""


def display_available() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def require_display(what: str = "render_mode='human'") -> None:
    """Raise :class:`NoDisplayError`, naming the missing display, unless one is there."""
    if not display_available():
        raise NoDisplayError(
            f"{what} needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set; "
            "use render_mode='rgb_array' (e.g. with gymnasium.wrappers.RecordVideo) instead"
        )


class Window:
    """Frames shown one after another in a matplotlib window, ``fps`` a second.

    Made where a display exists (:func:`require_display`); matplotlib, with an interactive
    backend (TkAgg by default), is imported only here.
    """

    def __init__(self, title: str, fps: float):
        require_display()
        import matplotlib
        import matplotlib.pyplot as plt

        backend = matplotlib.get_backend().lower()
        if backend in ("agg", "pdf", "ps", "svg", "cairo", "template") or "inline" in backend:
            try:
                plt.switch_backend("TkAgg")
            except ImportError as exc:
                raise NoDisplayError(
                    f"render_mode='human' needs an interactive matplotlib backend: {exc}"
                ) from None
        self._plt, self.title, self.fps = plt, title, fps
        self._fig = self._image = None

    def show(self, frame: np.ndarray) -> None:
        plt = self._plt
        if self._fig is None or not plt.fignum_exists(self._fig.number):
            h, w, _ = frame.shape
            self._fig = plt.figure(self.title, figsize=(w / 100, h / 100), dpi=100)
            ax = self._fig.add_axes((0, 0, 1, 1))
            ax.set_axis_off()
            self._image = ax.imshow(frame, interpolation="nearest")
            plt.show(block=False)
        else:
            self._image.set_data(frame)
        self._fig.canvas.draw_idle()
        plt.pause(1.0 / self.fps)

    def close(self) -> None:
        if self._fig is not None:
            self._plt.close(self._fig)
            self._fig = None
