"""The camera's images against analytic geometry sampled at the pixel centres, and its RGB against
the frame renderer's palette."""

import math

import numpy as np
import pytest

from boxpush2d.errors import ConfigError
from boxpush2d.physics.camera import CameraBatch, CameraConfig, pixel_centres
from boxpush2d.render.frames import GOAL, WALL, FrameRenderer, friction_shade

from .conftest import make_spec

BOX = {"name": "box", "position": (20.0, 5.0), "size": (1.3, 0.7), "angle": 0.0}


def spec_with(box_pose=(23.1, 5.4, 0.6), agent_pose=(20.2, 4.9, 0.35), **kw):
    box = {**BOX, "position": box_pose[:2], "angle": box_pose[2]}
    agent = {"position": agent_pose[:2], "angle": agent_pose[2]}
    return make_spec(agents=[agent], boxes=[box], **kw)


def image(spec, config, names=("agent", "box"), poses=None):
    """One image with the bodies at `poses` (default: the scene's)."""
    cam = CameraBatch(1, config)
    cam.load(0, spec, list(names), "agent")
    items = {a.name: (*a.position, a.angle) for a in spec.agents} | {b.name: (*b.position, b.angle) for b in spec.boxes}
    items.update(poses or {})
    state = np.array([[items[n] for n in names]], dtype=float)
    return cam.render([0], state)[0].copy(), items


