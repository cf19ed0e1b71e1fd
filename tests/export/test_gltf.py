"""The glTF export against the trajectory it came from: pygltflib and trimesh read it back, three.js plays it."""

from __future__ import annotations

import json

import numpy as np
import pygltflib
import pytest
from typer.testing import CliRunner

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.cli import app
from boxpush2d.episodes import load_trajectory
from boxpush2d.export.gltf import export_gltf
from boxpush2d.render.meshes import AGENT_HEIGHT, BOX_HEIGHT
from tests.test_hostile_inputs import _umask

COMPONENTS = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}


def accessor(gl: pygltflib.GLTF2, index: int) -> np.ndarray:
    acc = gl.accessors[index]
    view = gl.bufferViews[acc.bufferView]
    dtype = np.uint32 if acc.componentType == pygltflib.UNSIGNED_INT else np.float32
    n = COMPONENTS[acc.type]
    data = np.frombuffer(
        gl.binary_blob(), dtype=dtype, count=acc.count * n, offset=view.byteOffset + (acc.byteOffset or 0)
    )
    return data.reshape(acc.count, n) if n > 1 else data


def channels(gl: pygltflib.GLTF2, anim: pygltflib.Animation) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    out = {}
    for ch in anim.channels:
        s = anim.samplers[ch.sampler]
        out[(gl.nodes[ch.target.node].name, ch.target.path)] = (accessor(gl, s.input), accessor(gl, s.output))
    return out


def run_cli(*args):
    return CliRunner().invoke(app, ["export", *map(str, args)])


def test_gltf_round_trip_keyframes_equal_the_trajectory(animation, tmp_path):
    res = run_cli(animation, "--gltf", tmp_path / "a.glb")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "a.glb").stat().st_mode & 0o777 == 0o666 & ~_umask()  # the umask's mode, not 0600
    assert not list(tmp_path.glob(".a.glb.*"))  # no temporary file left
    (ep,), _ = load_trajectory(animation)
    gl = pygltflib.GLTF2().load(str(tmp_path / "a.glb"))
    names = [n.name for n in gl.nodes]
    assert {"agent", "crate", "floor", "wall_south", "wall_north", "wall_west", "wall_east", "goal_crate"} <= set(names)
    assert len(gl.animations) == 1 and gl.animations[0].name == "episode 0"
    got = channels(gl, gl.animations[0])
    assert set(got) == {(b, p) for b in ep.bodies for p in ("translation", "rotation")}
    for k, body in enumerate(ep.bodies):
        t, xyz = got[(body, "translation")]
        t2, quat = got[(body, "rotation")]
        assert len(t) == len(ep.time) == ep.steps + 1  # one keyframe per decision, and the start
        np.testing.assert_allclose(t, ep.time - ep.time[0], atol=1e-5)
        np.testing.assert_array_equal(t, t2)
        x, y, theta = ep.pose[:, k].T
        np.testing.assert_allclose(xyz, np.c_[x, np.zeros_like(x), -y], atol=1e-5)  # y-up: world y is -Z
        np.testing.assert_allclose(quat[:, [0, 2]], 0.0, atol=1e-7)  # a heading turns about +Y only
        turned = 2 * np.arctan2(quat[:, 1], quat[:, 3]) - theta  # the same heading, up to whole turns
        np.testing.assert_allclose(np.angle(np.exp(1j * turned)), 0.0, atol=1e-5)
    moved = np.linalg.norm(ep.path("crate")[-1, :2] - ep.path("crate")[0, :2])
    assert moved > 2.0  # the crate was pushed: the channels carry motion, not a constant pose
    extras = gl.animations[0].extras
    assert extras["success"] is True and extras["scene"] == ep.scene.name and extras["steps"] == ep.steps
    for k, term in enumerate(ep.terms):
        assert extras["reward_terms"][term] == pytest.approx(ep.term_values[:, k].sum())
    assert "height, -y" in gl.extras["boxpush2d"]["axes"]


