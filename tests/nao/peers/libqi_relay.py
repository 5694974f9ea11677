"""A NAO on the real libqi (PyPI `qi`) whose head and camera are another NAOqi endpoint's: ALMotion and
ALVideoDevice, with the NAOqi signatures, served by a libqi session and forwarded call by call through a
libqi client session to the URL given (`anv1 nao sim`, the simulated head). So a client of this
endpoint speaks to libqi while the world it moves is the simulator's (no ground truth is relayed: to
the client it is a robot).

Usage: libqi_relay.py tcp://HOST:PORT   (prints its own tcp:// endpoint on the first line of stdout,
serves until stdin closes or 300 s pass)
"""
import os
import sys
import threading

import qi


class ALMotion:
    def __init__(self, remote):
        self.remote = remote

    @qi.bind(qi.List(qi.Float), (qi.Dynamic, qi.Bool))
    def getAngles(self, names, use_sensors):
        return self.remote.getAngles(names, use_sensors)

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic, qi.Float))
    def setAngles(self, names, angles, fraction):
        self.remote.setAngles(names, angles, fraction)

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic, qi.Float))
    def changeAngles(self, names, changes, fraction):
        self.remote.changeAngles(names, changes, fraction)

    @qi.bind(qi.Void, (qi.Dynamic, qi.Dynamic))
    def setStiffnesses(self, names, values):
        self.remote.setStiffnesses(names, values)

    @qi.bind(qi.Dynamic, (qi.Dynamic,))
    def getLimits(self, name):
        return self.remote.getLimits(name)


class ALVideoDevice:
    def __init__(self, remote):
        self.remote = remote

    @qi.bind(qi.String, (qi.String, qi.Int32, qi.Int32, qi.Int32, qi.Int32))
    def subscribeCamera(self, name, camera, resolution, color_space, fps):
        return self.remote.subscribeCamera(name, camera, resolution, color_space, fps)

    @qi.bind(qi.Dynamic, (qi.String,))
    def getImageRemote(self, handle):
        return self.remote.getImageRemote(handle)

    @qi.bind(qi.Bool, (qi.String,))
    def unsubscribe(self, handle):
        return self.remote.unsubscribe(handle)

    @qi.bind(qi.List(qi.String), ())
    def getSubscribers(self):
        return self.remote.getSubscribers()


def main():
    threading.Timer(300.0, lambda: os._exit(3)).start()
    upstream = qi.Session()
    upstream.connect(sys.argv[1])
    session = qi.Session()
    session.listenStandalone("tcp://127.0.0.1:0")
    session.registerService("ALMotion", ALMotion(upstream.service("ALMotion")))
    session.registerService("ALVideoDevice", ALVideoDevice(upstream.service("ALVideoDevice")))
    endpoint = [e for e in session.endpoints() if e.startswith("tcp://127.0.0.1:")][0]
    sys.stdout.write(endpoint + "\n")
    sys.stdout.flush()
    sys.stdin.read()  # until the test closes our stdin
    os._exit(0)


if __name__ == "__main__":
    main()