def inside_box(points, pose, size):
    """Analytic rectangle test in the box's own frame."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    d = points - np.array(pose[:2])
    lx = c * d[..., 0] + s * d[..., 1]
    ly = -s * d[..., 0] + c * d[..., 1]
    return (np.abs(lx) < size[0] / 2) & (np.abs(ly) < size[1] / 2)


@pytest.mark.parametrize("rotate", [True, False])
@pytest.mark.parametrize("size", [(64, 64), (84, 84), (48, 32)])
def test_a_box_lands_on_the_pixels_of_its_rectangle(rotate, size):
    cfg = CameraConfig(size=size, fov=9.0, rotate=rotate, tags=("box", "agent", "wall"))
    spec = spec_with()
    img, poses = image(spec, cfg)
    centres = pixel_centres(cfg, poses["agent"])
    want = inside_box(centres, poses["box"], BOX["size"])
    assert want.sum() > 10  # the box is in view and covers several pixels
    np.testing.assert_array_equal(img[0] == 255, want)
    disc = np.hypot(*(centres - np.array(poses["agent"][:2])).transpose(2, 0, 1)) < 0.5
    np.testing.assert_array_equal(img[1] == 255, disc)
    assert set(np.unique(img)) <= {0, 255}


def test_rotation_turns_the_image_with_the_heading():
    spec = spec_with(box_pose=(22.0, 5.0, 0.0), agent_pose=(20.0, 5.0, math.pi / 2))  # box east, agent north
    on, off = (CameraConfig(size=(64, 64), fov=8.0, rotate=r, tags=("box",)) for r in (True, False))
    north_up = image(spec, off)[0][0]
    rows, cols = np.nonzero(north_up)
    assert cols.min() > 32 and abs(rows.mean() - 31.5) < 0.01  # east of the agent: to the right
    np.testing.assert_array_equal(image(spec, on)[0][0], north_up)  # facing north, rotation changes nothing
    facing_east = {"agent": (20.0, 5.0, 0.0)}
    turned = image(spec, on, poses=facing_east)[0][0]
    rows, cols = np.nonzero(turned)
    assert rows.max() < 32 and abs(cols.mean() - 31.5) < 0.01  # facing the box: straight ahead, up
    np.testing.assert_array_equal(turned, np.rot90(north_up))  # a quarter turn of the view
    np.testing.assert_array_equal(image(spec, off, poses=facing_east)[0][0], north_up)  # unrotated: no change


def test_an_object_outside_the_field_of_view_is_absent():
    cfg = CameraConfig(size=(64, 64), fov=6.0, tags=("box", "obstacle"))
    spec = spec_with(box_pose=(30.0, 5.0, 0.3), obstacles=[{"name": "o", "position": (10.0, 5.0), "size": (1, 1)}])
    img, _ = image(spec, cfg)
    assert img.max() == 0
    near, _ = image(spec, cfg, poses={"box": (21.5, 5.0, 0.3)})
    assert near[0].max() == 255 and near[1].max() == 0


def test_walls_goal_and_obstacles_in_their_channels():
    goal = {"kind": "box_pose", "box": "box", "position": (18.0, 6.0), "tolerance": {"position": 0.8}}
    ob = {"name": "o", "position": (20.0, 8.5), "size": (2.0, 1.0), "angle": 0.2}
    spec = spec_with(agent_pose=(20.0, 7.0, 0.0), goal=goal, obstacles=[ob])
    cfg = CameraConfig(size=(64, 64), fov=10.0, rotate=False, tags=("wall", "goal", "obstacle"))
    img, poses = image(spec, cfg)
    p = pixel_centres(cfg, poses["agent"])
    north_wall = (p[..., 1] > 10.0) & (p[..., 1] < 11.0)  # 1 m thick beyond y = 10; past it nothing
    assert north_wall.any() and (p[..., 1] > 11.0).any()
    np.testing.assert_array_equal(img[0] == 255, north_wall)
    np.testing.assert_array_equal(img[1] == 255, np.hypot(p[..., 0] - 18.0, p[..., 1] - 6.0) < 0.8)
    np.testing.assert_array_equal(img[2] == 255, inside_box(p, (20.0, 8.5, 0.2), (2.0, 1.0)))


def test_rgb_uses_the_frame_renderers_palette():
    """Away from edges, every camera pixel has the colour the frame renderer paints at that point."""
    zone = {"name": "ice", "polygon": [(15, 2), (19, 2), (19, 6), (15, 6)], "friction": 0.1}
    goal = {"kind": "agent_reach", "position": (24.0, 3.0), "tolerance": {"position": 1.0}}
    ob = {"name": "o", "position": (22.0, 7.5), "size": (2.0, 1.0), "color": (10, 120, 200)}
    spec = spec_with(agent_pose=(20.0, 6.0, 0.4), goal=goal, obstacles=[ob], floor={"friction": 0.6, "zones": [zone]})
    cfg = CameraConfig(size=(64, 64), fov=14.0, rotate=True, channels="rgb")
    img, poses = image(spec, cfg)
    assert img.shape == (3, 64, 64) and img.dtype == np.uint8
    r = FrameRenderer(spec, (1616, 600))  # 40 px/m, the walls on the canvas
    frame = r.draw(poses)
    p = pixel_centres(cfg, poses["agent"]).reshape(-1, 2)
    cam = img.reshape(3, -1).T
    # sample the renderer where the 13 x 13 px square around the point holds one colour (no edges, no arrows)
    px = r.view.px(p) / 16.0
    ok = np.zeros(len(p), dtype=bool)
    want = np.zeros((len(p), 3), dtype=np.uint8)
    for k, (x, y) in enumerate(px):
        xi, yi = round(x), round(y)
        if not (6 <= xi < frame.shape[1] - 6 and 6 <= yi < frame.shape[0] - 6):
            continue  # off the renderer's canvas
        patch = frame[yi - 6 : yi + 7, xi - 6 : xi + 7].reshape(-1, 3)
        if (patch == patch[0]).all():
            ok[k], want[k] = True, patch[0]
    # the renderer outlines the goal's tolerance circle; the camera fills it, in the same colour
    in_goal = np.hypot(p[:, 0] - 24.0, p[:, 1] - 3.0) < 1.0
    assert in_goal.sum() > 30 and (cam[in_goal] == GOAL).all()
    ok &= ~in_goal
    assert ok.sum() > 1500
    np.testing.assert_array_equal(cam[ok], want[ok])
    colours = {tuple(c) for c in cam[ok]}
    for c in (friction_shade(0.6), friction_shade(0.1), WALL, (10, 120, 200), spec.boxes[0].color, (255, 255, 255)):
        assert tuple(c) in colours, c


def test_many_worlds_in_one_call_match_one_at_a_time():
    cfg = CameraConfig(size=(32, 32), fov=8.0, channels="rgb")
    specs = [spec_with(box_pose=(20.0 + k, 5.0, 0.3 * k), agent_pose=(19.0 + k, 4.0, 0.5 * k)) for k in range(3)]
    cam = CameraBatch(3, cfg)
    state = np.zeros((3, 2, 3))
    for i, s in enumerate(specs):
        cam.load(i, s, ["agent", "box"], "agent")
        state[i] = [(*s.agents[0].position, s.agents[0].angle), (*s.boxes[0].position, s.boxes[0].angle)]
    batch = cam.render([0, 1, 2], state).copy()
    for i, s in enumerate(specs):
        np.testing.assert_array_equal(batch[i], image(s, cfg)[0])
    assert not np.array_equal(batch[0], batch[1])


def test_config_is_closed():
    with pytest.raises(ConfigError, match="did you mean 'fov'"):
        from boxpush2d.config import parse_model

        parse_model(CameraConfig, {"fow": 3.0}, "camera")
    with pytest.raises(ValueError, match="duplicates"):
        CameraConfig(tags=("box", "box"))
