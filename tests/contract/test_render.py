"""The frames both envs draw: what the policy sees, as an image."""

import numpy as np
import pytest

from agent.contract import Action, DrivingConfig, build_grid
from agent.contract.grid import VehicleView
from agent.contract.render import (
    EGO,
    LANE_PX,
    MARGIN_PX,
    OFF_ROAD,
    ROAD,
    TILE_PX,
    NoDisplayError,
    Window,
    frame_shape,
    render_grid,
    render_tiles,
    require_display,
    speed_colours,
)

CFG = DrivingConfig()


def _scene(ego_lane: int = 1, vehicles=None) -> np.ndarray:
    """A grid with the ego at x = 0 (18 m/s) and, by default, one vehicle ahead in its lane
    (front at 40 m, 25 m/s) and one behind in the lane to its left (front at -20 m, 12 m/s)."""
    if vehicles is None:
        vehicles = [
            VehicleView(ego_lane, 40.0, 5.0, 25.0),
            VehicleView(ego_lane + 1, -20.0, 5.0, 12.0),
        ]
    return build_grid(ego_lane, 0.0, 18.0, vehicles, n_lanes=3)


def _pixel(frame, row, tile):
    """The colour at the middle of a lane's band, in the middle of a tile."""
    return tuple(frame[row * LANE_PX + LANE_PX // 2, MARGIN_PX + tile * TILE_PX + TILE_PX // 2])


def test_a_frame_is_an_rgb_uint8_image_of_a_size_video_codecs_take():
    frame = render_grid(_scene().reshape(-1), int(Action.KEEP))
    assert frame.shape == frame_shape() == (96, 704, 3) and frame.dtype == np.uint8
    assert frame.shape[0] % 16 == 0 and frame.shape[1] % 16 == 0


def test_the_frame_shows_the_grid_ego_vehicles_by_speed_and_the_road():
    grid = _scene(ego_lane=0)  # the ego in the rightmost lane: row 2 is off the road
    frame = render_grid(grid, None)
    behind = CFG.grid.behind_m
    assert _pixel(frame, 1, behind - 4) == EGO  # the ego covers the 5 tiles behind its front
    assert _pixel(frame, 1, behind + 37) == tuple(speed_colours(25.0))  # front at 40 m, 5 m long
    assert _pixel(frame, 0, behind - 22) == tuple(speed_colours(12.0))  # the left lane: row 0
    assert _pixel(frame, 1, behind + 60) == ROAD
    assert _pixel(frame, 2, behind) == OFF_ROAD
    assert speed_colours(25.0).tolist() != speed_colours(12.0).tolist()


def test_each_action_has_its_own_marker_and_label():
    grid = _scene()
    frames = [render_grid(grid, a) for a in Action] + [render_grid(grid, None)]
    for i, a in enumerate(frames):
        for b in frames[i + 1 :]:
            assert not np.array_equal(a, b)
    ego_box = (slice(LANE_PX, 2 * LANE_PX), slice(0, (CFG.grid.behind_m + 1) * TILE_PX))
    # the marker is on the ego itself, not only in the status line
    left, right = (render_grid(grid, a)[ego_box] for a in (Action.LANE_LEFT, Action.LANE_RIGHT))
    assert not np.array_equal(left, right)


def test_any_number_of_lanes_with_the_ego_in_any_of_them():
    tiles = np.zeros((4, CFG.grid.tiles), dtype=np.float32)
    tiles[3, 70:75] = 20.0
    frame = render_tiles(tiles, 3, int(Action.KEEP))
    assert frame.shape == frame_shape(rows=4) == (4 * LANE_PX + 24, 704, 3)
    assert _pixel(frame, 3, 70) == EGO  # the rear tile, beside the marker


def test_human_mode_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(NoDisplayError, match="DISPLAY"):
        require_display()
    monkeypatch.setenv("DISPLAY", ":99")
    require_display()  # a display is named: no error


@pytest.mark.filterwarnings("ignore:.*non-interactive:UserWarning")
def test_a_window_shows_each_frame_pixel_for_pixel(monkeypatch):
    """The window's figure, drawn off-screen (Agg named as a module, which the window takes as
    interactive), holds exactly the frame it was given, then the next one; closing it closes
    the figure."""
    import matplotlib.pyplot as plt

    monkeypatch.setenv("DISPLAY", ":99")
    before = plt.get_backend()
    plt.switch_backend("module://matplotlib.backends.backend_agg")
    try:
        window = Window("test", fps=1000)
        shown = []
        for action in (Action.KEEP, Action.LANE_LEFT):
            frame = render_grid(_scene(), int(action))
            window.show(frame)
            canvas = window._fig.canvas
            canvas.draw()
            pixels = np.asarray(canvas.buffer_rgba())[..., :3]
            assert pixels.shape == frame.shape
            np.testing.assert_array_equal(pixels, frame)
            shown.append(window._fig.number)
        assert shown[0] == shown[1]  # one window, its image replaced
        window.close()
        assert not plt.fignum_exists(shown[0])
        window.close()  # twice is harmless
    finally:
        plt.close("all")
        plt.switch_backend(before)