def test_trimesh_reads_the_meshes_where_the_scene_puts_them(animation, tmp_path):
    import trimesh

    (ep,), _ = load_trajectory(animation)
    export_gltf({0: ep}, tmp_path / "a.glb")
    scene = trimesh.load(tmp_path / "a.glb")
    spec = ep.scene
    crate = spec.box("crate")
    for name, want in (("crate", (crate.size[0], BOX_HEIGHT, crate.size[1])),
                       ("agent", (2 * spec.agents[0].radius, AGENT_HEIGHT + 0.02, 2 * spec.agents[0].radius))):  # fmt: skip
        transform, _ = scene.graph.get(name)
        x, y, theta = ep.path(name)[0]
        np.testing.assert_allclose(transform[:3, 3], [x, 0.0, -y], atol=1e-6)  # rests at the first pose
        rot = trimesh.transformations.rotation_matrix(theta, [0, 1, 0])
        np.testing.assert_allclose(transform[:3, :3], rot[:3, :3], atol=1e-6)
        geoms = [scene.geometry[g] for n in scene.graph.nodes_geometry if n == name or n.startswith(name + "_")
                 for g in [scene.graph[n][1]]]  # fmt: skip
        lo = np.min([m.bounds[0] for m in geoms], axis=0)
        hi = np.max([m.bounds[1] for m in geoms], axis=0)
        np.testing.assert_allclose(hi - lo, want, rtol=0.02)  # a 32-gon's width is within 0.5% of 2r
        assert lo[1] == pytest.approx(0.0, abs=1e-6)  # stands on the floor
    wall = spec.arena.width + 2 * spec.arena.wall_thickness
    south = scene.geometry[scene.graph["wall_south"][1]]
    assert south.extents[0] == pytest.approx(wall) and south.is_watertight


def test_fps_resamples_evenly_and_simple_meshes_are_low_poly(animation, tmp_path):
    (ep,), _ = load_trajectory(animation)
    export_gltf({0: ep}, tmp_path / "a.glb", fps=4.0, meshes="simple")
    gl = pygltflib.GLTF2().load(str(tmp_path / "a.glb"))
    t, xyz = channels(gl, gl.animations[0])[("crate", "translation")]
    duration = ep.time[-1] - ep.time[0]
    assert len(t) == int(np.ceil(duration * 4.0 - 1e-9)) + 1 and t[-1] == pytest.approx(duration, abs=1e-5)
    np.testing.assert_allclose(np.diff(t)[:-1], 0.25, atol=1e-5)
    x = np.interp(t.astype(float), ep.time - ep.time[0], ep.path("crate")[:, 0])
    np.testing.assert_allclose(xyz[:, 0], x, atol=1e-5)
    agent = next(m for m in gl.meshes if m.name == "agent")
    assert gl.accessors[agent.primitives[0].attributes.POSITION].count == 16  # an 8-sided prism


