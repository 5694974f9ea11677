"""A fake NAO on the real libqi (PyPI `qi`): ALMotion and ALVideoDevice with the NAOqi signatures.

Listens on tcp://127.0.0.1:0 (an ephemeral loopback port), prints the endpoint on the first line
of stdout, and serves until stdin closes (the test ends) or 120 s pass. The head moves instantly.

With --split, ALMotion lives in a second libqi session listening on its own port (printed on the
second line), as a module in another process of a robot would: its ServiceInfo endpoint differs
from the directory's, and a client has to connect there.
"""
import os
import sys
import threading

import qi

JOINTS = {"HeadYaw": (-2.0857, 2.0857, 8.26818, 0.547), "HeadPitch": (-0.671952, 0.514872, 7.19, 1.543)}


def joint_names(names):
    names = [names] if isinstance(names, str) else list(names)
    out = []
    for n in names:
        if n == "Head":
            out += ["HeadYaw", "HeadPitch"]
        elif n in JOINTS:
            out.append(n)
        else:
            raise RuntimeError("ALMotion: unknown joint '%s'" % n)
    return out


def as_list(v, n):
    return [float(v)] * n if isinstance(v, (int, float)) else [float(x) for x in v]


class ALMotion:
    def __init__(self):
        self.angles = {"HeadYaw": 0.0, "HeadPitch": 0.0}
        self.stiffness = {"HeadYaw": 0.0, "HeadPitch": 0.0}
        self.log = []

    @qi.bind(qi.List(qi.Float), (qi.Dynamic, qi.Bool))
    def getAngles(self, names, use_sensors):
        self.log.append("getAngles")
        return [self.angles[j] for j in joint_names(names)]

    def _move(self, names, values, fraction, relative):
        js = joint_names(names)
        if not 0.0 < fraction <= 1.0:
            raise RuntimeError("fractionMaxSpeed out of range")
        for j, v in zip(js, as_list(values, len(js))):
            if self.stiffness[j] > 0:
                lo, hi = JOINTS[j][0], JOINTS[j][1]
                self.angles[j] = min(hi, max(lo, (self.angles[j] if relative else 0.0) + v))

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic, qi.Float))
    def setAngles(self, names, angles, fraction):
        self.log.append("setAngles")
        self._move(names, angles, fraction, False)

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic, qi.Float))
    def changeAngles(self, names, changes, fraction):
        self.log.append("changeAngles")
        self._move(names, changes, fraction, True)

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic))
    def setStiffnesses(self, names, values):
        self.log.append("setStiffnesses")
        js = joint_names(names)
        for j, v in zip(js, as_list(values, len(js))):
            self.stiffness[j] = v

    @qi.bind(qi.Dynamic, (qi.Dynamic,))
    def getLimits(self, name):
        self.log.append("getLimits")
        return [list(JOINTS[j]) for j in joint_names(name)]

    @qi.bind(qi.List(qi.String), ())
    def callLog(self):
        return self.log


class ALVideoDevice:
    def __init__(self):
        self.subscribers = {}
        self.count = 0

    @qi.bind(qi.String, (qi.String, qi.Int32, qi.Int32, qi.Int32, qi.Int32))
    def subscribeCamera(self, name, camera, resolution, color_space, fps):
        sizes = {8: (40, 30), 7: (80, 60), 0: (160, 120), 1: (320, 240), 2: (640, 480)}
        if resolution not in sizes or color_space not in (11, 13):
            raise RuntimeError("ALVideoDevice: unsupported resolution or colour space")
        handle = "%s_%d" % (name, self.count)
        self.count += 1
        self.subscribers[handle] = (sizes[resolution], color_space, camera)
        return handle

    @qi.bind(qi.Dynamic, (qi.String,))
    def getImageRemote(self, handle):
        if handle not in self.subscribers:
            raise RuntimeError("ALVideoDevice: unknown subscriber '%s'" % handle)
        (w, h), cs, cam = self.subscribers[handle]
        # Pixel (x, y) = (x % 256, y % 256, 7) in RGB; BGR swaps the first and last byte.
        px = bytearray()
        for y in range(h):
            for x in range(w):
                r, g, b = x % 256, y % 256, 7
                px += bytes((r, g, b) if cs == 11 else (b, g, r))
        return [w, h, 3, cs, 1, 2, bytes(px), cam, 0.53, 0.42, -0.53, -0.42]

    @qi.bind(qi.Bool, (qi.String,))
    def unsubscribe(self, handle):
        return self.subscribers.pop(handle, None) is not None

    @qi.bind(qi.List(qi.String), ())
    def getSubscribers(self):
        return sorted(self.subscribers)


def main():
    threading.Timer(120.0, lambda: os._exit(3)).start()
    session = qi.Session()
    session.listenStandalone("tcp://127.0.0.1:0")
    motion, video = ALMotion(), ALVideoDevice()
    endpoint = [e for e in session.endpoints() if e.startswith("tcp://127.0.0.1:")][0]
    keep = []
    if "--split" in sys.argv:
        other = qi.Session()
        other.connect(endpoint)
        other.listen("tcp://127.0.0.1:0")
        other.registerService("ALMotion", motion)
        keep.append(other)
        motion_endpoint = [e for e in other.endpoints() if e.startswith("tcp://127.0.0.1:")][0]
    else:
        session.registerService("ALMotion", motion)
        motion_endpoint = endpoint
    session.registerService("ALVideoDevice", video)
    sys.stdout.write(endpoint + "\n" + motion_endpoint + "\n")
    sys.stdout.flush()
    sys.stdin.read()  # until the test closes our stdin
    os._exit(0)


if __name__ == "__main__":
    main()
