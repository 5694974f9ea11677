"""`import anv1` and a FlappyBird env load no MuJoCo (nor OSMesa, nor LocNet's module)."""
import subprocess
import sys

SCRIPT = r"""
import sys
import gymnasium
import anv1
env = gymnasium.make("anv1/FlappyBird-v0")
env.reset(seed=0)
env.step(1)
maps = open("/proc/self/maps").read()
print("mujoco" if "libmujoco" in maps else "no-mujoco")
print("osmesa" if "libOSMesa" in maps else "no-osmesa")
print(" ".join(sorted(m for m in ("anv1._head", "anv1.head", "anv1._locnet") if m in sys.modules)) or "none")
net = anv1.LocNet()  # LocNet loads on first access, still without MuJoCo
print("locnet" if "anv1._locnet" in sys.modules and "libmujoco" not in open("/proc/self/maps").read() else "?")
import anv1.head  # the first use loads it
maps = open("/proc/self/maps").read()
print("mujoco" if "libmujoco" in maps else "no-mujoco")
"""


def test_import_anv1_and_flappy_env_load_no_mujoco():
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[:3] == ["no-mujoco", "no-osmesa", "none"], out
    assert out[3] == "locnet"
    assert out[4] == "mujoco"  # the check above can see MuJoCo when it is there
