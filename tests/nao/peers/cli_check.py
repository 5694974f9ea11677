"""End-to-end check of `anv1 nao sim` and `anv1 nao probe`, with the real libqi as a third party.

1. `anv1 nao sim --listen tcp://127.0.0.1:0` (MuJoCo backend) prints the port it picked;
2. the libqi client (libqi_client.py) calls it: getAngles, setAngles, getLimits, an image, an error;
3. `anv1 nao probe URL --out frame.png` prints JSON with HeadYaw and its limits and saves a PNG;
4. bad usage exits 2 with one line on stderr; SIGINT stops the sim cleanly (exit 0, no subscriber left).

Usage: cli_check.py /path/to/anv1
"""
import json
import os
import signal
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    anv1 = sys.argv[1]
    sim = subprocess.Popen([anv1, "nao", "sim", "--listen", "tcp://127.0.0.1:0", "--backend", "mujoco",
                            "--start", "left", "--duration", "100"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = json.loads(sim.stdout.readline())
        url = first["listening"]
        if not url.startswith("tcp://127.0.0.1:") or url.endswith(":0"):
            fail("sim did not report its picked port: %r" % first)
        # libqi as the client
        out = subprocess.run([sys.executable, os.path.join(HERE, "libqi_client.py"), url],
                             capture_output=True, text=True, timeout=60)
        lines = [l for l in out.stdout.splitlines() if l.startswith("{")]
        if out.returncode != 0 or not lines:
            fail("libqi client: rc %d\n%s\n%s" % (out.returncode, out.stdout, out.stderr))
        got = json.loads(lines[-1])
        if abs(got["yaw1"] - 0.4) > 0.011:
            fail("libqi setAngles/getAngles: %r" % got)
        if got["image"] != [80, 60, 3, 11, 80 * 60 * 3] or not got["unsubscribed"]:
            fail("libqi image: %r" % got)
        if "LeftKnee" not in (got["error"] or ""):
            fail("libqi error reply: %r" % got)
        # our probe
        with tempfile.TemporaryDirectory() as tmp:
            png = os.path.join(tmp, "frame.png")
            p = subprocess.run([anv1, "nao", "probe", url, "--png", png], capture_output=True, text=True, timeout=60)
            if p.returncode != 0:
                fail("probe rc %d: %s" % (p.returncode, p.stderr))
            j = json.loads(p.stdout)
            names = [s["name"] for s in j["services"]]
            if "ALMotion" not in names or "ALVideoDevice" not in names:
                fail("probe services: %r" % names)
            if abs(j["HeadYaw"]["max"] - 2.0857) > 1e-4 or abs(j["HeadYaw"]["angle"] - 0.4) > 0.011:
                fail("probe HeadYaw: %r" % j["HeadYaw"])
            with open(png, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    fail("probe --png is not a PNG")
            if j["frame"]["width"] != 320 or j["frame"]["height"] != 240:
                fail("probe frame: %r" % j["frame"])
            if p.stdout.count("\n") != 1:
                fail("probe stdout is not one JSON line: %r" % p.stdout)
            # --out is the old name of --png, kept hidden for one release.
            old = subprocess.run([anv1, "nao", "probe", url, "--out", png + ".old.png", "--quiet"], capture_output=True,
                                 text=True, timeout=60)
            if old.returncode != 0 or old.stdout != "" or not os.path.exists(png + ".old.png"):
                fail("probe --out (alias) --quiet: rc %d stdout %r" % (old.returncode, old.stdout))
        # bad usage: exit 2, one line on stderr
        for args in (["nao", "probe", "http://127.0.0.1:1"], ["nao", "probe", url, "--png", "/nonexistent/x.png"],
                     ["nao", "sim", "--listen", "tcp://127.0.0.1:0", "--max-clients", "0"]):
            b = subprocess.run([anv1] + args, capture_output=True, text=True, timeout=30)
            if b.returncode != 2 or len(b.stderr.strip().splitlines()) != 1:
                fail("%r: rc %d stderr %r" % (args, b.returncode, b.stderr))
        # A range error names the user's flag, not the library's field (SimServerConfig.max_clients).
        b = subprocess.run([anv1, "nao", "sim", "--listen", "tcp://127.0.0.1:0", "--max-clients", "0"],
                           capture_output=True, text=True, timeout=30)
        if b.stderr.strip() != "anv1: error: --max-clients must be in 1..1024, got 0":
            fail("--max-clients 0: %r" % b.stderr)
        # an unreachable robot: exit 1 with a clear line
        c = subprocess.run([anv1, "nao", "probe", "tcp://127.0.0.1:1", "--timeout", "500"], capture_output=True,
                           text=True, timeout=30)
        if c.returncode != 1 or "cannot connect" not in c.stderr:
            fail("unreachable robot: rc %d stderr %r" % (c.returncode, c.stderr))
        sim.send_signal(signal.SIGINT)
        rc = sim.wait(timeout=10)
        last = json.loads(sim.stdout.read().strip().splitlines()[-1])
        if rc != 0 or last["subscribers_left"] != 0 or last["calls"] < 10:
            fail("sim shutdown: rc %d, %r" % (rc, last))
    finally:
        if sim.poll() is None:
            sim.kill()
            sim.wait()
    print("OK")


if __name__ == "__main__":
    main()
