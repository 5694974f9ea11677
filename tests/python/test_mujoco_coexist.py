"""anv1.head (Debian's MuJoCo 2.2.2) and PyPI's mujoco 3.x in one process, imported in either order.

Each run simulates and renders (MUJOCO_GL=osmesa) a PyPI model and runs an anv1 HeadCentering episode;
the numbers and frames must be those of each library alone (own processes), so neither library's
symbols reach the other.

What it shows: the two do not collide. Python dlopens extension modules RTLD_LOCAL, so anv1._head's
libmujoco.so.2.2.2 and PyPI's libmujoco.so.3.x (another soname, in the mujoco package's folder) are
two images, each resolved from its own module's lookup scope; both are mapped at once. The one symbol
scope anv1._head widens is OSMesa's (see head_module.cpp), which PyPI's OSMesa backend also uses.
"""
import os
import json
import subprocess
import sys

import pytest

pytest.importorskip("mujoco")

PYPI_PART = r"""
def pypi():
    import mujoco
    model = mujoco.MjModel.from_xml_string('''<mujoco><worldbody>
      <light pos="0 0 3"/>
      <geom type="plane" size="1 1 .1"/>
      <body pos="0 0 1"><freejoint/><geom type="sphere" size=".1"/></body>
      <body pos=".05 0 1.4"><freejoint/><geom type="box" size=".1 .05 .05"/></body>
    </worldbody></mujoco>''')
    data = mujoco.MjData(model)
    for _ in range(500):
        mujoco.mj_step(model, data)
    renderer = mujoco.Renderer(model, 48, 64)
    renderer.update_scene(data)
    frame = renderer.render()
    renderer.close()
    import hashlib
    return {"mj_version": mujoco.mj_version(), "qpos": [float(x) for x in data.qpos],
            "frame": hashlib.sha256(frame.tobytes()).hexdigest(), "frame_mean": float(frame.mean())}
"""

ANV1_PART = r"""
def ours():
    import gymnasium, hashlib
    import anv1
    env = gymnasium.make("anv1/HeadCentering-v0")
    obs, info = env.reset(seed=7, options={"start": "left"})
    digest, total = hashlib.sha256(obs.tobytes()), 0.0
    for _ in range(5):
        a = 1 if info["cell_index"] == 9 else info["cell_index"] % 3
        obs, r, term, trunc, info = env.step(a)
        digest.update(obs.tobytes())
        total += r
    env.close()
    return {"return": total, "frames": digest.hexdigest(), "yaw": info["yaw"]}
"""

MAIN = r"""
import json, sys
out = {}
for part in sys.argv[1].split(","):
    out[part] = {"pypi": pypi, "ours": ours}[part]()
maps = open("/proc/self/maps").read()
out["libs"] = sorted({line.split()[-1].rsplit("/", 1)[-1] for line in maps.splitlines() if "libmujoco" in line})
print(json.dumps(out))
"""


def run(order):
    env = dict(os.environ, MUJOCO_GL="osmesa", PYOPENGL_PLATFORM="osmesa")  # headless: no display here
    proc = subprocess.run([sys.executable, "-c", PYPI_PART + ANV1_PART + MAIN, order], capture_output=True, text=True,
                          env=env)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def alone():
    return {"pypi": run("pypi")["pypi"], "ours": run("ours")["ours"]}


@pytest.mark.parametrize("order", ["pypi,ours", "ours,pypi"])
def test_both_mujocos_in_one_process_give_their_own_numbers(alone, order):
    both = run(order)
    assert len(both["libs"]) == 2, both["libs"]  # two distinct libmujoco images are mapped
    assert both["pypi"]["mj_version"] >= 3000000 and both["pypi"] == alone["pypi"]
    assert both["pypi"]["frame_mean"] > 0  # PyPI's renderer drew something
    assert both["ours"] == alone["ours"]
    assert both["ours"]["return"] == 500.0


def test_extension_modules_export_no_library_symbols():
    """Each module keeps its copy of the anv1 libraries to itself (--exclude-libs): no anv1:: or mj
    symbol is defined in a module's dynamic table, so none can interpose on another module's."""
    import shutil

    import anv1

    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("binutils' nm is not installed")
    folder = os.path.dirname(anv1.__file__)
    modules = [f for f in os.listdir(folder) if f.startswith("_") and f.endswith(".so")]
    assert len(modules) >= 4
    for module in modules:
        out = subprocess.run([nm, "-DC", "--defined-only", os.path.join(folder, module)], capture_output=True,
                             text=True, check=True).stdout
        leaked = [line for line in out.splitlines() if " anv1::" in line or " mj" in line]
        assert not leaked, (module, leaked[:5])