def test_episodes_of_different_scenes_get_a_scene_each(random_run, tmp_path):
    eps, _ = load_trajectory(random_run)
    res = run_cli(random_run, "--gltf", tmp_path / "r.glb", "--episodes", "0,2")
    assert res.exit_code == 0, res.output
    gl = pygltflib.GLTF2().load(str(tmp_path / "r.glb"))
    assert [a.name for a in gl.animations] == ["episode 0", "episode 2"]
    for anim, ep in zip(gl.animations, (eps[0], eps[2]), strict=True):
        root = gl.nodes[gl.scenes[anim.extras["scene_index"]].nodes[0]]
        targets = {ch.target.node for ch in anim.channels}
        assert targets <= set(root.children)  # each animation moves the bodies of its own scene
        _, xyz = channels(gl, anim)[("box", "translation")]
        np.testing.assert_allclose(xyz[:, 0], ep.path("box")[:, 0], atol=1e-5)
        goal = next(gl.nodes[c] for c in root.children if gl.nodes[c].name == "goal_box")
        np.testing.assert_allclose(
            goal.translation, [ep.scene.goal.position[0], 0, -ep.scene.goal.position[1]], atol=1e-6
        )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--gltf", "out.gltf"], "name the file .glb"),
        (["--gltf", "out.glb", "--meshes", "fancy"], "--meshes 'fancy': expected one of boxes, simple"),
        (["--gltf", "out.glb", "--episodes", "9"], "no episode 9"),
        (["--gltf", "out.glb", "--fps", "0"], "--fps 0.0: expected a positive number"),
        ([], "nothing to export"),
    ],
)
def test_bad_requests_exit_2_and_write_nothing(random_run, tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    res = run_cli(random_run, *args)
    assert res.exit_code == 2 and message in " ".join(res.output.split())
    assert not list(tmp_path.iterdir())


def test_a_missing_or_corrupt_input_exits_2(tmp_path):
    res = run_cli(tmp_path / "nope.npz", "--gltf", tmp_path / "x.glb")
    assert res.exit_code == 2 and "file not found" in res.output
    (tmp_path / "bad.npz").write_bytes(b"junk")
    res = run_cli(tmp_path / "bad.npz", "--json", tmp_path / "x.json")
    assert res.exit_code == 2 and "not a readable trajectory file" in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.npz"]


THREE_PAGE = """<!doctype html><html><head><script type="importmap">
{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}
</script></head><body><script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
new GLTFLoader().load("/animation.glb", (gltf) => {
  const mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(gltf.animations[0]).play();
  mixer.update(0.5); mixer.update(0.5);  // play to t = 1 s
  gltf.scene.updateMatrixWorld(true);
  const out = {};
  for (const name of ["agent", "crate"]) {
    const node = gltf.scene.getObjectByName(name);
    const p = node.getWorldPosition(new THREE.Vector3());
    out[name] = {position: [p.x, p.y, p.z], rotationY: new THREE.Euler().setFromQuaternion(node.quaternion, "YXZ").y};
  }
  out.clip = {name: gltf.animations[0].name, duration: gltf.animations[0].duration, extras: gltf.animations[0].userData};
  window.result = out;
}, undefined, (err) => { window.result = {error: String(err)}; });
</script></body></html>"""


def test_threejs_plays_the_animation_to_the_trajectory_pose_at_one_second(animation, tmp_path, page, three_js):
    (ep,), _ = load_trajectory(animation)
    glb = export_gltf({0: ep}, tmp_path / "animation.glb")
    files = {"/animation.glb": glb.read_bytes(), "/index.html": THREE_PAGE.encode()}
    types = {".glb": "model/gltf-binary", ".html": "text/html", ".js": "text/javascript"}

    def serve(route):  # the page's files come from disk: no server, nothing leaves the machine
        path = "/" + route.request.url.split("://", 1)[1].split("/", 1)[1].split("?")[0]
        if path.startswith("/three/"):
            f = three_js / path[len("/three/") :]
            body = f.read_bytes() if f.is_file() else None
        else:
            body = files.get(path)
        if body is None:
            return route.fulfill(status=404, body="")
        return route.fulfill(
            status=200, body=body, content_type=types.get("." + path.rsplit(".", 1)[-1], "application/octet-stream")
        )

    page.route("http://boxpush2d.test/**", serve)
    page.route(lambda url: not url.startswith("http://boxpush2d.test/"), lambda route: route.abort())
    page.goto("http://boxpush2d.test/index.html")
    page.wait_for_function("window.result !== undefined")
    result = page.evaluate("window.result")
    assert "error" not in result, result
    t = ep.time - ep.time[0]
    for name in ("agent", "crate"):
        x = np.interp(1.0, t, ep.path(name)[:, 0])
        y = np.interp(1.0, t, ep.path(name)[:, 1])
        theta = np.interp(1.0, t, np.unwrap(ep.path(name)[:, 2]))
        np.testing.assert_allclose(result[name]["position"], [x, 0.0, -y], atol=1e-4)
        assert np.angle(np.exp(1j * (result[name]["rotationY"] - theta))) == pytest.approx(0.0, abs=1e-4)
    assert result["clip"]["name"] == "episode 0" and result["clip"]["duration"] == pytest.approx(t[-1], abs=1e-5)
    assert result["clip"]["extras"]["success"] is True
    assert json.dumps(result)  # plain data came back from the page
